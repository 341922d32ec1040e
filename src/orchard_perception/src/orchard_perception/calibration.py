"""Scanner mounting calibration against a surveyed wall (Barawid et al. 2007, eqs. 5-16).

ROS-free: numpy only (matplotlib for the optional residual plot, imported lazily).

Geometry and sign conventions
=============================

World: UTM, E (east) and N (north), metres; angles counter-clockwise from east.

Vehicle: the antenna frame ``gps_antenna`` has its origin at the RTK-GPS antenna
and the vehicle's axes (REP 103: x forward, y left, z up). The vehicle heading
``eta`` (CSV ``vehicle_yaw_deg``) is the direction of x, CCW from east.

Scanner: the ``laser`` frame sits at ``(x, y)`` in ``gps_antenna`` and is turned
by ``yaw`` (CCW) about z. These three numbers are the unknowns.

Wall: two surveyed points ``W0 = (wall_e0, wall_n0)``, ``W1 = (wall_e1,
wall_n1)``. Its direction is ``nu = atan2(N1 - N0, E1 - E0)`` and its unit
left normal (pointing to the left of the direction W0 -> W1) is
``n = (-sin nu, cos nu)``. The signed distance of a point P from the wall is
``s(P) = n . (P - W0)``: positive to the left of W0 -> W1. Eqs. (6)-(7) are
this with ``alpha = -sin nu``, ``beta = cos nu``, ``c = -n . W0`` but without
the absolute value.

Per observation i:

* ``psi_i = eta_i - nu`` (eq. 8): the vehicle's heading relative to the wall.
* ``D_i = s(antenna_i)`` (eq. 7, signed).
* ``E_i``: the scanner's perpendicular distance from the wall, from the scan
  (CSV ``laser_wall_distance``, always >= 0). A scanner that sees the wall is
  on the same side of it as its antenna (the vehicle cannot straddle a solid
  wall), so its signed distance is ``E_i = sign(D_i) |E_i|``.
* ``kappa_i`` (CSV ``laser_wall_angle_deg``): direction of the wall line in the
  scanner frame, CCW from the scanner's x axis, in [0, 180). A wall straight
  across the view is 90.

The laser sits at ``antenna + R(eta) (x, y)`` in the world, so its signed
distance is

    E_i = D_i + n . R(eta_i) (x, y) = D_i + x sin(psi_i) + y cos(psi_i)

which is the paper's eq. (10), ``a cos psi + b sin psi = E - D``, with

    a = y    (lateral offset of the scanner, REP 103: positive to the LEFT)
    b = x    (forward offset of the scanner)

Check with the paper's tractor, facing its wall: ``psi = -90 deg``, the front
scanner is nearer the wall than the antenna (E < D) and eq. (10) gives
``-b = E - D < 0``, so b = 2.57 m is forward, as on their tractor.

The wall's direction in the scanner frame is ``nu - (eta + yaw)``, so
``kappa = nu - eta - yaw = -(psi + yaw)`` (mod 180). The paper's kappa is
measured the other way, as the direction of the scanner axis from the wall
(``kappa_paper = psi + delta``, like its ``psi = eta - nu`` for the vehicle
axis), hence ``kappa_paper = -kappa`` and eq. (9) reads

    delta = kappa_paper - psi = -kappa - psi   (wrapped to [-90, 90) deg)

and ``delta`` is the scanner yaw, CCW positive. The wall line has no
direction, so each ``delta_i`` is only known modulo 180 deg; they are centred
on their doubled-angle circular mean before averaging.

Where this deviates from the paper
----------------------------------

Eq. (7) takes ``abs()`` and eq. (10) uses the unsigned E and D. That is right
only when the surveyed wall direction nu is chosen with the vehicle on its
left (``s > 0``). With the vehicle on the other side, the unsigned form flips
the sign of both a and b. Signed distances (both ``E`` and ``D`` relative to
the left normal of W0 -> W1) make eq. (10) hold for either side and either
order of the two surveyed points.

The paper does not state the handedness of its vehicle frame or of its angles,
so the sign of its lateral offset (a = -0.056 m) cannot be recovered from the
text alone. With the CCW angles used here, ``a = y``: the paper's result reads
``x = 2.57 m forward, y = -0.056 m (0.056 m to the right), yaw = +2.8 deg``.

Least squares
-------------

Eqs. (11)-(16): ``F_i = D_i - E_i`` and the 2x2 normal equations

    [sum c^2  sum cs] [a]     [sum c F]
    [sum cs   sum s^2] [b] = -[sum s F]     (c = cos psi_i, s = sin psi_i)

If all observations share one heading relative to the wall the matrix is
singular (only ``a cos psi + b sin psi`` along one direction is seen); the
condition number of the normal matrix is checked against a limit.

The residual of observation i is ``r_i = (E_i - D_i) - (a cos psi_i + b sin psi_i)``
(metres), the angle residual ``delta_i - delta`` (degrees).
"""

import csv
import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import numpy as np

#: CSV columns, in this order, of an observation file.
CSV_COLUMNS = (
    "antenna_e",
    "antenna_n",
    "vehicle_yaw_deg",
    "wall_e0",
    "wall_n0",
    "wall_e1",
    "wall_n1",
    "laser_wall_distance",
    "laser_wall_angle_deg",
)

#: Fewest observations that can determine (a, b, delta) with a residual.
MIN_OBSERVATIONS = 3
#: Default limit on the condition number of the 2x2 normal matrix.
DEFAULT_MAX_CONDITION = 1.0e3
#: Default rejection threshold, in robust standard deviations.
DEFAULT_REJECT_SIGMA = 3.5
#: Smallest robust scale used for rejection (so noiseless data rejects nothing).
MIN_DISTANCE_SCALE_M = 0.002
MIN_ANGLE_SCALE_DEG = 0.02
#: Shortest usable wall baseline between the two surveyed points.
MIN_WALL_LENGTH_M = 0.1
#: Antenna closer than this to the wall line: side of the wall undefined.
MIN_ANTENNA_WALL_DISTANCE_M = 0.05


class CalibrationError(ValueError):
    """The observations cannot determine the mount (too few, degenerate, invalid)."""


class ObservationFileError(ValueError):
    """An observation CSV is unreadable or malformed."""


@dataclass
class Observation:
    """One wall observation, in the units of the CSV columns.

    Positions in UTM metres, angles in degrees (CCW), see the module docstring.
    """

    antenna_e: float
    antenna_n: float
    vehicle_yaw_deg: float
    wall_e0: float
    wall_n0: float
    wall_e1: float
    wall_n1: float
    laser_wall_distance: float
    laser_wall_angle_deg: float


@dataclass
class Rejection:
    """An observation left out of the final fit, and why."""

    index: int
    reason: str


@dataclass
class CalibrationResult:
    """The mount of the laser in the gps_antenna frame and the fit statistics."""

    x: float  #: m, forward (paper's b)
    y: float  #: m, left (paper's a)
    yaw: float  #: rad, CCW (paper's delta)
    psi: np.ndarray  #: rad, heading relative to the wall, per observation
    residuals_m: np.ndarray  #: distance residual of every observation (used or not)
    angle_residuals_deg: np.ndarray  #: yaw residual of every observation
    used: List[int]  #: indices of the observations in the final fit
    rejected: List[Rejection] = field(default_factory=list)
    residual_rms_m: float = 0.0  #: RMS of residuals_m over the used observations
    angle_rms_deg: float = 0.0  #: RMS of angle_residuals_deg over the used ones
    condition: float = 0.0  #: condition number of the final normal matrix
    x_std: float = 0.0  #: m, standard error of x
    y_std: float = 0.0  #: m, standard error of y
    yaw_std_deg: float = 0.0  #: deg, standard error of yaw

    @property
    def yaw_deg(self) -> float:
        """Scanner yaw in degrees, CCW."""
        return math.degrees(self.yaw)

    @property
    def paper(self) -> Tuple[float, float, float]:
        """The paper's (a, b, delta_deg): a = y (left), b = x (forward), delta = yaw."""
        return self.y, self.x, self.yaw_deg


def wrap_half_turn(angle_rad):
    """Wrap a line direction (rad, modulo pi) to [-pi/2, pi/2)."""
    return (np.asarray(angle_rad) + math.pi / 2.0) % math.pi - math.pi / 2.0


def wrap_pi(angle_rad):
    """Wrap an angle (rad) to [-pi, pi)."""
    return (np.asarray(angle_rad) + math.pi) % (2.0 * math.pi) - math.pi


def observation_terms(observations: Sequence[Observation]):
    """Per-observation geometry of the calibration equations.

    @param observations the wall observations
    @return (psi rad, D m signed, E m signed, delta_i rad in [-pi/2, pi/2))
    @raise CalibrationError on an observation that cannot be used
    """
    n = len(observations)
    psi = np.empty(n)
    d_signed = np.empty(n)
    e_signed = np.empty(n)
    delta_i = np.empty(n)
    for i, ob in enumerate(observations):
        values = [getattr(ob, c) for c in CSV_COLUMNS]
        if not all(math.isfinite(v) for v in values):
            raise CalibrationError("observation %d: a value is not finite" % i)
        de = ob.wall_e1 - ob.wall_e0
        dn = ob.wall_n1 - ob.wall_n0
        length = math.hypot(de, dn)
        if length < MIN_WALL_LENGTH_M:
            raise CalibrationError(
                "observation %d: the two surveyed wall points are %.3f m apart "
                "(need >= %.1f m)" % (i, length, MIN_WALL_LENGTH_M))
        if ob.laser_wall_distance <= 0.0:
            raise CalibrationError(
                "observation %d: laser_wall_distance %.3f m is not positive"
                % (i, ob.laser_wall_distance))
        nu = math.atan2(dn, de)
        # Left normal of W0 -> W1: the signed distance of eq. (7) without abs().
        d = (-math.sin(nu) * (ob.antenna_e - ob.wall_e0)
             + math.cos(nu) * (ob.antenna_n - ob.wall_n0))
        if abs(d) < MIN_ANTENNA_WALL_DISTANCE_M:
            raise CalibrationError(
                "observation %d: the antenna is %.3f m from the wall line; its side "
                "of the wall is undefined" % (i, d))
        eta = math.radians(ob.vehicle_yaw_deg)
        psi[i] = wrap_pi(eta - nu)
        d_signed[i] = d
        # The scanner is on the antenna's side of the wall it sees.
        e_signed[i] = math.copysign(ob.laser_wall_distance, d)
        # Eq. (9) with the paper's kappa = -(CSV kappa), see the module docstring.
        delta_i[i] = wrap_half_turn(-math.radians(ob.laser_wall_angle_deg) - psi[i])
    return psi, d_signed, e_signed, delta_i


def _fit_offsets(psi, f, max_condition):
    """Solve the normal equations (15)-(16) for (a, b); returns (a, b, N, cond)."""
    c = np.cos(psi)
    s = np.sin(psi)
    normal = np.array([[np.dot(c, c), np.dot(c, s)],
                       [np.dot(c, s), np.dot(s, s)]])
    rhs = -np.array([np.dot(c, f), np.dot(s, f)])
    cond = np.linalg.cond(normal)
    if not np.isfinite(cond) or cond > max_condition:
        spread = math.degrees(np.ptp(psi)) if len(psi) else 0.0
        raise CalibrationError(
            "the observations cannot determine the offsets: the normal matrix has "
            "condition number %.3g (limit %.3g); the headings relative to the wall "
            "span only %.2f deg, spread them over at least +-30 deg"
            % (cond, max_condition, spread))
    a, b = np.linalg.solve(normal, rhs)
    return a, b, normal, cond


def _axial_centre(angles):
    """Circular mean of line directions (rad, modulo pi)."""
    return 0.5 * math.atan2(np.sum(np.sin(2.0 * angles)), np.sum(np.cos(2.0 * angles)))


def _robust_scale(values, floor):
    """1.4826 * median absolute deviation from zero, not below floor."""
    return max(1.4826 * float(np.median(np.abs(values))), floor)


def _least_median_offsets(psi, f, max_condition, max_pairs=2000):
    """(a, b) minimising the median squared residual over exact two-observation fits.

    A robust start for the rejection loop: a least-squares start is dragged by
    the outliers it is meant to find. All pairs are tried up to max_pairs, a
    seeded random sample of them beyond. None if no pair is well conditioned.
    """
    n = len(psi)
    i, j = np.triu_indices(n, k=1)
    if len(i) > max_pairs:
        pick = np.random.default_rng(0).choice(len(i), size=max_pairs, replace=False)
        i, j = i[pick], j[pick]
    c, s = np.cos(psi), np.sin(psi)
    # Rows (c, s) are unit vectors: the pair matrix has condition number^2
    # (1 + |cos g|) / (1 - |cos g|), g the angle between the two headings.
    cos_g = np.abs(c[i] * c[j] + s[i] * s[j])
    ok = (1.0 + cos_g) <= max_condition * (1.0 - cos_g)
    i, j = i[ok], j[ok]
    if len(i) == 0:
        return None
    det = c[i] * s[j] - s[i] * c[j]
    a = (s[i] * f[j] - f[i] * s[j]) / det
    b = (f[i] * c[j] - c[i] * f[j]) / det
    res = f[None, :] + a[:, None] * c[None, :] + b[:, None] * s[None, :]
    best = int(np.argmin(np.median(res ** 2, axis=1)))
    return a[best], b[best]


def _initial_inliers(psi, f, delta_u, reject_sigma, max_condition):
    """Observations consistent with a robust (least median) first fit."""
    n = len(psi)
    if reject_sigma <= 0.0:
        return np.ones(n, dtype=bool)
    start = _least_median_offsets(psi, f, max_condition)
    if start is None:
        # No well-conditioned pair: let the least-squares check report it.
        return np.ones(n, dtype=bool)
    a, b = start
    res = -(f + a * np.cos(psi) + b * np.sin(psi))
    ares = np.degrees(wrap_half_turn(delta_u - np.median(delta_u)))
    dist_limit = reject_sigma * _robust_scale(res, MIN_DISTANCE_SCALE_M)
    angle_limit = reject_sigma * _robust_scale(ares, MIN_ANGLE_SCALE_DEG)
    return (np.abs(res) <= dist_limit) & (np.abs(ares) <= angle_limit)


def solve(observations: Sequence[Observation],
          reject_sigma: float = DEFAULT_REJECT_SIGMA,
          max_condition: float = DEFAULT_MAX_CONDITION,
          max_iterations: int = 50) -> CalibrationResult:
    """Least-squares mount of the scanner relative to the antenna.

    Offsets from the normal equations (11)-(16), yaw from the mean of eq. (9).
    Outliers are found iteratively from a least-median-of-squares start (exact
    fits through pairs of observations): each pass refits on the current inliers,
    takes the residuals of every observation and keeps those within
    reject_sigma robust standard deviations (1.4826 MAD) in both the distance
    and the yaw residual; it stops when the inlier set no longer changes.

    @param observations at least MIN_OBSERVATIONS wall observations
    @param reject_sigma rejection threshold in robust standard deviations (<= 0: no rejection)
    @param max_condition limit on the normal matrix's condition number
    @param max_iterations limit on the rejection passes
    @return the mount, residuals, used and rejected observations
    @raise CalibrationError if the observations cannot determine the mount
    """
    n = len(observations)
    if n < MIN_OBSERVATIONS:
        raise CalibrationError(
            "%d observation(s); at least %d are needed" % (n, MIN_OBSERVATIONS))
    psi, d_signed, e_signed, delta_i = observation_terms(observations)
    f = d_signed - e_signed  # eq. (12)
    # Unwrap each delta_i next to the common centre so that the mean is meaningful.
    centre = _axial_centre(delta_i)
    delta_u = centre + wrap_half_turn(delta_i - centre)

    inliers = _initial_inliers(psi, f, delta_u, reject_sigma, max_condition)
    for _ in range(max_iterations):
        if inliers.sum() < MIN_OBSERVATIONS:
            raise CalibrationError(
                "only %d of %d observations agree with each other (at least %d are "
                "needed); check the survey and the scans" % (inliers.sum(), n,
                                                             MIN_OBSERVATIONS))
        a, b, _, _ = _fit_offsets(psi[inliers], f[inliers], max_condition)
        delta = float(np.mean(delta_u[inliers]))
        res = -(f + a * np.cos(psi) + b * np.sin(psi))
        ares = np.degrees(wrap_half_turn(delta_u - delta))
        if reject_sigma <= 0.0:
            break
        # Scales from all observations: the median ignores the outliers.
        dist_limit = reject_sigma * _robust_scale(res, MIN_DISTANCE_SCALE_M)
        angle_limit = reject_sigma * _robust_scale(ares, MIN_ANGLE_SCALE_DEG)
        new_inliers = (np.abs(res) <= dist_limit) & (np.abs(ares) <= angle_limit)
        if np.array_equal(new_inliers, inliers):
            break
        inliers = new_inliers

    if inliers.sum() < MIN_OBSERVATIONS:
        raise CalibrationError(
            "only %d of %d observations agree with each other (at least %d are needed)"
            % (inliers.sum(), n, MIN_OBSERVATIONS))
    a, b, normal, cond = _fit_offsets(psi[inliers], f[inliers], max_condition)
    delta = float(np.mean(delta_u[inliers]))
    res = -(f + a * np.cos(psi) + b * np.sin(psi))
    ares = np.degrees(wrap_half_turn(delta_u - delta))

    rejected = []
    if reject_sigma > 0.0:
        dist_limit = reject_sigma * _robust_scale(res, MIN_DISTANCE_SCALE_M)
        angle_limit = reject_sigma * _robust_scale(ares, MIN_ANGLE_SCALE_DEG)
        for i in np.flatnonzero(~inliers):
            why = []
            if abs(res[i]) > dist_limit:
                why.append("distance residual %+.3f m exceeds %.3f m (%.1f sigma)"
                           % (res[i], dist_limit, reject_sigma))
            if abs(ares[i]) > angle_limit:
                why.append("yaw residual %+.2f deg exceeds %.2f deg (%.1f sigma)"
                           % (ares[i], angle_limit, reject_sigma))
            if not why:
                why.append("outside the limits when the inlier set settled")
            rejected.append(Rejection(int(i), "; ".join(why)))

    used = [int(i) for i in np.flatnonzero(inliers)]
    m = len(used)
    rms = float(math.sqrt(np.mean(res[inliers] ** 2)))
    arms = float(math.sqrt(np.mean(ares[inliers] ** 2)))
    # Standard errors: residual variance with m - 2 (offsets) and m - 1 (yaw) dof.
    if m > 2:
        var = float(np.sum(res[inliers] ** 2)) / (m - 2)
        cov = var * np.linalg.inv(normal)
        y_std, x_std = math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])
    else:
        x_std = y_std = float("nan")
    yaw_std = float(np.std(ares[inliers], ddof=1) / math.sqrt(m)) if m > 1 else float("nan")

    return CalibrationResult(
        x=float(b), y=float(a), yaw=float(wrap_half_turn(delta)), psi=psi,
        residuals_m=res, angle_residuals_deg=ares, used=used, rejected=rejected,
        residual_rms_m=rms, angle_rms_deg=arms, condition=float(cond),
        x_std=x_std, y_std=y_std, yaw_std_deg=yaw_std)


def simulate_observation(antenna_e, antenna_n, vehicle_yaw_deg, wall, mount):
    """The exact observation a scanner at mount would make of a wall.

    @param antenna_e, antenna_n antenna position (UTM m)
    @param vehicle_yaw_deg vehicle heading (deg, CCW from east)
    @param wall (E0, N0, E1, N1) two points of the wall (UTM m)
    @param mount (x m, y m, yaw deg) of the laser in gps_antenna
    @return Observation with the scanner's E and kappa
    """
    e0, n0, e1, n1 = wall
    x, y, yaw_deg = mount
    eta = math.radians(vehicle_yaw_deg)
    le = antenna_e + x * math.cos(eta) - y * math.sin(eta)
    ln = antenna_n + x * math.sin(eta) + y * math.cos(eta)
    nu = math.atan2(n1 - n0, e1 - e0)
    dist = abs(-math.sin(nu) * (le - e0) + math.cos(nu) * (ln - n0))
    kappa = math.degrees(nu - eta) - yaw_deg
    kappa %= 180.0
    return Observation(antenna_e, antenna_n, vehicle_yaw_deg, e0, n0, e1, n1, dist, kappa)


def read_observations_csv(path: str) -> List[Observation]:
    """Read an observation CSV (header row with exactly CSV_COLUMNS, any order).

    @param path file path
    @return the observations, in file order
    @raise ObservationFileError naming the file, line and column on any defect
    """
    try:
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
    except (OSError, UnicodeDecodeError) as err:
        raise ObservationFileError("cannot read %s: %s" % (path, err)) from err
    except csv.Error as err:
        raise ObservationFileError("%s: not a CSV file: %s" % (path, err)) from err
    numbered = [(k + 1, r) for k, r in enumerate(rows) if any(c.strip() for c in r)]
    if not numbered:
        raise ObservationFileError("%s: empty file, expected a header row" % path)
    header_line, header = numbered[0]
    names = [h.strip() for h in header]
    missing = [c for c in CSV_COLUMNS if c not in names]
    if missing:
        raise ObservationFileError(
            "%s line %d: missing column(s) %s" % (path, header_line, ", ".join(missing)))
    unknown = [h for h in names if h not in CSV_COLUMNS]
    if unknown:
        raise ObservationFileError(
            "%s line %d: unknown column(s) %s" % (path, header_line, ", ".join(unknown)))
    if len(set(names)) != len(names):
        raise ObservationFileError("%s line %d: repeated column name" % (path, header_line))
    observations = []
    for line, row in numbered[1:]:
        if len(row) != len(names):
            raise ObservationFileError(
                "%s line %d: %d cells, the header has %d" % (path, line, len(row), len(names)))
        values = {}
        for name, cell in zip(names, row):
            try:
                value = float(cell)
            except ValueError:
                raise ObservationFileError(
                    "%s line %d: column %s: %r is not a number"
                    % (path, line, name, cell.strip())) from None
            if not math.isfinite(value):
                raise ObservationFileError(
                    "%s line %d: column %s: %r is not finite" % (path, line, name, cell.strip()))
            values[name] = value
        observations.append(Observation(**values))
    if len(observations) < MIN_OBSERVATIONS:
        raise ObservationFileError(
            "%s: %d observation row(s), at least %d are needed"
            % (path, len(observations), MIN_OBSERVATIONS))
    return observations


def write_observations_csv(path: str, observations: Sequence[Observation]) -> None:
    """Write observations as a CSV that read_observations_csv reads back."""
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_COLUMNS)
        for ob in observations:
            writer.writerow(["%.6f" % getattr(ob, c) for c in CSV_COLUMNS])


def format_result_yaml(result: CalibrationResult, z: float, source: str = "") -> str:
    """The calibration file (orchard_bringup/config/calibration.yaml format).

    @param result the solved mount
    @param z m, laser height in gps_antenna (not observable from a planar wall)
    @param source free text naming the input, written as a comment
    @return YAML text with comments
    """
    a, b, delta_deg = result.paper
    lines = [
        "# Scanner mounting calibration: pose of the laser frame in the gps_antenna",
        "# frame, as written by `rosrun orchard_perception calibrate_lms`.",
        "# REP 103: x forward, y left, yaw counter-clockwise (deg). z is measured by",
        "# hand (the wall calibration is planar).",
    ]
    if source:
        lines.append("# Solved from %s." % source)
    lines += [
        "laser_in_antenna: {x: %.4f, y: %.4f, z: %.4f, yaw_deg: %.3f}"
        % (result.x, result.y, z, result.yaw_deg),
        "# The same mount as the paper's eq. (10), a cos(psi) + b sin(psi) = E - D,",
        "# with psi = eta - nu CCW and signed distances: a = y (lateral, positive",
        "# left), b = x (forward), delta = yaw (CCW).",
        "paper: {a: %.4f, b: %.4f, delta_deg: %.3f}" % (a, b, delta_deg),
        "standard_error: {x: %.4f, y: %.4f, yaw_deg: %.3f}"
        % (result.x_std, result.y_std, result.yaw_std_deg),
        "residual_rms_m: %.4f" % result.residual_rms_m,
        "yaw_residual_rms_deg: %.3f" % result.angle_rms_deg,
        "observations_used: %d" % len(result.used),
        "# Rejected observations: 0-based index of the data row, and why.",
    ]
    if result.rejected:
        lines.append("observations_rejected:")
        for rej in result.rejected:
            lines.append("  - {index: %d, reason: \"%s\"}" % (rej.index, rej.reason))
    else:
        lines.append("observations_rejected: []")
    return "\n".join(lines) + "\n"


def plot_residuals(result: CalibrationResult, path: str) -> None:
    """Residuals per observation against the heading relative to the wall (PNG).

    @param result the solved mount
    @param path output image path
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    psi_deg = np.degrees(result.psi)
    used = np.zeros(len(psi_deg), dtype=bool)
    used[result.used] = True
    fig, (ax_d, ax_a) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    for ax, values, unit in ((ax_d, result.residuals_m * 100.0, "cm"),
                             (ax_a, result.angle_residuals_deg, "deg")):
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.plot(psi_deg[used], values[used], "o", color="tab:blue", label="used")
        if (~used).any():
            ax.plot(psi_deg[~used], values[~used], "x", color="tab:red", markersize=9,
                    label="rejected")
            for i in np.flatnonzero(~used):
                ax.annotate(str(i), (psi_deg[i], values[i]), textcoords="offset points",
                            xytext=(4, 4), fontsize=8, color="tab:red")
        ax.set_ylabel("residual (%s)" % unit)
        ax.grid(True, alpha=0.3)
    ax_d.set_title("x %.3f m, y %.3f m, yaw %.2f deg; distance RMS %.1f cm"
                   % (result.x, result.y, result.yaw_deg, result.residual_rms_m * 100.0))
    ax_d.legend(loc="best", fontsize=8)
    ax_a.set_xlabel("heading relative to the wall psi = eta - nu (deg)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


#: Laser height in gps_antenna when neither --z nor an existing output file gives
#: one (the value of orchard_bringup/config/calibration.yaml: 0.70 m above the
#: ground, antenna at 2.40 m).
DEFAULT_Z_M = -1.70

#: Exit status of the command line tool.
EXIT_OK = 0
EXIT_UNDETERMINED = 1  #: valid input that cannot determine the mount
EXIT_BAD_INPUT = 2  #: unreadable or malformed input, bad arguments


def _existing_z(path):
    """laser_in_antenna.z of an existing calibration file, or None."""
    import yaml
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
        z = float(data["laser_in_antenna"]["z"])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError):
        return None
    return z if math.isfinite(z) else None


def _parse_wall(text):
    """'E0,N0,E1,N1' -> tuple of four floats (argparse type)."""
    import argparse
    parts = text.split(",")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError("expected E0,N0,E1,N1 (four numbers), got %r" % text)
    return values


def build_arg_parser():
    """The calibrate_lms argument parser (errors: one line, exit status 2)."""
    import argparse
    import sys

    class OneLineParser(argparse.ArgumentParser):
        def error(self, message):
            sys.stderr.write("%s: error: %s (see --help)\n" % (self.prog, message))
            sys.exit(EXIT_BAD_INPUT)

    parser = OneLineParser(
        prog="calibrate_lms",
        description="Solve the laser scanner's mount on the RTK-GPS antenna (x, y, yaw) "
                    "from observations of a surveyed straight wall (Barawid et al. 2007, "
                    "eqs. 5-16) and write the calibration YAML.")
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--observations", metavar="CSV",
                     help="observation table, header: " + ",".join(CSV_COLUMNS))
    src.add_argument("--bag", metavar="BAG",
                     help="recording with LaserScan and antenna PoseStamped topics")
    parser.add_argument("--wall", type=_parse_wall, metavar="E0,N0,E1,N1",
                        help="two surveyed points of the wall, UTM m (required with --bag)")
    parser.add_argument("--scan-topic", default="scan", help="LaserScan topic (default: scan)")
    parser.add_argument("--pose-topic", default="antenna_pose",
                        help="geometry_msgs/PoseStamped antenna pose topic in UTM "
                             "(default: antenna_pose)")
    parser.add_argument("--max-time-offset", type=float, default=0.1, metavar="S",
                        help="largest gap from a scan to the poses around it (default 0.1 s)")
    parser.add_argument("--line-max-range", type=float, default=15.0, metavar="M",
                        help="with --bag: returns farther than this from the scanner are not "
                             "used for the wall line (default 15 m)")
    parser.add_argument("--save-observations", metavar="CSV",
                        help="with --bag: also write the paired observations as a CSV")
    parser.add_argument("--out", required=True, metavar="YAML", help="calibration file to write")
    parser.add_argument("--plot", metavar="PNG", help="residuals per observation vs heading")
    parser.add_argument("--z", type=float, default=None, metavar="M",
                        help="laser height in gps_antenna (default: from an existing --out "
                             "file, else %.2f)" % DEFAULT_Z_M)
    parser.add_argument("--reject-sigma", type=float, default=DEFAULT_REJECT_SIGMA,
                        help="outlier threshold in robust sigmas, 0 disables (default %.1f)"
                             % DEFAULT_REJECT_SIGMA)
    parser.add_argument("--max-condition", type=float, default=DEFAULT_MAX_CONDITION,
                        help="condition number limit of the normal matrix (default %.0f)"
                             % DEFAULT_MAX_CONDITION)
    return parser


def main(argv=None):
    """calibrate_lms entry point; returns the exit status."""
    import sys
    parser = build_arg_parser()
    args = parser.parse_args(argv)

    def fail(status, message):
        sys.stderr.write("calibrate_lms: error: %s\n" % message)
        return status

    try:
        if args.observations is not None:
            observations = read_observations_csv(args.observations)
            source = args.observations
        else:
            if args.wall is None:
                return fail(EXIT_BAD_INPUT, "--bag needs --wall E0,N0,E1,N1")
            from orchard_perception import bag_observations
            observations = bag_observations.observations_from_bag(
                args.bag, args.wall, scan_topic=args.scan_topic, pose_topic=args.pose_topic,
                max_time_offset=args.max_time_offset, max_range=args.line_max_range)
            source = args.bag
            if args.save_observations:
                write_observations_csv(args.save_observations, observations)
    except ObservationFileError as err:
        return fail(EXIT_BAD_INPUT, str(err))
    except OSError as err:
        return fail(EXIT_BAD_INPUT, str(err))

    try:
        result = solve(observations, reject_sigma=args.reject_sigma,
                       max_condition=args.max_condition)
    except CalibrationError as err:
        return fail(EXIT_UNDETERMINED, str(err))

    z = args.z
    if z is None:
        z = _existing_z(args.out)
    if z is None:
        z = DEFAULT_Z_M
    text = format_result_yaml(result, z, source)
    try:
        with open(args.out, "w") as stream:
            stream.write(text)
        if args.plot:
            plot_residuals(result, args.plot)
    except OSError as err:
        return fail(EXIT_UNDETERMINED, "cannot write output: %s" % err)

    print("laser in gps_antenna: x %.4f m (+-%.4f), y %.4f m (+-%.4f), yaw %.3f deg (+-%.3f)"
          % (result.x, result.x_std, result.y, result.y_std, result.yaw_deg,
             result.yaw_std_deg))
    print("residual RMS %.4f m, %.3f deg; %d of %d observations used; condition %.1f"
          % (result.residual_rms_m, result.angle_rms_deg, len(result.used), len(observations),
             result.condition))
    for rej in result.rejected:
        print("rejected observation %d: %s" % (rej.index, rej.reason))
    print("wrote %s" % args.out)
    return EXIT_OK
