# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The simulated tractor: a kinematic bicycle with a lagged steering actuator.

base_link is the rear-axle centre on the ground (REP 103 axes). The bicycle
model steers the front axle a wheelbase ahead; the steering actuator follows
its command with a first-order lag and a slew-rate limit. Every number comes
from the :class:`orchard_tractor.TractorModel` (``tractor.yaml``).
"""

import math
from typing import List, Tuple

import numpy as np

from orchard_tractor import TractorModel, corners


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

    State: x, y (m, map), yaw (rad), v (m/s), steer (rad, front wheel).
    """

    def __init__(self, config: TractorModel, x: float = 0.0, y: float = 0.0,
                 yaw: float = 0.0) -> None:
        self.cfg = config
        self.x, self.y, self.yaw = float(x), float(y), float(yaw)
        self.v = 0.0
        self.steer = 0.0
        self.v_cmd = 0.0
        self.steer_cmd = 0.0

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

    def step(self, dt: float) -> None:
        """Advance the actuators and the pose.

        :param dt: time step (s), > 0.
        """
        c = self.cfg
        # Steering actuator: first-order lag towards the command, slew-limited.
        if c.steering_lag_s > 0.0:
            rate = (self.steer_cmd - self.steer) / max(c.steering_lag_s, dt)
        else:
            rate = (self.steer_cmd - self.steer) / dt
        rate = _clamp(rate, -c.max_steering_rate, c.max_steering_rate)
        self.steer = _clamp(self.steer + rate * dt, -c.max_steering_angle,
                            c.max_steering_angle)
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
