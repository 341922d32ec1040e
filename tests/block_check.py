#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client: a block mission driven end to end in the simulator.

``~mode`` ``complete``: the DriveBlock goal succeeds with every lane driven,
each turn of ``~turn_kind``, no collision and the tractor never off the
headland (the simulator's referee on sim/status). ``obstacle``: the turn
stops short of the post on the headland (controller state obstacle in path
mode, standing, no collision) and stays stopped for ``~hold_s``.
"""

import json
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from std_msgs.msg import String

from orchard_msgs.msg import ControllerState, DriveBlockAction, DriveBlockGoal

PKG = "orchard_tests"


def report(name, value, unit):
    """One measured figure on stdout (kept in the rostest log)."""
    print("block_check: %s = %s %s" % (name, value, unit), flush=True)


class BlockCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.status = None
        cls.collision = False
        cls.left_headland = False
        cls.state = None
        rospy.Subscriber("sim/status", String, cls.on_status, queue_size=20)
        rospy.Subscriber("row_controller/state", ControllerState, cls.on_state, queue_size=20)

    @classmethod
    def on_status(cls, msg):
        s = json.loads(msg.data)
        with cls.lock:
            cls.status = s
            cls.collision |= bool(s.get("collision"))
            cls.left_headland |= bool(s.get("left_headland"))

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg

    def client(self):
        # on sim time the clock reads 0 until /clock arrives
        deadline = time.monotonic() + 60.0
        while rospy.Time.now().is_zero() and time.monotonic() < deadline:
            time.sleep(0.05)
        c = actionlib.SimpleActionClient("drive_block", DriveBlockAction)
        self.assertTrue(c.wait_for_server(rospy.Duration(60.0)), "no drive_block server")
        return c

    def test_block(self):
        mode = rospy.get_param("~mode")
        timeout = float(rospy.get_param("~timeout_s", 600.0))
        c = self.client()
        t0 = rospy.get_time()
        c.send_goal(DriveBlockGoal())
        if mode == "complete":
            self.check_complete(c, t0, timeout)
        elif mode == "obstacle":
            self.check_obstacle(c, t0, timeout)
        else:
            self.fail("unknown ~mode %r" % mode)

    def check_complete(self, c, t0, timeout):
        lanes = int(rospy.get_param("~lanes"))
        kind = rospy.get_param("~turn_kind")
        self.assertTrue(c.wait_for_result(rospy.Duration(timeout)), "no result in %.0f s" % timeout)
        res = c.get_result()
        report("block_s", "%.1f" % (rospy.get_time() - t0), "s (sim)")
        self.assertEqual(c.get_state(), actionlib.GoalStatus.SUCCEEDED,
                         "%s: %s" % (res.reason, res.detail))
        self.assertEqual(res.lanes_completed, lanes)
        self.assertEqual([t.kind for t in res.turns], [kind] * (lanes - 1))
        for t in res.turns:
            report("turn_%d_%d_s" % (t.from_lane, t.to_lane), "%.1f" % t.duration_s, "s")
            self.assertGreater(t.duration_s, 0.0)
        with self.lock:
            self.assertFalse(self.collision, "collision: %s" % self.status)
            self.assertFalse(self.left_headland, "left the headland: %s" % self.status)

    def check_obstacle(self, c, t0, timeout):
        hold = float(rospy.get_param("~hold_s", 5.0))
        stopped_at = None
        deadline = t0 + timeout
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            with self.lock:
                s, st = self.status, self.state
            if st is not None and st.mode == "path" and st.reason == "obstacle" \
                    and st.state == "stopped" and s is not None and s["speed_mps"] == 0.0:
                stopped_at = rospy.get_time()
                break
            time.sleep(0.05)
        self.assertIsNotNone(stopped_at, "the turn never stopped for the post: %s %s"
                             % (self.state, self.status))
        report("stopped_after_s", "%.1f" % (stopped_at - t0), "s (sim)")
        while rospy.get_time() < stopped_at + hold and not rospy.is_shutdown():
            time.sleep(0.05)
        with self.lock:
            self.assertFalse(self.collision, "collision: %s" % self.status)
            self.assertEqual(self.state.reason, "obstacle")
            self.assertLess(abs(self.status["speed_mps"]), 1e-6)
            self.assertLess(abs(self.state.speed), 1e-6)
        c.cancel_goal()


if __name__ == "__main__":
    rospy.init_node("block_check")
    rostest.rosrun(PKG, "block_check", BlockCheck)
