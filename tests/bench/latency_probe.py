#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Measures scan-to-estimate latency and command age on a running stack.

row_estimate_filtered: latency = wall receive time - header.stamp (the
driver's scan stamp, the first byte's arrival minus time_offset 0).
row_estimate (the detector's, before the AR filter): the same, so the
difference of the two is the AR filter node's hop (its transport in and
out and its callback).
cmd_vel: age = wall receive time - stamp of the newest row_estimate_filtered
received before it. Prints 'name value unit' lines on stdout.
"""
import argparse
import sys
import time

import numpy as np
import rospy
from geometry_msgs.msg import Twist
from orchard_msgs.msg import RowEstimate


def main():
    """Probe for --seconds (s, wall) after --warmup (s); exits with a message on too
    few samples."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=40.0)
    ap.add_argument("--warmup", type=float, default=5.0)
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("latency_probe", anonymous=True, disable_signals=True)
    if rospy.get_param("/use_sim_time", False):
        sys.exit("latency_probe: needs wall time (use_sim_time false)")
    lat, raw, age, newest = [], [], [], [None]

    def on_raw(msg):
        raw.append((rospy.Time.now() - msg.header.stamp).to_sec() * 1e3)

    def on_est(msg):
        now = rospy.Time.now()
        newest[0] = msg.header.stamp
        lat.append((now - msg.header.stamp).to_sec() * 1e3)

    def on_cmd(_msg):
        now = rospy.Time.now()
        if newest[0] is not None:
            age.append((now - newest[0]).to_sec() * 1e3)

    rospy.Subscriber("row_estimate_filtered", RowEstimate, on_est, queue_size=100,
                     tcp_nodelay=True)
    rospy.Subscriber("cmd_vel", Twist, on_cmd, queue_size=100, tcp_nodelay=True)
    rospy.Subscriber("row_estimate", RowEstimate, on_raw, queue_size=100, tcp_nodelay=True)
    deadline = time.monotonic() + 60.0
    while not lat and time.monotonic() < deadline:
        time.sleep(0.1)
    if not lat:
        sys.exit("latency_probe: no row_estimate_filtered within 60 s")
    time.sleep(args.warmup)
    del lat[:], age[:], raw[:]
    time.sleep(args.seconds)
    lat_a, age_a, raw_a = np.array(lat), np.array(age), np.array(raw)
    print("estimates %d, commands %d over %.0f s" % (len(lat_a), len(age_a), args.seconds),
          file=sys.stderr)
    if len(lat_a) < 10 or len(age_a) < 10 or len(raw_a) < 10:
        sys.exit("latency_probe: too few samples")
    print("scan_to_estimate_latency_ms_p50 %.2f ms" % np.percentile(lat_a, 50))
    print("scan_to_estimate_latency_ms_p99 %.2f ms" % np.percentile(lat_a, 99))
    print("scan_to_raw_estimate_latency_ms_p50 %.2f ms" % np.percentile(raw_a, 50))
    print("scan_to_raw_estimate_latency_ms_p99 %.2f ms" % np.percentile(raw_a, 99))
    print("cmd_age_ms_p99 %.2f ms" % np.percentile(age_a, 99))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
