# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The simulator's wall world, recorded to a bag, through ``calibrate_lms --bag``.

The laser sits at the paper's mount on the antenna (calibration.yaml's
values), the antenna where config/tractor.yaml puts it on base_link. The
Simulator (tests/worlds/wall.yaml: 3 cm posts 5 cm apart, its scanner noise
and seed) ray-casts one scan at each of STOPS standstill poses in front of the
wall; the antenna's PoseStamped goes into the bag in UTM (map + UTM_OFFSET).
The tool must give the mount back. Needs orchard_perception built
(fit_wall_lines) and devel/setup.bash sourced.
"""
import math
import os
import subprocess

import numpy as np
import yaml

from orchard_sim.sim import Simulator
from orchard_sim.world import load_world
from orchard_tractor import laser_on_base, load_tractor, parse_laser_in_antenna

import rosbag
import rospy  # rospy.Time only; no master is used
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import LaserScan

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
BRINGUP_CONFIG = os.path.join(REPO, "src", "orchard_bringup", "config")
WALL_WORLD = os.path.join(REPO, "tests", "worlds", "wall.yaml")

#: Laser in gps_antenna (x m forward, y m left, yaw deg CCW): the paper's mount
#: as calibration.yaml writes it (a = y = -0.056, b = x = 2.57, delta = 2.8).
TRUE_MOUNT = (2.57, -0.056, 2.8)
#: map -> UTM: the simulator's map has UTM's axes, shifted to a UTM-sized place.
UTM_OFFSET = (500000.0, 4770000.0)
STOPS = 40
SPREAD_DEG = 40.0                 # headings relative to the wall: square-on +- this
DISTANCES = (3.0, 8.0)            # m, scanner to the wall face
SCAN_OFFSET_S = 0.047             # scan stamp after each stop's middle pose stamp
SEED = 17


def pose_msg(stamp, e, n, yaw):
    msg = PoseStamped()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = "utm"
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = e, n, 52.0
    msg.pose.orientation.z, msg.pose.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
    return msg


def scan_msg(stamp, ranges, angles):
    msg = LaserScan()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = "laser"
    msg.angle_min = float(angles[0])
    msg.angle_increment = float(angles[1] - angles[0])
    msg.angle_max = float(angles[-1])
    msg.scan_time = 0.013
    msg.range_min = 0.1
    msg.range_max = 80.0
    msg.ranges = [float(r) for r in ranges]
    return msg


def wall_face(world):
    """The wall world's posts' face on the vehicle's side (-y), map (x0, y0, x1, y1).

    This is what a survey of the fence would give: the line touching the
    posts' fronts, trunk_radius in front of their centre line.
    """
    (row,) = world.rows
    d = row.direction
    normal = np.array([d[1], -d[0]])     # right of start -> end: the -y side here
    p0 = np.asarray(row.start) + row.trunk_radius * normal
    p1 = np.asarray(row.end) + row.trunk_radius * normal
    return (float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1])), normal


def write_bag(path, true_mount=TRUE_MOUNT):
    """Ray-cast the wall world from STOPS poses with the simulator; return the wall in UTM."""
    world = load_world(WALL_WORLD)
    tractor = load_tractor(os.path.join(BRINGUP_CONFIG, "tractor.yaml"))
    x, y, yaw_deg = true_mount
    mount = laser_on_base(tractor, parse_laser_in_antenna(
        {"laser_in_antenna": {"x": x, "y": y, "z": -1.70, "yaw_deg": yaw_deg}}))
    sim = Simulator(world, tractor, mount)
    (fx0, fy0, fx1, fy1), away = wall_face(world)
    u = np.array([fx1 - fx0, fy1 - fy0]) / math.hypot(fx1 - fx0, fy1 - fy0)
    facing = math.atan2(-away[1], -away[0])
    ax, ay = tractor.antenna.x, tractor.antenna.y
    rng = np.random.default_rng(SEED)
    e_off, n_off = UTM_OFFSET
    with rosbag.Bag(path, "w") as bag:
        for k in range(STOPS):
            rel = -SPREAD_DEG + 2.0 * SPREAD_DEG * k / (STOPS - 1)
            yaw = facing + math.radians(rel + rng.normal(0.0, 1.0))
            # Scanner 3-8 m in front of the face, 8-14 m along the 30 m wall.
            laser = (np.array([fx0, fy0]) + rng.uniform(8.0, 14.0) * u
                     + rng.uniform(*DISTANCES) * away)
            c, s = math.cos(yaw), math.sin(yaw)
            tr = sim.tractor
            tr.x = laser[0] - (c * mount.x - s * mount.y)
            tr.y = laser[1] - (s * mount.x + c * mount.y)
            tr.yaw = yaw
            antenna_e = tr.x + c * ax - s * ay + e_off
            antenna_n = tr.y + s * ax + c * ay + n_off
            t0 = 100.0 + 2.0 * k
            # The vehicle stands still; the receiver reports at 10 Hz.
            for j in range(-3, 4):
                stamp = t0 + 0.1 * j
                bag.write("antenna_pose", pose_msg(stamp, antenna_e, antenna_n, yaw),
                          rospy.Time.from_sec(stamp))
            stamp = t0 + SCAN_OFFSET_S
            bag.write("scan", scan_msg(stamp, sim.scan(), sim.angles),
                      rospy.Time.from_sec(stamp))
    return (fx0 + e_off, fy0 + n_off, fx1 + e_off, fy1 + n_off)


def test_simulated_wall_bag_recovers_the_mount(tmp_path):
    bag = str(tmp_path / "wall.bag")
    wall = write_bag(bag)
    out = tmp_path / "calibration.yaml"
    p = subprocess.run(["rosrun", "orchard_perception", "calibrate_lms", "--bag", bag,
                        "--wall", ",".join("%.3f" % v for v in wall), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    data = yaml.safe_load(out.read_text())
    got = data["laser_in_antenna"]
    x, y, yaw_deg = TRUE_MOUNT
    print("recovered x %.4f y %.4f yaw %.3f deg, used %d, rms %.4f m"
          % (got["x"], got["y"], got["yaw_deg"], data["observations_used"],
             data["residual_rms_m"]))
    # The fitted line lies behind the posts' faces by the mean depth of the
    # scalloped fence the scanner sees (a few mm): 1 cm still holds.
    assert abs(got["x"] - x) < 0.01, got
    assert abs(got["y"] - y) < 0.01, got
    assert abs(got["yaw_deg"] - yaw_deg) < 0.1, got
    assert data["observations_used"] >= 20, data


def test_wall_survey_recovers_a_true_mount_the_stack_does_not_know(tmp_path):
    """The simulator casts from the world's true_mount (5 cm left of and 1 deg
    turned from calibration.yaml's); rosrun orchard_sim wall_survey records
    the wall run and calibrate_lms gives the true mount back, not the file's."""
    bag = str(tmp_path / "wall.bag")
    x, y, yaw_deg = TRUE_MOUNT[0], TRUE_MOUNT[1] + 0.05, TRUE_MOUNT[2] + 1.0
    p = subprocess.run(["rosrun", "orchard_sim", "wall_survey", "--world", WALL_WORLD,
                        "--tractor-config", os.path.join(BRINGUP_CONFIG, "tractor.yaml"),
                        "--calibration", os.path.join(BRINGUP_CONFIG, "calibration.yaml"),
                        "--true-mount", "%g,%g,%g" % (x, y, yaw_deg), "--out", bag],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    wall = p.stdout.split()
    assert wall[0] == "--wall", p.stdout
    out = tmp_path / "calibration.yaml"
    p = subprocess.run(["rosrun", "orchard_perception", "calibrate_lms", "--bag", bag] + wall
                       + ["--out", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    got = yaml.safe_load(out.read_text())["laser_in_antenna"]
    assert abs(got["x"] - x) < 0.01, got
    assert abs(got["y"] - y) < 0.01, got
    assert abs(got["yaw_deg"] - yaw_deg) < 0.1, got
