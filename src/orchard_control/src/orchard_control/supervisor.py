"""Row-following supervisor: the stop logic and speed profile (no ROS).

Driven by :meth:`Supervisor.step` once per control cycle with the current
time (float seconds, any clock: wall or simulated) and by the latest
:class:`Estimate`, e-stop state and resume requests.  It returns a
:class:`Command` (speed, steering angle, angular rate, state, reason).

Stops (see the package README for the table):

=============  ==========================================  ===========  =========
reason         condition                                   speed        clears
=============  ==========================================  ===========  =========
no_estimate    no estimate received yet                    0 at once    first fresh valid estimate
stale          now - estimate stamp > max_age              0 at once    a fresh estimate
gap            invalid estimates for > gap_distance        0 at once    a fresh valid estimate
               travelled (course held until then)
e_stop         e_stop true                                 0 at once    e_stop false, then resume()
obstacle       obstacle clearance <= v^2 / (2 max_decel)   max_decel    resume()
               + v distance_window / 2
row_end        row end + row_end_offset reached            max_decel    resume()
=============  ==========================================  ===========  =========

Obstacle and row-end distances are medians over the estimates of the last
``distance_window`` seconds (:class:`DistanceWindow`), advanced by the
commanded travel since each estimate.
"""

import math

from orchard_control.steering import (PurePursuit, RateLimiter, SteeringParams,
                                      speed_for_confidence, twist_from_steering)

__all__ = ["Estimate", "Command", "ControllerParams", "DistanceWindow", "Supervisor",
           "STATES", "REASONS"]

STATES = ("waiting", "running", "gap", "stopping", "stopped")
REASONS = ("", "no_estimate", "stale", "gap", "e_stop", "obstacle", "row_end")
_LATCHING = ("e_stop", "obstacle", "row_end")
# Below this remaining distance (m) the row-end target counts as reached.
_ARRIVED = 0.005


class Estimate(object):
    """One (filtered) row estimate, plain data (SI units, radians).

    :param stamp: s, acquisition time of the scan.
    :param valid: the lane was found; lateral/heading are usable.
    :param lateral_error: m, centreline offset at base_link (+ left).
    :param heading_error: rad, row direction relative to the vehicle (+ left).
    :param confidence: 0..1.
    :param end_of_row_distance: m ahead of base_link along the lane to the
        last tree, +Inf: rows go on, NaN: unknown.
    :param obstacle_distance: m ahead of base_link to the nearest return in
        the lane corridor, +Inf: clear.
    """

    __slots__ = ("stamp", "valid", "lateral_error", "heading_error", "confidence",
                 "end_of_row_distance", "obstacle_distance")

    def __init__(self, stamp, valid, lateral_error=float("nan"), heading_error=float("nan"),
                 confidence=0.0, end_of_row_distance=float("inf"),
                 obstacle_distance=float("inf")):
        self.stamp = float(stamp)
        self.valid = bool(valid) and math.isfinite(lateral_error) and math.isfinite(heading_error)
        self.lateral_error = float(lateral_error)
        self.heading_error = float(heading_error)
        self.confidence = float(confidence)
        self.end_of_row_distance = float(end_of_row_distance)
        self.obstacle_distance = float(obstacle_distance)


class Command(object):
    """Output of one control cycle."""

    __slots__ = ("speed", "steering_angle", "angular_z", "state", "reason")

    def __init__(self, speed, steering_angle, angular_z, state, reason):
        self.speed = speed                    #: m/s, Twist linear.x
        self.steering_angle = steering_angle  #: rad, front-wheel angle, + left
        self.angular_z = angular_z            #: rad/s, Twist angular.z
        self.state = state                    #: one of STATES
        self.reason = reason                  #: why speed is limited to 0 now ("" if not)

    def __repr__(self):
        return "Command(v=%.3f, steer=%.4f, wz=%.4f, %s, %r)" % (
            self.speed, self.steering_angle, self.angular_z, self.state, self.reason)


class ControllerParams(object):
    """Parameters of the supervisor (SI units).  Validated on construction."""

    _SPEC = (
        # name, default, check, description
        ("speed", 0.36, lambda v: 0.0 <= v <= 5.0, "m/s, speed set-point"),
        ("max_age", 0.3, lambda v: v > 0.0, "s, oldest usable estimate"),
        ("gap_distance", 3.0, lambda v: v >= 0.0, "m, blind travel allowed in a gap"),
        ("gap_steer_decay", 1.0, lambda v: v >= 0.0,
         "m, e-folding distance of the held steering angle in a gap (0: hold)"),
        ("max_decel", 1.0, lambda v: v > 0.0, "m/s^2, braking limit"),
        ("max_accel", 0.5, lambda v: v > 0.0, "m/s^2, acceleration limit"),
        ("slowdown_decel", 0.5, lambda v: v > 0.0,
         "m/s^2, deceleration of the approach profile to an obstacle or row end"),
        ("stop_margin", 1.0, lambda v: v >= 0.0, "m, clearance left before an obstacle"),
        ("front_overhang", 3.2, lambda v: v >= 0.0, "m, base_link to the front bumper"),
        ("row_end_offset", 0.5, lambda v: -50.0 <= v <= 50.0,
         "m, stop base_link this far past end_of_row_distance"),
        ("row_end_blind_extra", 2.5, lambda v: v >= 0.0,
         "m, a row-end point up to gap_distance + this ahead is reached blind"),
        ("distance_window", 0.3, lambda v: 0.0 <= v <= 5.0,
         "s, obstacle and row-end distances are medians over this window"),
        ("confidence_full", 0.5, lambda v: 0.0 < v <= 1.0, "confidence for full speed"),
        ("min_speed_ratio", 0.5, lambda v: 0.0 <= v <= 1.0, "speed fraction at confidence 0"),
        ("max_dt", 0.5, lambda v: v > 0.0, "s, longest cycle integrated"),
    )

    def __init__(self, **kwargs):
        for name, default, check, _ in self._SPEC:
            value = kwargs.pop(name, default)
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise ValueError("%s is not a number: %r" % (name, value))
            if isinstance(value, bool) or not math.isfinite(v) or not check(v):
                raise ValueError("%s out of range: %r" % (name, value))
            setattr(self, name, v)
        if kwargs:
            raise ValueError("unknown parameter %s" % sorted(kwargs)[0])
        if self.slowdown_decel > self.max_decel:
            raise ValueError("slowdown_decel (%g) must not exceed max_decel (%g)"
                             % (self.slowdown_decel, self.max_decel))

    @classmethod
    def names(cls):
        return [s[0] for s in cls._SPEC]


class DistanceWindow(object):
    """Median of a distance over the estimates of a short time window.

    A distance ahead (m) reported by one estimate is advanced by the travel
    since that estimate (odometer, m); the median over the estimates whose
    stamps lie within ``window`` s of the newest one rejects single-scan
    outliers (a mis-fitted row line that puts a trunk into the corridor)
    while a real object, seen in most scans, passes with a delay of about
    half the window.  +Inf (nothing there) takes part in the median; NaN
    (unknown) is not stored.
    """

    def __init__(self, window, capacity=256):
        self.window = float(window)
        self._items = []          # (stamp s, odometer m, distance m), oldest first
        self._capacity = capacity
        self._scratch = []

    def clear(self):
        del self._items[:]

    def add(self, stamp, odometer, distance):
        if math.isnan(distance):
            return
        items = self._items
        items.append((stamp, odometer, distance))
        cut = stamp - self.window
        drop = 0
        while drop < len(items) - 1 and (items[drop][0] < cut or len(items) - drop > self._capacity):
            drop += 1
        if drop:
            del items[:drop]

    def __len__(self):
        return len(self._items)

    @property
    def newest_stamp(self):
        """Stamp (s) of the newest stored distance, -Inf if none."""
        return self._items[-1][0] if self._items else float("-inf")

    def median(self, odometer):
        """Median distance (m) now, +Inf if nothing stored."""
        items = self._items
        if not items:
            return float("inf")
        vals = self._scratch
        del vals[:]
        for _, odo, d in items:
            vals.append(d - (odometer - odo))
        vals.sort()
        n = len(vals)
        mid = n // 2
        if n % 2:
            return vals[mid]
        lo, hi = vals[mid - 1], vals[mid]
        return hi if math.isinf(hi) else 0.5 * (lo + hi)


class Supervisor(object):
    """Stop logic, speed profile and steering for the row controller."""

    def __init__(self, params=None, steering=None):
        """
        :param params: ControllerParams.
        :param steering: SteeringParams (gains, wheelbase, actuator limits).
        """
        self.p = params if params is not None else ControllerParams()
        self.sp = steering if steering is not None else SteeringParams()
        self.law = PurePursuit(self.sp)
        self.steer = RateLimiter(self.sp.max_steering_rate, self.sp.max_steering_angle)
        self.estimate = None
        self.e_stop = False
        self.latched = ""        # a latching stop reason, cleared by resume()
        self.last_stop_reason = ""
        self.speed = 0.0         # m/s, last commanded
        self.odometer = 0.0      # m, integral of the commanded speed
        self.gap_travel = 0.0    # m travelled on invalid estimates
        self.state = "waiting"
        self.reason = "no_estimate"
        self._last_now = None
        self._obstacles = DistanceWindow(self.p.distance_window)
        self._row_ends = DistanceWindow(self.p.distance_window)
        self._hold_steer = 0.0   # steering angle at the last valid estimate
        self._hold_speed = 0.0   # speed target at the last valid estimate
        self._row_end = None     # (distance incl. offset, odometer then)
        self.obstacle_clearance = float("inf")
        self.row_end_remaining = float("inf")

    # --- inputs ------------------------------------------------------------
    def set_estimate(self, est):
        """Store the newest estimate (an :class:`Estimate`)."""
        self.estimate = est
        self._obstacles.add(est.stamp, self.odometer, est.obstacle_distance)
        if est.valid and self.latched != "row_end":
            self._row_ends.add(est.stamp, self.odometer, est.end_of_row_distance)

    def set_e_stop(self, active):
        """E-stop input; true latches a stop until released and resumed."""
        self.e_stop = bool(active)
        if self.e_stop:
            self._latch("e_stop")

    def resume(self):
        """Re-arm after a latching stop.

        :returns: (success, message).  Refused while e_stop is active.
        """
        if self.e_stop:
            return False, "e_stop is still active"
        was = self.latched
        self.latched = ""
        self._row_end = None
        self._row_ends.clear()
        self._obstacles.clear()
        return True, ("resumed after %s" % was) if was else "nothing to resume"

    def _latch(self, reason):
        # an e-stop latch is only replaced by resume()
        if self.latched != "e_stop" or reason == "e_stop":
            self.latched = reason
            self.last_stop_reason = reason

    def _update_row_end(self):
        """Row-end stop point from the median of recent valid estimates.

        +Inf (rows go on) clears it; with no recent valid estimate (a gap)
        the last point is kept and counted down by odometry.
        """
        if self.latched == "row_end" or not len(self._row_ends):
            return
        newest = self._row_ends.newest_stamp
        if self.estimate is not None and self.estimate.stamp - newest > self.p.distance_window:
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

    # --- cycle -------------------------------------------------------------
    def step(self, now):
        """Run one control cycle at time now (s); returns a :class:`Command`."""
        p = self.p
        dt = 0.0 if self._last_now is None else min(max(now - self._last_now, 0.0), p.max_dt)
        self._last_now = now
        travel = self.speed * dt
        self.odometer += travel
        est = self.estimate
        steer_target = self.steer.value
        v_target = 0.0
        immediate = ""           # reason for an immediate zero
        if self.e_stop:
            self._latch("e_stop")
        if self.latched == "e_stop":
            immediate = "e_stop"
        elif est is None:
            immediate = "no_estimate"
        elif abs(now - est.stamp) > p.max_age:
            # a stamp further in the future than max_age is a clock fault
            # (e.g. a wrong time_offset): its age cannot be trusted either
            immediate = "stale"
        elif est.valid:
            self.gap_travel = 0.0
            v_set = speed_for_confidence(p.speed, est.confidence, p.confidence_full,
                                         p.min_speed_ratio)
            steer_target = self.law.steering_angle(est.lateral_error, est.heading_error, v_set)
            self._hold_steer = steer_target
            self._hold_speed = v_set
            v_target = v_set
        else:
            self.gap_travel += travel
            if self.gap_travel >= self._gap_allowance():
                immediate = "gap"
            else:
                decay = (math.exp(-self.gap_travel / p.gap_steer_decay)
                         if p.gap_steer_decay > 0 else 1.0)
                steer_target = self._hold_steer * decay
                v_target = self._hold_speed

        # Distance-based limits from the recent estimates (valid or not).
        self.obstacle_clearance = float("inf")
        self.row_end_remaining = float("inf")
        if est is not None and not immediate:
            d_obs = self._obstacles.median(self.odometer)
            if math.isfinite(d_obs):
                c = d_obs - p.front_overhang - p.stop_margin
                self.obstacle_clearance = c
                # the median lags by about half the window: add that travel
                lag = self.speed * 0.5 * p.distance_window
                if c <= self.speed * self.speed / (2.0 * p.max_decel) + lag:
                    self._latch("obstacle")
                else:
                    v_target = min(v_target, math.sqrt(2.0 * p.slowdown_decel * (c - lag)))
            self._update_row_end()
            if self._row_end is not None:
                rem = self._row_end[0] - (self.odometer - self._row_end[1])
                self.row_end_remaining = rem
                if rem <= _ARRIVED:
                    self._latch("row_end")
                else:
                    v_target = min(v_target, math.sqrt(2.0 * p.slowdown_decel * rem))

        if immediate:
            self.speed = 0.0
            if immediate not in ("no_estimate",):
                self.last_stop_reason = immediate
            self.state = "waiting" if immediate == "no_estimate" else "stopped"
            self.reason = immediate
        elif self.latched:
            # obstacle / row end: brake within max_decel
            self.speed = max(self.speed - p.max_decel * dt, 0.0)
            self.state = "stopping" if self.speed > 0.0 else "stopped"
            self.reason = self.latched
        else:
            if v_target > self.speed:
                self.speed = min(v_target, self.speed + p.max_accel * dt)
            else:
                self.speed = max(v_target, self.speed - p.max_decel * dt)
            self.state = "running" if est.valid else "gap"
            self.reason = ""
        if self.speed == 0.0 and self.state in ("stopped", "waiting", "stopping"):
            steer_target = self.steer.value   # do not steer at standstill
        delta = self.steer.step(steer_target, dt)
        v, wz = twist_from_steering(self.speed, delta, self.sp.wheelbase)
        return Command(v, delta, wz, self.state, self.reason)
