# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The speed limit from the scan rate, and the supervisor keeping to it."""

import math

import pytest

from orchard_control.scan_rate import speed_limit_for_scan_rate
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams, Estimate, Supervisor

DT = 0.1


def test_limit_is_the_travel_per_scan_times_the_rate():
    # 180 deg / 1 deg at 38400 Bd: 38400 / (372 bytes * 10 bits) = 10.32 scans/s
    assert speed_limit_for_scan_rate(38400 / 3720.0) == pytest.approx(1.032, abs=1e-3)
    # the native 75.08 Hz of a 500000 Bd link: 7.5 m/s, above any tractor
    assert speed_limit_for_scan_rate(75.08) == pytest.approx(7.508)
    assert speed_limit_for_scan_rate(5.2, 0.05) == pytest.approx(0.26)


def test_unknown_rate_gives_no_limit_and_bad_travel_is_refused():
    for rate in (0.0, -1.0, float("nan"), float("inf")):
        assert speed_limit_for_scan_rate(rate) == math.inf
    for travel in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError):
            speed_limit_for_scan_rate(10.0, travel)


def drive(sup, t, cycles):
    """Cycles with a fresh, valid, centred estimate; returns (t, commanded speeds)."""
    speeds = []
    for _ in range(cycles):
        sup.set_e_stop(False, t)
        sup.set_estimate(Estimate(t - DT, True, 0.0, 0.0, 0.9, math.inf, math.inf), t)
        speeds.append(sup.step(t).speed)
        t += DT
    return t, speeds


def test_supervisor_holds_the_speed_limit_below_the_set_point():
    sup = Supervisor(ControllerParams(speed=1.5, max_accel=2.0), SteeringParams())
    t = 100.0
    sup.set_e_stop(False, t)
    assert sup.arm()[0]
    t, speeds = drive(sup, t, 30)
    assert max(speeds) == pytest.approx(1.5)
    # the scanner falls back to 10.32 scans/s: braked to 1.032 m/s within max_decel
    sup.set_speed_limit(speed_limit_for_scan_rate(10.32, sup.p.max_travel_per_scan))
    assert sup.speed_setpoint == pytest.approx(1.032)
    t, speeds = drive(sup, t, 30)
    assert speeds[0] >= speeds[-1]
    assert speeds[-1] == pytest.approx(1.032)
    assert all(b <= a + 1e-9 for a, b in zip(speeds, speeds[1:]))
    # the limit lifted again: back to the set-point
    sup.set_speed_limit(math.inf)
    t, speeds = drive(sup, t, 30)
    assert speeds[-1] == pytest.approx(1.5)


def test_a_bad_limit_is_refused():
    sup = Supervisor(ControllerParams(), SteeringParams())
    for bad in (-0.1, float("nan")):
        with pytest.raises(ValueError):
            sup.set_speed_limit(bad)
    with pytest.raises(ValueError):
        ControllerParams(max_travel_per_scan=0.0)
