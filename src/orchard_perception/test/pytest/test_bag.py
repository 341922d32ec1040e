# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The bag input (orchard_perception.calibration.bag): poses, wall lines, their pairing.

The recordings come from bag_synth; the wall lines from the C++ fit_wall_lines
(the row detector's Hough line finder), so the workspace must be built.
"""
import math

import numpy as np
import pytest

from calib_synth import PAPER_MOUNT, WALL
from orchard_perception.calibration import bag
from orchard_perception.calibration.observations import ObservationFileError
from orchard_perception.calibration.solver import simulate_observation

rosbag = pytest.importorskip("rosbag")  # Debian's python3-rosbag; always present in the workspace
import bag_synth  # noqa: E402  (needs rosbag)
import rospy  # noqa: E402  (rospy.Time only; no master is used)


def test_interpolate_pose_between_stamps():
    poses = [(1.0, 10.0, 20.0, math.radians(170.0)), (1.1, 11.0, 19.0, math.radians(-170.0))]
    e, n, yaw = bag.interpolate_pose(poses, 1.025, 0.1)
    assert (e, n) == pytest.approx((10.25, 19.75))
    assert math.degrees(yaw) == pytest.approx(175.0)  # along the shorter arc
    assert bag.interpolate_pose(poses, 1.1, 0.01)[0] == 11.0
    assert bag.interpolate_pose(poses, 1.2, 0.5) is None
    assert bag.interpolate_pose(poses, 1.05, 0.04) is None


def test_interpolate_pose_outside_the_poses_is_none():
    poses = [(1.0, 10.0, 20.0, 0.0), (1.1, 11.0, 19.0, 0.0)]
    assert bag.interpolate_pose(poses, 0.99, 1.0) is None
    assert bag.interpolate_pose(poses, 1.0, 0.0) == (10.0, 20.0, 0.0)


@pytest.mark.parametrize("yaw_deg", [-179.0, -90.0, 0.0, 2.8, 135.0])
def test_yaw_from_quaternion_about_z(yaw_deg):
    half = math.radians(yaw_deg) / 2.0
    assert math.degrees(bag.yaw_from_quaternion(0.0, 0.0, math.sin(half), math.cos(half))) \
        == pytest.approx(yaw_deg)


def test_read_poses_sorts_by_stamp_and_falls_back_to_record_time(tmp_path):
    path = str(tmp_path / "poses.bag")
    with rosbag.Bag(path, "w") as out:
        out.write("antenna_pose", bag_synth.pose_msg(5.0, 1.0, 2.0, 0.5), rospy.Time(9))
        out.write("antenna_pose", bag_synth.pose_msg(3.0, 3.0, 4.0, -0.5), rospy.Time(9))
        unstamped = bag_synth.pose_msg(0.0, 5.0, 6.0, 1.0)
        out.write("antenna_pose", unstamped, rospy.Time(4))
    poses = bag.read_poses(path, "antenna_pose")
    assert [p[0] for p in poses] == pytest.approx([3.0, 4.0, 5.0])
    assert poses[0][1:] == pytest.approx((3.0, 4.0, -0.5))
    assert poses[1][1:] == pytest.approx((5.0, 6.0, 1.0))


def test_read_poses_of_another_type_is_refused(tmp_path):
    path = str(tmp_path / "scan_as_pose.bag")
    with rosbag.Bag(path, "w") as out:
        out.write("antenna_pose", bag_synth.scan_msg(1.0, [1.0, 2.0], 0.0, 0.1), rospy.Time(1))
    with pytest.raises(ObservationFileError,
                       match="topic antenna_pose is sensor_msgs/LaserScan, expected "
                             "geometry_msgs/PoseStamped"):
        bag.read_poses(path, "antenna_pose")


def test_fit_wall_lines_distance_and_angle(wall_bag):
    lines = bag.run_fit_wall_lines(wall_bag, "scan")
    assert len(lines) == 3 * bag_synth.STOPS
    obs = bag.observations_from_bag(wall_bag, WALL, max_time_offset=0.1)
    for ob in obs:
        want = simulate_observation(ob.antenna_e, ob.antenna_n, ob.vehicle_yaw_deg, WALL,
                                    PAPER_MOUNT)
        assert ob.laser_wall_distance == pytest.approx(want.laser_wall_distance, abs=0.01)
        dk = (ob.laser_wall_angle_deg - want.laser_wall_angle_deg + 90.0) % 180.0 - 90.0
        assert abs(dk) < 0.3


def test_the_time_offset_decides_which_scans_pair(wall_bag):
    # Two scans per stop have poses within 0.1 s; the third is 0.25 s after the
    # last pose of its stop and 1.15 s before the next stop's first (the last
    # stop's third scan has no pose after it).
    obs = bag.observations_from_bag(wall_bag, WALL, max_time_offset=0.1)
    assert len(obs) == 2 * bag_synth.STOPS
    assert all((o.wall_e0, o.wall_n0, o.wall_e1, o.wall_n1) == WALL for o in obs)
    assert len(bag.observations_from_bag(wall_bag, WALL, max_time_offset=1.2)) \
        == 3 * bag_synth.STOPS - 1


def test_line_max_range_reaches_the_tool(wall_bag):
    # The scanner stands 3-8 m from the wall: with 2 m no scan has a wall line.
    assert bag.run_fit_wall_lines(wall_bag, "scan", max_range=2.0) == []
    with pytest.raises(ObservationFileError, match="no wall line found in the scans on scan"):
        bag.observations_from_bag(wall_bag, WALL, max_range=2.0)


def test_tool_failure_ends_with_its_last_stderr_line(tmp_path, wall_bag):
    not_a_bag = tmp_path / "text.bag"
    not_a_bag.write_text("not a bag\n")
    with pytest.raises(ObservationFileError) as err:
        bag.run_fit_wall_lines(str(not_a_bag), "scan")
    assert str(err.value).startswith("fit_wall_lines: ")
    assert str(not_a_bag) in str(err.value)
    with pytest.raises(ObservationFileError, match="cannot run /nonexistent/fit_wall_lines"):
        bag.run_fit_wall_lines(wall_bag, "scan", tool="/nonexistent/fit_wall_lines")


def test_scans_without_poses_near_them(tmp_path, wall_bag):
    path = str(tmp_path / "late_poses.bag")
    with rosbag.Bag(wall_bag) as src, rosbag.Bag(path, "w") as out:
        for topic, msg, t in src.read_messages():
            if topic == "scan":
                out.write(topic, msg, t)
        for k in range(3):
            out.write("antenna_pose", bag_synth.pose_msg(1000.0 + k, 0.0, 0.0, 0.0),
                      rospy.Time(1000 + k))
    with pytest.raises(ObservationFileError,
                       match="none of the %d scans with a wall line has antenna poses "
                             "within 0.100 s" % (3 * bag_synth.STOPS)):
        bag.observations_from_bag(path, WALL)


def test_observations_from_bag_recover_the_mount(wall_bag):
    from orchard_perception.calibration.solver import solve
    r = solve(bag.observations_from_bag(wall_bag, WALL))
    assert np.allclose((r.x, r.y), PAPER_MOUNT[:2], atol=0.01)
    assert abs(r.yaw_deg - PAPER_MOUNT[2]) < 0.1
