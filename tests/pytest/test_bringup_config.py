# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""orchard_bringup's tractor files: they load through the tractor model, and
the URDF's wheels stand where tractor.yaml says."""

import math
import os
import xml.etree.ElementTree as ET

import pytest

from orchard_tractor import load_mount, load_tractor

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BRINGUP = os.path.join(REPO, "src", "orchard_bringup")
TRACTOR = os.path.join(BRINGUP, "config", "tractor.yaml")
CALIBRATION = os.path.join(BRINGUP, "config", "calibration.yaml")


def test_shipped_tractor_and_calibration_compose():
    tractor, laser = load_mount(TRACTOR, CALIBRATION)
    # antenna 0.30 m ahead of the rear axle, the paper's mount 2.57 m ahead of it, 0.70 m up
    assert laser.x == pytest.approx(tractor.antenna.x + 2.57)
    assert laser.z == pytest.approx(0.70)
    assert math.degrees(laser.yaw) == pytest.approx(2.8)


def test_urdf_wheels_agree_with_tractor_yaml():
    tractor = load_tractor(TRACTOR)
    root = ET.parse(os.path.join(BRINGUP, "urdf", "tractor.urdf")).getroot()
    wheels = {}
    for joint in root.iter("joint"):
        name = joint.get("name")
        if "wheel" in name:
            xyz = [float(v) for v in joint.find("origin").get("xyz").split()]
            wheels[name] = xyz
    assert len(wheels) == 4
    for name, (x, y, _z) in wheels.items():
        assert x == pytest.approx(tractor.wheelbase if "front" in name else 0.0), name
        assert abs(y) == pytest.approx(0.5 * tractor.track_width), name
