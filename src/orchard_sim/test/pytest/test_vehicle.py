# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Kinematic bicycle, steering actuator and footprint checks (the tractor
model itself is tested in orchard_tractor)."""
import dataclasses
import math

import numpy as np
import pytest

from orchard_sim.vehicle import Bicycle, footprint_hits, steering_from_twist


def ideal(cfg):
    """The configured tractor with an instant, unlimited steering actuator."""
    return dataclasses.replace(cfg, steering_lag_s=0.0, max_steering_rate=1e6,
                               max_accel=1e6, max_decel=1e6)


def drive(bike, seconds, dt=0.005):
    for _ in range(int(round(seconds / dt))):
        bike.step(dt)


def test_straight_line(tractor_cfg):
    b = Bicycle(ideal(tractor_cfg), 1.0, 2.0, math.radians(30.0))
    b.v = 1.0
    b.command_twist(1.0, 0.0)
    drive(b, 10.0)
    assert b.x == pytest.approx(1.0 + 10.0 * math.cos(math.radians(30)), abs=1e-6)
    assert b.y == pytest.approx(2.0 + 10.0 * math.sin(math.radians(30)), abs=1e-6)
    assert b.yaw == pytest.approx(math.radians(30.0))


def test_constant_turn_radius(tractor_cfg):
    cfg = ideal(tractor_cfg)
    b = Bicycle(cfg)
    v, radius = 1.0, 8.0
    b.command_twist(v, v / radius)
    assert b.steer_cmd == pytest.approx(math.atan(cfg.wheelbase / radius))
    b.step(0.005)
    pts = []
    for _ in range(40):
        drive(b, 0.5)
        pts.append((b.x, b.y))
    # Circle centred at (0, R) through the origin (the steer was instant).
    d = np.hypot(np.array(pts)[:, 0], np.array(pts)[:, 1] - radius)
    assert np.allclose(d, radius, atol=1e-3)
    assert b.yaw_rate == pytest.approx(v / radius)


def test_steering_rate_limit(tractor_cfg):
    cfg = dataclasses.replace(tractor_cfg, steering_lag_s=0.0)
    b = Bicycle(cfg)
    b.command(0.0, math.radians(30.0))
    drive(b, 0.5)
    # 30 deg/s slew: half a second gives 15 deg.
    assert math.degrees(b.steer) == pytest.approx(15.0, abs=0.2)
    drive(b, 1.0)
    assert math.degrees(b.steer) == pytest.approx(30.0, abs=1e-6)


def test_steering_first_order_lag(tractor_cfg):
    cfg = dataclasses.replace(tractor_cfg, max_steering_rate=1e6)
    b = Bicycle(cfg)
    target = math.radians(5.0)
    b.command(0.0, target)
    drive(b, cfg.steering_lag_s, dt=0.001)
    # After one time constant: 1 - 1/e of the step.
    assert b.steer / target == pytest.approx(1.0 - math.exp(-1.0), abs=0.01)
    drive(b, 5 * cfg.steering_lag_s, dt=0.001)
    assert b.steer / target == pytest.approx(1.0, abs=0.01)


def test_steering_clamped_and_standstill(tractor_cfg):
    assert steering_from_twist(1.0, 10.0, 2.1, math.radians(35)) == pytest.approx(
        math.radians(35))
    assert steering_from_twist(0.0, 0.5, 2.1, math.radians(35)) == 0.0
    b = Bicycle(tractor_cfg)
    b.command(5.0, 1.5)
    assert b.v_cmd == tractor_cfg.max_speed
    assert b.steer_cmd == pytest.approx(tractor_cfg.max_steering_angle)


def test_speed_limits(tractor_cfg):
    b = Bicycle(tractor_cfg)
    b.command(1.0, 0.0)
    drive(b, 0.5)
    assert b.v == pytest.approx(0.5 * tractor_cfg.max_accel, abs=0.01)
    drive(b, 5.0)
    assert b.v == pytest.approx(1.0)
    b.command(0.0, 0.0)
    drive(b, 0.25)
    assert b.v == pytest.approx(1.0 - 0.25 * tractor_cfg.max_decel, abs=0.01)


def test_footprint_hits(tractor_cfg):
    c = tractor_cfg
    f = c.footprint
    circles = np.array([
        [f.front + 0.09, 0.0, 0.1],     # just touching the front bumper
        [f.front + 0.11, 0.0, 0.1],     # just clear
        [0.0, f.half_width + 0.05, 0.08],   # touching the side
        [0.0, -(f.half_width + 0.1), 0.08],  # clear of the side
        [-f.rear - 0.05, 0.0, 0.06],    # touching the hitch
        [f.front + 0.05, f.half_width + 0.05, 0.08],  # touching the corner
        [f.front + 0.06, f.half_width + 0.06, 0.08],  # clear of the corner
    ])
    assert list(footprint_hits(c, 0.0, 0.0, 0.0, circles)) == [
        True, False, True, False, True, True, False]
    # The same, with the tractor moved and turned.
    yaw = math.radians(90.0)
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])
    moved = circles.copy()
    moved[:, :2] = circles[:, :2] @ rot.T + np.array([5.0, -2.0])
    assert list(footprint_hits(c, 5.0, -2.0, yaw, moved)) == [
        True, False, True, False, True, True, False]
