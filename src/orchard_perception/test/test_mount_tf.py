#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client: the static transforms published by mount_tf_publisher."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest
import tf2_ros

# test/data/mount_tractor.yaml and test/data/mount_calibration.yaml composed
# by hand: laser = antenna + R(5 deg) * (2.57, -0.056, -1.70), yaw 5 + 2.8 deg.
ANTENNA = (0.30, 0.05, 2.40)
ANTENNA_YAW_DEG = 5.0
_C, _S = math.cos(math.radians(5.0)), math.sin(math.radians(5.0))
LASER = (0.30 + _C * 2.57 + _S * 0.056, 0.05 + _S * 2.57 - _C * 0.056, 2.40 - 1.70)
LASER_YAW_DEG = 7.8
LASER_IN_ANTENNA_YAW_DEG = 2.8


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class MountTfTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_mount_tf")
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)

    def lookup(self, child):
        return self.buffer.lookup_transform("base_link", child, rospy.Time(0),
                                            rospy.Duration(10.0))

    def check(self, tf, xyz, yaw_deg):
        t = tf.transform.translation
        for got, want in zip((t.x, t.y, t.z), xyz):
            self.assertAlmostEqual(got, want, places=6)
        self.assertAlmostEqual(math.degrees(yaw_of(tf.transform.rotation)), yaw_deg, places=6)
        q = tf.transform.rotation
        self.assertAlmostEqual(q.x, 0.0, places=9)
        self.assertAlmostEqual(q.y, 0.0, places=9)

    def test_antenna(self):
        self.check(self.lookup("gps_antenna"), ANTENNA, ANTENNA_YAW_DEG)

    def test_laser(self):
        self.check(self.lookup("laser"), LASER, LASER_YAW_DEG)

    def test_laser_in_antenna(self):
        tf = self.buffer.lookup_transform("gps_antenna", "laser", rospy.Time(0),
                                          rospy.Duration(10.0))
        self.check(tf, (2.57, -0.056, -1.70), LASER_IN_ANTENNA_YAW_DEG)

    def run_bad(self, name, **params):
        """Run a second mount_tf_publisher with bad params; (status, stderr lines)."""
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts",
                              "mount_tf_publisher")
        args = [sys.executable, script, "__name:=" + name]
        args += ["_%s:=%s" % kv for kv in params.items()]
        p = subprocess.run(args, capture_output=True, text=True, timeout=60)
        return p.returncode, [ln for ln in p.stderr.splitlines() if ln.strip()]

    def test_missing_calibration_file_stops_with_one_line(self):
        here = os.path.dirname(os.path.abspath(__file__))
        status, lines = self.run_bad(
            "mount_tf_no_file", tractor_config=os.path.join(here, "data", "mount_tractor.yaml"),
            calibration="/nonexistent/calibration.yaml")
        self.assertEqual(status, 2)
        self.assertEqual(len(lines), 1, lines)
        self.assertIn("mount_tf_publisher: parameter ~calibration: cannot read "
                      "/nonexistent/calibration.yaml", lines[0])

    def test_missing_key_stops_with_one_line(self):
        here = os.path.dirname(os.path.abspath(__file__))
        with tempfile.NamedTemporaryFile("w", suffix=".yaml") as calib:
            calib.write("laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70}\n")
            calib.flush()
            status, lines = self.run_bad(
                "mount_tf_no_key",
                tractor_config=os.path.join(here, "data", "mount_tractor.yaml"),
                calibration=calib.name)
        self.assertEqual(status, 2)
        self.assertEqual(len(lines), 1, lines)
        self.assertIn("parameter ~calibration: ", lines[0])
        self.assertIn("laser_in_antenna.yaw_deg: required key is missing", lines[0])


if __name__ == "__main__":
    rostest.rosrun("orchard_perception", "test_mount_tf", MountTfTest)
