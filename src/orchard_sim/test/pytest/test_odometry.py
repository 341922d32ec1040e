# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Wheel odometry: exact without errors, drifting with them, seeded."""

import math

import numpy as np
import pytest

from orchard_sim.odometry import OdometryErrors, WheelOdometry

NONE = OdometryErrors(0.0, 0.0, 0.0, 0.0, 0.0, gyro_bias_std_dps=0.0, gyro_noise_dps=0.0)


def drive(odo, v, steer, seconds, dt=0.01):
    """The true chassis: the kinematic bicycle with wheelbase 2.1 m."""
    for _ in range(int(round(seconds / dt))):
        odo.step(v, steer, dt, v * math.tan(steer) / 2.1)


def test_without_errors_it_is_the_kinematic_bicycle():
    o = WheelOdometry(2.1, NONE, np.random.default_rng(1))
    drive(o, 1.0, 0.0, 10.0)
    assert o.pose == pytest.approx((10.0, 0.0, 0.0))
    # a full circle at radius L / tan(steer)
    o = WheelOdometry(2.1, NONE, np.random.default_rng(1))
    r = 2.1 / math.tan(0.5)
    drive(o, 1.0, 0.5, 2 * math.pi * r, dt=0.001)
    assert o.x == pytest.approx(0.0, abs=2e-3) and o.y == pytest.approx(0.0, abs=2e-3)
    assert o.distance == pytest.approx(2 * math.pi * r, rel=1e-3)


def test_reverse_counts_distance_and_goes_back():
    o = WheelOdometry(2.1, NONE, np.random.default_rng(1))
    drive(o, -0.5, 0.0, 4.0)
    assert o.x == pytest.approx(-2.0) and o.distance == pytest.approx(2.0)


def test_slip_and_scale_overcount_travel():
    e = OdometryErrors(scale_error_std=0.0, slip=0.03, steering_bias_std_deg=0.0,
                       steering_noise_deg=0.0, speed_noise_mps=0.0)
    o = WheelOdometry(2.1, e, np.random.default_rng(1))
    drive(o, 1.0, 0.0, 20.0)
    assert o.x == pytest.approx(20.0 * 1.03)


def test_default_errors_drift_over_a_lane_like_a_tractor():
    # over 100 seeds, 40 m straight: the position error is a few per cent of
    # the distance, the heading error of the order of the steering bias
    errs, heads = [], []
    for seed in range(100):
        o = WheelOdometry(2.1, OdometryErrors(), np.random.default_rng(seed))
        drive(o, 1.0, 0.0, 40.0, dt=0.05)
        errs.append(abs(o.x - 40.0))
        heads.append(abs(o.yaw))
    assert 0.2 < np.median(errs) < 1.6           # 2 % slip +- 1 % scale
    assert np.median(heads) < math.radians(3.0)
    assert np.max(heads) > math.radians(0.1)     # it does drift
    # the covariance states the spread
    assert math.sqrt(o.var_xy) == pytest.approx(0.03 * 40.0, rel=0.05)


@pytest.mark.parametrize("yaw_from", ["gyro", "wheels"])
def test_without_errors_both_headings_agree(yaw_from):
    o = WheelOdometry(2.1, OdometryErrors(0.0, 0.0, 0.0, 0.0, 0.0, yaw_from, 0.0, 0.0),
                      np.random.default_rng(1))
    drive(o, 1.0, 0.3, 8.0, dt=0.001)
    assert o.yaw == pytest.approx(8.0 * math.tan(0.3) / 2.1)


def test_gyro_heading_ignores_the_speed_error_of_a_half_turn():
    # a 4 % overcount of the speed (slip): the wheels' heading after a half
    # turn at full lock is off by 4 % of pi (7 deg); the gyro's by its bias
    steer = math.radians(33.0)
    seconds = math.pi / (math.tan(steer) / 2.1)     # at 1 m/s
    out, odo = {}, {}
    for yaw_from in ("gyro", "wheels"):
        e = OdometryErrors(0.0, 0.04, 0.0, 0.0, 0.0, yaw_from, 0.01, 0.05)
        o = WheelOdometry(2.1, e, np.random.default_rng(3))
        drive(o, 1.0, steer, seconds, dt=0.01)
        odo[yaw_from] = o
        out[yaw_from] = abs(math.atan2(math.sin(o.yaw - math.pi), math.cos(o.yaw - math.pi)))
    assert out["wheels"] == pytest.approx(0.04 * math.pi, rel=0.05)
    assert out["gyro"] < math.radians(0.5)
    # its variance grows with the time driven
    assert math.sqrt(odo["gyro"].var_yaw) == pytest.approx(math.radians(0.01) * seconds, rel=0.01)


def test_same_seed_same_odometry():
    a = WheelOdometry(2.1, OdometryErrors(), np.random.default_rng(5))
    b = WheelOdometry(2.1, OdometryErrors(), np.random.default_rng(5))
    drive(a, 0.8, 0.1, 10.0)
    drive(b, 0.8, 0.1, 10.0)
    assert a.pose == b.pose


@pytest.mark.parametrize("bad", [{"slip": -0.1}, {"slip": 0.6}, {"scale_error_std": float("nan")},
                                 {"speed_noise_mps": True}, {"yaw_from": "compass"},
                                 {"gyro_bias_std_dps": -1.0}])
def test_bad_errors(bad):
    with pytest.raises(ValueError) as err:
        OdometryErrors(**bad)
    assert next(iter(bad)) in str(err.value)
