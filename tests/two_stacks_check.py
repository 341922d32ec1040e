#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that stacks started in namespaces (two_stacks.test: sim.launch
ns:=S frame_prefix:=S for each S of ~stacks) share nothing but the global
topics, and that each of them drives.

  - every stack publishes its scan, raw and filtered estimates and cmd_vel,
    and its simulated tractor moves ~min_along_lane_m along its lane;
  - every node but this one and /rosout lives in one stack's namespace; a
    stack topic (any topic but /tf, /tf_static, /diagnostics, /rosout,
    /rosout_agg) lies in one namespace, has exactly one publisher, from that
    namespace (a nodelet manager's bond: all of them from the namespace);
    the stacks have the same relative topic names;
  - every service and every parameter (but the master's and roslaunch's
    own, /use_sim_time and this node's) lies in a namespace;
  - each tf frame a stack's node publishes (parent and child, /tf and
    /tf_static, told apart by the message's caller id) starts with that
    stack's prefix, and the stacks' frame sets are disjoint; each has
    map, odom, base_link, gps_antenna and laser;
  - each stack's diagnostic aggregator (S/diagnostics_agg) reports only
    its own nodes' statuses, under /S/.
"""
import collections
import json
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from orchard_msgs.msg import RowEstimate
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

PKG = "orchard_tests"
GLOBAL_TOPICS = {"/tf", "/tf_static", "/diagnostics", "/rosout", "/rosout_agg"}
GLOBAL_PARAMS = ("/run_id", "/rosdistro", "/rosversion", "/roslaunch/", "/use_sim_time")
FRAMES = ("map", "odom", "base_link", "gps_antenna", "laser")
STREAMS = (("scan", LaserScan), ("row_estimate", RowEstimate),
           ("row_estimate_filtered", RowEstimate), ("cmd_vel", Twist))


def stack_of(name, stacks):
    """The stack whose namespace holds the graph name, else None."""
    for s in stacks:
        if name.startswith("/" + s + "/"):
            return s
    return None


class TwoStacks(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("two_stacks_check")
        cls.me = rospy.get_name()
        cls.stacks = [str(s) for s in rospy.get_param("~stacks")]
        cls.timeout = float(rospy.get_param("~timeout_s", 60.0))
        cls.min_along = float(rospy.get_param("~min_along_lane_m", 1.0))
        cls.lock = threading.Lock()
        cls.counts = collections.Counter()       # (stack, stream) -> messages
        cls.along = {}                           # stack -> along_lane_m
        cls.frames = collections.defaultdict(set)   # publisher node -> frames
        cls.agg = collections.defaultdict(set)   # stack -> aggregated status names
        cls.subs = []
        for s in cls.stacks:
            for topic, kind in STREAMS:
                cls.subs.append(rospy.Subscriber("/%s/%s" % (s, topic), kind, cls.count,
                                                 callback_args=(s, topic), queue_size=20))
            cls.subs.append(rospy.Subscriber("/%s/sim/status" % s, String, cls.status,
                                             callback_args=s, queue_size=5))
            cls.subs.append(rospy.Subscriber("/%s/diagnostics_agg" % s, DiagnosticArray,
                                             cls.diag, callback_args=s, queue_size=5))
        for topic in ("/tf", "/tf_static"):
            cls.subs.append(rospy.Subscriber(topic, TFMessage, cls.tf, queue_size=200))
        cls.ready = cls.wait_until_driving()
        # the graph once every node is up and has published
        cls.state = rosgraph.Master(cls.me).getSystemState()
        cls.params = rosgraph.Master(cls.me).getParamNames()

    @classmethod
    def count(cls, msg, key):
        with cls.lock:
            cls.counts[key] += 1

    @classmethod
    def status(cls, msg, stack):
        with cls.lock:
            cls.along[stack] = json.loads(msg.data)["along_lane_m"]

    @classmethod
    def diag(cls, msg, stack):
        with cls.lock:
            cls.agg[stack].update(st.name for st in msg.status)

    @classmethod
    def tf(cls, msg):
        caller = msg._connection_header["callerid"]
        with cls.lock:
            for t in msg.transforms:
                cls.frames[caller].update((t.header.frame_id, t.child_frame_id))

    @classmethod
    def wait_until_driving(cls):
        """True once every stream of every stack has 20 messages, each
        tractor has driven min_along metres and each aggregator reported."""
        deadline = time.monotonic() + cls.timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with cls.lock:
                done = (all(cls.counts[(s, t)] >= 20 for s in cls.stacks for t, _ in STREAMS)
                        and all(cls.along.get(s, 0.0) >= cls.min_along for s in cls.stacks)
                        and all(cls.agg[s] for s in cls.stacks))
            if done:
                time.sleep(2.0)      # one more aggregator period and tf_static settled
                return True
            time.sleep(0.2)
        return False

    def test_both_stacks_publish_and_drive(self):
        with self.lock:
            counts, along = dict(self.counts), dict(self.along)
        for s in self.stacks:
            for t, _ in STREAMS:
                self.assertGreaterEqual(counts.get((s, t), 0), 20, "/%s/%s: %d messages"
                                        % (s, t, counts.get((s, t), 0)))
            self.assertGreaterEqual(along.get(s, 0.0), self.min_along,
                                    "%s: tractor at %.2f m along the lane" % (s, along.get(s, 0.0)))
        self.assertTrue(self.ready)

    def test_every_node_in_a_namespace(self):
        pubs, subs, srvs = self.state
        nodes = {n for _, ns in pubs + subs + srvs for n in ns}
        outside = sorted(n for n in nodes - {self.me, "/rosout"}
                         if stack_of(n, self.stacks) is None)
        self.assertEqual(outside, [])
        for s in self.stacks:
            self.assertIn("/%s/row_controller" % s, nodes)
            self.assertIn("/%s/orchard_sim" % s, nodes)

    def test_one_publisher_per_stack_topic_inside_its_namespace(self):
        pubs, _, _ = self.state
        relative = collections.defaultdict(set)
        for topic, nodes in pubs:
            nodes = [n for n in nodes if n != self.me]
            if topic in GLOBAL_TOPICS or not nodes:
                continue
            s = stack_of(topic, self.stacks)
            self.assertIsNotNone(s, "%s (published by %s) is in no stack's namespace"
                                 % (topic, nodes))
            self.assertEqual([stack_of(n, self.stacks) for n in nodes], [s] * len(nodes),
                             "%s published by %s" % (topic, nodes))
            if not topic.endswith("/bond"):
                # a nodelet manager's bond is shared by the manager and its loaders
                self.assertEqual(len(nodes), 1, "%s has %d publishers: %s"
                                 % (topic, len(nodes), nodes))
            relative[s].add(topic[len(s) + 2:])
        for s in self.stacks:
            for t, _ in STREAMS:
                self.assertIn(t, relative[s])
            self.assertEqual(relative[s], relative[self.stacks[0]])
        for topic, nodes in pubs:
            if topic == "/diagnostics":
                # each stack's nodes report on the one global /diagnostics
                for s in self.stacks:
                    self.assertTrue(any(stack_of(n, self.stacks) == s for n in nodes), s)

    def test_services_and_parameters_in_namespaces(self):
        _, _, srvs = self.state
        for srv, nodes in srvs:
            nodes = [n for n in nodes if n not in (self.me, "/rosout")]
            if not nodes:
                continue
            s = stack_of(srv, self.stacks)
            self.assertIsNotNone(s, "service %s (of %s) is in no stack's namespace" % (srv, nodes))
            self.assertEqual([stack_of(n, self.stacks) for n in nodes], [s], srv)
        for s in self.stacks:
            self.assertIn("/%s/row_controller/arm" % s, [srv for srv, _ in srvs])
        for p in self.params:
            if p.startswith(GLOBAL_PARAMS) or p.startswith(self.me + "/"):
                continue
            self.assertIsNotNone(stack_of(p, self.stacks), "parameter %s" % p)
        for s in self.stacks:
            self.assertIn("/%s/robot_description" % s, self.params)
            self.assertIn("/%s/lms_driver/serial_port" % s, self.params)

    def test_tf_frames_prefixed_and_disjoint(self):
        with self.lock:
            frames = {k: set(v) for k, v in self.frames.items()}
        per_stack = collections.defaultdict(set)
        for caller, fs in frames.items():
            s = stack_of(caller, self.stacks)
            self.assertIsNotNone(s, "tf from %s, outside every stack" % caller)
            bad = sorted(f for f in fs if not f.startswith(s + "/"))
            self.assertEqual(bad, [], "%s publishes frames without the prefix %s/" % (caller, s))
            per_stack[s] |= fs
        for s in self.stacks:
            for f in FRAMES:
                self.assertIn("%s/%s" % (s, f), per_stack[s])
        a, b = self.stacks[0], self.stacks[1]
        self.assertEqual(per_stack[a] & per_stack[b], set())
        # the same tractor in each: the frame names agree but for the prefix
        self.assertEqual({f[len(a) + 1:] for f in per_stack[a]},
                         {f[len(b) + 1:] for f in per_stack[b]})

    def test_each_aggregator_reports_its_own_stack(self):
        with self.lock:
            agg = {k: set(v) for k, v in self.agg.items()}
        for s in self.stacks:
            names = agg.get(s, set())
            self.assertIn("/%s/Scanner" % s, names)
            self.assertIn("/%s/Control" % s, names)
            bad = sorted(n for n in names if not n.startswith("/%s/" % s) and n != "/" + s)
            self.assertEqual(bad, [])
            for other in self.stacks:
                if other != s:
                    self.assertEqual(sorted(n for n in names if other in n), [])


if __name__ == "__main__":
    rostest.rosrun(PKG, "two_stacks_check", TwoStacks, sys.argv)
