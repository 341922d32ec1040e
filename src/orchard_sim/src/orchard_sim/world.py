# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Orchard world file: strict loading, validation and scene generation.

The world file format is documented in the package README ("Writing a world
file"). Everything is in the ``map`` frame, metres and degrees. Loading never
guesses: an unknown key, a missing key or a value out of range raises
:class:`WorldError` whose message names the offending key, e.g.
``rows[1].trunk_radius: must be >= 0, got -0.1``.
"""

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple, Type

import numpy as np
import numpy.typing as npt
import yaml

from orchard_control.block import BlockError, parse_block

#: Maximum range (m) of each LMS 2xx range mode: 8183 counts in mm or cm.
RANGE_MODES = {"8m": 8.183, "80m": 81.83}
#: Angular resolutions (deg) of a 180 deg LMS 2xx scan.
RESOLUTIONS_DEG = (1.0, 0.5, 0.25)


class WorldError(ValueError):
    """A world file that cannot be used; the message names the key."""


INF = float("inf")


@dataclass
class RowSpec:
    """One straight line of trees.

    Heights are above the ground at each trunk (m); absent, a trunk and its
    canopy are infinitely tall, as in the planar simulator.
    """
    start: Tuple[float, float]
    end: Tuple[float, float]
    tree_spacing: float
    trunk_radius: float
    canopy_radius: float = 0.0
    position_jitter: float = 0.0
    missing: List[Tuple[float, float]] = field(default_factory=list)
    trunk_height: float = INF
    canopy_bottom: float = -INF   # absent: the canopy reaches down to the ground
    canopy_top: float = INF

    @property
    def has_heights(self) -> bool:
        """True when a trunk or canopy height is finite (the 3D ray-cast is needed)."""
        return (math.isfinite(self.trunk_height)
                or (self.canopy_radius > 0.0 and (math.isfinite(self.canopy_bottom)
                                                  or math.isfinite(self.canopy_top))))

    @property
    def length(self) -> float:
        """Distance (m) from the first to the last nominal trunk."""
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    @property
    def direction(self) -> np.ndarray:
        """Unit vector (2,) (map) from start to end."""
        d = np.subtract(self.end, self.start)
        return d / np.linalg.norm(d)


#: What an obstacle returns to the scanner (ObstacleSpec.surface).
OBSTACLE_SURFACES = ("normal", "unreadable")


@dataclass
class ObstacleSpec:
    """A round obstacle that appears at ``appear_at_s`` (sim time, s).

    ``surface``: ``normal`` returns ranges; ``unreadable`` (a retro-reflective
    vest dazzling the scanner, a black object returning no signal) gives the
    beams that hit it no range at all: NaN, as the driver reports the LMS's
    invalid codes.
    """
    x: float
    y: float
    radius: float
    appear_at_s: float = 0.0
    surface: str = "normal"
    height: float = INF       #: m above the ground; absent: infinitely tall


#: When each beam of a scan is taken (ScannerSpec.beam_timing).
BEAM_TIMINGS = ("instant", "sweep")


@dataclass
class ScannerSpec:
    """Scanner settings of the simulated LMS.

    The sensor model (package README, "The field models"): Gaussian range
    noise ``noise_std`` (m); each beam read invalid (NaN, as the driver reads
    the LMS's error codes) with probability ``dropout_prob``; a beam passes
    through each canopy it meets with probability ``foliage_porosity``; a
    beam ``beam_width_deg`` wide (0: a line) returns the mean range of what
    its footprint covers (mixed pixels at edges); ``beam_timing`` ``sweep``
    takes each beam at its own time in the mirror's rotation.
    """
    noise_std: float = 0.025
    resolution_deg: float = 1.0
    range_mode: str = "80m"
    dropout_prob: float = 0.0
    foliage_porosity: float = 0.0
    beam_width_deg: float = 0.0
    beam_timing: str = "instant"

    @property
    def max_range(self) -> float:
        """Largest range (m) the scanner reports; beyond it: no return."""
        return RANGE_MODES[self.range_mode]


@dataclass
class TerrainSpec:
    """The ground: a plane sloped along and across the lane plus a seeded
    roughness (RMS height amplitude_m, central wavelength wavelength_m)."""
    slope_along_deg: float = 0.0     #: positive: uphill in the rows' direction
    slope_across_deg: float = 0.0    #: positive: rising to the lane's left
    roughness_amplitude_m: float = 0.0
    roughness_wavelength_m: float = 1.0


@dataclass
class MountSpec:
    """Where the laser really is in the gps_antenna frame (m, deg), when it
    differs from the stack's calibration.yaml. ``z`` None: the calibration's."""
    x: float
    y: float
    yaw_deg: float
    z: Optional[float] = None
    roll_deg: float = 0.0
    pitch_deg: float = 0.0      #: positive: the scan plane tilted nose down


@dataclass
class WorldSpec:
    """A validated world file (map frame: m; start_pose yaw in deg)."""
    rows: List[RowSpec]
    start_pose: Tuple[float, float, float]
    goal_along_lane: float
    clutter_density_per_m2: float = 0.0
    clutter_radius: float = 0.02
    clutter_radius_max: float = 0.02  # weeds' radii are drawn in [radius, radius_max]
    clutter_clear_width: float = 0.0
    obstacles: List[ObstacleSpec] = field(default_factory=list)
    specified_segment: Optional[Tuple[float, float]] = None
    scanner: ScannerSpec = field(default_factory=ScannerSpec)
    seed: int = 0
    name: str = ""
    clutter_height: float = INF      #: m above the ground; absent: infinitely tall
    terrain: Optional[TerrainSpec] = None   #: None: flat ground at z = 0
    true_mount: Optional[MountSpec] = None  #: None: the laser is where calibration.yaml says
    #: the block of lanes to drive (orchard_control.block.Block), None: one lane
    block: Optional[Any] = None

    @property
    def needs_3d(self) -> bool:
        """True when a scan needs the 3D ray-cast: terrain, heights, a tilted
        true mount, wide beams, porous canopies or beams taken during the sweep.
        Without any of them the scan plane is level, everything is infinitely
        tall, and the planar ray-cast gives the same ranges."""
        sc = self.scanner
        tilted = self.true_mount is not None and (self.true_mount.roll_deg != 0.0
                                                  or self.true_mount.pitch_deg != 0.0)
        return (self.terrain is not None or tilted or sc.beam_width_deg > 0.0
                or sc.foliage_porosity > 0.0 or sc.beam_timing != "instant"
                or any(r.has_heights for r in self.rows)
                or math.isfinite(self.clutter_height)
                or any(math.isfinite(o.height) for o in self.obstacles))


# ----------------------------------------------------------------------------
# validation helpers: each takes the dotted path of the value for the message


def _fail(path, msg):
    raise WorldError("%s: %s" % (path, msg))


def _mapping(value, path, allowed, required=()):
    if not isinstance(value, dict):
        _fail(path, "must be a mapping, got %s" % type(value).__name__)
    for key in value:
        if key not in allowed:
            _fail("%s.%s" % (path, key) if path else str(key),
                  "unknown key (allowed: %s)" % ", ".join(allowed))
    for key in required:
        if key not in value:
            _fail("%s.%s" % (path, key) if path else key, "required key is missing")
    return value


def _number(value, path, minimum=None, strict=False, maximum=None):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(path, "must be a number, got %r" % (value,))
    try:
        value = float(value)
    except OverflowError:  # an integer beyond the float range
        _fail(path, "must be finite, got %r" % value)
    if not math.isfinite(value):
        _fail(path, "must be finite, got %r" % value)
    if minimum is not None:
        if strict and value <= minimum:
            _fail(path, "must be > %g, got %g" % (minimum, value))
        if not strict and value < minimum:
            _fail(path, "must be >= %g, got %g" % (minimum, value))
    if maximum is not None and value > maximum:
        _fail(path, "must be <= %g, got %g" % (maximum, value))
    return value


def _vector(value, path, n):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        _fail(path, "must be a list of %d numbers, got %r" % (n, value))
    return tuple(_number(v, "%s[%d]" % (path, i)) for i, v in enumerate(value))


def _interval(value, path, minimum=None):
    a, b = _vector(value, path, 2)
    if minimum is not None and a < minimum:
        _fail(path, "must start at >= %g, got %g" % (minimum, a))
    if b <= a:
        _fail(path, "end must be > start, got [%g, %g]" % (a, b))
    return (a, b)


def _parse_row(raw, path):
    _mapping(raw, path,
             ("start", "end", "tree_spacing", "trunk_radius", "canopy_radius",
              "position_jitter", "missing", "trunk_height", "canopy_bottom", "canopy_top"),
             ("start", "end", "tree_spacing", "trunk_radius"))
    row = RowSpec(
        start=_vector(raw["start"], path + ".start", 2),
        end=_vector(raw["end"], path + ".end", 2),
        tree_spacing=_number(raw["tree_spacing"], path + ".tree_spacing", 0.0, strict=True),
        trunk_radius=_number(raw["trunk_radius"], path + ".trunk_radius", 0.0),
        canopy_radius=_number(raw.get("canopy_radius", 0.0), path + ".canopy_radius", 0.0),
        position_jitter=_number(raw.get("position_jitter", 0.0),
                                path + ".position_jitter", 0.0))
    if row.length < 1e-6:
        _fail(path + ".end", "must differ from start")
    if row.canopy_radius and row.canopy_radius < row.trunk_radius:
        _fail(path + ".canopy_radius",
              "must be 0 or >= trunk_radius (%g), got %g" % (row.trunk_radius,
                                                             row.canopy_radius))
    missing = raw.get("missing", [])
    if missing is None:
        missing = []
    if not isinstance(missing, list):
        _fail(path + ".missing", "must be a list of [from, to] intervals")
    row.missing = [_interval(m, "%s.missing[%d]" % (path, i), 0.0)
                   for i, m in enumerate(missing)]
    if "trunk_height" in raw:
        row.trunk_height = _number(raw["trunk_height"], path + ".trunk_height", 0.0, strict=True)
    for key in ("canopy_bottom", "canopy_top"):
        if key in raw and not row.canopy_radius:
            _fail("%s.%s" % (path, key), "needs canopy_radius > 0")
    if "canopy_bottom" in raw:
        row.canopy_bottom = _number(raw["canopy_bottom"], path + ".canopy_bottom", 0.0)
    if "canopy_top" in raw:
        row.canopy_top = _number(raw["canopy_top"], path + ".canopy_top", 0.0, strict=True)
        if row.canopy_top <= max(row.canopy_bottom, 0.0):
            _fail(path + ".canopy_top", "must be > canopy_bottom (%g), got %g"
                  % (max(row.canopy_bottom, 0.0), row.canopy_top))
    return row


def _parse_terrain(raw):
    _mapping(raw, "terrain", ("slope_deg", "roughness"))
    spec = TerrainSpec()
    if raw.get("slope_deg") is not None:
        sl = _mapping(raw["slope_deg"], "terrain.slope_deg", ("along", "across"))
        spec.slope_along_deg = _number(sl.get("along", 0.0), "terrain.slope_deg.along",
                                       -30.0, maximum=30.0)
        spec.slope_across_deg = _number(sl.get("across", 0.0), "terrain.slope_deg.across",
                                        -30.0, maximum=30.0)
    if raw.get("roughness") is not None:
        ro = _mapping(raw["roughness"], "terrain.roughness", ("amplitude_m", "wavelength_m"),
                      ("amplitude_m", "wavelength_m"))
        spec.roughness_amplitude_m = _number(ro["amplitude_m"], "terrain.roughness.amplitude_m",
                                             0.0, maximum=0.5)
        spec.roughness_wavelength_m = _number(ro["wavelength_m"],
                                              "terrain.roughness.wavelength_m", 0.2,
                                              maximum=100.0)
    return spec


def _parse_true_mount(raw):
    _mapping(raw, "true_mount", ("x", "y", "z", "yaw_deg", "roll_deg", "pitch_deg"),
             ("x", "y", "yaw_deg"))
    return MountSpec(
        x=_number(raw["x"], "true_mount.x"), y=_number(raw["y"], "true_mount.y"),
        yaw_deg=_number(raw["yaw_deg"], "true_mount.yaw_deg", -180.0, maximum=180.0),
        z=_number(raw["z"], "true_mount.z") if raw.get("z") is not None else None,
        roll_deg=_number(raw.get("roll_deg", 0.0), "true_mount.roll_deg", -30.0, maximum=30.0),
        pitch_deg=_number(raw.get("pitch_deg", 0.0), "true_mount.pitch_deg", -30.0,
                          maximum=30.0))


def _parse_scanner(raw):
    s = _mapping(raw, "scanner", ("noise_std", "resolution_deg", "range_mode", "dropout_prob",
                                  "foliage_porosity", "beam_width_deg", "beam_timing"))
    sc = ScannerSpec()
    sc.noise_std = _number(s.get("noise_std", sc.noise_std), "scanner.noise_std", 0.0)
    res = _number(s.get("resolution_deg", sc.resolution_deg), "scanner.resolution_deg")
    if res not in RESOLUTIONS_DEG:
        _fail("scanner.resolution_deg", "must be one of 1.0, 0.5, 0.25, got %g" % res)
    sc.resolution_deg = res
    mode = s.get("range_mode", sc.range_mode)
    if not isinstance(mode, str) or mode not in RANGE_MODES:
        _fail("scanner.range_mode", "must be one of %s, got %r"
              % (", ".join(sorted(RANGE_MODES)), mode))
    sc.range_mode = mode
    sc.dropout_prob = _number(s.get("dropout_prob", 0.0), "scanner.dropout_prob", 0.0,
                              maximum=1.0)
    sc.foliage_porosity = _number(s.get("foliage_porosity", 0.0), "scanner.foliage_porosity",
                                  0.0, maximum=1.0)
    sc.beam_width_deg = _number(s.get("beam_width_deg", 0.0), "scanner.beam_width_deg", 0.0,
                                maximum=5.0)
    timing = s.get("beam_timing", sc.beam_timing)
    if timing not in BEAM_TIMINGS:
        _fail("scanner.beam_timing", "must be one of %s, got %r"
              % ("|".join(BEAM_TIMINGS), timing))
    sc.beam_timing = timing
    return sc


def parse_world(raw: Optional[Dict[str, Any]], name: str = "") -> WorldSpec:
    """Validate a world given as parsed YAML.

    :param raw: the mapping read from the world file.
    :param name: label of the world (usually the file name).
    :returns: a WorldSpec.
    :raises WorldError: naming the first offending key.
    """
    if raw is None:
        _fail("world", "file is empty")
    if not isinstance(raw, dict):
        _fail("world", "must be a mapping, got %s" % type(raw).__name__)
    _mapping(raw, "",
             ("rows", "clutter", "obstacles", "start_pose", "goal_along_lane",
              "specified_segment", "scanner", "seed", "terrain", "true_mount", "block"),
             ("rows", "start_pose") + (() if "block" in raw else ("goal_along_lane",)))
    rows_raw = raw["rows"]
    if not isinstance(rows_raw, list) or not rows_raw:
        _fail("rows", "must be a non-empty list of rows")
    rows = [_parse_row(r, "rows[%d]" % i) for i, r in enumerate(rows_raw)]
    if len(rows) >= 2:
        cosang = abs(float(np.dot(rows[0].direction, rows[1].direction)))
        if cosang < math.cos(math.radians(5.0)):
            _fail("rows[1]", "must be parallel to rows[0] within 5 deg (the lane)")
        if float(np.dot(rows[0].direction, rows[1].direction)) < 0.0:
            _fail("rows[1]", "must run in the same direction as rows[0]")
    block = None
    if "block" in raw:
        try:
            block = parse_block(rows_raw, raw["block"])
        except BlockError as e:
            raise WorldError(str(e))
    goal = INF if "goal_along_lane" not in raw else _number(
        raw["goal_along_lane"], "goal_along_lane", 0.0, strict=True)
    world = WorldSpec(rows=rows,
                      start_pose=_vector(raw["start_pose"], "start_pose", 3),
                      goal_along_lane=goal, name=name, block=block)
    if "clutter" in raw and raw["clutter"] is not None:
        c = _mapping(raw["clutter"], "clutter",
                     ("density_per_m2", "radius", "radius_max", "clear_width", "height"))
        world.clutter_density_per_m2 = _number(c.get("density_per_m2", 0.0),
                                               "clutter.density_per_m2", 0.0)
        world.clutter_radius = _number(c.get("radius", 0.02), "clutter.radius", 0.0)
        world.clutter_radius_max = _number(c.get("radius_max", world.clutter_radius),
                                           "clutter.radius_max", world.clutter_radius)
        world.clutter_clear_width = _number(c.get("clear_width", 0.0), "clutter.clear_width",
                                            0.0)
        if "height" in c:
            world.clutter_height = _number(c["height"], "clutter.height", 0.0, strict=True)
    obstacles = raw.get("obstacles", []) or []
    if not isinstance(obstacles, list):
        _fail("obstacles", "must be a list")
    for i, o in enumerate(obstacles):
        p = "obstacles[%d]" % i
        _mapping(o, p, ("x", "y", "radius", "appear_at_s", "surface", "height"),
                 ("x", "y", "radius"))
        surface = o.get("surface", "normal")
        if surface not in OBSTACLE_SURFACES:
            _fail(p + ".surface", "must be one of %s, got %r"
                  % ("|".join(OBSTACLE_SURFACES), surface))
        world.obstacles.append(ObstacleSpec(
            x=_number(o["x"], p + ".x"), y=_number(o["y"], p + ".y"),
            radius=_number(o["radius"], p + ".radius", 0.0, strict=True),
            appear_at_s=_number(o.get("appear_at_s", 0.0), p + ".appear_at_s", 0.0),
            surface=surface,
            height=_number(o["height"], p + ".height", 0.0, strict=True) if "height" in o
            else INF))
    if raw.get("specified_segment") is not None:
        world.specified_segment = _interval(raw["specified_segment"], "specified_segment")
    if raw.get("scanner") is not None:
        world.scanner = _parse_scanner(raw["scanner"])
    if raw.get("terrain") is not None:
        world.terrain = _parse_terrain(raw["terrain"])
    if raw.get("true_mount") is not None:
        world.true_mount = _parse_true_mount(raw["true_mount"])
    if "seed" in raw:
        seed = raw["seed"]
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            _fail("seed", "must be an integer >= 0, got %r" % (seed,))
        world.seed = seed
    return world


def load_world(path: str) -> WorldSpec:
    """Read and validate a world file.

    :param path: file name of the YAML world.
    :returns: a WorldSpec.
    :raises WorldError: the file is unreadable, not YAML or not a valid world.
    """
    return parse_world(read_yaml(path, WorldError), name=path)


def read_yaml(path: str, error: Type[Exception], first_line: bool = False) -> Any:
    """The document of a YAML file (the world and family loaders' reader).

    :param path: file name.
    :param error: the exception class raised, with a message that starts with path.
    :param first_line: keep only the first line of the parser's message.
    :returns: the parsed document (any YAML value).
    :raises error: the file is unreadable, not UTF-8 text or not YAML.
    """
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as e:
        raise error("%s: cannot read: %s" % (path, e.strerror))
    except UnicodeDecodeError as e:
        raise error("%s: not UTF-8 text: %s" % (path, e.reason))
    except yaml.YAMLError as e:
        raise error("%s: not valid YAML: %s"
                    % (path, str(e).splitlines()[0] if first_line else e))


# ----------------------------------------------------------------------------
# lane frame


def sorted_rows(world: WorldSpec) -> List[RowSpec]:
    """The rows sorted across the block, most negative lateral offset first.

    Looking along the block's +x (orchard_control.block's order; without a
    block, the file's order)."""
    if world.block is None:
        return list(world.rows)
    ux, uy = world.block.direction
    return sorted(world.rows, key=lambda r: -uy * (r.start[0] + r.end[0])
                  + ux * (r.start[1] + r.end[1]))


class Lane:
    """The lane between rows[0] and rows[1] (or along rows[0] if it is alone);
    in a block world the block's first lane.

    Lane coordinates: ``s`` along the rows from the midpoint of the two rows'
    start points, ``n`` to the left of the lane direction. The target course is
    the midline (n = 0).
    """

    def __init__(self, world: WorldSpec, index: Optional[int] = None) -> None:
        """
        :param world: the world.
        :param index: in a block world, the lane (between the sorted rows
            index and index + 1); default its first lane.
        """
        rows = world.rows
        if world.block is not None:
            i = world.block.lanes[0] if index is None else index
            srt = sorted_rows(world)
            rows = [srt[i], srt[i + 1]]
        r0 = rows[0]
        if len(rows) >= 2:
            r1 = rows[1]
            d = r0.direction + r1.direction
            self.origin = 0.5 * (np.asarray(r0.start) + np.asarray(r1.start))
        else:
            r1 = None
            d = r0.direction
            self.origin = np.asarray(r0.start, dtype=float)
        self.u = d / np.linalg.norm(d)
        self.nrm = np.array([-self.u[1], self.u[0]])
        self.yaw = math.atan2(self.u[1], self.u[0])
        # Offsets (n) of the nominal row lines that bound the lane.
        self.row_n = [self.to_lane(r.start[0], r.start[1])[1] for r in rows[:2]]
        if r1 is None:
            self.width = float("nan")
        else:
            self.width = abs(self.row_n[0] - self.row_n[1])

    def to_lane(self, x: npt.ArrayLike, y: npt.ArrayLike) -> Tuple[Any, Any]:
        """Map point -> lane coordinates; arrays broadcast.

        :param x: map x (m).
        :param y: map y (m).
        :returns: (s, n) lane coordinates (m), scalars or arrays like x and y.
        """
        dx = np.asarray(x) - self.origin[0]
        dy = np.asarray(y) - self.origin[1]
        return dx * self.u[0] + dy * self.u[1], dx * self.nrm[0] + dy * self.nrm[1]

    def truth(self, x: float, y: float, yaw: float) -> Tuple[float, float, float]:
        """Ground truth of a base_link pose in the map.

        :param x: base_link x (m, map).
        :param y: base_link y (m, map).
        :param yaw: base_link heading (rad, map).
        :returns: (lateral_error m, heading_error rad, along_lane m) with the
            signs of orchard_msgs/RowEstimate: lateral_error is positive
            when the centreline lies to the left of base_link, heading_error
            positive when the rows turn left relative to the vehicle.
        """
        s, n = self.to_lane(x, y)
        heading = wrap_half_pi(self.yaw - yaw)
        # The perpendicular distance to the midline, signed as seen from the
        # vehicle: the midline is to the left when base_link is at n < 0.
        return -n, heading, s


def wrap_pi(a: float) -> float:
    """Angle into [-pi, pi).

    :param a: angle (rad).
    :returns: the same direction (rad) in [-pi, pi).
    """
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def wrap_half_pi(a: float) -> float:
    """Line direction into (-pi/2, pi/2].

    :param a: direction of an undirected line (rad).
    :returns: the same line's direction (rad) in (-pi/2, pi/2].
    """
    a = wrap_pi(a)
    if a > math.pi / 2:
        a -= math.pi
    elif a <= -math.pi / 2:
        a += math.pi
    return a


# ----------------------------------------------------------------------------
# scene


@dataclass
class Scene:
    """The circles of one world instance (map frame, m)."""
    trunks: np.ndarray            # (N, 3): x, y, r
    canopies: np.ndarray          # (M, 3)
    clutter: np.ndarray           # (K, 3)
    obstacles: np.ndarray         # (J, 3)
    obstacle_appear_s: np.ndarray  # (J,)
    obstacle_unreadable: Optional[np.ndarray] = None  # (J,) bool: beams hitting it read NaN
    # (., 2) lowest and highest point above the ground at each centre (m);
    # None: -inf, +inf (infinitely tall)
    trunk_z: Optional[np.ndarray] = None
    canopy_z: Optional[np.ndarray] = None
    clutter_z: Optional[np.ndarray] = None
    obstacle_z: Optional[np.ndarray] = None

    def __post_init__(self):
        self._cache = {}
        if self.obstacle_unreadable is None:
            self.obstacle_unreadable = np.zeros(len(self.obstacles), dtype=bool)
        tall = np.array([-np.inf, np.inf])
        for name, circles in (("trunk", self.trunks), ("canopy", self.canopies),
                              ("clutter", self.clutter), ("obstacle", self.obstacles)):
            if getattr(self, name + "_z") is None:
                setattr(self, name + "_z", np.tile(tall, (len(circles), 1)))

    def visible_cylinders(self, t: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The circles of visible_circles(t) as vertical cylinders.

        :param t: sim time (s).
        :returns: (cylinders (N, 5): x, y, r, z_lo, z_hi with the z range
            above the ground at the centre (m, +-inf: unbounded); porous (N,)
            bool: canopies; unreadable (N,) bool: obstacles whose hits read NaN),
            in the order of visible_circles(t).
        """
        n = int(np.count_nonzero(self.obstacle_appear_s <= t))
        key = ("cylinders", n)
        if key not in self._cache:
            shown = self.obstacle_appear_s <= t
            xy = self.visible_circles(t)
            z = np.vstack([self.trunk_z, self.canopy_z, self.clutter_z,
                           self.obstacle_z[shown]])
            porous = np.zeros(len(xy), dtype=bool)
            porous[len(self.trunks):len(self.trunks) + len(self.canopies)] = True
            unreadable = np.zeros(len(xy), dtype=bool)
            unreadable[len(xy) - int(shown.sum()):] = self.obstacle_unreadable[shown]
            self._cache[key] = (np.column_stack([xy, z]), porous, unreadable)
        return self._cache[key]

    def _stack(self, kind, t):
        # Rebuild only when another obstacle has appeared.
        n = int(np.count_nonzero(self.obstacle_appear_s <= t))
        key = (kind, n)
        if key not in self._cache:
            shown = self.obstacle_appear_s <= t
            obs = self.obstacles[shown]
            if kind == "unreadable":
                self._cache[key] = self.obstacles[shown & self.obstacle_unreadable]
            else:
                parts = [self.trunks, self.canopies, self.clutter] if kind == "visible" \
                    else [self.trunks]
                self._cache[key] = np.vstack(parts + [obs])
        return self._cache[key]

    def unreadable_circles(self, t: float) -> np.ndarray:
        """Obstacles present at sim time t (s) whose hits read NaN.

        :returns: (N, 3) x, y, r (m, map).
        """
        return self._stack("unreadable", t)

    def visible_circles(self, t: float) -> np.ndarray:
        """All circles the scanner can see at sim time t (s).

        :returns: (N, 3) x, y, r (m, map).
        """
        return self._stack("visible", t)

    def solid_circles(self, t: float) -> np.ndarray:
        """Circles the tractor must not touch at sim time t (s): trunks, obstacles.

        :returns: (N, 3) x, y, r (m, map).
        """
        return self._stack("solid", t)


def trunk_positions(row: RowSpec) -> np.ndarray:
    """Nominal trunk distances along a row, with the gaps removed.

    :param row: the row.
    :returns: distances (m) from row.start, one per trunk.
    """
    n = int(math.floor(row.length / row.tree_spacing + 1e-9))
    d = np.arange(n + 1) * row.tree_spacing
    keep = np.ones(d.shape, dtype=bool)
    for a, b in row.missing:
        keep &= ~((d >= a - 1e-9) & (d <= b + 1e-9))
    return d[keep]


def _lane_clutter(world: WorldSpec, rng: np.random.Generator,
                  index: Optional[int]) -> np.ndarray:
    """Weeds (N, 3: x, y, radius, m) in one lane (index None: rows[0], rows[1])."""
    lane = Lane(world, index)
    if index is None:
        r0, r1 = world.rows[0], world.rows[1]
    else:
        r0, r1 = sorted_rows(world)[index:index + 2]
    s0 = min(lane.to_lane(*r0.start)[0], lane.to_lane(*r1.start)[0])
    s1 = max(lane.to_lane(*r0.end)[0], lane.to_lane(*r1.end)[0])
    n_lo, n_hi = sorted(lane.row_n)
    # Keep weeds clear of the trunks themselves: inside the lane only.
    margin = max(r0.trunk_radius, r1.trunk_radius) + world.clutter_radius_max
    n_lo, n_hi = n_lo + margin, n_hi - margin
    # Two strips along the rows, clear_width kept free around the midline
    # (the driven track); sampled as one interval with the middle cut out.
    mid, half_clear = 0.5 * (n_lo + n_hi), 0.5 * world.clutter_clear_width
    strip = max(0.0, mid - half_clear - n_lo)
    area = max(0.0, (s1 - s0) * 2.0 * strip)
    k = rng.poisson(world.clutter_density_per_m2 * area)
    s = rng.uniform(s0, s1, k)
    w = rng.uniform(0.0, 2.0 * strip, k)
    n = np.where(w < strip, n_lo + w, mid + half_clear + (w - strip))
    xy = lane.origin[None, :] + s[:, None] * lane.u[None, :] + n[:, None] * lane.nrm[None, :]
    if world.clutter_radius_max > world.clutter_radius:
        radii = rng.uniform(world.clutter_radius, world.clutter_radius_max, k)
    else:
        radii = np.full(k, world.clutter_radius)
    return _apart(np.column_stack([xy, radii]), WEED_GAP_M)


#: m, the least gap between two weeds: each one stays a plant of its own
#: drawn size (two touching would be one object twice as wide).
WEED_GAP_M = 0.1


def _apart(circles: np.ndarray, gap: float) -> np.ndarray:
    """The circles (N, 3: x, y, radius, m) in order, without each one that
    comes within gap (m) of one kept before it."""
    keep: List[int] = []
    for i in range(len(circles)):
        d = np.hypot(circles[keep, 0] - circles[i, 0], circles[keep, 1] - circles[i, 1])
        if np.all(d >= circles[keep, 2] + circles[i, 2] + gap):
            keep.append(i)
    return circles[keep]


def build_scene(world: WorldSpec) -> Scene:
    """Place trunks, canopies, clutter and obstacles with the world's seed.

    :param world: the validated world.
    :returns: a Scene (m, map); the same world and seed always give the same scene.
    """
    rng = np.random.default_rng(world.seed)
    trunks, canopies, trunk_z, canopy_z = [], [], [], []
    for row in world.rows:
        d = trunk_positions(row)
        pts = np.asarray(row.start) + d[:, None] * row.direction[None, :]
        if row.position_jitter > 0.0:
            pts = pts + rng.normal(0.0, row.position_jitter, pts.shape)
        trunks.append(np.column_stack([pts, np.full(len(d), row.trunk_radius)]))
        trunk_z.append(np.tile([-np.inf, row.trunk_height], (len(d), 1)))
        if row.canopy_radius > 0.0:
            canopies.append(np.column_stack([pts, np.full(len(d), row.canopy_radius)]))
            canopy_z.append(np.tile([row.canopy_bottom, row.canopy_top], (len(d), 1)))
    empty = np.zeros((0, 3))
    empty_z = np.zeros((0, 2))
    clutter = empty
    if world.clutter_density_per_m2 > 0.0 and len(world.rows) >= 2:
        # one lane, or every lane of a block
        lanes = [None] if world.block is None else range(len(world.block.lane_table))
        clutter = np.vstack([_lane_clutter(world, rng, i) for i in lanes])
    obstacles = np.array([[o.x, o.y, o.radius] for o in world.obstacles]).reshape(-1, 3)
    appear = np.array([o.appear_at_s for o in world.obstacles], dtype=float)
    unreadable = np.array([o.surface == "unreadable" for o in world.obstacles], dtype=bool)
    return Scene(trunks=np.vstack(trunks) if trunks else empty,
                 canopies=np.vstack(canopies) if canopies else empty,
                 clutter=clutter, obstacles=obstacles, obstacle_appear_s=appear,
                 obstacle_unreadable=unreadable,
                 trunk_z=np.vstack(trunk_z) if trunk_z else empty_z,
                 canopy_z=np.vstack(canopy_z) if canopy_z else empty_z,
                 clutter_z=np.tile([-np.inf, world.clutter_height], (len(clutter), 1)),
                 obstacle_z=np.array([[-np.inf, o.height] for o in world.obstacles])
                 .reshape(-1, 2))
