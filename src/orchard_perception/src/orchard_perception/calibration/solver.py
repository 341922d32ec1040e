# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The mount solver: the scanner's pose on the antenna from wall observations.

Barawid et al. (2007), eqs. 5-16. numpy and the standard library only: nothing
here or in what it imports needs ROS (test_layout.py checks it).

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

import math
from dataclasses import dataclass, field
from typing import List, Sequence, Tuple, Union

import numpy as np

from .observations import CSV_COLUMNS, MIN_OBSERVATIONS, Observation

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

#: An angle or an array of angles.
Angles = Union[float, np.ndarray]


class CalibrationError(ValueError):
    """The observations cannot determine the mount (too few, degenerate, invalid)."""


@dataclass
class Rejection:
    """An observation left out of the final fit, and why."""

    index: int  #: 0-based index of the observation in the solver's input
    reason: str  #: the residual(s) beyond the limit, with the limit


@dataclass
class CalibrationResult:
    """The mount of the laser in the gps_antenna frame and the fit statistics."""

    x: float  #: m, forward (paper's b)
    y: float  #: m, left (paper's a)
    yaw: float  #: rad, CCW (paper's delta)
    psi: np.ndarray  #: rad, heading relative to the wall, per observation
    residuals_m: np.ndarray  #: m, distance residual of every observation (used or not)
    angle_residuals_deg: np.ndarray  #: deg, yaw residual of every observation
    used: List[int]  #: indices of the observations in the final fit
    rejected: List[Rejection] = field(default_factory=list)
    residual_rms_m: float = 0.0  #: m, RMS of residuals_m over the used observations
    angle_rms_deg: float = 0.0  #: deg, RMS of angle_residuals_deg over the used ones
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
        """The paper's (a m, b m, delta deg): a = y (left), b = x (forward), delta = yaw."""
        return self.y, self.x, self.yaw_deg


def wrap_half_turn(angle_rad: Angles) -> Angles:
    """Wrap a line direction, known modulo pi, to [-pi/2, pi/2).

    :param angle_rad: angle(s) (rad), a float or an array
    :returns: the wrapped angle(s) (rad), a numpy scalar or array of the same shape
    """
    return (np.asarray(angle_rad) + math.pi / 2.0) % math.pi - math.pi / 2.0


def wrap_pi(angle_rad: Angles) -> Angles:
    """Wrap an angle to [-pi, pi).

    :param angle_rad: angle(s) (rad), a float or an array
    :returns: the wrapped angle(s) (rad), a numpy scalar or array of the same shape
    """
    return (np.asarray(angle_rad) + math.pi) % (2.0 * math.pi) - math.pi


def observation_terms(observations: Sequence[Observation]
                      ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per-observation geometry of the calibration equations (eqs. 7-9, signed).

    :param observations: the wall observations
    :returns: arrays ``(psi, D, E, delta_i)``: heading relative to the wall (rad),
        signed antenna and scanner distances from the wall (m), and the
        per-observation scanner yaw of eq. 9 (rad, in [-pi/2, pi/2))
    :raises CalibrationError: naming the observation's index if a value is not
        finite, the surveyed points are closer than :data:`MIN_WALL_LENGTH_M`,
        ``laser_wall_distance`` is not positive, or the antenna is within
        :data:`MIN_ANTENNA_WALL_DISTANCE_M` of the wall line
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


def _fit(psi, f, delta_u, inliers, max_condition):
    """Offsets and yaw from the inliers: (a m, b m, delta rad, normal matrix, cond)."""
    a, b, normal, cond = _fit_offsets(psi[inliers], f[inliers], max_condition)
    return a, b, float(np.mean(delta_u[inliers])), normal, cond


def _residuals(psi, f, delta_u, a, b, delta):
    """Distance residuals (m) and yaw residuals (deg) of every observation."""
    res = -(f + a * np.cos(psi) + b * np.sin(psi))
    ares = np.degrees(wrap_half_turn(delta_u - delta))
    return res, ares


def _axial_centre(angles):
    """Circular mean of line directions (rad, modulo pi)."""
    return 0.5 * math.atan2(np.sum(np.sin(2.0 * angles)), np.sum(np.cos(2.0 * angles)))


def _robust_scale(values, floor):
    """1.4826 * median absolute deviation from zero, not below floor."""
    return max(1.4826 * float(np.median(np.abs(values))), floor)


def _limits(res, ares, reject_sigma):
    """(distance m, yaw deg) rejection limits: reject_sigma robust sigmas of all residuals.

    The scales come from every observation: the median ignores the outliers.
    """
    return (reject_sigma * _robust_scale(res, MIN_DISTANCE_SCALE_M),
            reject_sigma * _robust_scale(ares, MIN_ANGLE_SCALE_DEG))


def _within(res, ares, limits):
    """Observations whose distance and yaw residuals are both within the limits."""
    return (np.abs(res) <= limits[0]) & (np.abs(ares) <= limits[1])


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
    res, ares = _residuals(psi, f, delta_u, a, b, np.median(delta_u))
    return _within(res, ares, _limits(res, ares, reject_sigma))


def _rejections(res, ares, inliers, limits, reject_sigma):
    """A Rejection, with the residual(s) beyond the limits, for each observation not used."""
    dist_limit, angle_limit = limits
    rejected = []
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
    return rejected


def _standard_errors(res, ares, normal):
    """(x m, y m, yaw deg) standard errors from the used observations' residuals.

    Residual variance with m - 2 (offsets) and m - 1 (yaw) degrees of freedom.
    """
    m = len(res)
    if m > 2:
        var = float(np.sum(res ** 2)) / (m - 2)
        cov = var * np.linalg.inv(normal)
        y_std, x_std = math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])
    else:
        x_std = y_std = float("nan")
    yaw_std = float(np.std(ares, ddof=1) / math.sqrt(m)) if m > 1 else float("nan")
    return x_std, y_std, yaw_std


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

    :param observations: at least :data:`MIN_OBSERVATIONS` wall observations
    :param reject_sigma: rejection threshold in robust standard deviations
        (<= 0: no rejection)
    :param max_condition: limit on the condition number of the 2x2 normal matrix
    :param max_iterations: limit on the rejection passes
    :returns: the mount, residuals, used and rejected observations
    :raises CalibrationError: if the observations cannot determine the mount (too
        few, too few that agree, headings too alike, or an invalid observation)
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
        a, b, delta, _, _ = _fit(psi, f, delta_u, inliers, max_condition)
        if reject_sigma <= 0.0:
            break
        res, ares = _residuals(psi, f, delta_u, a, b, delta)
        new_inliers = _within(res, ares, _limits(res, ares, reject_sigma))
        if np.array_equal(new_inliers, inliers):
            break
        inliers = new_inliers

    if inliers.sum() < MIN_OBSERVATIONS:
        raise CalibrationError(
            "only %d of %d observations agree with each other (at least %d are needed)"
            % (inliers.sum(), n, MIN_OBSERVATIONS))
    a, b, delta, normal, cond = _fit(psi, f, delta_u, inliers, max_condition)
    res, ares = _residuals(psi, f, delta_u, a, b, delta)
    rejected = []
    if reject_sigma > 0.0:
        rejected = _rejections(res, ares, inliers, _limits(res, ares, reject_sigma),
                               reject_sigma)
    x_std, y_std, yaw_std = _standard_errors(res[inliers], ares[inliers], normal)
    return CalibrationResult(
        x=float(b), y=float(a), yaw=float(wrap_half_turn(delta)), psi=psi,
        residuals_m=res, angle_residuals_deg=ares,
        used=[int(i) for i in np.flatnonzero(inliers)], rejected=rejected,
        residual_rms_m=float(math.sqrt(np.mean(res[inliers] ** 2))),
        angle_rms_deg=float(math.sqrt(np.mean(ares[inliers] ** 2))), condition=float(cond),
        x_std=x_std, y_std=y_std, yaw_std_deg=yaw_std)


def simulate_observation(antenna_e: float, antenna_n: float, vehicle_yaw_deg: float,
                         wall: Tuple[float, float, float, float],
                         mount: Tuple[float, float, float]) -> Observation:
    """The exact observation a scanner at mount would make of a wall (the forward model).

    :param antenna_e: antenna easting (UTM m)
    :param antenna_n: antenna northing (UTM m)
    :param vehicle_yaw_deg: vehicle heading (deg, CCW from east)
    :param wall: ``(E0, N0, E1, N1)``, two points of the wall (UTM m)
    :param mount: ``(x m, y m, yaw deg)`` of the laser in gps_antenna
    :returns: the observation, with the scanner's distance E (m) and wall angle kappa
        (deg, in [0, 180))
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
