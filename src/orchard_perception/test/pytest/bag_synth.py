# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Synthetic recordings of a wall from a known mount (shared by the bag tests).

The bag is written with the rosbag Python API: LaserScans ray-cast against the
surveyed wall segment from the scanner at the known mount, and the antenna's
PoseStamped in UTM at 10 Hz, the vehicle stopping at STOPS places and headings
in front of the wall (a flat face, or a fence of 3 cm posts 5 cm apart like the
simulator's wall world).
"""
import math

import numpy as np
import rosbag
import rospy  # rospy.Time only; no master is used
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Header

from calib_synth import PAPER_MOUNT, WALL, poses_facing_wall

STOPS = 30
SCAN_OFFSETS = (0.037, 0.113)   # s after each stop's reference time, between pose stamps
STALE_SCAN_OFFSET = 0.55        # s: a scan with no pose within the tolerance


def ray_cast(laser_e, laser_n, laser_yaw, wall, angles, rng, noise=0.01):
    """Ranges (m) from the laser to the wall segment; +Inf where a beam misses it."""
    e0, n0, e1, n1 = wall
    length = math.hypot(e1 - e0, n1 - n0)
    u = np.array([(e1 - e0) / length, (n1 - n0) / length])
    n = np.array([-u[1], u[0]])
    rel = np.array([laser_e - e0, laser_n - n0])
    s = float(n @ rel)
    ranges = np.full(len(angles), np.inf)
    for k, a in enumerate(angles):
        d = np.array([math.cos(laser_yaw + a), math.sin(laser_yaw + a)])
        nd = float(n @ d)
        if abs(nd) < 1e-9:
            continue
        t = -s / nd
        if t <= 0.0:
            continue
        along = float(u @ (rel + t * d))
        if 0.0 <= along <= length:
            # LMS 80 m mode: centimetre units.
            ranges[k] = round(t + rng.normal(0.0, noise), 2)
    return ranges


def post_fence(wall, radius=0.03, spacing=0.05, side=1.0):
    """Centres of round posts whose faces touch the wall line from behind.

    Like the simulator's wall world (3 cm posts, 5 cm apart): the surveyed line
    is the fence's face on the vehicle's side (side +1: left of W0 -> W1).
    """
    e0, n0, e1, n1 = wall
    length = math.hypot(e1 - e0, n1 - n0)
    u = np.array([(e1 - e0) / length, (n1 - n0) / length])
    n = np.array([-u[1], u[0]]) * side
    along = np.arange(0.0, length + 1e-9, spacing)
    return np.array([e0, n0]) + along[:, None] * u - radius * n, radius


def ray_cast_posts(laser_e, laser_n, laser_yaw, posts, angles, rng, noise=0.01):
    """Ranges (m) from the laser to the nearest post; +Inf where a beam hits none."""
    centres, radius = posts
    rel = centres - np.array([laser_e, laser_n])          # laser -> centre
    d = np.stack([np.cos(laser_yaw + angles), np.sin(laser_yaw + angles)], axis=1)
    b = d @ rel.T                                           # beams x posts
    disc = b ** 2 - (np.sum(rel ** 2, axis=1)[None, :] - radius ** 2)
    t = np.where(disc >= 0.0, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
    t = np.where(t > 0.0, t, np.inf).min(axis=1)
    hit = np.isfinite(t)
    t[hit] = np.round(t[hit] + rng.normal(0.0, noise, hit.sum()), 2)
    return t


def pose_msg(stamp, e, n, yaw):
    """The antenna at (e, n) UTM m, 52 m up, heading yaw (rad CCW from east)."""
    header = Header(stamp=rospy.Time.from_sec(stamp), frame_id="utm")
    turn = Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
    return PoseStamped(header=header, pose=Pose(Point(e, n, 52.0), turn))


def scan_msg(stamp, ranges, angle_min, increment):
    msg = LaserScan()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = "laser"
    msg.angle_min = angle_min
    msg.angle_increment = increment
    msg.angle_max = angle_min + increment * (len(ranges) - 1)
    msg.time_increment = 0.0
    msg.scan_time = 0.013
    msg.range_min = 0.1
    msg.range_max = 80.0
    msg.ranges = [float(r) for r in ranges]
    return msg


def write_wall_bag(path, mount=PAPER_MOUNT, seed=21, posts=None):
    """Stops in front of WALL (a flat face, or the post fence given by posts).

    Each stop has 7 poses 0.1 s apart around its reference time and three scans:
    two at SCAN_OFFSETS (poses on both sides) and one at STALE_SCAN_OFFSET (none
    within 0.1 s).
    """
    rng = np.random.default_rng(seed)
    x, y, yaw_deg = mount
    increment = math.radians(0.5)
    angles = -math.pi / 2.0 + increment * np.arange(361)
    with rosbag.Bag(path, "w") as bag:
        for k, (e, n, heading_deg) in enumerate(poses_facing_wall(STOPS, rng, mount=mount)):
            t0 = 100.0 + 2.0 * k
            eta = math.radians(heading_deg)
            for j in range(-3, 4):
                stamp = t0 + 0.1 * j
                bag.write("antenna_pose", pose_msg(stamp, e, n, eta), rospy.Time.from_sec(stamp))
            le = e + x * math.cos(eta) - y * math.sin(eta)
            ln = n + x * math.sin(eta) + y * math.cos(eta)
            for dt in SCAN_OFFSETS + (STALE_SCAN_OFFSET,):
                if posts is None:
                    ranges = ray_cast(le, ln, eta + math.radians(yaw_deg), WALL, angles, rng)
                else:
                    ranges = ray_cast_posts(le, ln, eta + math.radians(yaw_deg), posts, angles,
                                            rng)
                stamp = t0 + dt
                bag.write("scan", scan_msg(stamp, ranges, angles[0], increment),
                          rospy.Time.from_sec(stamp))
