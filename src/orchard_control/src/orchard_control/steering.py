# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Pure-pursuit steering on the lane centreline (no ROS).

Geometry (REP 103, base_link = rear-axle centre): the row detector gives, at
base_link, ``lateral_error`` e (m, signed perpendicular distance to the lane
centreline, positive: centreline to the left) and ``heading_error`` psi (rad,
direction of the rows relative to the vehicle x axis, positive: rows turn
left).  The centreline is then the line ``{p : n . p = e}`` with normal
``n = (-sin psi, cos psi)`` and direction ``(cos psi, sin psi)``.

Pure pursuit picks the point of that line at distance L from base_link, ahead
along the rows::

    foot = e * n,   s = sqrt(L^2 - e^2),   g = foot + s * (cos psi, sin psi)
    curvature kappa = 2 * g_y / L^2,       steer = atan(wheelbase * kappa)

For small errors ``kappa ~= 2 (e + L psi) / L^2``: positive e or psi steers
left (positive steering angle, positive angular.z).  Linearised in the
distance travelled, pure pursuit gives the lateral error the characteristic
polynomial ``s^2 + (2/L) s + 2/L^2``: damping 0.71 whatever L, natural
"wavelength" ``2 pi L / sqrt(2)``, i.e. it settles in about 3-4 L of travel.
L is therefore the one gain and sets how hard the tractor corrects:

* ``L = lookahead_min + lookahead_gain * v`` (m, m/s).
* Lower bound: the loop delay (10 Hz cycle, AR filter, 0.2 s actuator lag,
  slew 30 deg/s) is about 0.35-0.5 s; the delay must stay a small fraction of
  the time L/v the law needs to act, and the scanner's own noise
  (~0.05 m) amplified by ``2 wheelbase / L^2`` must stay small.
* Upper bound: the lane is 3 m wide and the tractor 1.6 m, so a 0.3 m
  deviation must be corrected within a few tree spacings.
* Defaults ``lookahead_min = 2.5 m`` (above the wheelbase 2.10 m; near the
  2.9 m where the scanner sits) and ``lookahead_gain = 1.0 s``:
  L = 2.86 m at 0.36 m/s (2 wheelbase / L^2 = 0.51 rad/m, i.e. 1.5 deg of
  steering for the 0.05 m noise floor) and 3.9 m at 1.43 m/s.
"""

import math
from typing import Tuple

__all__ = ["SteeringParams", "PurePursuit", "RateLimiter", "speed_for_confidence",
           "twist_from_steering", "stopping_distance"]


class SteeringParams(object):
    """Gains and actuator limits of the steering law (SI units, radians)."""

    def __init__(self, wheelbase: float = 2.10,
                 max_steering_angle: float = math.radians(35.0),
                 max_steering_rate: float = math.radians(30.0), lookahead_min: float = 2.5,
                 lookahead_gain: float = 1.0) -> None:
        """
        :param wheelbase: m, rear to front axle, > 0.
        :param max_steering_angle: rad, front-wheel angle limit, in (0, pi/2).
        :param max_steering_rate: rad/s, steering slew limit, > 0.
        :param lookahead_min: m, look-ahead distance at standstill, > 0.
        :param lookahead_gain: s, look-ahead added per m/s of speed, >= 0.
        :raises ValueError: naming the first parameter out of range.
        """
        checks = (
            ("wheelbase", wheelbase, lambda v: v > 0.0),
            ("max_steering_angle", max_steering_angle, lambda v: 0.0 < v < math.pi / 2),
            ("max_steering_rate", max_steering_rate, lambda v: v > 0.0),
            ("lookahead_min", lookahead_min, lambda v: v > 0.0),
            ("lookahead_gain", lookahead_gain, lambda v: v >= 0.0),
        )
        for name, value, ok in checks:
            try:
                v = float(value)
            except (TypeError, ValueError, OverflowError):
                raise ValueError("%s out of range: %r" % (name, value)) from None
            if not math.isfinite(v) or not ok(v):
                raise ValueError("%s out of range: %r" % (name, value))
        self.wheelbase = float(wheelbase)
        self.max_steering_angle = float(max_steering_angle)
        self.max_steering_rate = float(max_steering_rate)
        self.lookahead_min = float(lookahead_min)
        self.lookahead_gain = float(lookahead_gain)


class PurePursuit(object):
    """The steering law: lane errors -> front-wheel angle (not rate limited).

    :param params: gains and limits.
    """

    def __init__(self, params: SteeringParams) -> None:
        self.p = params

    def lookahead(self, speed: float) -> float:
        """Look-ahead distance at a speed.

        :param speed: m/s (its magnitude counts).
        :returns: L (m) = lookahead_min + lookahead_gain * abs(speed).
        """
        return self.p.lookahead_min + self.p.lookahead_gain * abs(speed)

    def curvature(self, lateral_error: float, heading_error: float, speed: float) -> float:
        """Path curvature towards the look-ahead point.

        :param lateral_error: m, centreline offset at base_link (+ left).
        :param heading_error: rad, row direction relative to the vehicle (+ left).
        :param speed: m/s, sets the look-ahead distance.
        :returns: curvature (1/m, positive left).
        """
        e = float(lateral_error)
        psi = float(heading_error)
        L = self.lookahead(speed)
        # Farther than L from the line: aim at the foot point (s = 0), i.e.
        # straight back towards the centreline.
        s = math.sqrt(max(L * L - e * e, 0.0))
        gy = e * math.cos(psi) + s * math.sin(psi)
        d2 = max(L * L, e * e)
        return 2.0 * gy / d2

    def steering_angle(self, lateral_error: float, heading_error: float, speed: float) -> float:
        """Front-wheel angle towards the look-ahead point.

        :param lateral_error: m, centreline offset at base_link (+ left).
        :param heading_error: rad, row direction relative to the vehicle (+ left).
        :param speed: m/s, sets the look-ahead distance.
        :returns: the angle (rad, + left), clamped to +-max_steering_angle.
        """
        k = self.curvature(lateral_error, heading_error, speed)
        delta = math.atan(self.p.wheelbase * k)
        lim = self.p.max_steering_angle
        return min(max(delta, -lim), lim)


class RateLimiter(object):
    """Slew-rate limit of the steering command plus the angle limit.

    :param max_rate: rad/s, slew limit.
    :param max_value: rad, magnitude limit of the output.
    :param initial: rad, the starting output.
    """

    def __init__(self, max_rate: float, max_value: float, initial: float = 0.0) -> None:
        for name, v in (("max_rate", max_rate), ("max_value", max_value)):
            if not (math.isfinite(float(v)) and float(v) > 0.0):
                raise ValueError("%s must be finite and > 0, got %r" % (name, v))
        self.max_rate = float(max_rate)
        self.max_value = float(max_value)
        self.value = min(max(float(initial), -self.max_value), self.max_value)

    def step(self, target: float, dt: float) -> float:
        """Move towards target by at most max_rate * dt.

        A NaN or infinite target holds the current value, a NaN or negative
        dt moves nothing: the output is always finite.

        :param target: rad, clamped to +-max_value.
        :param dt: s, time since the last step.
        :returns: the new value (rad).
        """
        target = float(target)
        if not math.isfinite(target):
            target = self.value
        target = min(max(target, -self.max_value), self.max_value)
        dt = float(dt)
        dmax = self.max_rate * dt if math.isfinite(dt) and dt > 0.0 else 0.0
        delta = min(max(target - self.value, -dmax), dmax)
        self.value += delta
        return self.value


def speed_for_confidence(speed: float, confidence: float, confidence_full: float = 0.5,
                         min_ratio: float = 0.5) -> float:
    """Speed set-point reduced when the row detection is weak.

    Linear from ``min_ratio * speed`` at confidence 0 to ``speed`` at
    ``confidence >= confidence_full``.

    :param speed: m/s, the set-point.
    :param confidence: 0..1 (RowEstimate.confidence); NaN counts as 0.
    :param confidence_full: confidence for full speed (<= 0: always full speed).
    :param min_ratio: fraction of speed at confidence 0.
    :returns: the reduced set-point (m/s).
    """
    c = float(confidence)
    if not math.isfinite(c):
        c = 0.0
    frac = min(max(c / confidence_full, 0.0), 1.0) if confidence_full > 0 else 1.0
    return speed * (min_ratio + (1.0 - min_ratio) * frac)


def twist_from_steering(speed: float, steering_angle: float,
                        wheelbase: float) -> Tuple[float, float]:
    """(linear.x, angular.z) of geometry_msgs/Twist for a bicycle model.

    :param speed: m/s.
    :param steering_angle: rad, front-wheel angle (+ left).
    :param wheelbase: m.
    :returns: (v m/s, v tan(steer) / wheelbase rad/s).
    """
    return speed, speed * math.tan(steering_angle) / wheelbase


def stopping_distance(speed: float, max_decel: float, margin: float) -> float:
    """Distance needed to stop, plus a margin: v^2/(2a) + margin.

    :param speed: m/s.
    :param max_decel: m/s^2, > 0.
    :param margin: m.
    :returns: the distance (m).
    """
    return speed * speed / (2.0 * max_decel) + margin
