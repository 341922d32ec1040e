# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Procedural orchards: a family of lanes (YAML of ranges) -> world files.

A family file gives, for every property of a lane, the range it is drawn
from (``[lo, hi]``: uniform; ``{choices: [...]}``: one of them). A seed
picks one lane: :func:`draw_world` returns a world mapping that
:func:`orchard_sim.world.parse_world` accepts, the same for the same family
and seed. The keys, their meaning and the hard limits they must respect are
in the package README ("Procedural orchards"); ``families/default.yaml``
covers all of them.
"""

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
import yaml

from orchard_tractor import finite

from .world import read_yaml

__all__ = ["FamilyError", "Family", "load_family", "parse_family", "draw_world", "dump_world",
           "OBSTACLE_KINDS"]

#: Obstacle kinds a family may place in the lane: radius (m) of the circle.
OBSTACLE_KINDS = {"person": 0.25, "post": 0.08, "bin": 0.35}
#: Where the rows end at the goal, the goal lies this far (m) before the last trunk.
ROW_END_GOAL_M = 1.0
#: Lanes start no nearer the first and the last trees than this (m) with a gap.
GAP_KEEP_OUT_M = 4.0


class FamilyError(ValueError):
    """A family file that cannot be used; the message names the key."""


def _fail(path: str, msg: str):
    raise FamilyError("%s: %s" % (path, msg))


# (key path, kind, hard lower bound, hard upper bound); kinds: range | prob | choice
_SPEC = (
    ("lane_width_m", "range", 2.2, 8.0),
    ("row_length_m", "range", 10.0, 200.0),
    ("tree_spacing_m", "range", 0.3, 10.0),
    ("trunk_radius_m", "range", 0.01, 0.5),
    ("canopy.radius_m", "range", 0.0, 2.0),
    ("canopy.none_prob", "prob", 0.0, 1.0),
    ("canopy.hedgerow_prob", "prob", 0.0, 1.0),
    ("canopy.swath_clearance_m", "value", 0.0, 2.0),
    ("swath.front_m", "value", 0.5, 10.0),
    ("swath.rear_m", "value", 0.0, 5.0),
    ("swath.half_width_m", "value", 0.3, 3.0),
    ("swath.margin_m", "value", 0.0, 1.0),
    ("position_jitter_m", "range", 0.0, 0.5),
    ("missing_tree_prob", "range", 0.0, 0.5),
    ("gaps.count", "range", 0.0, 10.0),
    ("gaps.length_m", "range", 0.5, 20.0),
    ("gaps.both_sides_prob", "prob", 0.0, 1.0),
    ("gaps.both_sides_max_m", "value", 0.0, 20.0),
    ("weeds.density_per_m2", "range", 0.0, 2.0),
    ("weeds.radius_m", "range", 0.005, 0.2),
    ("heading_deg", "range", -180.0, 180.0),
    ("rows_end_at_goal_prob", "prob", 0.0, 1.0),
    ("rows_beyond_goal_m", "range", 1.0, 50.0),
    ("start.before_trees_m", "range", 0.0, 20.0),
    ("start.lateral_m", "range", -1.0, 1.0),
    ("start.yaw_deg", "range", -30.0, 30.0),
    ("scanner.resolution_deg", "choice", None, None),
    ("scanner.noise_std_m", "range", 0.0, 0.2),
    ("obstacles.prob", "prob", 0.0, 1.0),
    ("obstacles.kinds", "choice", None, None),
    ("obstacles.along_m", "range", 0.0, 200.0),
    ("obstacles.lateral_m", "range", -2.0, 2.0),
)
_SECTIONS = ("swath", "canopy", "gaps", "weeds", "start", "scanner", "obstacles")


class Family:
    """A validated family: ``values[path]`` is (lo, hi), a probability, a
    number or a list of choices, by the key's kind."""

    def __init__(self, values: Dict[str, Any], name: str = ""):
        self.values = values
        self.name = name

    def __getitem__(self, path: str) -> Any:
        return self.values[path]


def _get(raw: Mapping[str, Any], path: str):
    cur: Any = raw
    for part in path.split("."):
        if not isinstance(cur, dict) or part not in cur:
            _fail(path, "required key is missing")
        cur = cur[part]
    return cur


def _num(value: Any, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not finite(value):
        _fail(path, "must be a finite number, got %r" % (value,))
    return float(value)


def parse_family(raw: Any, name: str = "") -> Family:
    """Validate a family given as parsed YAML.

    :param raw: the file's top-level mapping.
    :param name: label (the file name) for messages and world comments.
    :raises FamilyError: naming the first missing, unknown or bad key.
    """
    if not isinstance(raw, dict):
        _fail("family", "must be a mapping")
    known_top = {p.split(".")[0] for p, _, _, _ in _SPEC}
    for key in raw:
        if key not in known_top:
            _fail(str(key), "unknown key (allowed: %s)" % ", ".join(sorted(known_top)))
    for sec in _SECTIONS:
        allowed = sorted(p.split(".", 1)[1] for p, _, _, _ in _SPEC if p.startswith(sec + "."))
        if not isinstance(raw.get(sec), dict):
            _fail(sec, "must be a mapping with %s" % ", ".join(allowed))
        for key in raw[sec]:
            if key not in allowed:
                _fail("%s.%s" % (sec, key), "unknown key (allowed: %s)" % ", ".join(allowed))
    values: Dict[str, Any] = {}
    for path, kind, lo, hi in _SPEC:
        v = _get(raw, path)
        if kind == "range":
            if not isinstance(v, list) or len(v) != 2:
                _fail(path, "must be a range [lo, hi], got %r" % (v,))
            a, b = _num(v[0], path + "[0]"), _num(v[1], path + "[1]")
            if b < a:
                _fail(path, "hi must be >= lo, got [%g, %g]" % (a, b))
            if a < lo or b > hi:
                _fail(path, "must lie within [%g, %g], got [%g, %g]" % (lo, hi, a, b))
            values[path] = (a, b)
        elif kind in ("prob", "value"):
            x = _num(v, path)
            if not lo <= x <= hi:
                _fail(path, "must lie within [%g, %g], got %g" % (lo, hi, x))
            values[path] = x
        else:
            if not isinstance(v, dict) or list(v) != ["choices"] or not isinstance(
                    v["choices"], list) or not v["choices"]:
                _fail(path, "must be {choices: [...]} with at least one entry")
            values[path] = list(v["choices"])
    for r in values["scanner.resolution_deg"]:
        if r not in (1.0, 0.5, 0.25):
            _fail("scanner.resolution_deg", "choices must be 1.0, 0.5 or 0.25, got %r" % (r,))
    for k in values["obstacles.kinds"]:
        if not isinstance(k, str) or k not in OBSTACLE_KINDS:
            _fail("obstacles.kinds", "choices must be among %s, got %r"
                  % ("|".join(OBSTACLE_KINDS), k))
    need = 2.0 * (values["swath.half_width_m"] + values["swath.margin_m"]) + 0.4
    if values["lane_width_m"][0] < need - 1e-9:
        _fail("lane_width_m", "lanes narrower than %.2f m leave the swath (2 x (half_width_m "
              "+ margin_m) + 0.4) no room" % need)
    return Family(values, name)


def load_family(path: str) -> Family:
    """parse_family() of a YAML file.

    :raises FamilyError: the file is unreadable, not YAML or not a valid family.
    """
    raw = read_yaml(path, FamilyError, first_line=True)
    try:
        return parse_family(raw, name=path)
    except FamilyError as e:
        raise FamilyError("%s: %s" % (path, e))


def _uniform(rng: np.random.Generator, lohi: Tuple[float, float]) -> float:
    lo, hi = lohi
    return float(lo) if hi <= lo else float(rng.uniform(lo, hi))


def _gaps(rng: np.random.Generator, fam: Family, length: float,
          spacing: float) -> List[List[float]]:
    """Along-row intervals without trees for one row: gaps and single missing trees."""
    out = []
    lo, hi = GAP_KEEP_OUT_M, length - GAP_KEEP_OUT_M
    n = int(round(_uniform(rng, fam["gaps.count"])))
    for _ in range(n):
        g = _uniform(rng, fam["gaps.length_m"])
        if hi - lo <= g:
            break
        a = float(rng.uniform(lo, hi - g))
        out.append([a, a + g])
    p_missing = _uniform(rng, fam["missing_tree_prob"])
    k = int(math.floor(length / spacing + 1e-9))
    for i in range(1, k):
        if rng.random() < p_missing:
            d = i * spacing
            out.append([d - 0.25 * spacing, d + 0.25 * spacing])
    return out


def _merge(intervals: Sequence[Sequence[float]]) -> List[List[float]]:
    out: List[List[float]] = []
    for a, b in sorted(intervals):
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return out


def _limit_facing(left: List[List[float]], right: List[List[float]], max_overlap: float,
                  rng: np.random.Generator, fam: Family) -> List[List[float]]:
    """The right row's gaps, so that a gap facing a left gap overlaps it by at
    most max_overlap m; with both_sides_prob a left gap gets a facing one."""
    out = [list(g) for g in right]
    for c, d in left:
        if d - c > 1.0 and rng.random() < fam["gaps.both_sides_prob"]:
            ov = min(d - c, max_overlap)
            start = max(float(rng.uniform(c - 0.5 * ov, d - 0.5 * ov)), GAP_KEEP_OUT_M)
            out.append([start, start + ov])
    out = _merge(out)
    changed = True
    while changed:
        changed = False
        for i, (a, b) in enumerate(out):
            for c, d in left:
                lo, hi = max(a, c), min(b, d)
                if hi - lo > max_overlap + 1e-9:
                    # trees come back in the right row after max_overlap of blind travel
                    pieces = [[a, lo + max_overlap - 1e-3], [hi, b]]
                    out[i:i + 1] = [p for p in pieces if p[1] - p[0] > 1e-3]
                    changed = True
                    break
            if changed:
                break
    return _merge(out)


def _specified(length: float, gaps: Sequence[Sequence[float]],
               goal: float) -> Optional[List[float]]:
    """The longest stretch (>= 6 m, at most 10 m) of the lane without gaps, before the goal."""
    edges = [0.0] + [x for g in _merge(gaps) for x in g] + [min(length, goal)]
    best = None
    for a, b in zip(edges[0::2], edges[1::2]):
        a, b = a + 0.5, b - 0.5
        if b - a >= 6.0 and (best is None or b - a > best[1] - best[0]):
            best = [a, min(b, a + 10.0)]
    return [round(best[0], 3), round(best[1], 3)] if best else None


def draw_world(fam: Family, seed: int,
               obstacle: Optional[bool] = None) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """One lane of the family as a world mapping (parse_world accepts it).

    :param fam: the family.
    :param seed: picks the lane, and seeds the world's own scene (trunk
        jitter, weeds, noise); the same family and seed give the same world.
    :param obstacle: True: always an obstacle; False: never; None: with the
        family's obstacles.prob.
    :returns: (world mapping, what was drawn: lane width, row length, tree
        spacing, trunk and canopy radius, heading, whether the rows end at
        the goal, the obstacle's kind or None).
    """
    rng = np.random.default_rng([20261215, int(seed)])
    width = _uniform(rng, fam["lane_width_m"])
    length = _uniform(rng, fam["row_length_m"])
    spacing = _uniform(rng, fam["tree_spacing_m"])
    trunk = _uniform(rng, fam["trunk_radius_m"])
    # canopy: none, free-standing crowns, or a hedgerow (crowns that touch)
    canopy = 0.0
    u = rng.random()
    half = fam["swath.half_width_m"]
    max_canopy = 0.5 * width - half - fam["canopy.swath_clearance_m"]
    if u >= fam["canopy.none_prob"]:
        lo, hi = fam["canopy.radius_m"]
        if rng.random() < fam["canopy.hedgerow_prob"]:
            lo = max(lo, 0.5 * spacing)
        canopy = _uniform(rng, (lo, max(lo, hi)))
    jitter = _uniform(rng, fam["position_jitter_m"])
    # crowns move with their jittered trunks: the clearance holds for two
    # standard deviations of it
    canopy = min(canopy, max_canopy - 2.0 * jitter)
    if canopy < trunk + 0.02:
        canopy = 0.0
    heading = math.radians(_uniform(rng, fam["heading_deg"]))
    ux, uy = math.cos(heading), math.sin(heading)
    nx, ny = -uy, ux
    origin = (float(rng.uniform(-50.0, 50.0)), float(rng.uniform(-50.0, 50.0)))

    # rows ending at the goal: the goal is a metre before the last trunk, so
    # the run is complete only when the tractor drives to the row end (it
    # stops just past the last tree), not when it takes the end for a gap.
    # The last trunk stands at the last whole tree spacing (trunk_positions;
    # neither end tree is ever missing), up to one spacing short of `length`.
    last = math.floor(length / spacing + 1e-9) * spacing
    at_goal = rng.random() < fam["rows_end_at_goal_prob"]
    goal = last - ROW_END_GOAL_M if at_goal else last - _uniform(rng, fam["rows_beyond_goal_m"])
    goal = max(goal, 0.5 * length)

    left_gaps = _merge(_gaps(rng, fam, length, spacing))
    right_gaps = _limit_facing(left_gaps, _merge(_gaps(rng, fam, length, spacing)),
                               fam["gaps.both_sides_max_m"], rng, fam)

    def row(side: float, gaps: List[List[float]]) -> Dict[str, Any]:
        sx = origin[0] + side * 0.5 * width * nx
        sy = origin[1] + side * 0.5 * width * ny
        r = {"start": [round(sx, 4), round(sy, 4)],
             "end": [round(sx + length * ux, 4), round(sy + length * uy, 4)],
             "tree_spacing": round(spacing, 4), "trunk_radius": round(trunk, 4),
             "position_jitter": round(jitter, 4)}
        if canopy > 0.0:
            r["canopy_radius"] = round(canopy, 4)
        if gaps:
            r["missing"] = [[round(a, 3), round(b, 3)] for a, b in gaps]
        return r

    before = _uniform(rng, fam["start.before_trees_m"])
    lat = _uniform(rng, fam["start.lateral_m"])
    yaw = _uniform(rng, fam["start.yaw_deg"])
    # the whole footprint starts inside the lane, margin_m off the trees
    # (their crowns, else their trunks, which jitter towards it): in a narrow
    # lane or one of wide crowns the offset shrinks
    front, rear = fam["swath.front_m"], fam["swath.rear_m"]
    tree = max(trunk, canopy)
    cy, sy = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    reach = max(abs(fx * sy + fy * cy) for fx in (front, -rear) for fy in (half, -half))
    room = 0.5 * width - fam["swath.margin_m"] - tree - 2.0 * jitter - reach
    if room < 0.0:
        yaw, reach = 0.0, half
        room = max(0.0, 0.5 * width - fam["swath.margin_m"] - tree - 2.0 * jitter - half)
    lat = max(-room, min(room, lat))
    sx = origin[0] - before * ux + lat * nx
    sy = origin[1] - before * uy + lat * ny
    world: Dict[str, Any] = {
        "rows": [row(+1.0, left_gaps), row(-1.0, right_gaps)],
        "start_pose": [round(sx, 4), round(sy, 4),
                       round(math.degrees(heading) + yaw, 4)],
        "goal_along_lane": round(goal, 3),
        "scanner": {"noise_std": round(_uniform(rng, fam["scanner.noise_std_m"]), 4),
                    "resolution_deg": float(rng.choice(fam["scanner.resolution_deg"])),
                    "range_mode": "80m"},
        "seed": int(seed),
    }
    density = _uniform(rng, fam["weeds.density_per_m2"])
    if density > 0.0:
        r_lo, r_hi = fam["weeds.radius_m"]
        world["clutter"] = {"density_per_m2": round(density, 4), "radius": round(r_lo, 4),
                            "radius_max": round(r_hi, 4)}
    spec = _specified(length, left_gaps + right_gaps, goal)
    if spec:
        world["specified_segment"] = spec
    with_obstacle = (rng.random() < fam["obstacles.prob"]) if obstacle is None else obstacle
    if with_obstacle:
        kind = str(rng.choice(fam["obstacles.kinds"]))
        along = min(_uniform(rng, fam["obstacles.along_m"]), goal - 2.0)
        olat = _uniform(rng, fam["obstacles.lateral_m"])
        world["obstacles"] = [{
            "x": round(origin[0] + along * ux + olat * nx, 4),
            "y": round(origin[1] + along * uy + olat * ny, 4),
            "radius": OBSTACLE_KINDS[kind]}]
    else:
        kind = None
    info = {
        "lane_width_m": round(width, 3), "row_length_m": round(length, 3),
        "tree_spacing_m": round(spacing, 3), "trunk_radius_m": round(trunk, 3),
        "canopy_radius_m": round(canopy, 3), "heading_deg": round(math.degrees(heading), 2),
        "rows_end_at_goal": bool(at_goal), "obstacle": kind}
    return world, info


def dump_world(world: Dict[str, Any], info: Dict[str, Any], family_name: str, seed: int) -> str:
    """The world as YAML text with a header saying where it came from and what was drawn."""
    head = ["# Generated by `rosrun orchard_sim make_world --family %s --seed %d`."
            % (family_name, seed),
            "# " + ", ".join("%s %s" % (k, v) for k, v in info.items())]
    return "\n".join(head) + "\n" + yaml.safe_dump(world, sort_keys=False,
                                                   default_flow_style=None)
