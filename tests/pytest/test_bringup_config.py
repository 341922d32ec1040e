# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""orchard_bringup's tractor files: they load through the tractor model, and
the URDF's wheels stand where tractor.yaml says."""

import math
import os
import subprocess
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


def urdf_prefix(*args):
    """Output and status of orchard_bringup's scripts/urdf_prefix."""
    run = subprocess.run([os.path.join(BRINGUP, "scripts", "urdf_prefix")] + list(args),
                         capture_output=True, text=True)
    return run.stdout, run.stderr, run.returncode


def test_urdf_prefix_names_every_link_and_joint_end():
    urdf = os.path.join(BRINGUP, "urdf", "tractor.urdf")
    plain = ET.parse(urdf).getroot()
    out, _, rc = urdf_prefix(urdf, "stack_a/")
    assert rc == 0
    root = ET.fromstring(out)
    links = [link.get("name") for link in root.iter("link")]
    assert links == ["stack_a/" + link.get("name") for link in plain.iter("link")]
    assert "stack_a/base_link" in links
    for joint in root.iter("joint"):
        for end in ("parent", "child"):
            assert joint.find(end).get("link") in links
    # the geometry is untouched
    assert ([j.find("origin").get("xyz") for j in root.iter("joint")]
            == [j.find("origin").get("xyz") for j in plain.iter("joint")])


def test_urdf_prefix_without_prefix_prints_the_file_unchanged():
    urdf = os.path.join(BRINGUP, "urdf", "tractor.urdf")
    with open(urdf) as f:
        assert urdf_prefix(urdf) == (f.read(), "", 0)


def test_urdf_prefix_bad_file_is_one_line_and_exit_2():
    _, err, rc = urdf_prefix(os.path.join(BRINGUP, "config", "tractor.yaml"), "p")
    assert rc == 2 and err.count("\n") == 1 and "urdf_prefix:" in err
