# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The tractor model: reading tractor.yaml and the calibration, composing the mount."""

import math
import os

import pytest

from orchard_tractor import (PlanarPose, Suspension, TractorConfigError, corners, laser_on_base,
                             load_laser_in_antenna, load_mount, load_tractor,
                             parse_laser_in_antenna, parse_tractor)

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
TRACTOR = os.path.join(DATA, "tractor.yaml")
CALIBRATION = os.path.join(DATA, "calibration.yaml")


def tractor_dict(**antenna):
    d = {"tractor": {"wheelbase": 2.10, "track_width": 1.40, "max_steering_angle_deg": 35.0,
                     "max_steering_rate_deg_s": 30.0, "steering_lag_s": 0.2, "max_speed": 2.0,
                     "max_decel": 1.0, "footprint": {"front": 3.2, "rear": 0.6,
                                                     "half_width": 0.8}},
         "gps_antenna": {"x": 0.30, "y": 0.0, "z": 2.40}}
    d["gps_antenna"].update(antenna)
    return d


def test_values_and_units():
    t = load_tractor(TRACTOR)
    assert t.wheelbase == pytest.approx(2.10)
    assert t.max_steering_angle == pytest.approx(math.radians(35.0))
    assert t.max_steering_rate == pytest.approx(math.radians(30.0))
    assert (t.footprint.front, t.footprint.rear, t.footprint.half_width) == (3.2, 0.6, 0.8)
    assert (t.antenna.x, t.antenna.y, t.antenna.z, t.antenna.yaw) == (0.30, 0.0, 2.40, 0.0)
    assert t.min_turning_radius == pytest.approx(2.10 / math.tan(math.radians(35.0)))
    assert t.min_turning_radius == pytest.approx(3.0, abs=0.01)


def test_max_accel_defaults_to_max_decel():
    assert parse_tractor(tractor_dict()).max_accel == 1.0


def test_field_keys_default_to_an_ideal_rigid_tractor():
    t = load_tractor(TRACTOR)
    assert t.suspension is None
    assert (t.steering_deadband, t.steering_backlash, t.side_slip_coefficient) == (0, 0, 0)


def test_field_keys_values_and_units():
    d = tractor_dict()
    d["tractor"].update(suspension={"natural_frequency_hz": 2.0, "damping_ratio": 0.3},
                        steering_deadband_deg=0.5, steering_backlash_deg=1.0,
                        side_slip_coefficient=0.25)
    t = parse_tractor(d)
    assert t.suspension == Suspension(natural_frequency_hz=2.0, damping_ratio=0.3)
    assert t.steering_deadband == pytest.approx(math.radians(0.5))
    assert t.steering_backlash == pytest.approx(math.radians(1.0))
    assert t.side_slip_coefficient == 0.25


def test_antenna_yaw_optional():
    t = parse_tractor(tractor_dict(yaw_deg=5.0))
    assert t.antenna.yaw == pytest.approx(math.radians(5.0))


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["tractor"].pop("wheelbase"), "tractor.wheelbase: required key is missing"),
    (lambda d: d["tractor"].update(wheelbase=-2.0), "tractor.wheelbase: must be > 0, got -2"),
    (lambda d: d["tractor"].update(max_steering_angle_deg=95.0),
     "tractor.max_steering_angle_deg: must be in (0, 90), got 95"),
    (lambda d: d["tractor"].update(steering_lag_s="slow"),
     "tractor.steering_lag_s: must be a finite number, got 'slow'"),
    (lambda d: d["tractor"]["footprint"].update(rear=-0.1),
     "tractor.footprint.rear: must be >= 0, got -0.1"),
    (lambda d: d.pop("gps_antenna"), "gps_antenna.x: required key is missing"),
    (lambda d: d["gps_antenna"].update(z=float("nan")), "gps_antenna.z: must be a finite"),
    (lambda d: d["gps_antenna"].update(y=True), "gps_antenna.y: must be a finite"),
    (lambda d: d["tractor"].update(suspension=2.0),
     "tractor.suspension: must be a mapping {natural_frequency_hz, damping_ratio}, got 2.0"),
    (lambda d: d["tractor"].update(suspension={"natural_frequency_hz": 2.0}),
     "tractor.suspension.damping_ratio: required key is missing"),
    (lambda d: d["tractor"].update(suspension={"natural_frequency_hz": 0.0,
                                               "damping_ratio": 0.3}),
     "tractor.suspension.natural_frequency_hz: must be in (0, 50], got 0"),
    (lambda d: d["tractor"].update(suspension={"natural_frequency_hz": 2.0,
                                               "damping_ratio": -0.1}),
     "tractor.suspension.damping_ratio: must be in (0, 5], got -0.1"),
    (lambda d: d["tractor"].update(suspension={"natural_frequency_hz": 2.0,
                                               "damping_ratio": 0.3, "mass": 1}),
     "tractor.suspension.mass: unknown key"),
    (lambda d: d["tractor"].update(steering_deadband_deg=-0.5),
     "tractor.steering_deadband_deg: must be >= 0 and < max_steering_angle_deg (35), got -0.5"),
    (lambda d: d["tractor"].update(steering_backlash_deg=40.0),
     "tractor.steering_backlash_deg: must be >= 0 and < max_steering_angle_deg (35), got 40"),
    (lambda d: d["tractor"].update(steering_backlash_deg="some"),
     "tractor.steering_backlash_deg: must be a finite number, got 'some'"),
    (lambda d: d["tractor"].update(side_slip_coefficient=7.0),
     "tractor.side_slip_coefficient: must be in [0, 5], got 7"),
])
def test_errors_name_the_key(mutate, message):
    d = tractor_dict()
    mutate(d)
    with pytest.raises(TractorConfigError) as err:
        parse_tractor(d, "tractor.yaml")
    assert str(err.value).startswith("tractor.yaml: " + message)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("text, message", [
    ("- 1\n- 2\n", "mapping at the top level"),
    ("tractor: {wheelbase: [1\n", "not valid YAML"),
])
def test_bad_files(tmp_path, text, message):
    p = tmp_path / "tractor.yaml"
    p.write_text(text)
    with pytest.raises(TractorConfigError, match=message):
        load_tractor(str(p))
    with pytest.raises(TractorConfigError, match="cannot read .*nothing.yaml"):
        load_tractor(str(tmp_path / "nothing.yaml"))


def test_calibration_errors_name_the_key(tmp_path):
    with pytest.raises(TractorConfigError, match="laser_in_antenna.yaw_deg: required key"):
        parse_laser_in_antenna({"laser_in_antenna": {"x": 2.57, "y": -0.056, "z": -1.7}})
    with pytest.raises(TractorConfigError, match="laser_in_antenna.x: required key"):
        parse_laser_in_antenna({})


def test_composition_numerically():
    tractor, laser = load_mount(TRACTOR, CALIBRATION)
    assert (laser.x, laser.y, laser.z) == pytest.approx((2.87, -0.056, 0.70), abs=1e-12)
    assert math.degrees(laser.yaw) == pytest.approx(2.8, abs=1e-12)
    qx, qy, qz, qw = laser.quaternion()
    assert (qx, qy) == (0.0, 0.0)
    assert qz == pytest.approx(math.sin(math.radians(1.4)))
    assert qw == pytest.approx(math.cos(math.radians(1.4)))


def test_composition_with_yaw_at_both_links():
    tractor = parse_tractor(tractor_dict(y=0.05, yaw_deg=90.0))
    laser = laser_on_base(tractor, PlanarPose(2.0, 0.5, -1.7, math.radians(100.0)))
    # the antenna turned 90 deg: the laser's forward 2.0 m is base_link's +y
    assert (laser.x, laser.y, laser.z) == pytest.approx((0.30 - 0.5, 0.05 + 2.0, 0.70))
    assert math.degrees(laser.yaw) == pytest.approx(-170.0, abs=1e-9)
    # compose agrees with applying both poses to a point
    px, py = tractor.antenna.apply(*PlanarPose(2.0, 0.5, 0.0, math.radians(100.0)).apply(1.0, 0.0))
    assert laser.apply(1.0, 0.0) == pytest.approx((px, py))


def test_load_laser_in_antenna_reads_degrees():
    pose = load_laser_in_antenna(CALIBRATION)
    assert pose.yaw == pytest.approx(math.radians(2.8))


def test_corners():
    t = load_tractor(TRACTOR)
    assert corners(t.footprint) == ((3.2, 0.8), (3.2, -0.8), (-0.6, -0.8), (-0.6, 0.8))
