# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Steering law: signs, saturation, rate limit, speed and Twist conversion."""

import math

import pytest

from orchard_control.steering import (PurePursuit, RateLimiter, SteeringParams,
                                      speed_for_confidence, stopping_distance,
                                      twist_from_steering)


@pytest.fixture
def law():
    return PurePursuit(SteeringParams())


def test_signs(law):
    # centreline to the left -> steer left (positive angle, positive angular.z)
    d = law.steering_angle(0.3, 0.0, 0.36)
    assert d > 0.0
    assert twist_from_steering(0.36, d, 2.10)[1] > 0.0
    assert law.steering_angle(-0.3, 0.0, 0.36) < 0.0
    # rows turning left relative to the vehicle -> steer left
    assert law.steering_angle(0.0, math.radians(5.0), 0.36) > 0.0
    assert law.steering_angle(0.0, -math.radians(5.0), 0.36) < 0.0
    assert law.steering_angle(0.0, 0.0, 0.36) == 0.0
    # symmetric
    assert law.steering_angle(0.2, 0.05, 1.0) == pytest.approx(
        -law.steering_angle(-0.2, -0.05, 1.0))


def test_small_error_gain_matches_linearisation(law):
    v = 0.36
    L = law.lookahead(v)
    assert L == pytest.approx(2.5 + 1.0 * v)
    e, psi = 0.01, 0.002
    want = math.atan(2.10 * 2.0 * (e + L * psi) / L ** 2)
    assert law.steering_angle(e, psi, v) == pytest.approx(want, rel=1e-3)


def test_saturation(law):
    lim = math.radians(35.0)
    assert law.steering_angle(2.0, 0.0, 0.36) == pytest.approx(lim)
    assert law.steering_angle(-2.0, 0.0, 0.36) == pytest.approx(-lim)
    assert law.steering_angle(0.0, 1.4, 0.36) == pytest.approx(lim)
    # far from the line: still finite and towards it
    assert 0.0 < law.steering_angle(10.0, -0.3, 0.36) <= lim
    assert 0.0 < law.steering_angle(10.0, 0.0, 0.36) < lim   # aims at the foot point


def test_rate_limit():
    r = RateLimiter(math.radians(30.0), math.radians(35.0))
    out = [r.step(math.radians(35.0), 0.1) for _ in range(20)]
    steps = [b - a for a, b in zip([0.0] + out[:-1], out)]
    assert max(steps) == pytest.approx(math.radians(3.0))
    assert out[-1] == pytest.approx(math.radians(35.0))
    assert r.step(math.radians(90.0), 1.0) == pytest.approx(math.radians(35.0))
    back = r.step(-math.radians(35.0), 0.5)
    assert back == pytest.approx(math.radians(35.0 - 15.0))


def test_speed_for_confidence():
    assert speed_for_confidence(0.36, 1.0) == pytest.approx(0.36)
    assert speed_for_confidence(0.36, 0.5) == pytest.approx(0.36)
    assert speed_for_confidence(0.36, 0.25) == pytest.approx(0.36 * 0.75)
    assert speed_for_confidence(0.36, 0.0) == pytest.approx(0.18)
    assert speed_for_confidence(0.36, float("nan")) == pytest.approx(0.18)


def test_twist_and_stopping_distance():
    v, wz = twist_from_steering(0.5, math.radians(20.0), 2.10)
    assert v == 0.5
    assert wz == pytest.approx(0.5 * math.tan(math.radians(20.0)) / 2.10)
    assert stopping_distance(1.0, 1.0, 0.5) == pytest.approx(1.0)


@pytest.mark.parametrize("kwargs, name", [
    ({"wheelbase": 0.0}, "wheelbase"),
    ({"max_steering_angle": 2.0}, "max_steering_angle"),
    ({"max_steering_rate": -1.0}, "max_steering_rate"),
    ({"lookahead_min": float("nan")}, "lookahead_min"),
    ({"lookahead_gain": -0.1}, "lookahead_gain"),
])
def test_bad_params(kwargs, name):
    with pytest.raises(ValueError, match=name):
        SteeringParams(**kwargs)


def test_closed_loop_converges_and_blend_beats_prediction():
    import lane_sim
    lat, head = lane_sim.run("blend", duration=90.0, lat_noise=0.2,
                             head_noise=math.radians(3.0), seed=3)
    assert abs(lat[0]) > 0.25
    blend = lane_sim.rms_after(lat, 300)
    lat_p, _ = lane_sim.run("predict", duration=90.0, lat_noise=0.2,
                            head_noise=math.radians(3.0), seed=3)
    pred = lane_sim.rms_after(lat_p, 300)
    print("closed loop true lateral RMS: blend %.3f m, predict %.3f m" % (blend, pred))
    assert blend < 0.05
    assert blend < pred


@pytest.mark.parametrize("speed", [0.36, 1.43])
def test_lateral_integral_removes_the_offset_of_a_side_slip(speed):
    """On a cross slope the tractor slips 1 deg downhill of its heading. Pure
    pursuit on the body's heading alone settles L * slip off the centreline
    (L = 2.5 + 1.0 s * v: 5.0 cm at 0.36 m/s, 6.9 cm at 1.43); the integral
    action steers it back to within 5 mm over the lane, without wind-up on
    the approach from 0.3 m off."""
    import lane_sim
    slip = -math.radians(1.0)
    n = int(round(40.0 / speed * 10))  # 40 m of lane, 10 Hz samples
    lat_off, _ = lane_sim.run(speed=speed, duration=n / 10.0, lat_noise=0.0, head_noise=0.0,
                              slip=slip, params={"lateral_integral_distance": 0.0})
    lat_on, _ = lane_sim.run(speed=speed, duration=n / 10.0, lat_noise=0.0, head_noise=0.0,
                             slip=slip)
    L = SteeringParams().lookahead_min + SteeringParams().lookahead_gain * speed
    last = int(round(5.0 / speed * 10))  # the last 5 m
    off = float(lane_sim.np.mean(lat_off[-last:]))
    on = float(lane_sim.np.mean(lat_on[-last:]))
    # the error convention is the centreline's offset: slipping right leaves it to the left
    assert off == pytest.approx(-L * math.tan(slip), rel=0.15), off
    assert abs(on) < 0.005, on
    # Past the approach's first crossing of the centreline the integral adds
    # no overshoot of its own (within 5 mm of the run without it) and does
    # not swing the tractor past the centreline the other way. Wound up (a
    # distance of 3 m instead of 10) it overshoots 9 mm more and swings
    # 3-4 cm past.
    z_on = int(lane_sim.np.argmax(lat_on > 0.0))
    z_off = int(lane_sim.np.argmax(lat_off > 0.0))
    assert z_on > 0 and z_off > 0
    assert lat_on[z_on:].max() <= lat_off[z_off:].max() + 0.005
    assert lat_on[z_on:].min() >= -0.005
