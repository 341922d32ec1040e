#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Recorded-scan regression: publishes the static transforms of ~bag, replays
its scan with `rosbag play --clock --pause`, stepped scan by scan, through the
row detector and the AR filter that the .test file starts, and compares every
row_estimate and row_estimate_filtered with the reference CSV ~reference
(matched by header stamp).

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

import rosbag
import rosgraph
import rospy
import rostest
from orchard_msgs.msg import RowEstimate
from tf2_msgs.msg import TFMessage

PKG = "orchard_tests"
TOPICS = ("row_estimate", "row_estimate_filtered")
FIELDS = ("lateral_error", "heading_error", "left_distance", "right_distance", "row_width")
ANGLES = ("heading_error",)


def same(a, b, tol):
    """a equals b within tol (their unit); NaN equals NaN, infinities only themselves."""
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
        cls.step_timeout = float(rospy.get_param("~step_timeout", 2.0))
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

    def wait_for_publisher(self, topic, proc, timeout=30.0):
        """Blocks until someone publishes topic (the player's /clock), or fails."""
        master = rosgraph.Master(rospy.get_name())
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and proc.poll() is None:
            pubs = dict(master.getSystemState()[0])
            if pubs.get(topic):
                return
            time.sleep(0.05)
        self.fail("no publisher of %s within %.0f s" % (topic, timeout))

    def publish_static_tf(self):
        """The bag's static transforms, latched, before any scan: the detector
        must know base_link <- laser from the first scan on."""
        merged = TFMessage()
        with rosbag.Bag(self.bag) as bag:
            for _, msg, _ in bag.read_messages(topics=["/tf_static"]):
                merged.transforms.extend(msg.transforms)
        self.assertTrue(merged.transforms, "no /tf_static in %s" % self.bag)
        self.tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.tf_pub.publish(merged)
        # the detector's tf listener takes the latched message when it connects
        deadline = time.monotonic() + 30.0
        while self.tf_pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertGreater(self.tf_pub.get_num_connections(), 0,
                           "nobody subscribed to /tf_static within 30 s")

    def replay(self):
        """rosbag play --clock --pause, stepped one scan at a time: the next
        scan goes out once the filtered estimate of the previous one is back,
        so no scan is dropped however slow the machine (the filter's output
        depends on every estimate)."""
        self.wait_for_subscribers()
        self.publish_static_tf()
        with rosbag.Bag(self.bag) as bag:
            stamps = [m.header.stamp.to_nsec() for _, m, _ in bag.read_messages(topics=["/scan"])]
        player = subprocess.Popen(["rosbag", "play", "--clock", "--pause", "-q", "-d", "1",
                                   "--topics", "/scan", "--bags", self.bag],
                                  stdin=subprocess.PIPE, stdout=subprocess.DEVNULL)
        try:
            self.wait_for_publisher("/clock", player)
            late = 0
            for i, stamp in enumerate(stamps):
                player.stdin.write(b"s")
                player.stdin.flush()
                # the first step advertises the topic and waits 1 s (-d 1)
                deadline = time.monotonic() + (10.0 if i == 0 else self.step_timeout)
                while time.monotonic() < deadline:
                    with self.lock:
                        if stamp in self.got["row_estimate_filtered"]:
                            break
                    time.sleep(0.001)
                else:
                    late += 1
            print("stepped %d scans, %d without a filtered estimate within %.1f s"
                  % (len(stamps), late, self.step_timeout))
        finally:
            player.stdin.close()
            player.terminate()
            player.wait(10.0)

    def write_reference(self):
        with open(self.reference, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(("topic", "stamp_ns", "valid") + FIELDS)
            for t in TOPICS:
                for stamp in sorted(self.got[t]):
                    m = self.got[t][stamp]
                    w.writerow((t, stamp, int(m.valid))
                               + tuple(repr(getattr(m, k)) for k in FIELDS))

    def test_replay_matches_reference(self):
        self.replay()
        with self.lock:
            counts = {t: len(self.got[t]) for t in TOPICS}
        print("replayed estimates: %s" % counts)
        self.assertGreater(min(counts.values()), 100, "too few estimates from the replay")
        if self.record:
            self.write_reference()
            return
        with open(self.reference, newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertGreater(len(rows), 200, "reference too short")
        for t in TOPICS:
            ref = set(int(r["stamp_ns"]) for r in rows if r["topic"] == t)
            got = set(self.got[t])
            print("%s: reference %d, replay %d" % (t, len(ref), len(got)))
            self.assertEqual(len(ref - got), 0, "%s: %d reference estimates not reproduced"
                             % (t, len(ref - got)))
            self.assertEqual(len(got - ref), 0, "%s: %d estimates more than the reference"
                             % (t, len(got - ref)))
        worst = {k: 0.0 for k in FIELDS}
        for row in rows:
            m = self.got[row["topic"]][int(row["stamp_ns"])]
            where = "%s at %s" % (row["topic"], row["stamp_ns"])
            self.assertEqual(bool(int(row["valid"])), m.valid, "valid differs: " + where)
            for k in FIELDS:
                ref, val = float(row[k]), getattr(m, k)
                tol = self.tol_rad if k in ANGLES else self.tol_m
                self.assertTrue(same(ref, val, tol), "%s: %r != %r (tol %g), %s"
                                % (k, val, ref, tol, where))
                if not (math.isnan(ref) or math.isinf(ref)):
                    worst[k] = max(worst[k], abs(ref - val))
        print("%d estimates match; largest differences %s" % (len(rows), worst))


if __name__ == "__main__":
    rostest.rosrun(PKG, "regression_check", Replay, sys.argv)
