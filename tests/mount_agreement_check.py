#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client: the simulator's laser pose equals the published tf base_link -> laser."""

import math
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros

from orchard_sim import raycast
from orchard_sim.sim import Simulator
from orchard_sim.world import load_world
from orchard_tractor import PlanarPose, laser_on_base, load_laser_in_antenna, load_tractor


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class MountAgreement(unittest.TestCase):
    def test_simulator_casts_from_the_published_laser_pose(self):
        tractor = load_tractor(rospy.get_param("~tractor_config"))
        in_antenna = load_laser_in_antenna(rospy.get_param("~calibration"))
        self.assertNotEqual(tractor.antenna.yaw, 0.0)
        self.assertNotEqual(in_antenna.yaw, 0.0)
        world = load_world(rospy.get_param("~world"))
        sim = Simulator(world, tractor, laser_on_base(tractor, in_antenna))

        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        tf = buf.lookup_transform("base_link", "laser", rospy.Time(0), rospy.Duration(20.0))
        t = tf.transform.translation
        published = PlanarPose(t.x, t.y, t.z, yaw_of(tf.transform.rotation))
        m = sim.mount
        for got, want in ((published.x, m.x), (published.y, m.y), (published.z, m.z)):
            self.assertAlmostEqual(got, want, places=9)
        self.assertAlmostEqual(published.yaw, m.yaw, places=9)
        # the pose the ray-cast starts from, for base_link somewhere in the lane
        for x, y, yaw in ((2.0, 0.2, 0.05), (10.0, -0.3, -0.1), (-1.0, 0.0, 0.0)):
            sim.tractor.x, sim.tractor.y, sim.tractor.yaw = x, y, yaw
            origin = raycast.scan_origin(x, y, yaw, sim.mount)
            expect = PlanarPose(x, y, 0.0, yaw).compose(published)
            np.testing.assert_allclose(origin, (expect.x, expect.y, expect.yaw), atol=1e-9)
            # and the scan the simulator casts is the one cast from the published pose
            clean = raycast.cast(expect.x, expect.y, expect.yaw, sim.angles,
                                 sim.scene.visible_circles(sim.t), world.scanner.max_range)
            world.scanner.noise_std = 0.0
            np.testing.assert_allclose(sim.scan(), clean, atol=1e-9)
        print("MEASURED mount agreement: laser (%.4f, %.4f, %.4f) m, yaw %.3f deg in both"
              % (m.x, m.y, m.z, math.degrees(m.yaw)))


if __name__ == "__main__":
    rospy.init_node("mount_agreement")
    rostest.rosrun("orchard_tests", "mount_agreement", MountAgreement)
