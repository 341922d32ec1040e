#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client for ar_filter: variance reduction, pass-through, diagnostics."""

import math
import threading
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from orchard_msgs.msg import RowEstimate

PKG = "orchard_control"


def truth(t):
    """Slow lateral (m) and heading (rad) signals at sample time t (s)."""
    return (0.2 * math.sin(2 * math.pi * t / 30.0) + 0.1 * math.sin(2 * math.pi * t / 11.0),
            0.05 * math.sin(2 * math.pi * t / 20.0))


class TestArFilter(unittest.TestCase):
    def test_filter_lowers_variance_and_reports_order(self):
        lock = threading.Lock()
        out = {}
        diag = {}

        def out_cb(msg):
            # matched by stamp: publishers renumber header.seq
            with lock:
                out[msg.header.stamp.to_nsec()] = msg

        def diag_cb(msg):
            for st in msg.status:
                if "AR filter" in st.name:
                    with lock:
                        diag.update({kv.key: kv.value for kv in st.values})

        pub = rospy.Publisher("row_estimate", RowEstimate, queue_size=1000)
        rospy.Subscriber("row_estimate_filtered", RowEstimate, out_cb, queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, diag_cb)
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertGreater(pub.get_num_connections(), 0, "ar_filter not subscribed")
        rng = np.random.default_rng(42)
        n = 800
        t0 = rospy.Time.now()
        sent = {}
        rate = rospy.Rate(200)
        for i in range(n):
            m = RowEstimate()
            m.header.stamp = t0 + rospy.Duration(0.1 * i)   # 10 Hz sample times
            lat, head = truth(0.1 * i)
            invalid = (i % 50 == 49)
            m.valid = not invalid
            if invalid:
                m.lateral_error = m.heading_error = float("nan")
            else:
                m.lateral_error = lat + rng.normal(0.0, 0.05)
                m.heading_error = head + rng.normal(0.0, math.radians(1.0))
            m.confidence = 0.8
            m.row_width = 3.0
            m.end_of_row_distance = float("inf")
            m.obstacle_distance = 7.5
            sent[m.header.stamp.to_nsec()] = (i, m)
            pub.publish(m)
            rate.sleep()
        deadline = rospy.Time.now() + rospy.Duration(5.0)
        while rospy.Time.now() < deadline:
            with lock:
                if len(out) >= n and "lateral_error order" in diag:
                    break
            rospy.sleep(0.1)
        with lock:
            got = dict(out)
            d = dict(diag)
        self.assertGreaterEqual(len(got), 0.95 * n, "lost filtered messages")
        raw_err, filt_err, hraw, hfilt = [], [], [], []
        for key, msg in got.items():
            i, src = sent[key]
            self.assertEqual(msg.valid, src.valid)
            self.assertEqual(msg.obstacle_distance, 7.5)    # passed through
            self.assertEqual(msg.confidence, src.confidence)
            if not src.valid:
                self.assertTrue(math.isnan(msg.lateral_error))
                continue
            if i < 300:
                continue
            lat, head = truth(0.1 * i)
            raw_err.append(src.lateral_error - lat)
            filt_err.append(msg.lateral_error - lat)
            hraw.append(src.heading_error - head)
            hfilt.append(msg.heading_error - head)
        ratio = np.var(filt_err) / np.var(raw_err)
        hratio = np.var(hfilt) / np.var(hraw)
        print("MEASURED ar_filter error variance ratio lateral %.3f heading %.3f" % (ratio, hratio))
        self.assertLess(ratio, 0.6)
        self.assertLess(hratio, 0.6)
        self.assertIn("lateral_error order", d, "no AR filter diagnostics")
        order = int(d["lateral_error order"])
        self.assertTrue(1 <= order <= 10, d)
        self.assertTrue(1 <= int(d["heading_error order"]) <= 10, d)
        self.assertEqual(len(d["lateral_error coefficients"].split()), order)
        self.assertEqual(d["lateral_error window fill"], "300/300")


if __name__ == "__main__":
    rospy.init_node("ar_filter_test")
    rostest.rosrun(PKG, "ar_filter_variance", TestArFilter)
