# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The simulated tractor: a kinematic bicycle with a lagged steering actuator.

base_link is the rear-axle centre on the ground (REP 103 axes). The bicycle
model steers the front axle a wheelbase ahead; the steering actuator follows
its command with a first-order lag and a slew-rate limit, through a dead band
and a backlash when tractor.yaml gives them; on a cross slope the tractor
side-slips downhill. The chassis' pitch and roll follow the ground through
a suspension (:class:`ChassisAttitude`). Every number comes from the
:class:`orchard_tractor.TractorModel` (``tractor.yaml``).
"""

import math
from typing import List, Optional, Tuple

import numpy as np

from orchard_tractor import Suspension, TractorModel, corners


def _clamp(v, lo, hi):
    # Scalar clip: np.clip costs ~100x more on Python floats.
    return lo if v < lo else hi if v > hi else v


def steering_from_twist(v: float, omega: float, wheelbase: float, max_angle: float) -> float:
    """Front-wheel angle that turns at omega when driving at v.

    atan(omega * L / v), clamped to +-max_angle. At standstill the curvature
    is undefined; the wheels are then held straight.

    :param v: speed (m/s).
    :param omega: yaw rate (rad/s).
    :param wheelbase: L (m).
    :param max_angle: steering limit (rad).
    :returns: the front-wheel angle (rad); 0 when abs(v) < 1 mm/s.
    """
    if abs(v) < 1e-3:
        return 0.0
    return _clamp(math.atan(omega * wheelbase / v), -max_angle, max_angle)


class Bicycle:
    """Kinematic bicycle on base_link with a lagged, rate-limited steering.

    State: x, y (m, map), yaw (rad), v (m/s), steer (rad, front wheel),
    actuator (rad, the steering servo's position; the wheels' angle but for
    the backlash).

    Steering servo: a first-order lag of ``steering_lag_s`` towards the
    command, slew-limited to ``max_steering_rate``. With a dead band d it
    acts on the command error less d/2 and holds still while the error is
    within +-d/2 (it settles up to d/2 short of the command). With a backlash
    b the wheels follow the servo only once the play is taken up: they stay
    put while the servo moves within +-b/2 of them, and are dragged along
    b/2 behind it beyond.

    Side slip: on a ground rolled by phi (positive: left side up) the tyres
    take the downhill pull m g sin(phi) at a slip angle of about m g sin(phi)
    / C (C their cornering stiffness), so the tractor drifts sideways at
    ``v_lat = -side_slip_coefficient * v * sin(phi)`` (to its right when the
    left side is up) while its heading follows the bicycle.
    """

    def __init__(self, config: TractorModel, x: float = 0.0, y: float = 0.0,
                 yaw: float = 0.0) -> None:
        self.cfg = config
        self.x, self.y, self.yaw = float(x), float(y), float(yaw)
        self.v = 0.0
        self.steer = 0.0
        self.actuator = 0.0
        self.v_cmd = 0.0
        self.steer_cmd = 0.0
        self.v_lat = 0.0
        self._play = config.steering_deadband > 0.0 or config.steering_backlash > 0.0

    def command(self, v: float, steer: float) -> None:
        """Set the commanded speed and front-wheel angle, both clamped to the limits.

        :param v: speed (m/s).
        :param steer: front-wheel angle (rad).
        """
        self.v_cmd = _clamp(float(v), -self.cfg.max_speed, self.cfg.max_speed)
        self.steer_cmd = _clamp(float(steer), -self.cfg.max_steering_angle,
                                self.cfg.max_steering_angle)

    def command_twist(self, v: float, omega: float) -> None:
        """Set the command from a cmd_vel twist.

        :param v: speed (m/s).
        :param omega: yaw rate (rad/s), turned into a front-wheel angle.
        """
        self.command(v, steering_from_twist(v, omega, self.cfg.wheelbase,
                                            self.cfg.max_steering_angle))

    def _steer_with_play(self, dt):
        c = self.cfg
        err = self.steer_cmd - self.actuator
        half = 0.5 * c.steering_deadband
        err = 0.0 if abs(err) <= half else err - math.copysign(half, err)
        rate = err / max(c.steering_lag_s, dt) if c.steering_lag_s > 0.0 else err / dt
        rate = _clamp(rate, -c.max_steering_rate, c.max_steering_rate)
        self.actuator = _clamp(self.actuator + rate * dt, -c.max_steering_angle,
                               c.max_steering_angle)
        play = 0.5 * c.steering_backlash
        if self.actuator - self.steer > play:
            self.steer = self.actuator - play
        elif self.actuator - self.steer < -play:
            self.steer = self.actuator + play

    def step(self, dt: float, ground_roll: float = 0.0) -> None:
        """Advance the actuators and the pose.

        :param dt: time step (s), > 0.
        :param ground_roll: roll of the ground under the tractor (rad,
            positive left side up): the cross slope it side-slips on.
        """
        c = self.cfg
        if self._play:
            self._steer_with_play(dt)
        else:
            # Steering actuator: first-order lag towards the command, slew-limited.
            if c.steering_lag_s > 0.0:
                rate = (self.steer_cmd - self.steer) / max(c.steering_lag_s, dt)
            else:
                rate = (self.steer_cmd - self.steer) / dt
            rate = _clamp(rate, -c.max_steering_rate, c.max_steering_rate)
            self.steer = _clamp(self.steer + rate * dt, -c.max_steering_angle,
                                c.max_steering_angle)
            self.actuator = self.steer
        # Speed: accelerate / brake towards the command within the limits.
        dv = self.v_cmd - self.v
        braking = abs(self.v_cmd) < abs(self.v) or self.v_cmd * self.v < 0.0
        limit = (c.max_decel if braking else c.max_accel) * dt
        v0 = self.v
        self.v += _clamp(dv, -limit, limit)
        v = 0.5 * (v0 + self.v)
        # Exact integration along the arc of constant curvature over dt.
        kappa = math.tan(self.steer) / c.wheelbase
        ds = v * dt
        dyaw = ds * kappa
        if abs(dyaw) < 1e-9:
            self.x += ds * math.cos(self.yaw)
            self.y += ds * math.sin(self.yaw)
        else:
            r = 1.0 / kappa
            self.x += r * (math.sin(self.yaw + dyaw) - math.sin(self.yaw))
            self.y -= r * (math.cos(self.yaw + dyaw) - math.cos(self.yaw))
        if c.side_slip_coefficient > 0.0 and ground_roll != 0.0:
            # downhill drift across the heading (the mid-step heading)
            self.v_lat = -c.side_slip_coefficient * v * math.sin(ground_roll)
            mid = self.yaw + 0.5 * dyaw
            self.x -= self.v_lat * dt * math.sin(mid)
            self.y += self.v_lat * dt * math.cos(mid)
        else:
            self.v_lat = 0.0
        self.yaw = math.atan2(math.sin(self.yaw + dyaw), math.cos(self.yaw + dyaw))

    @property
    def yaw_rate(self) -> float:
        """Current yaw rate (rad/s)."""
        return self.v * math.tan(self.steer) / self.cfg.wheelbase

    def footprint(self) -> List[Tuple[float, float]]:
        """:returns: the 4 corners (x, y) of the footprint rectangle in the map (m)."""
        cy, sy = math.cos(self.yaw), math.sin(self.yaw)
        return [(self.x + cy * fx - sy * fy, self.y + sy * fx + cy * fy)
                for fx, fy in corners(self.cfg.footprint)]


class SuspensionAxis:
    """One rotation of the chassis (pitch or roll) on its tyres.

    A base-excited mass-spring-damper: the chassis angle theta follows the
    ground's angle g (what the wheels' contact points impose) through

        theta'' = w^2 (g - theta) + 2 zeta w (g' - theta')

    with w = 2 pi natural_frequency_hz and zeta the damping ratio. A ground
    wave of frequency f (speed / wavelength) is passed with the gain
    sqrt(1 + (2 zeta r)^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2), r = f /
    natural_frequency: 1 for slow waves, a resonance of about 1 / (2 zeta)
    near r = 1, attenuated above. Integrated by semi-implicit Euler in
    sub-steps of at most 0.02 / w, the ground linear over each step.
    """

    def __init__(self, suspension: Suspension) -> None:
        self.w = 2.0 * math.pi * suspension.natural_frequency_hz
        self.zeta = suspension.damping_ratio
        self.angle = 0.0
        self.rate = 0.0
        self._ground = None

    def reset(self, ground: float) -> None:
        """Settle on a ground angle (rad) at rest."""
        self.angle, self.rate, self._ground = ground, 0.0, ground

    def step(self, ground: float, dt: float) -> None:
        """Advance by dt (s) towards the ground angle (rad) reached at its end."""
        if self._ground is None:
            self.reset(ground)
            return
        g0, self._ground = self._ground, ground
        g_rate = (ground - g0) / dt
        n = max(1, int(math.ceil(self.w * dt / 0.02)))
        h = dt / n
        w2, c = self.w * self.w, 2.0 * self.zeta * self.w
        for i in range(n):
            g = g0 + g_rate * (i + 1) * h
            self.rate += h * (w2 * (g - self.angle) + c * (g_rate - self.rate))
            self.angle += h * self.rate


class ChassisAttitude:
    """The chassis' roll and pitch (rad, REP 103) on the ground's.

    :param suspension: the tractor's; None: rigid, the chassis takes the
        ground's attitude and its rates (finite differences over each step).
    """

    def __init__(self, suspension: Optional[Suspension]) -> None:
        self.axes = None if suspension is None else (SuspensionAxis(suspension),
                                                     SuspensionAxis(suspension))
        self.roll = self.pitch = 0.0
        self.roll_rate = self.pitch_rate = 0.0
        self._started = False

    def settle(self, ground_roll: float, ground_pitch: float) -> None:
        """At rest on the ground's roll and pitch (rad)."""
        self.roll, self.pitch = ground_roll, ground_pitch
        self.roll_rate = self.pitch_rate = 0.0
        if self.axes is not None:
            self.axes[0].reset(ground_roll)
            self.axes[1].reset(ground_pitch)
        self._started = True

    def step(self, ground_roll: float, ground_pitch: float, dt: float) -> None:
        """Advance by dt (s) to the ground's roll and pitch (rad) at its end."""
        if self.axes is None:
            if self._started:
                self.roll_rate = (ground_roll - self.roll) / dt
                self.pitch_rate = (ground_pitch - self.pitch) / dt
            self.roll, self.pitch = ground_roll, ground_pitch
        else:
            r, p = self.axes
            r.step(ground_roll, dt)
            p.step(ground_pitch, dt)
            self.roll, self.pitch = r.angle, p.angle
            self.roll_rate, self.pitch_rate = r.rate, p.rate
        self._started = True


def footprint_hits(cfg: TractorModel, x: float, y: float, yaw: float,
                   circles: np.ndarray) -> np.ndarray:
    """Which circles touch the footprint rectangle of the tractor.

    :param cfg: the tractor, whose footprint is tested.
    :param x: base_link x in the map (m).
    :param y: base_link y in the map (m).
    :param yaw: base_link heading in the map (rad).
    :param circles: (N, 3) x, y, r in the map (m).
    :returns: boolean array (N,).
    """
    if len(circles) == 0:
        return np.zeros(0, dtype=bool)
    cy, sy = math.cos(yaw), math.sin(yaw)
    dx = circles[:, 0] - x
    dy = circles[:, 1] - y
    lx = cy * dx + sy * dy
    ly = -sy * dx + cy * dy
    # Closest point of the rectangle to each centre.
    fp = cfg.footprint
    qx = np.clip(lx, -fp.rear, fp.front)
    qy = np.clip(ly, -fp.half_width, fp.half_width)
    return (lx - qx) ** 2 + (ly - qy) ** 2 <= circles[:, 2] ** 2
