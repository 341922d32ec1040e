#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The driver's nodelet manager killed and respawned, on real processes.

The launch file's manager is killed ~kills times (rosnode kill, as an
operator would); each time the old process is gone within ~exit_within_s
and exited with status 0 as roslaunch logged it, a new one registers, and
/scan flows again within ~scans_within_s (the driver's loader saw its bond
break, respawned and reloaded the driver).
"""
import glob
import os
import re
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

PKG = "sick_lms_driver"


def node_pid(name):
    """The pid of the ROS node called name, or None while it is not registered."""
    try:
        uri = rosnode.get_api_uri(rosgraph.Master("/manager_restart_check"), name,
                                  skip_cache=True)
        if not uri:
            return None
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/manager_restart_check")
        return pid if code == 1 else None
    except (OSError, xmlrpc.client.Error, rosnode.ROSNodeIOException):
        return None


def launch_exits(node):
    """The exit statuses roslaunch logged for node's process, oldest first (0
    for 'finished cleanly'), from this test's parent rostest's log; None when
    that log is not found."""
    logs = glob.glob(os.path.join(rospkg.get_log_dir(), "rostest-*-%d.log" % os.getppid()))
    if not logs:
        return None
    pattern = re.compile(r"\[%s-\d+\] process has (finished cleanly|died \[pid \d+, "
                         r"exit code (-?\d+))" % re.escape(node.strip("/")))
    with open(logs[0], errors="replace") as f:
        return [0 if m.group(1) == "finished cleanly" else int(m.group(2))
                for m in pattern.finditer(f.read())]


def gone(pid):
    """True once pid has exited (a zombie waiting for its parent counts as gone)."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().split(")")[-1].split()[0] == "Z"
    except OSError:
        return True


def wait_for(pred, timeout_s, period_s=0.05):
    """Polls pred every period_s (s) until it holds or timeout_s (s, wall)
    pass; returns its last value."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(period_s)
    return pred()


class ManagerRestart(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("manager_restart_check")
        cls.lock = threading.Lock()
        cls.scans = []
        rospy.Subscriber("scan", LaserScan, cls.on_scan, queue_size=50)
        if rospy.get_param("/use_sim_time", False):
            # on sim time, as the simulated stack runs
            threading.Thread(target=cls.publish_clock, daemon=True).start()

    @staticmethod
    def publish_clock():
        """/clock at 100 Hz from the wall clock, from 100 s on."""
        pub = rospy.Publisher("/clock", Clock, queue_size=1)
        t0 = time.monotonic()
        while not rospy.is_shutdown():
            pub.publish(Clock(clock=rospy.Time.from_sec(100.0 + time.monotonic() - t0)))
            time.sleep(0.01)

    @classmethod
    def on_scan(cls, _msg):
        """Notes each scan's arrival (s, monotonic)."""
        with cls.lock:
            cls.scans.append(time.monotonic())

    def scans_since(self, t):
        """Scans that arrived after t (s, monotonic)."""
        with self.lock:
            return sum(1 for s in self.scans if s > t)

    def test_restart(self):
        within = float(rospy.get_param("~exit_within_s", 5.0))
        scans_within = float(rospy.get_param("~scans_within_s", 30.0))
        self.assertTrue(wait_for(lambda: self.scans_since(0.0) > 10, 30.0),
                        "no scans before the first kill")
        for i in range(int(rospy.get_param("~kills", 3))):
            pid = node_pid("/manager")
            self.assertIsNotNone(pid, "the manager is not registered")
            exits_before = launch_exits("/manager")
            self.assertIsNotNone(exits_before, "no rostest log to read the manager's exit from")
            t0 = time.monotonic()
            self.assertTrue(rosnode.kill_nodes(["/manager"])[0], "could not kill /manager")
            self.assertTrue(wait_for(lambda: gone(pid), within),
                            "kill %d: manager pid %d still running %.1f s after its shutdown"
                            % (i, pid, within))
            exited = time.monotonic() - t0
            self.assertTrue(wait_for(lambda: len(launch_exits("/manager")) > len(exits_before),
                                     5.0, 0.1), "kill %d: roslaunch logged no exit" % i)
            self.assertEqual(launch_exits("/manager")[len(exits_before):], [0],
                             "kill %d: the manager's exit status (0 = finished cleanly)" % i)
            self.assertTrue(wait_for(lambda: (node_pid("/manager") or pid) != pid, 20.0, 0.2),
                            "kill %d: no new manager registered" % i)
            self.assertTrue(wait_for(lambda: self.scans_since(t0 + exited + 0.5) > 10,
                                     scans_within, 0.2),
                            "kill %d: no scans within %.0f s of the manager's restart"
                            % (i, scans_within))
            print("MANAGER kill %d: old exited in %.2f s, scans back in %.1f s"
                  % (i, exited, time.monotonic() - t0))


if __name__ == "__main__":
    rostest.rosrun(PKG, "manager_restart", ManagerRestart, sys.argv)
