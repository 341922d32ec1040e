# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Wheel odometry of the simulated tractor (REP 105 ``odom`` frame).

What a tractor's interface reports: the rear-wheel speed and the measured
front-wheel angle, dead-reckoned with the kinematic bicycle. Its errors:

* a scale error of the wheel speed (tyre radius, tyre load), drawn once per
  run with ``scale_error_std``;
* wheel slip: the driven wheels turn faster than the ground goes by, by
  ``slip`` of the speed (longitudinal, when driving);
* a bias of the steering-angle sensor, drawn once per run with
  ``steering_bias_std_deg``, and white noise on both readings;
* whatever the true chassis does that the kinematic model does not know
  (side slip downhill, the steering servo's dead band): the odometry
  integrates the readings, not the truth.

The pose starts at (0, 0, 0) where the run starts. The errors are the same
all run, so the standard deviations grow in proportion to the distance
driven s: ``(scale_error_std + slip) * s`` for x and y,
``radians(steering_bias_std_deg) / wheelbase * s`` for the heading.
"""

import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np

__all__ = ["OdometryErrors", "WheelOdometry"]


@dataclass(frozen=True)
class OdometryErrors:
    """Error model of the wheel odometry (dimensionless, deg, m/s)."""

    scale_error_std: float = 0.01       #: sigma of the speed scale error
    slip: float = 0.02                  #: longitudinal slip of the driven wheels
    steering_bias_std_deg: float = 0.1  #: sigma of the steering sensor's bias
    steering_noise_deg: float = 0.1     #: white noise on each steering reading
    speed_noise_mps: float = 0.01       #: white noise on each speed reading

    def __post_init__(self) -> None:
        for name in ("scale_error_std", "slip", "steering_bias_std_deg", "steering_noise_deg",
                     "speed_noise_mps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    math.isfinite(v) and 0.0 <= v):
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
        self.x = self.y = self.yaw = 0.0
        self.v = 0.0            #: m/s, the speed reading
        self.yaw_rate = 0.0     #: rad/s, the model's yaw rate
        self.distance = 0.0     #: m, driven (odometry's count)
        self.var_xy = 0.0       #: m^2
        self.var_yaw = 0.0      #: rad^2

    def step(self, v_true: float, steer_true: float, dt: float) -> None:
        """Read the wheels and integrate over dt.

        :param v_true: m/s, the chassis' true speed (negative: reverse).
        :param steer_true: rad, the true front-wheel angle.
        :param dt: s.
        """
        e = self.e
        slip = 1.0 + e.slip if v_true != 0.0 else 1.0
        v = v_true * self.scale * slip
        if v_true != 0.0 and e.speed_noise_mps > 0.0:
            v += float(self.rng.normal(0.0, e.speed_noise_mps))
        steer = steer_true + self.steer_bias
        if e.steering_noise_deg > 0.0:
            steer += math.radians(float(self.rng.normal(0.0, e.steering_noise_deg)))
        k = math.tan(steer) / self.wheelbase
        ds = v * dt
        mid = self.yaw + 0.5 * ds * k
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self.yaw = math.atan2(math.sin(self.yaw + ds * k), math.cos(self.yaw + ds * k))
        self.v = v
        self.yaw_rate = v * k
        self.distance += abs(ds)
        # the scale, slip and bias errors are the same all run: they grow
        # with the distance, not with its square root
        self.var_xy = ((e.scale_error_std + e.slip) * self.distance) ** 2
        sigma_k = math.radians(e.steering_bias_std_deg) / self.wheelbase
        self.var_yaw = (sigma_k * self.distance) ** 2

    @property
    def pose(self) -> Tuple[float, float, float]:
        """(x m, y m, yaw rad) of base_link in odom."""
        return self.x, self.y, self.yaw
