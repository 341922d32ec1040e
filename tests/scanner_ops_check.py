#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""End-to-end check of the scanner's operating faults (tests/e2e_scanner_ops.test).

In order, on one run:

  fallback   the driver's "LMS 2xx status" diagnostics WARN naming
             ~fallback_baud with Serial Baud = ~fallback_baud; scan_rate is
             ~fallback_rate_hz (+-0.05); the controller's diagnostics show the
             speed limit ~max_travel_per_scan x that rate and no cmd_vel ever
             exceeds it while the tractor drives.
  pollution  lms2xx_emulator/status_flags 0x80: the driver WARNs "polluted",
             the tractor keeps moving.
  implausible status_flags 0x40: the driver goes ERROR "implausible", no
             scan stamped more than 0.2 s after that is published, cmd_vel
             commands zero at most ~max_age + 0.1 s (sim time) after the stamp
             of the last scan, and the controller's state says stale.

All times are sim time except ~timeout_s (wall).
"""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from orchard_msgs.msg import ControllerState
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Float64, UInt8

PKG = "orchard_tests"
DRIVER_TASK = "LMS 2xx status"
CONTROLLER_TASK = "Row controller"


class Recorder:
    """What the run produced, thread-safe."""

    def __init__(self):
        self.lock = threading.Lock()
        self.scans = []       # (receive sim time, stamp s)
        self.cmds = []        # (receive sim time, linear.x m/s)
        self.diag = {}        # task suffix -> (receive sim time, DiagnosticStatus)
        self.rate = None      # Hz from scan_rate
        self.state = None     # newest ControllerState
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=100)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=50)
        rospy.Subscriber("scan_rate", Float64, self.on_rate, queue_size=1)
        rospy.Subscriber("row_controller/state", ControllerState, self.on_state, queue_size=10)

    def on_scan(self, msg):
        with self.lock:
            self.scans.append((rospy.get_time(), msg.header.stamp.to_sec()))

    def on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x))

    def on_diag(self, msg):
        with self.lock:
            for st in msg.status:
                for task in (DRIVER_TASK, CONTROLLER_TASK):
                    if st.name.endswith(task):
                        self.diag[task] = (rospy.get_time(), st)

    def on_rate(self, msg):
        with self.lock:
            self.rate = msg.data

    def on_state(self, msg):
        with self.lock:
            self.state = msg

    def status(self, task):
        with self.lock:
            return self.diag.get(task, (None, None))[1]


def values(st):
    """A DiagnosticStatus's key/values as a dict."""
    return {v.key: v.value for v in st.values}


def describe(st):
    return "none" if st is None else "level %d %r %s" % (st.level, st.message, values(st))


class ScannerOps(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("scanner_ops_check", anonymous=True)
        cls.timeout_s = float(rospy.get_param("~timeout_s", 40.0))
        cls.max_age = float(rospy.get_param("~max_age", 0.3))
        cls.travel = float(rospy.get_param("~max_travel_per_scan", 0.1))
        cls.baud = int(rospy.get_param("~fallback_baud", 38400))
        cls.rate = float(rospy.get_param("~fallback_rate_hz", 10.32))
        cls.rec = Recorder()
        cls.flags = rospy.Publisher("lms2xx_emulator/status_flags", UInt8, queue_size=1,
                                    latch=True)

    def wait(self, done, what, timeout=None):
        """Spin until done() is true or timeout (wall s, default ~timeout_s)."""
        deadline = time.monotonic() + (timeout or self.timeout_s)
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if done():
                return
            time.sleep(0.05)
        self.fail("timed out waiting for %s; driver %s; controller %s"
                  % (what, describe(self.rec.status(DRIVER_TASK)),
                     describe(self.rec.status(CONTROLLER_TASK))))

    def driver_is(self, level, text):
        st = self.rec.status(DRIVER_TASK)
        return st is not None and st.level == level and text in st.message

    def test_fallback_pollution_implausible(self):
        # -- fallback: WARN naming the rate, Serial Baud, scan_rate, the speed limit
        self.wait(lambda: self.driver_is(DiagnosticStatus.WARN, "running at %d Bd" % self.baud),
                  "the driver's WARN naming %d Bd" % self.baud)
        st = self.rec.status(DRIVER_TASK)
        self.assertEqual(values(st)["Serial Baud"], str(self.baud), describe(st))
        self.assertGreaterEqual(int(values(st)["Baud switch failures"]), 3, describe(st))
        self.wait(lambda: self.rec.rate is not None, "scan_rate")
        self.assertAlmostEqual(self.rec.rate, self.rate, delta=0.05)
        limit = self.travel * self.rec.rate

        def limited():
            c = self.rec.status(CONTROLLER_TASK)
            return c is not None and abs(float(values(c)["scan-rate speed limit (m/s)"])
                                         - limit) < 1e-3
        self.wait(limited, "the controller's speed limit %.3f m/s" % limit)
        # drive 4 s of sim time at the limit
        self.wait(lambda: any(v > 0.5 for _, v in self.rec.cmds), "the tractor moving")
        t0 = rospy.get_time()
        self.wait(lambda: rospy.get_time() > t0 + 4.0, "4 s of driving")
        with self.rec.lock:
            fastest = max(v for _, v in self.rec.cmds)
        print("E2E fallback_speed_limit %.3f m/s fastest_cmd %.3f m/s" % (limit, fastest))
        self.assertLessEqual(fastest, limit + 1e-6)
        self.assertGreater(fastest, 0.5)

        # -- pollution: WARN, the tractor drives on
        self.flags.publish(UInt8(0x80))
        self.wait(lambda: self.driver_is(DiagnosticStatus.WARN, "polluted"),
                  "the driver's pollution WARN", timeout=10.0)
        t1 = rospy.get_time()
        self.wait(lambda: rospy.get_time() > t1 + 1.0, "1 s polluted")
        with self.rec.lock:
            recent = [v for t, v in self.rec.cmds if t > t1]
        self.assertTrue(recent and min(recent) > 0.3,
                        "the tractor slowed or stopped on pollution: %s" % recent[-10:])

        # -- implausible values: ERROR, scans withheld, cmd_vel zero within max_age + 0.1 s
        t_set = rospy.get_time()
        self.flags.publish(UInt8(0x40))
        self.wait(lambda: self.driver_is(DiagnosticStatus.ERROR, "implausible"),
                  "the driver's implausible ERROR", timeout=10.0)

        def zero():
            with self.rec.lock:
                return any(t > t_set and abs(v) < 1e-3 for t, v in self.rec.cmds)
        self.wait(zero, "zero cmd_vel", timeout=10.0)
        t_err = rospy.get_time()
        self.wait(lambda: rospy.get_time() > t_err + 1.0, "1 s in ERROR")
        with self.rec.lock:
            t_zero = min(t for t, v in self.rec.cmds if t > t_set and abs(v) < 1e-3)
            before = [s for r, s in self.rec.scans if r <= t_zero]
            late = [s for _, s in self.rec.scans if s > t_err + 0.2]
            after = [v for t, v in self.rec.cmds if t > t_zero]
        last_stamp = max(before)
        print("E2E implausible_stop_after_last_scan %.3f s" % (t_zero - last_stamp))
        self.assertLessEqual(t_zero - last_stamp, self.max_age + 0.1)
        self.assertEqual(late, [], "scans published while the scanner reports an error")
        self.assertTrue(all(abs(v) < 1e-3 for v in after), "moving again in ERROR")
        st = self.rec.state
        self.assertIsNotNone(st)
        self.assertEqual(st.reason, "stale", "controller state %s" % st)


if __name__ == "__main__":
    rostest.rosrun(PKG, "scanner_ops_check", ScannerOps)
