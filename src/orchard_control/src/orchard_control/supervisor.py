# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Row-following supervisor: the stop logic and speed profile (no ROS).

Driven by :meth:`Supervisor.step` once per control cycle with the current
time ``now`` (float seconds of the ROS clock: wall or simulated) and by the
latest :class:`Estimate`, the e-stop heartbeat, measured odometry and resume
requests, each given with the ``now`` of its arrival. It returns a
:class:`Command` (speed, steering angle, angular rate, state, reason).

Stops (the package README has the full table and the state diagram):

==============  ==========================================  ==========  ===========================
reason          condition                                   speed       clears
==============  ==========================================  ==========  ===========================
e_stop          e_stop true, or its heartbeat silent for    0 at once   heartbeat back and false,
                longer than e_stop_timeout (latches)                    then resume()
no_estimate     no estimate received yet                    0 at once   a fresh valid estimate
stale           estimate older than max_age, or stamped     0 at once   a fresh estimate
                more than future_tolerance in the future,
                or the clock stepped back
lane_not_found  invalid estimates at standstill             0 at once   a fresh valid estimate
gap             invalid estimates for > gap_distance        0 at once   a fresh valid estimate
                travelled (course held until then)
obstacle        obstacle clearance <= v^2 / (2 max_decel)   max_decel   resume() once clear
                + v distance_window / 2; also a corridor
                the scanner cannot see (unknown distance)
row_end         row end + row_end_offset reached            max_decel   resume(), or a mission
                                                                        taking the tractor on
                                                                        (guidance mode path)
hold            a mission holds the tractor (guidance       max_decel   the mission's guidance
                mode hold), or guided and no guidance yet
==============  ==========================================  ==========  ===========================

Guided by a mission (``guided=True``, :meth:`Supervisor.set_guidance`), the
mission chooses the mode: ``row`` (the lane is followed as above), ``path``
(speed, in reverse too, and steering come from the mission, which follows a
planned headland turn on odometry; the stops of e_stop and stale apply, stale
also when the guidance is older than guidance_timeout or the odometry older
than odom_timeout; obstacle from the guidance's distance along the path) or
``hold`` (brake to a stop; lane_not_found when the mission says so).

Travel (the odometer) is the larger of the measured odometry, when fresh,
and a model of the tractor's speed that follows the command within
max_accel and brakes at max_decel (so the coasting after an immediate stop is
counted). Each estimate's distances are marked with the odometer at the
estimate's stamp. Obstacle and row-end distances are medians over the
estimates of the last ``distance_window`` seconds (:class:`DistanceWindow`)
on the supervisor's own monotonic clock, which a step of the ROS clock does
not disturb.
"""

import bisect
import collections
import enum
import math
from typing import List, Optional, Tuple, Union

from orchard_control.steering import (PurePursuit, RateLimiter, SteeringParams,
                                      speed_for_confidence, twist_from_steering)

__all__ = ["State", "Reason", "Estimate", "Guidance", "Command", "ControllerParams",
           "DistanceWindow", "Supervisor", "STATES", "REASONS", "LATCHING", "FAULTS", "UNKNOWN",
           "MODES"]


class State(str, enum.Enum):
    """What the tractor is doing (compares equal to its string value)."""

    WAITING = "waiting"      #: not started: no estimate, no lane or no e-stop heartbeat yet
    RUNNING = "running"      #: following the lane on valid estimates
    GAP = "gap"              #: holding the course on invalid estimates, within gap_distance
    STOPPING = "stopping"    #: braking within max_decel for a latched stop
    STOPPED = "stopped"      #: zero speed for a stop reason

    def __str__(self) -> str:
        return self.value


class Reason(str, enum.Enum):
    """Why the speed is limited to zero (compares equal to its string value)."""

    NONE = ""
    NO_ESTIMATE = "no_estimate"
    LANE_NOT_FOUND = "lane_not_found"
    STALE = "stale"
    GAP = "gap"
    E_STOP = "e_stop"
    OBSTACLE = "obstacle"
    ROW_END = "row_end"
    HOLD = "hold"
    NOT_ARMED = "not_armed"

    def __str__(self) -> str:
        return self.value


STATES = tuple(s.value for s in State)
REASONS = tuple(r.value for r in Reason)
#: Stops caused by a fault: zero at once, held until resume() even when the
#: fault clears.
FAULTS = (Reason.STALE, Reason.LANE_NOT_FOUND, Reason.GAP)
#: Stops that hold until resume().
LATCHING = (Reason.E_STOP, Reason.OBSTACLE, Reason.ROW_END) + FAULTS
#: Stored in a DistanceWindow for "there may be something at any distance":
#: a valid estimate whose corridor the scanner could not see.
UNKNOWN = float("-inf")
INF = float("inf")
#: Guidance modes: follow the lane, follow the mission's path, stand.
MODES = ("row", "path", "hold")
# Below this remaining distance (m) the row-end target counts as reached.
_ARRIVED = 0.005
# Faster measured speeds (m/s) are not a tractor's: ignored.
_MAX_ODOM_SPEED = 100.0
# Longest cycle (s) the odometer integrates; longer ones are clock faults.
_MAX_ODOMETER_DT = 3600.0
# Odometer history kept for marking estimates at their stamps (cycles).
_HISTORY = 256


class Estimate(object):
    """One (filtered) row estimate, plain data (SI units, radians).

    :param stamp: s, acquisition time of the scan (ROS clock).
    :param valid: the lane was found; lateral/heading are usable.
    :param lateral_error: m, centreline offset at base_link (+ left).
    :param heading_error: rad, row direction relative to the vehicle (+ left).
    :param confidence: 0..1 (NaN counts as 0).
    :param end_of_row_distance: m ahead of base_link along the lane to the
        last tree, +Inf: rows go on, NaN: unknown.
    :param obstacle_distance: m ahead of base_link to the nearest obstacle in
        the lane corridor, +Inf: clear, NaN: unknown (with ``valid``: the
        corridor could not be seen, e.g. unreadable beams). Invalid: the
        nearest obstacle on the tractor's own way straight ahead, NaN: none seen.
    :param unknown_distance: m ahead of base_link to where unreadable beams
        hide the corridor (invalid: the own way); +Inf or NaN: not hidden.
    """

    __slots__ = ("stamp", "valid", "lateral_error", "heading_error", "confidence",
                 "end_of_row_distance", "obstacle_distance", "unknown_distance")

    def __init__(self, stamp: float, valid: bool, lateral_error: float = float("nan"),
                 heading_error: float = float("nan"), confidence: float = 0.0,
                 end_of_row_distance: float = float("inf"),
                 obstacle_distance: float = float("inf"),
                 unknown_distance: float = float("inf")) -> None:
        self.stamp = float(stamp)
        self.valid = (bool(valid) and math.isfinite(lateral_error)
                      and math.isfinite(heading_error) and math.isfinite(self.stamp))
        self.lateral_error = float(lateral_error)
        self.heading_error = float(heading_error)
        c = float(confidence)
        self.confidence = min(max(c, 0.0), 1.0) if math.isfinite(c) else 0.0
        self.end_of_row_distance = float(end_of_row_distance)
        self.obstacle_distance = float(obstacle_distance)
        self.unknown_distance = float(unknown_distance)


class Guidance(object):
    """What a mission asks of the supervisor (see the module's notes).

    :param stamp: ROS time (s) the guidance was made.
    :param mode: one of :data:`MODES`.
    :param speed: m/s, signed (negative: reverse); path mode only.
    :param steering_angle: rad, front wheels, + left; path mode only.
    :param obstacle_distance: m along the path to the first return the
        footprint would touch (+Inf: clear, NaN: the path cannot be seen).
    :param reason: hold mode: ``lane_not_found`` or any other word (a hold).
    :param detail: one line for the operator.
    :raises ValueError: an unknown mode.
    """

    __slots__ = ("stamp", "mode", "speed", "steering_angle", "obstacle_distance", "reason",
                 "detail")

    def __init__(self, stamp: float, mode: str, speed: float = 0.0, steering_angle: float = 0.0,
                 obstacle_distance: float = float("inf"), reason: str = "",
                 detail: str = "") -> None:
        if mode not in MODES:
            raise ValueError("guidance mode must be one of %s, got %r" % ("|".join(MODES), mode))
        self.stamp = float(stamp)
        self.mode = mode
        self.speed = float(speed)
        self.steering_angle = float(steering_angle)
        self.obstacle_distance = float(obstacle_distance)
        self.reason = str(reason)
        self.detail = str(detail)


class Command(object):
    """Output of one control cycle; speed and angles are always finite.

    :param speed: m/s, Twist linear.x.
    :param steering_angle: rad, front-wheel angle, + left.
    :param angular_z: rad/s, Twist angular.z.
    :param state: a State.
    :param reason: a Reason: why speed is limited to 0 now.
    :param detail: one line on the reason, for diagnostics.
    """

    __slots__ = ("speed", "steering_angle", "angular_z", "state", "reason", "detail")

    def __init__(self, speed: float, steering_angle: float, angular_z: float, state: State,
                 reason: Reason, detail: str = "") -> None:
        self.speed = speed                    #: m/s, Twist linear.x
        self.steering_angle = steering_angle  #: rad, front-wheel angle, + left
        self.angular_z = angular_z            #: rad/s, Twist angular.z
        self.state = state                    #: a State
        self.reason = reason                  #: a Reason: why speed is limited to 0 now
        self.detail = detail                  #: one line on the reason, for diagnostics

    def __repr__(self) -> str:
        return "Command(v=%.3f, steer=%.4f, wz=%.4f, %s, %r)" % (
            self.speed, self.steering_angle, self.angular_z, self.state, str(self.reason))


class ControllerParams(object):
    """Parameters of the supervisor (SI units).  Validated on construction.

    Keyword arguments: any of :meth:`names` (units in :meth:`describe`); the
    others keep their defaults.

    :raises ValueError: naming the first unknown, non-numeric or out-of-range
        parameter, or an inconsistent pair.
    """

    _SPEC = (
        # name, default, allowed range (lo, hi, lo excluded), description
        ("rate", 10.0, (5.0, 100.0, False),
         "Hz, control cycle (the braking and stop timing assume at least 5 Hz)"),
        ("speed", 0.36, (0.0, 5.0, False), "m/s, speed set-point"),
        ("max_age", 0.3, (0.0, INF, True), "s, oldest usable estimate"),
        ("future_tolerance", 0.05, (0.0, 1.0, False),
         "s, an estimate stamped further than this ahead of now is stale (a clock fault)"),
        ("e_stop_timeout", 0.5, (0.0, 10.0, False),
         "s, e-stop heartbeat silence that latches an e-stop (0: no heartbeat required)"),
        ("odom_timeout", 0.2, (0.0, INF, True), "s, older measured odometry is not used"),
        ("acquire_timeout", 2.0, (0.0, 60.0, True),
         "s, armed at standstill without a valid estimate this long: lane_not_found"),
        ("guidance_timeout", 0.5, (0.0, 10.0, True),
         "s, older guidance from a mission stops the tractor (guided only)"),
        ("gap_distance", 3.0, (0.0, INF, False), "m, blind travel allowed in a gap"),
        ("gap_steer_decay", 1.0, (0.0, INF, False),
         "m, e-folding distance of the held steering angle in a gap (0: hold)"),
        ("max_decel", 1.0, (0.0, INF, True),
         "m/s^2, braking limit; also the tractor's braking assumed by the odometer"),
        ("max_accel", 0.5, (0.0, INF, True), "m/s^2, acceleration limit"),
        ("slowdown_decel", 0.5, (0.0, INF, True),
         "m/s^2, deceleration of the approach profile to an obstacle or row end"),
        ("stop_margin", 1.0, (0.0, INF, False), "m, clearance left before an obstacle"),
        ("front_overhang", 3.2, (0.0, INF, False), "m, base_link to the front bumper"),
        ("row_end_offset", 0.5, (-50.0, 50.0, False),
         "m, stop base_link this far past end_of_row_distance"),
        ("row_end_blind_extra", 7.0, (0.0, INF, False),
         "m, a row-end point up to gap_distance + this ahead is reached blind"),
        ("distance_window", 0.3, (0.0, 5.0, False),
         "s, obstacle and row-end distances are medians over this window"),
        ("confidence_full", 0.5, (0.0, 1.0, True), "confidence for full speed"),
        ("min_speed_ratio", 0.5, (0.0, 1.0, False), "speed fraction at confidence 0"),
        ("max_travel_per_scan", 0.1, (0.0, INF, True),
         "m, longest travel between two scans: the speed limit is this times the scan rate"),
        ("max_dt", 0.5, (0.0, INF, True),
         "s, longest cycle over which the speed is ramped (the odometer counts any cycle)"),
        ("lateral_integral_distance", 10.0, (0.0, INF, False),
         "m of travel, integral action on the lateral error: the steady offset a side "
         "slip leaves (look-ahead times slip angle) is removed over about this (0: off)"),
        ("lateral_integral_limit", 0.1, (0.0, 1.0, False),
         "m, the integral's largest offset; it accumulates only while the lateral error "
         "is within it"),
    )

    def __init__(self, **kwargs: float) -> None:
        for name, default, (lo, hi, lo_open), desc in self._SPEC:
            value = kwargs.pop(name, default)
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise ValueError("%s is not a number: %r" % (name, value))
            except OverflowError:  # an integer beyond the float range
                v = INF
            ok = (v > lo if lo_open else v >= lo) and v <= hi
            if isinstance(value, bool) or not math.isfinite(v) or not ok:
                raise ValueError("%s out of range: %r (%s; allowed %s%g..%s)"
                                 % (name, value, desc, "above " if lo_open else "", lo,
                                    "%g" % hi if math.isfinite(hi) else "any"))
            setattr(self, name, v)
        if kwargs:
            raise ValueError("unknown parameter %s" % sorted(kwargs)[0])
        if self.slowdown_decel > self.max_decel:
            raise ValueError("slowdown_decel (%g) must not exceed max_decel (%g)"
                             % (self.slowdown_decel, self.max_decel))
        if self.future_tolerance >= self.max_age:
            raise ValueError("future_tolerance (%g) must be below max_age (%g)"
                             % (self.future_tolerance, self.max_age))
        if self.max_dt < 2.0 / self.rate:
            raise ValueError("max_dt (%g) must be at least two cycles at rate %g Hz"
                             % (self.max_dt, self.rate))

    @classmethod
    def names(cls) -> List[str]:
        """Names of all parameters, in declaration order."""
        return [s[0] for s in cls._SPEC]

    @classmethod
    def describe(cls, name: str) -> str:
        """One-line description (with unit) of a parameter.

        :param name: one of :meth:`names`.
        :raises KeyError: an unknown name.
        """
        return {s[0]: s[3] for s in cls._SPEC}[name]


class DistanceWindow(object):
    """Median of a distance over the estimates of a short time window.

    A distance ahead (m) reported by one estimate is advanced by the travel
    since that estimate (odometer, m); the median over the entries added
    within ``window`` s of the newest one rejects single-scan outliers (a
    mis-fitted row line that puts a trunk into the corridor) while a real
    object, seen in most scans, passes with a delay of about half the window.
    +Inf (nothing there) and :data:`UNKNOWN` (-Inf, could be anywhere) take
    part in the median, taken over the newest odd number of entries (so it
    is always one of them, never a tie); NaN is not stored. Entries only
    leave the window when newer ones push them out: without new entries (the
    rows hidden) the last distances are kept and counted down by the
    odometer.

    Times are those of the caller's monotonic clock (the supervisor's).

    :param window: s, entries older than this before the newest are dropped.
    :param capacity: most entries kept.
    """

    def __init__(self, window: float, capacity: int = 256) -> None:
        self.window = float(window)
        self._items = collections.deque()  # (t s, odometer m, distance m), oldest first
        self._capacity = capacity
        self._scratch = []

    def clear(self) -> None:
        """Forget every entry."""
        self._items.clear()

    def add(self, t: float, odometer: float, distance: float) -> None:
        """Store a distance reported at a time and odometer mark (NaN is not stored).

        :param t: s, monotonic time of the report.
        :param odometer: m, odometer at the report.
        :param distance: m ahead then; +Inf: nothing there, UNKNOWN: anywhere.
        """
        if math.isnan(distance):
            return
        items = self._items
        items.append((t, odometer, distance))
        cut = t - self.window
        while len(items) > 1 and (items[0][0] < cut or len(items) > self._capacity):
            items.popleft()

    def __len__(self) -> int:
        return len(self._items)

    @property
    def newest(self) -> float:
        """Monotonic time (s) of the newest entry, -Inf if none."""
        return self._items[-1][0] if self._items else float("-inf")

    def median(self, odometer: float) -> float:
        """Median distance now, each entry advanced by the travel since its mark.

        :param odometer: m, the odometer now.
        :returns: the median (m), +Inf if nothing stored, -Inf if unknown wins.
        """
        items = self._items
        if not items:
            return float("inf")
        vals = self._scratch
        del vals[:]
        # an odd number of entries, the newest: the median is always one of
        # them and a tie (as many "clear" as not) cannot occur
        skip = 0 if len(items) % 2 else 1
        for k, (_, odo, d) in enumerate(items):
            if k >= skip:
                vals.append(d - (odometer - odo))
        vals.sort()
        return vals[len(vals) // 2]


def _ramp(v0, target, up, down, dt):
    """Speed v0 (m/s) moving towards target at up / down (m/s^2) for dt (s).

    :returns: (distance m, speed at the end m/s).
    """
    if dt <= 0.0:
        return 0.0, v0
    rate = up if target >= v0 else down
    t_reach = abs(target - v0) / rate
    if t_reach >= dt:
        v1 = v0 + math.copysign(rate * dt, target - v0)
        return 0.5 * (v0 + v1) * dt, v1
    return 0.5 * (v0 + target) * t_reach + target * (dt - t_reach), target


class Supervisor(object):
    """Stop logic, speed profile and steering for the row controller."""

    def __init__(self, params: Optional[ControllerParams] = None,
                 steering: Optional[SteeringParams] = None,
                 latched: Union[Reason, str] = Reason.NONE, guided: bool = False) -> None:
        """
        :param params: ControllerParams (default: all defaults).
        :param steering: SteeringParams (gains, wheelbase, actuator limits;
            default: all defaults).
        :param latched: a latching Reason (or its string value) to start with
            (restored after a restart of the node), or Reason.NONE.
        :param guided: a mission guides the tractor (:meth:`set_guidance`):
            nothing moves before its first guidance or after it falls silent.
        :raises ValueError: latched is not a latching reason.
        """
        self.p = params if params is not None else ControllerParams()
        self.sp = steering if steering is not None else SteeringParams()
        self.law = PurePursuit(self.sp)
        self.steer = RateLimiter(self.sp.max_steering_rate, self.sp.max_steering_angle)
        latched = Reason(latched)
        if latched not in LATCHING and latched != Reason.NONE:
            raise ValueError("latched must be one of %s, got %r"
                             % ("|".join(r.value for r in LATCHING), latched.value))
        self.estimate = None
        self.armed = False       # nothing moves before arm(); a restart starts disarmed
        self.paused = False      # the operator's pause: brake and stand until resume()
        self.disarm_detail = ""  # why the tractor was disarmed
        self._armed_mono = None  # own-clock time of arming
        self._searching = None   # own-clock time the standstill search for the lane began
        self.guided = bool(guided)
        self.guidance = None     # the newest Guidance
        self.direction = 1.0     # of travel: -1 reversing (path mode only)
        self.e_stop = False
        self.latched = latched   # a latching stop reason, cleared by resume()
        self.latch_detail = "restored after restart" if latched else ""
        self.last_stop_reason = latched
        self.speed = 0.0         # m/s, last commanded
        self.v_model = 0.0       # m/s, the tractor's speed as the odometer models it
        self.odometer = 0.0      # m, travel (larger of model and measured odometry)
        self.mono = 0.0          # s, own monotonic clock: sum of the non-negative cycle times
        self.gap_travel = 0.0    # m travelled on invalid estimates
        self.clock_steps = 0     # backward steps of the clock seen
        self.state = State.WAITING
        self.reason = Reason.NO_ESTIMATE
        self.detail = ""
        self.obstacle_unknown = False
        self._last_now = None
        self._hist_t = collections.deque(maxlen=_HISTORY)  # ROS time of each step
        self._hist_odo = collections.deque(maxlen=_HISTORY)
        self._odom_v = 0.0       # m/s, measured
        self._odom_mono = None   # own-clock time of the measurement
        self._heard_mono = None  # own-clock time of the last e-stop heartbeat
        self._moving = False     # driving since a fresh valid estimate: a gap may be crossed
        self._obstacles = DistanceWindow(self.p.distance_window)
        self._own_way = DistanceWindow(self.p.distance_window)
        self._row_ends = DistanceWindow(self.p.distance_window)
        self._hold_steer = 0.0   # steering angle at the last valid estimate
        self.lateral_integral = 0.0  # m, added to the lateral error (lateral_integral_distance)
        self._hold_speed = 0.0   # speed target at the last valid estimate
        self.speed_limit = INF   # m/s, from the scanner's scan rate (set_speed_limit)
        self._row_end = None     # (distance incl. offset, odometer then)
        self.obstacle_clearance = float("inf")
        self.row_end_remaining = float("inf")

    # --- clocks --------------------------------------------------------------
    def _mono_at(self, now):
        """Own-clock time of an input arriving at ROS time now (s)."""
        if self._last_now is None or not math.isfinite(now):
            return self.mono
        return self.mono + max(now - self._last_now, 0.0)

    def _travel_since_step(self, dt):
        """Travel (m) over dt s after the last step, as the odometer counts it."""
        d, _ = _ramp(self.v_model, self.speed, self.p.max_accel, self.p.max_decel, dt)
        if self._odom_fresh(self.mono + max(dt, 0.0)):
            d = max(d, self._odom_v * max(dt, 0.0))
        return d

    def _odom_fresh(self, mono):
        return self._odom_mono is not None and mono - self._odom_mono <= self.p.odom_timeout

    def odometer_at(self, stamp: float) -> float:
        """Odometer (m) at ROS time stamp, from the step history.

        After the last step it is extrapolated with the same model the next
        step integrates; before the history it is the oldest mark (more
        travel since: the safe side).
        """
        ts = self._hist_t
        if not ts:
            return self.odometer
        if stamp >= ts[-1]:
            return self.odometer + self._travel_since_step(min(stamp - ts[-1], self.p.max_dt))
        i = bisect.bisect_right(ts, stamp)
        if i == 0:
            return self._hist_odo[0]
        t0, t1 = ts[i - 1], ts[i]
        o0, o1 = self._hist_odo[i - 1], self._hist_odo[i]
        return o0 + (o1 - o0) * (stamp - t0) / (t1 - t0) if t1 > t0 else o1

    # --- inputs ------------------------------------------------------------
    def set_estimate(self, est: Estimate, now: float) -> None:
        """Store the newest estimate (an :class:`Estimate`) received at ROS time now (s).

        Distances of a valid estimate enter the median windows, marked with
        the odometer at the estimate's stamp; an invalid estimate knows no
        corridor and adds nothing (what was seen is kept). Off the lane (a
        mission's path or hold) the detector's corridor runs along whatever
        rows are in view, not along the tractor's way: nothing is added.
        """
        self.estimate = est
        if self.mode != "row" or not math.isfinite(est.stamp):
            # a stamp that is not a time places nothing (step() refuses it as stale)
            return
        t = self._mono_at(now)
        mark = self.odometer_at(est.stamp)
        d = est.obstacle_distance
        if not est.valid:
            # No lane, but the detector may still see the tractor's own way:
            # an obstacle there, or where unreadable beams hide it from (taken
            # as an obstacle there). Its own window, so a stop needs most
            # scans, and nothing it holds ever clears what the lane's corridor
            # showed.
            u = est.unknown_distance
            near = min(d if math.isfinite(d) else INF, u if math.isfinite(u) else INF)
            self._own_way.add(t, mark, near)
            return
        if d == INF:
            # a clear lane corridor (it holds the own way) counts against
            # the own-way sightings, by the same median
            self._own_way.add(t, mark, INF)
        self._obstacles.add(t, mark, UNKNOWN if math.isnan(d) else d)
        if self.latched != Reason.ROW_END:
            self._row_ends.add(t, mark, est.end_of_row_distance)

    def reconfigure(self, **changes: float) -> None:
        """Change parameters at run time.

        ControllerParams and the look-ahead of SteeringParams; they apply
        from the next cycle, the speed within the acceleration limits.

        :raises ValueError: naming a bad value; nothing is changed then.
        """
        sp_names = ("lookahead_min", "lookahead_gain")
        cp = {n: getattr(self.p, n) for n in ControllerParams.names()}
        sp = {n: getattr(self.sp, n) for n in ("wheelbase", "max_steering_angle",
                                               "max_steering_rate") + sp_names}
        for name, value in changes.items():
            if name in sp_names:
                sp[name] = value
            elif name in cp:
                cp[name] = value
            else:
                raise ValueError("unknown parameter %s" % name)
        params, steering = ControllerParams(**cp), SteeringParams(**sp)
        self.p, self.sp = params, steering
        self.law = PurePursuit(steering)

    def set_speed_limit(self, limit: float) -> None:
        """Cap every speed at limit (m/s) from the next cycle.

        inf is no cap; the limit is, e.g., the one the scanner's scan rate
        allows (scan_rate.speed_limit_for_scan_rate). It is reached within
        the acceleration limits like a lower set-point.

        :raises ValueError: limit is negative or NaN.
        """
        limit = float(limit)
        if math.isnan(limit) or limit < 0.0:
            raise ValueError("speed limit must be >= 0 m/s, got %r" % (limit,))
        self.speed_limit = limit

    @property
    def speed_setpoint(self) -> float:
        """The set-point in force (m/s): the configured speed within the speed limit."""
        return min(self.p.speed, self.speed_limit)

    def set_guidance(self, g: Guidance, now: float) -> None:
        """Store the mission's newest :class:`Guidance` received at ROS time now (s).

        Taking the tractor on along a path after it stopped at a row end is
        the mission's decision: it clears the row_end latch (no other).
        """
        if g.mode == "path" and self.latched == Reason.ROW_END:
            self.latched = Reason.NONE
            self.latch_detail = ""
            self._row_end = None
            self._row_ends.clear()
        if g.mode == "row" and self.mode != "row":
            # a new lane: the distances remembered belong to the last one
            self._obstacles.clear()
            self._own_way.clear()
            self._row_ends.clear()
            self._row_end = None
        self.guidance = g

    @property
    def mode(self) -> str:
        """The guidance mode in force: 'row' unless a mission says otherwise."""
        if not self.guided:
            return "row"
        return self.guidance.mode if self.guidance is not None else "hold"

    def set_e_stop(self, active: bool, now: float) -> None:
        """E-stop heartbeat received at ROS time now (s); true latches a stop."""
        self.e_stop = bool(active)
        self._heard_mono = self._mono_at(now)
        if self.e_stop:
            self._latch(Reason.E_STOP, "e_stop pressed")

    def set_odometry(self, speed: float, now: float) -> None:
        """Measured speed (m/s, any sign) of the tractor received at ROS time now (s)."""
        v = abs(float(speed))
        if v <= _MAX_ODOM_SPEED:     # also rejects NaN
            self._odom_v = v
            self._odom_mono = self._mono_at(now)

    def arm(self) -> Tuple[bool, str]:
        """Arm: nothing moves before the operator's go-ahead.

        The operator's go-ahead: nothing moves before it (a latched stop
        still needs resume() as well).

        :returns: (success, message).
        """
        if self.e_stop:
            return False, "e_stop is still active"
        if self._heartbeat() != "ok":
            return False, "no e-stop heartbeat"
        if self.armed:
            return False, "already armed"
        self.armed = True
        self.paused = False
        self.disarm_detail = ""
        self._armed_mono = self.mono
        self._searching = None
        return True, "armed" + (" (latched: %s, resume to go on)" % self.latched
                                if self.latched else "")

    def disarm(self, detail: str = "stopped by the operator") -> Tuple[bool, str]:
        """The operator's stop: zero at once; arm() again to move.

        :returns: (success, message).
        """
        was = self.armed
        self.armed = False
        self.paused = False
        self.last_stop_reason = Reason.NOT_ARMED
        self.disarm_detail = detail
        return True, "disarmed" if was else "was not armed"

    def pause(self) -> Tuple[bool, str]:
        """The operator's pause: brake within max_decel and stand; resume() goes on.

        :returns: (success, message).
        """
        if not self.armed:
            return False, "not armed"
        if self.paused:
            return False, "already paused"
        self.paused = True
        return True, "paused"

    def resume(self) -> Tuple[bool, str]:
        """Go on after a latching stop or a pause.

        Clears the latched reason (and the pause) only.

        Remembered obstacles stay until valid estimates show the way clear;
        the row end just stopped at is forgotten. From standstill the tractor
        still needs a fresh valid estimate to move.

        :returns: (success, message).
        """
        if self.e_stop:
            return False, "e_stop is still active"
        if self._heartbeat() != "ok":
            return False, "no e-stop heartbeat"
        if not self.armed:
            return False, "not armed: arm first"
        if not self.latched and not self.paused:
            return False, "nothing to resume"
        was = self.latched or Reason.HOLD
        self.paused = False
        self.latched = Reason.NONE
        self.latch_detail = ""
        self._searching = None
        if was == Reason.ROW_END:
            self._row_end = None
            self._row_ends.clear()
        if was == Reason.GAP:
            self.gap_travel = 0.0
        return True, "resumed after %s" % was

    def _latch(self, reason, detail):
        # an e-stop latch is only replaced by resume()
        if self.latched != Reason.E_STOP or reason == Reason.E_STOP:
            if self.latched != reason:
                self.latch_detail = detail
            self.latched = reason
            self.last_stop_reason = reason

    def heartbeat_state(self, now: float) -> str:
        """The state of the e-stop heartbeat at ROS time now (s).

        The e-stop heartbeat at ROS time now (s): 'ok', 'never' (not heard
        yet) or 'silent' (heard, then silent for more than e_stop_timeout)."""
        return self._heartbeat(self._mono_at(now))

    def odometry_fresh(self, now: float) -> bool:
        """Whether measured odometry is younger than odom_timeout at ROS time now (s)."""
        return self._odom_fresh(self._mono_at(now))

    def _heartbeat(self, mono=None):
        """'ok', 'never' (not heard yet) or 'silent' (heard, then silent too long)."""
        if self.p.e_stop_timeout <= 0.0:
            return "ok"
        if self._heard_mono is None:
            return "never"
        age = (self.mono if mono is None else mono) - self._heard_mono
        return "silent" if age > self.p.e_stop_timeout else "ok"

    def _staleness(self, now, est):
        """Why est cannot be used at ROS time now, or '' when it is fresh."""
        age = now - est.stamp
        if not math.isfinite(age):
            return "estimate stamped %r: not a time" % (est.stamp,)
        if age > self.p.max_age:
            return "estimate %.3f s old (max_age %.3f s)" % (age, self.p.max_age)
        if -age > self.p.future_tolerance:
            return ("estimate stamped %.3f s in the future (tolerance %.3f s): clock fault"
                    % (-age, self.p.future_tolerance))
        return ""

    def urgent(self, now: float) -> bool:
        """Whether a step at ROS time now (s) would stop at once.

        True when a step at ROS time now (s) would stop at once (e-stop,
        heartbeat silence, no or stale estimate, stale guidance or odometry
        on a mission's path, unusable clock)."""
        if not math.isfinite(now):
            return True
        if self.e_stop or self.latched == Reason.E_STOP:
            return True
        if self._heartbeat(self._mono_at(now)) != "ok":
            return True
        if self.mode != "row":
            g = self.guidance
            if g is None or now - g.stamp > self.p.guidance_timeout:
                return True
            return g.mode == "path" and not self._odom_fresh(self._mono_at(now))
        return self.estimate is None or bool(self._staleness(now, self.estimate))

    def _update_row_end(self):
        """Row-end stop point from the median of recent valid estimates.

        +Inf (rows go on) clears it; with no recent valid estimate (a gap)
        the last point is kept and counted down by odometry.
        """
        if self.latched == Reason.ROW_END or not len(self._row_ends):
            return
        if self.mono - self._row_ends.newest > self.p.distance_window:
            return
        d = self._row_ends.median(self.odometer)
        if math.isinf(d):
            self._row_end = None
        else:
            self._row_end = (d + self.p.row_end_offset, self.odometer)

    def _gap_allowance(self):
        """Blind travel allowed on invalid estimates (m).

        gap_distance, except near a row end already seen: the detector loses
        the rows while the last trees are still a few metres ahead (in the
        simulator: last tree 4.1 m ahead of base_link, 1.2 m ahead of the
        scanner), so the remaining way to the row-end stop point is driven
        blind and the stop there is the row-end stop, as long as that point
        was at most gap_distance + row_end_blind_extra ahead when the gap
        began.
        """
        if self._row_end is None:
            return self.p.gap_distance
        rem_at_gap_start = (self._row_end[0] - (self.odometer - self._row_end[1])
                            + self.gap_travel)
        if rem_at_gap_start <= self.p.gap_distance + self.p.row_end_blind_extra:
            return max(self.p.gap_distance, rem_at_gap_start + 0.05)
        return self.p.gap_distance

    def _first_stop(self, stepped_back, heartbeat):
        """The stops that come before any driving mode's own, in precedence order.

        Returns (reason, detail, waiting); Reason.NONE when none applies.
        """
        if self.latched == Reason.E_STOP:
            return Reason.E_STOP, self.latch_detail, False
        if stepped_back:
            # what was stamped before the step cannot be placed in time:
            # stop, and go on with what is stamped after it
            return Reason.STALE, "clock stepped back %.3f s" % stepped_back, False
        if heartbeat == "never":
            return Reason.E_STOP, "no e-stop heartbeat yet", True
        if not self.armed:
            return Reason.NOT_ARMED, self.disarm_detail or "waiting for the operator to arm", True
        if self.latched in FAULTS:
            return self.latched, self.latch_detail, False
        return Reason.NONE, "", False

    # --- cycle -------------------------------------------------------------
    def step(self, now: float) -> Command:
        """Run one control cycle at ROS time now (s); returns a :class:`Command`."""
        p = self.p
        now = float(now)
        if not math.isfinite(now):
            return self._output(0.0, Reason.STALE, State.STOPPED,
                                "clock reads %r" % now, immediate=True)
        dt = 0.0
        stepped_back = 0.0
        if self._last_now is not None:
            dt = now - self._last_now
            if dt < 0.0:
                stepped_back = -dt
                # the clock stepped back: marks by stamp restart from here, and
                # the cycle is taken to have lasted its nominal time
                self.clock_steps += 1
                self._hist_t.clear()
                self._hist_odo.clear()
                dt = 1.0 / p.rate
            # a forward jump of hours is a clock fault: count it, but finitely
            dt = min(dt, _MAX_ODOMETER_DT)
        travel = self._travel_since_step(dt)
        _, self.v_model = _ramp(self.v_model, self.speed, p.max_accel, p.max_decel, dt)
        self._last_now = now
        self.mono += dt
        self.odometer += travel
        self._hist_t.append(now)
        self._hist_odo.append(self.odometer)
        if self._odom_fresh(self.mono):
            self.v_model = max(self.v_model, self._odom_v)
        dt_ramp = min(dt, p.max_dt)

        est = self.estimate
        steer_target = self.steer.value
        v_target = 0.0
        immediate = Reason.NONE   # reason for an immediate zero
        detail = ""
        waiting = False
        heartbeat = self._heartbeat()
        if self.e_stop:
            self._latch(Reason.E_STOP, "e_stop pressed")
        elif heartbeat == "silent":
            self._latch(Reason.E_STOP, "e-stop heartbeat silent for more than %.2f s"
                        % p.e_stop_timeout)
        if self.guided and self.mode != "row":
            return self._step_guided(now, dt, dt_ramp, stepped_back, heartbeat)
        self.direction = 1.0
        immediate, detail, waiting = self._first_stop(stepped_back, heartbeat)
        if immediate:
            pass  # the common stop stands
        elif est is None:
            immediate, detail, waiting = self._search("no estimate received")
        else:
            detail = self._staleness(now, est)
            if detail:
                immediate = Reason.STALE
            elif est.valid:
                self._searching = None
                self.gap_travel = 0.0
                v_set = speed_for_confidence(self.speed_setpoint, est.confidence,
                                             p.confidence_full,
                                             p.min_speed_ratio)
                e = est.lateral_error
                if p.lateral_integral_distance > 0.0 and abs(e) <= p.lateral_integral_limit:
                    # Integral action over distance: pure pursuit on the body's
                    # heading settles a side-slipping tractor at L * slip angle off
                    # the centreline; the integral steers that offset away.
                    lim = p.lateral_integral_limit
                    self.lateral_integral = min(max(
                        self.lateral_integral + e * travel / p.lateral_integral_distance,
                        -lim), lim)
                steer_target = self.law.steering_angle(e + self.lateral_integral,
                                                       est.heading_error, v_set)
                self._hold_steer = steer_target
                self._hold_speed = v_set
                v_target = v_set
                self._moving = True
            elif self.latched in (Reason.ROW_END, Reason.OBSTACLE) and not self._moving:
                # held by its latch: past a row end no rows are in view, and
                # that is not a lane that cannot be found
                self._searching = None
            elif self._moving:
                self.gap_travel += travel
                if self.gap_travel >= self._gap_allowance():
                    immediate = Reason.GAP
                    detail = "invalid estimates for %.2f m" % self.gap_travel
                else:
                    decay = (math.exp(-self.gap_travel / p.gap_steer_decay)
                             if p.gap_steer_decay > 0 else 1.0)
                    steer_target = self._hold_steer * decay
                    v_target = self._hold_speed
            else:
                immediate, detail, waiting = self._search(
                    "invalid estimates at standstill: waiting for a valid one")
        if immediate in FAULTS and not waiting:
            self._latch(immediate, detail)

        # Distance-based limits from what the recent valid estimates saw.
        self.obstacle_clearance = float("inf")
        self.row_end_remaining = float("inf")
        self.obstacle_unknown = False
        v_now = max(self.speed, self.v_model)
        if est is not None and not immediate:
            d_obs = self._obstacles.median(self.odometer)
            if d_obs != UNKNOWN:
                d_obs = min(d_obs, self._own_way.median(self.odometer))
            if d_obs == UNKNOWN:
                self.obstacle_unknown = True
                self.obstacle_clearance = UNKNOWN
                self._latch(Reason.OBSTACLE, "corridor unknown (unreadable beams)")
            elif math.isfinite(d_obs):
                c = d_obs - p.front_overhang - p.stop_margin
                self.obstacle_clearance = c
                # the median lags by about half the window: add that travel
                lag = v_now * 0.5 * p.distance_window
                if c <= v_now * v_now / (2.0 * p.max_decel) + lag:
                    self._latch(Reason.OBSTACLE, "clearance %.2f m" % c)
                else:
                    v_target = min(v_target, math.sqrt(2.0 * p.slowdown_decel * (c - lag)))
            self._update_row_end()
            if self._row_end is not None:
                rem = self._row_end[0] - (self.odometer - self._row_end[1])
                self.row_end_remaining = rem
                if rem <= _ARRIVED:
                    self._latch(Reason.ROW_END, "row end reached")
                else:
                    v_target = min(v_target, math.sqrt(2.0 * p.slowdown_decel * rem))

        if immediate:
            return self._stop_now(immediate, detail, waiting)
        if self.paused:
            speed = max(self.speed - p.max_decel * dt_ramp, 0.0)
            return self._output(speed, Reason.HOLD, State.STOPPING if speed > 0.0
                                else State.STOPPED, "paused by the operator",
                                steer_target=steer_target, dt=dt)
        if self.latched:
            # obstacle / row end: brake within max_decel
            speed = max(self.speed - p.max_decel * dt_ramp, 0.0)
            state = State.STOPPING if speed > 0.0 else State.STOPPED
            return self._output(speed, self.latched, state, self.latch_detail,
                                steer_target=steer_target, dt=dt)
        if v_target > self.speed:
            speed = min(v_target, self.speed + p.max_accel * dt_ramp)
        else:
            speed = max(v_target, self.speed - p.max_decel * dt_ramp)
        state = State.RUNNING if est.valid else State.GAP
        return self._output(speed, Reason.NONE, state, "", steer_target=steer_target, dt=dt)

    def _step_guided(self, now, dt, dt_ramp, stepped_back, heartbeat):
        """A cycle in the mission's path or hold mode."""
        p = self.p
        self.lateral_integral = 0.0  # a turn ends the lane's integral action
        g = self.guidance
        immediate, detail, waiting = self._first_stop(stepped_back, heartbeat)
        if immediate:
            pass  # the common stop stands
        elif g is None:
            immediate, detail, waiting = Reason.HOLD, "no guidance from the mission yet", True
        else:
            age = now - g.stamp
            if age > p.guidance_timeout:
                immediate = Reason.STALE
                detail = ("guidance %.3f s old (guidance_timeout %.3f s)"
                          % (age, p.guidance_timeout))
            elif -age > p.future_tolerance:
                immediate = Reason.STALE
                detail = ("guidance stamped %.3f s in the future (tolerance %.3f s): clock fault"
                          % (-age, p.future_tolerance))
            elif g.mode == "path" and not self._odom_fresh(self.mono):
                immediate = Reason.STALE
                silent = (self.mono - self._odom_mono if self._odom_mono is not None
                          else float("inf"))
                detail = ("no odometry for %.3f s (odom_timeout %.3f s): the path is driven on it"
                          % (silent, p.odom_timeout))
        self.obstacle_clearance = float("inf")
        self.row_end_remaining = float("inf")
        self.obstacle_unknown = False
        if immediate in FAULTS and not waiting:
            self._latch(immediate, detail)
        if immediate:
            return self._stop_now(immediate, detail, waiting)
        brake = max(self.speed - p.max_decel * dt_ramp, 0.0)
        if self.paused:
            return self._output(brake, Reason.HOLD, State.STOPPING if brake > 0.0
                                else State.STOPPED, "paused by the operator", dt=dt)
        if g.mode == "hold":
            reason = Reason.LANE_NOT_FOUND if g.reason == Reason.LANE_NOT_FOUND else Reason.HOLD
            state = State.STOPPING if brake > 0.0 else State.STOPPED
            return self._output(brake, reason, state, g.detail or g.reason, dt=dt)
        v_now = max(self.speed, self.v_model)
        v_target = min(abs(g.speed), self.speed_limit)
        d = g.obstacle_distance
        if math.isnan(d):
            self.obstacle_unknown = True
            self.obstacle_clearance = UNKNOWN
            self._latch(Reason.OBSTACLE, "path ahead unknown (unreadable beams)")
        elif math.isfinite(d):
            c = d - p.stop_margin
            self.obstacle_clearance = c
            if c <= v_now * v_now / (2.0 * p.max_decel):
                self._latch(Reason.OBSTACLE, "clearance %.2f m along the path" % c)
            else:
                v_target = min(v_target, math.sqrt(2.0 * p.slowdown_decel * c))
        if self.latched:
            state = State.STOPPING if brake > 0.0 else State.STOPPED
            return self._output(brake, self.latched, state, self.latch_detail,
                                steer_target=g.steering_angle, dt=dt, standing_steer=True)
        want = 1.0 if g.speed >= 0.0 else -1.0
        if want != self.direction:
            # a change of direction passes through a stop
            if self.speed > 0.0:
                v_target = 0.0
            else:
                self.direction = want
        if v_target > self.speed:
            speed = min(v_target, self.speed + p.max_accel * dt_ramp)
        else:
            speed = max(v_target, self.speed - p.max_decel * dt_ramp)
        return self._output(speed, Reason.NONE, State.RUNNING, "", steer_target=g.steering_angle,
                            dt=dt, standing_steer=True)

    def _search(self, detail):
        """Armed at standstill without a usable estimate: wait acquire_timeout,
        then lane_not_found (latched). Returns (reason, detail, waiting)."""
        if self._searching is None:
            self._searching = self.mono
        waited = self.mono - self._searching
        if waited > self.p.acquire_timeout:
            return (Reason.LANE_NOT_FOUND, "%s for %.1f s (acquire_timeout %.1f s)"
                    % (detail, waited, self.p.acquire_timeout), False)
        return Reason.LANE_NOT_FOUND if self.estimate is not None else Reason.NO_ESTIMATE, \
            detail, True

    def _stop_now(self, reason, detail, waiting):
        """Zero at once for reason (waiting: not started yet, not a stop)."""
        self.speed = 0.0
        state = State.WAITING if waiting else State.STOPPED
        if not waiting:
            self.last_stop_reason = reason
        return self._output(0.0, reason, state, detail, immediate=True)

    def _output(self, speed, reason, state, detail, steer_target=None, dt=0.0,
                immediate=False, standing_steer=False):
        """Set the commanded speed (a magnitude; self.direction gives the
        sign), slew the steering, build the Command."""
        if not math.isfinite(speed) or speed < 0.0:
            speed = 0.0
        self.speed = speed
        if speed == 0.0:
            self._moving = False
            self.lateral_integral = 0.0  # a stop ends the lane's integral action
        self.state = state
        self.reason = reason
        self.detail = detail
        if immediate or steer_target is None or not math.isfinite(steer_target) or (
                speed == 0.0 and state != State.RUNNING and not standing_steer):
            steer_target = self.steer.value   # do not steer at standstill
        delta = self.steer.step(steer_target, dt)
        v, wz = twist_from_steering(self.direction * speed, delta, self.sp.wheelbase)
        if not (math.isfinite(v) and math.isfinite(wz)):
            # the rate limiter keeps delta finite; a non-finite twist stops
            self.speed = 0.0
            v, wz = 0.0, 0.0
        return Command(v, delta, wz, state, reason, detail)
