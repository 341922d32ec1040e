#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client: a bad parameter stops each node at start-up with one line
naming it and a non-zero exit status."""

import os
import subprocess
import unittest

import rospkg
import rospy
import rostest

PKG = "orchard_control"

TRACTOR = "_tractor_config:=" + os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                             "data", "tractor.yaml")

CASES = [
    # (executable, args, parameter named in the message)
    ("ar_filter", ["_window_s:=0.5"], "~window_s"),
    ("ar_filter", ["_window:=300"], "~window"),
    ("ar_filter", ["_sample_period:=0"], "~sample_period"),
    ("ar_filter", ["_mode:=smooth"], "~mode"),
    ("row_controller", [TRACTOR, "_speed:=-1.0"], "~speed"),
    ("row_controller", [TRACTOR, "_max_age:=abc"], "~max_age"),
    ("row_controller", [], "~tractor_config"),
    ("row_controller", ["_tractor_config:=/nonexistent/tractor.yaml"], "~tractor_config"),
    ("row_controller", [TRACTOR, "_max_decel:=2.0"], "~max_decel"),
    ("row_controller", [TRACTOR, "_rate:=1.0"], "~rate"),
    ("row_controller", [TRACTOR, "_e_stop_timeout:=-1.0"], "~e_stop_timeout"),
    ("row_controller", [TRACTOR, "_future_tolerance:=0.5"], "~future_tolerance"),
    ("row_controller", [TRACTOR, "_latched:=tired"], "~latched"),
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
            lines = [ln for ln in out.splitlines() if ln.strip()]
            self.assertEqual(proc.returncode, 2, "%s %s exited %d" % (exe, args, proc.returncode))
            self.assertEqual(len(lines), 1, "%s %s printed %r" % (exe, args, lines))
            self.assertIn("%s: parameter %s: " % (exe, name), lines[0])


if __name__ == "__main__":
    rospy.init_node("bad_params_test")
    rostest.rosrun(PKG, "bad_params", TestBadParams)
