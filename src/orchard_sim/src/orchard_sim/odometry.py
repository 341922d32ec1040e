# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Wheel odometry of the simulated tractor (REP 105 ``odom`` frame).

What a tractor's interface reports: the rear-wheel speed and, for the
heading, a yaw-rate gyro (``yaw_from="gyro"``, the default: what an
interface fusing wheels and an IMU, e.g. robot_localization, gives) or the
measured front-wheel angle through the kinematic bicycle
(``yaw_from="wheels"``). Its errors:

* a scale error of the wheel speed (tyre radius, tyre load), drawn once per
  run with ``scale_error_std``;
* wheel slip: the driven wheels turn faster than the ground goes by, by
  ``slip`` of the speed (longitudinal, when driving);
* a bias of the steering-angle sensor, drawn once per run with
  ``steering_bias_std_deg``, and white noise on both readings;
* the gyro's bias, drawn once per run with ``gyro_bias_std_dps`` (what is
  left after the interface's standstill bias estimate), and its white noise
  ``gyro_noise_dps`` on each reading;
* whatever the true chassis does that the kinematic model does not know
  (side slip downhill, the steering servo's dead band): wheel-angle headings
  integrate the readings, not the truth.

Wheel-angle headings carry the speed's scale and slip errors into the yaw
rate (v tan(delta) / L): a 4 % error of the speed turns a half turn of pi into
an 7 deg heading error, which puts the tractor 0.5-1 m off its path at the
end of a headland turn. The gyro's heading does not depend on the speed.

The pose starts at (0, 0, 0) where the run starts. The errors are the same
all run, so the standard deviations grow in proportion to the distance
driven s: ``(scale_error_std + slip) * s`` for x and y; for the heading
``radians(gyro_bias_std_dps) * t`` over the time t driven (gyro) or
``radians(steering_bias_std_deg) / wheelbase * s`` (wheels).
"""

import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np

from orchard_tractor import finite

__all__ = ["OdometryErrors", "WheelOdometry"]


@dataclass(frozen=True)
class OdometryErrors:
    """Error model of the wheel odometry (dimensionless, deg, m/s)."""

    scale_error_std: float = 0.01       #: sigma of the speed scale error
    slip: float = 0.02                  #: longitudinal slip of the driven wheels
    steering_bias_std_deg: float = 0.1  #: sigma of the steering sensor's bias
    steering_noise_deg: float = 0.1     #: white noise on each steering reading
    speed_noise_mps: float = 0.01       #: white noise on each speed reading
    yaw_from: str = "gyro"              #: heading from "gyro" or "wheels"
    gyro_bias_std_dps: float = 0.01     #: sigma of the gyro's bias, deg/s
    gyro_noise_dps: float = 0.05        #: white noise on each gyro reading, deg/s

    def __post_init__(self) -> None:
        if self.yaw_from not in ("gyro", "wheels"):
            raise ValueError("yaw_from must be gyro or wheels, got %r" % (self.yaw_from,))
        for name in ("scale_error_std", "slip", "steering_bias_std_deg", "steering_noise_deg",
                     "speed_noise_mps", "gyro_bias_std_dps", "gyro_noise_dps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    finite(v) and 0.0 <= v):
                raise ValueError("%s must be a finite number >= 0, got %r" % (name, v))
        if self.slip >= 0.5 or self.scale_error_std >= 0.2:
            raise ValueError("slip must be < 0.5 and scale_error_std < 0.2, got %r, %r"
                             % (self.slip, self.scale_error_std))


class WheelOdometry(object):
    """Dead reckoning from noisy wheel-speed and steering readings.

    :param wheelbase: m.
    :param errors: the error model.
    :param rng: the run's generator (the scale and the bias are drawn here).
    """

    def __init__(self, wheelbase: float, errors: OdometryErrors,
                 rng: np.random.Generator) -> None:
        self.wheelbase = float(wheelbase)
        self.e = errors
        self.rng = rng
        self.scale = 1.0 + float(rng.normal(0.0, errors.scale_error_std))
        self.steer_bias = math.radians(float(rng.normal(0.0, errors.steering_bias_std_deg)))
        self.gyro_bias = math.radians(float(rng.normal(0.0, errors.gyro_bias_std_dps)))
        self.time = 0.0         #: s driven (moving)
        self.x = self.y = self.yaw = 0.0
        self.v = 0.0            #: m/s, the speed reading
        self.yaw_rate = 0.0     #: rad/s, the model's yaw rate
        self.distance = 0.0     #: m, driven (odometry's count)
        self.var_xy = 0.0       #: m^2
        self.var_yaw = 0.0      #: rad^2

    def step(self, v_true: float, steer_true: float, dt: float,
             yaw_rate_true: float = 0.0) -> None:
        """Read the wheels (and the gyro) and integrate over dt.

        :param v_true: m/s, the chassis' true speed (negative: reverse).
        :param steer_true: rad, the true front-wheel angle.
        :param dt: s.
        :param yaw_rate_true: rad/s, the chassis' true yaw rate (the gyro's input).
        """
        e = self.e
        slip = 1.0 + e.slip if v_true != 0.0 else 1.0
        v = v_true * self.scale * slip
        if v_true != 0.0 and e.speed_noise_mps > 0.0:
            v += float(self.rng.normal(0.0, e.speed_noise_mps))
        steer = steer_true + self.steer_bias
        if e.steering_noise_deg > 0.0:
            steer += math.radians(float(self.rng.normal(0.0, e.steering_noise_deg)))
        ds = v * dt
        if e.yaw_from == "gyro":
            rate = yaw_rate_true + self.gyro_bias
            if e.gyro_noise_dps > 0.0:
                rate += math.radians(float(self.rng.normal(0.0, e.gyro_noise_dps)))
        else:
            rate = v * math.tan(steer) / self.wheelbase
        dyaw = rate * dt
        mid = self.yaw + 0.5 * dyaw
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self.yaw = math.atan2(math.sin(self.yaw + dyaw), math.cos(self.yaw + dyaw))
        self.v = v
        self.yaw_rate = rate
        self.distance += abs(ds)
        if v_true != 0.0:
            self.time += dt
        # the scale, slip and bias errors are the same all run: they grow
        # with the distance, not with its square root
        self.var_xy = ((e.scale_error_std + e.slip) * self.distance) ** 2
        if e.yaw_from == "gyro":
            self.var_yaw = (math.radians(e.gyro_bias_std_dps) * self.time) ** 2
        else:
            sigma_k = math.radians(e.steering_bias_std_deg) / self.wheelbase
            self.var_yaw = (sigma_k * self.distance) ** 2

    @property
    def pose(self) -> Tuple[float, float, float]:
        """(x m, y m, yaw rad) of base_link in odom."""
        return self.x, self.y, self.yaw
