#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The short soak as a rostest (tests/soak_short.test): soak_run's run of
the whole stack for ~seconds (wall), then soak_core.check's assertions: no
scan lost between emulator and driver (but the one on the wire at the end),
one estimate per scan and one filtered estimate per estimate, no respawn,
each node's RSS growth at most ~rss_growth_max_mb_per_h. Results and plot go
to ~out (default: $ROS_HOME/soak_short)."""
import json
import os
import sys
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import soak_core  # noqa: E402
import soak_run  # noqa: E402


class SoakShort(unittest.TestCase):
    def test_counts_and_rss(self):
        seconds = float(rospy.get_param("~seconds", 60.0))
        warmup = float(rospy.get_param("~warmup_s", 10.0))
        bound = float(rospy.get_param("~rss_growth_max_mb_per_h", 100.0))
        out = rospy.get_param("~out", "") or os.path.join(
            os.environ.get("ROS_HOME", "/tmp"), "soak_short")
        log_path = os.path.join(out, "launch.log")
        os.makedirs(out, exist_ok=True)
        with open(log_path, "w") as log:
            run = soak_run.run_soak(seconds, warmup, log=log)
        res = soak_core.summarize(run)
        soak_run.write(run, res, out)
        rospy.loginfo("soak_short: %s", json.dumps(res, sort_keys=True))
        fails = soak_core.check(res, bound, soak_run.STACK_NODES)
        self.assertEqual(fails, [], "\n".join(fails) + "\n(results in %s)" % out)


if __name__ == "__main__":
    rospy.init_node("soak_probe", disable_signals=True)
    rostest.rosrun("orchard_tests", "soak_short", SoakShort, sys.argv)
