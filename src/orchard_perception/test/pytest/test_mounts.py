"""Mount composition: gps_antenna on base_link + laser_in_antenna -> base_link -> laser."""
import math

import pytest

from orchard_perception.mounts import (MountConfigError, PlanarPose, antenna_on_base,
                                       laser_in_antenna, mount_transforms)


def test_composition_numerically():
    antenna = antenna_on_base({"gps_antenna": {"x": 0.30, "y": 0.05, "z": 2.40}})
    laser = laser_in_antenna({"laser_in_antenna": {"x": 2.57, "y": -0.056, "z": -1.70,
                                                    "yaw_deg": 2.8}})
    out = antenna.compose(laser)
    assert (out.x, out.y, out.z) == pytest.approx((2.87, -0.006, 0.70), abs=1e-12)
    assert math.degrees(out.yaw) == pytest.approx(2.8, abs=1e-12)
    qx, qy, qz, qw = out.quaternion()
    assert (qx, qy) == (0.0, 0.0)
    assert qz == pytest.approx(math.sin(math.radians(1.4)))
    assert qw == pytest.approx(math.cos(math.radians(1.4)))


def test_composition_with_a_turned_parent():
    parent = PlanarPose(1.0, 2.0, 0.5, math.radians(90.0))
    out = parent.compose(PlanarPose(2.0, 0.5, 0.1, math.radians(100.0)))
    assert (out.x, out.y, out.z) == pytest.approx((0.5, 4.0, 0.6), abs=1e-12)
    assert math.degrees(out.yaw) == pytest.approx(-170.0, abs=1e-9)


def test_files(tmp_path):
    tractor = tmp_path / "tractor.yaml"
    tractor.write_text("tractor: {wheelbase: 2.1}\ngps_antenna: {x: 0.3, y: 0.0, z: 2.4}\n")
    calib = tmp_path / "calibration.yaml"
    calib.write_text("laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70, yaw_deg: 2.8}\n")
    antenna, laser = mount_transforms(str(tractor), str(calib))
    assert (antenna.x, antenna.y, antenna.z, antenna.yaw) == (0.3, 0.0, 2.4, 0.0)
    assert (laser.x, laser.y, laser.z) == pytest.approx((2.87, -0.056, 0.70))


@pytest.mark.parametrize("text,message", [
    ("tractor: {}\n", "missing key 'gps_antenna'"),
    ("gps_antenna: {x: 1.0, y: 0.0}\n", "missing key 'gps_antenna.z'"),
    ("gps_antenna: {x: 1.0, y: abc, z: 1.0}\n", "'gps_antenna.y' is 'abc'"),
    ("gps_antenna: {x: .nan, y: 0, z: 1.0}\n", "expected a finite number"),
    ("- 1\n- 2\n", "mapping at the top level"),
    ("gps_antenna: {x: [1\n", "not valid YAML"),
])
def test_bad_tractor_file(tmp_path, text, message):
    tractor = tmp_path / "tractor.yaml"
    tractor.write_text(text)
    calib = tmp_path / "calibration.yaml"
    calib.write_text("laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70, yaw_deg: 2.8}\n")
    with pytest.raises(MountConfigError, match="tractor.yaml") as err:
        mount_transforms(str(tractor), str(calib))
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_missing_files(tmp_path):
    with pytest.raises(MountConfigError, match="cannot read .*nothing.yaml"):
        mount_transforms(str(tmp_path / "nothing.yaml"), str(tmp_path / "c.yaml"))
    tractor = tmp_path / "tractor.yaml"
    tractor.write_text("gps_antenna: {x: 0.3, y: 0.0, z: 2.4}\n")
    calib = tmp_path / "c.yaml"
    calib.write_text("laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70}\n")
    with pytest.raises(MountConfigError, match="missing key 'laser_in_antenna.yaw_deg'"):
        mount_transforms(str(tractor), str(calib))


def test_shipped_config_files_compose():
    import os
    src = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..")
    config = os.path.join(src, "orchard_bringup", "config")
    antenna, laser = mount_transforms(os.path.join(config, "tractor.yaml"),
                                      os.path.join(config, "calibration.yaml"))
    # Antenna 0.30 m ahead of the rear axle, laser 2.57 m ahead of it, 0.70 m up.
    assert laser.x == pytest.approx(antenna.x + 2.57)
    assert laser.z == pytest.approx(0.70)
