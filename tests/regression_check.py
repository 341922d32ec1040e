#!/usr/bin/env python3
"""Recorded-scan regression: replays ~bag (scan + tf_static) with
`rosbag play --clock` through the row detector and the AR filter that the
.test file starts, and compares every row_estimate and row_estimate_filtered
with the reference CSV ~reference (matched by header stamp).

Tolerance: |lateral_error|, |left/right_distance|, |row_width| within
~tolerance_m (default 1e-4 m), |heading_error| within ~tolerance_rad (default
1e-4 rad), `valid` equal, and every reference estimate reproduced. With
~record true it writes ~reference instead (tests/record_regression.sh).
"""
import csv
import math
import subprocess
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from orchard_perception.msg import RowEstimate

PKG = "orchard_bringup"
TOPICS = ("row_estimate", "row_estimate_filtered")
FIELDS = ("lateral_error", "heading_error", "left_distance", "right_distance", "row_width")
ANGLES = ("heading_error",)


def same(a, b, tol):
    if math.isnan(a) or math.isnan(b) or math.isinf(a) or math.isinf(b):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return abs(a - b) <= tol


class Replay(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("regression_check")
        cls.bag = rospy.get_param("~bag")
        cls.reference = rospy.get_param("~reference")
        cls.record = bool(rospy.get_param("~record", False))
        cls.tol_m = float(rospy.get_param("~tolerance_m", 1e-4))
        cls.tol_rad = float(rospy.get_param("~tolerance_rad", 1e-4))
        cls.lock = threading.Lock()
        cls.got = {t: {} for t in TOPICS}
        for t in TOPICS:
            rospy.Subscriber(t, RowEstimate, cls.on_estimate, callback_args=t, queue_size=1000)

    @classmethod
    def on_estimate(cls, msg, topic):
        with cls.lock:
            cls.got[topic][msg.header.stamp.to_nsec()] = msg

    def wait_for_subscribers(self, timeout=30.0):
        """Blocks until the detector listens to scan and the filter to row_estimate."""
        master = rosgraph.Master(rospy.get_name())
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            _, subs, _ = master.getSystemState()
            subs = dict(subs)
            if subs.get("/scan") and any(n != rospy.get_name()
                                         for n in subs.get("/row_estimate", [])):
                return
            time.sleep(0.2)
        self.fail("row detector / AR filter not subscribed after %.0f s" % timeout)

    def replay(self):
        self.wait_for_subscribers()
        time.sleep(1.0)
        subprocess.run(["rosbag", "play", "--clock", "-q", "-d", "1", "--topics",
                        "/scan", "/tf_static", "--bags", self.bag], check=True,
                       stdout=subprocess.DEVNULL)
        # let the last estimates through the filter
        time.sleep(2.0)

    def write_reference(self):
        with open(self.reference, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(("topic", "stamp_ns", "valid") + FIELDS)
            for t in TOPICS:
                for stamp in sorted(self.got[t]):
                    m = self.got[t][stamp]
                    w.writerow((t, stamp, int(m.valid)) + tuple(repr(getattr(m, k)) for k in FIELDS))

    def test_replay_matches_reference(self):
        self.replay()
        with self.lock:
            counts = {t: len(self.got[t]) for t in TOPICS}
        print("replayed estimates: %s" % counts)
        self.assertGreater(min(counts.values()), 100, "too few estimates from the replay")
        if self.record:
            self.write_reference()
            return
        missing, worst = 0, {k: 0.0 for k in FIELDS}
        n = 0
        with open(self.reference, newline="") as f:
            for row in csv.DictReader(f):
                n += 1
                m = self.got[row["topic"]].get(int(row["stamp_ns"]))
                if m is None:
                    missing += 1
                    continue
                where = "%s at %s" % (row["topic"], row["stamp_ns"])
                self.assertEqual(bool(int(row["valid"])), m.valid, "valid differs: " + where)
                for k in FIELDS:
                    ref, val = float(row[k]), getattr(m, k)
                    tol = self.tol_rad if k in ANGLES else self.tol_m
                    self.assertTrue(same(ref, val, tol), "%s: %r != %r (tol %g), %s"
                                    % (k, val, ref, tol, where))
                    if not (math.isnan(ref) or math.isinf(ref)):
                        worst[k] = max(worst[k], abs(ref - val))
        print("reference estimates %d, missing %d, worst differences %s" % (n, missing, worst))
        self.assertGreater(n, 200, "reference too short")
        self.assertEqual(missing, 0, "%d reference estimates not reproduced" % missing)
        extra = sum(counts.values()) - n
        self.assertEqual(extra, 0, "%d estimates more than the reference" % extra)


if __name__ == "__main__":
    rostest.rosrun(PKG, "regression_check", Replay, sys.argv)
