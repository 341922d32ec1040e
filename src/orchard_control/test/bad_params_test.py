#!/usr/bin/env python3
"""rostest client: a bad parameter stops each node at start-up with one line
naming it and a non-zero exit status."""

import os
import subprocess
import unittest

import rospkg
import rospy
import rostest

PKG = "orchard_control"

CASES = [
    # (executable, args, parameter named in the message)
    ("ar_filter", ["_window:=5"], "~window"),
    ("ar_filter", ["_mode:=smooth"], "~mode"),
    ("row_controller", ["_speed:=-1.0"], "~speed"),
    ("row_controller", ["_max_age:=abc"], "~max_age"),
    ("row_controller", ["_tractor_config:=/nonexistent/tractor.yaml"], "~tractor_config"),
    ("row_controller", ["_max_steering_angle_deg:=95.0"], "~max_steering_angle_deg"),
    ("row_controller", ["_rate:=1.0"], "~rate"),
    ("row_controller", ["_e_stop_timeout:=-1.0"], "~e_stop_timeout"),
    ("row_controller", ["_future_tolerance:=0.5"], "~future_tolerance"),
    ("row_controller", ["_latched:=gap"], "~latched"),
    ("e_stop_source", ["_rate:=1.0"], "~rate"),
]


class TestBadParams(unittest.TestCase):
    def test_each_bad_parameter_stops_the_node(self):
        scripts = os.path.join(rospkg.RosPack().get_path(PKG), "scripts")
        procs = []
        for i, (exe, args, name) in enumerate(CASES):
            node = "bad_param_%d" % i   # own names: no private parameters shared
            procs.append(subprocess.Popen([os.path.join(scripts, exe), "__name:=" + node] + args,
                                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                          universal_newlines=True))
        for (exe, args, name), proc in zip(CASES, procs):
            out, _ = proc.communicate(timeout=60)
            lines = [l for l in out.splitlines() if l.strip()]
            self.assertNotEqual(proc.returncode, 0, "%s %s exited 0" % (exe, args))
            self.assertEqual(len(lines), 1, "%s %s printed %r" % (exe, args, lines))
            self.assertIn("parameter " + name, lines[0])


if __name__ == "__main__":
    rospy.init_node("bad_params_test")
    rostest.rosrun(PKG, "bad_params", TestBadParams)
