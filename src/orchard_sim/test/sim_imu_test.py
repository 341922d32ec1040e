#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client: the simulator's imu/data on a cross slope, and its bad parameters."""

import math
import os
import subprocess
import threading
import unittest

import rospkg
import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu

PKG = "orchard_sim"
GRAVITY = 9.80665
SLOPE = math.radians(3.0)
ORIENTATION_SD = math.radians(0.2)       # the node's default
YAW_SD = math.radians(0.5)               # set in sim_imu.test
COUNT = 200


def rpy(q):
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    return roll, pitch, yaw


def mean(v):
    return sum(v) / len(v)


class SimImu(unittest.TestCase):
    def test_imu_on_a_cross_slope(self):
        msgs, truth = [], []
        done = threading.Event()

        def on_imu(m):
            msgs.append(m)
            if len(msgs) >= COUNT:
                done.set()

        rospy.Subscriber("imu/data", Imu, on_imu, queue_size=COUNT)
        rospy.Subscriber("sim/ground_truth", Odometry, truth.append, queue_size=10)
        self.assertTrue(done.wait(60.0), "got %d imu/data messages" % len(msgs))
        msgs = msgs[:COUNT]
        self.assertEqual({m.header.frame_id for m in msgs}, {"base_link"})
        stamps = [m.header.stamp.to_sec() for m in msgs]
        dt = [b - a for a, b in zip(stamps, stamps[1:])]
        self.assertAlmostEqual(mean(dt), 0.02, delta=0.001)       # 50 Hz of sim time
        angles = [rpy(m.orientation) for m in msgs]
        for m in msgs:
            q = m.orientation
            self.assertAlmostEqual(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2, 1.0, places=9)
        # standing across the slope: rolled left side up, level along it
        tol = 4 * ORIENTATION_SD / math.sqrt(COUNT)
        self.assertAlmostEqual(mean([a[0] for a in angles]), SLOPE, delta=tol)
        self.assertAlmostEqual(mean([a[1] for a in angles]), 0.0, delta=tol)
        self.assertTrue(truth, "no sim/ground_truth")
        q = truth[-1].pose.pose.orientation
        yaw = 2.0 * math.atan2(q.z, q.w)
        self.assertAlmostEqual(mean([a[2] for a in angles]), yaw,
                               delta=4 * YAW_SD / math.sqrt(COUNT))
        # gravity's reaction seen rolled; no rotation
        acc = [m.linear_acceleration for m in msgs]
        self.assertAlmostEqual(mean([a.y for a in acc]), GRAVITY * math.sin(SLOPE), delta=0.01)
        self.assertAlmostEqual(mean([a.z for a in acc]), GRAVITY * math.cos(SLOPE), delta=0.01)
        self.assertAlmostEqual(mean([m.angular_velocity.z for m in msgs]), 0.0, delta=0.001)
        c = msgs[0]
        self.assertAlmostEqual(c.orientation_covariance[0], ORIENTATION_SD ** 2, places=12)
        self.assertAlmostEqual(c.orientation_covariance[8], YAW_SD ** 2, places=12)
        self.assertAlmostEqual(c.angular_velocity_covariance[4], 0.002 ** 2, places=12)
        self.assertAlmostEqual(c.linear_acceleration_covariance[8], 0.02 ** 2, places=12)

    def test_bad_imu_parameters_stop_the_node(self):
        data = os.path.join(rospkg.RosPack().get_path(PKG), "test", "data")
        files = ["_world:=" + os.path.join(data, "slope.yaml"),
                 "_tractor_config:=" + os.path.join(data, "tractor.yaml"),
                 "_calibration:=" + os.path.join(data, "calibration.yaml")]
        exe = os.path.join(rospkg.RosPack().get_path(PKG), "scripts", "orchard_sim")
        cases = [("_imu_rate:=0", "~imu_rate: must be > 0"),
                 ("_imu_rate:=500", "~imu_rate: must be <= 1 / ~step (200 Hz), got 500"),
                 ("_imu_gyro_noise:=-1", "~imu_gyro_noise: must be >= 0"),
                 ("_imu_frame_id:=5", "~imu_frame_id: must be a non-empty frame name, got 5")]
        for i, (arg, text) in enumerate(cases):
            p = subprocess.run([exe, "__name:=bad_imu_%d" % i, "_publish_clock:=false"] + files
                               + [arg], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, timeout=60)
            lines = [ln for ln in p.stdout.splitlines() if ln.strip()]
            self.assertEqual(p.returncode, 2, p.stdout)
            self.assertEqual(len(lines), 1, lines)
            self.assertIn("orchard_sim: parameter " + text, lines[0])


if __name__ == "__main__":
    rospy.init_node("sim_imu_test")
    rostest.rosrun(PKG, "sim_imu", SimImu)
