#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""End-to-end check of one simulated run (started by a tests/*.test file).

Watches the simulator's referee (sim/status), the scan, the filtered
estimate and cmd_vel, and asserts what the scenario (~mode) must show:

  drive     the tractor reaches the goal without collision or leaving the
            lane; ground-truth lateral / heading RMS over the lane (along-lane
            0 .. goal) at most ~lateral_rms_max_m / ~heading_rms_max_deg
            (<= 0 disables a bound); with ~no_stop, never standing between
            its first move and the goal.
  obstacle  the tractor stops before the obstacle in the lane and stays
            stopped for ~hold_s, without collision.
  unplug    at along-lane ~unplug_at_m the emulator is unplugged for
            ~unplug_s: cmd_vel commands zero speed at most ~max_age + 0.1 s
            (sim time) after the stamp of the last scan before the gap, the
            tractor stops, and the driver reconnects (scan and
            row_estimate_filtered resume); the stale stop holds until
            row_controller/resume, then the tractor drives on.
  node_death each node of ~kill_nodes (comma separated) is killed in turn
            while the tractor drives: cmd_vel commands zero within ~max_age
            + 0.1 s of the last filtered estimate (sim time), the
            controller's state says stale and latches; roslaunch respawns
            the node, the estimates return, the tractor stays at zero until
            row_controller/resume, then drives on; the next death ~settle_s
            (sim) after it drives again. Each killed node of
            ~clean_exit_nodes exited with status 0, as roslaunch saw it (the
            nodelet manager: nodelet's own crashes or hangs on shutdown).

All times are sim time except ~timeout_s (wall).
"""
import glob
import json
import math
import os
import re
import sys
import threading
import time
import unittest

import rosnode
import rospkg
import rospy
import rostest
from geometry_msgs.msg import Twist
from orchard_msgs.msg import ControllerState, RowEstimate
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Float64, String
from std_srvs.srv import Trigger

PKG = "orchard_tests"


def rms(values):
    """Root mean square of the values (their unit); NaN when there are none."""
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


class Recorder:
    """Collects what a run produced, thread-safe."""

    def __init__(self):
        self.lock = threading.Lock()
        self.status = []          # dicts from sim/status
        self.scans = []           # (receive sim time, stamp)
        self.estimates = []       # (receive sim time, stamp, valid)
        self.cmds = []            # (receive sim time, linear.x, angular.z)
        self.diagnostics = {}     # name -> latest "message (key=value, ...)"
        self.states = []          # (receive sim time, ControllerState)
        rospy.Subscriber("row_controller/state", ControllerState, self.on_state, queue_size=50)
        rospy.Subscriber("sim/status", String, self.on_status, queue_size=100)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=100)
        rospy.Subscriber("row_estimate_filtered", RowEstimate, self.on_estimate, queue_size=100)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=50)

    def on_status(self, msg):
        s = json.loads(msg.data)
        with self.lock:
            self.status.append(s)

    def on_scan(self, msg):
        with self.lock:
            self.scans.append((rospy.get_time(), msg.header.stamp.to_sec()))

    def on_estimate(self, msg):
        with self.lock:
            self.estimates.append((rospy.get_time(), msg.header.stamp.to_sec(), msg.valid))

    def on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def on_state(self, msg):
        with self.lock:
            self.states.append((rospy.get_time(), msg))

    def on_diagnostics(self, msg):
        with self.lock:
            for st in msg.status:
                self.diagnostics[st.name] = "%s (%s)" % (st.message, ", ".join(
                    "%s=%s" % (v.key, v.value) for v in st.values))

    def describe(self):
        """The latest diagnostics of the detector and the controller, for failures."""
        with self.lock:
            return "; ".join("%s: %s" % (k, v) for k, v in sorted(self.diagnostics.items())
                             if "controller" in k.lower() or "detector" in k.lower())

    def last_status(self):
        with self.lock:
            return self.status[-1] if self.status else None


def report(name, value, unit):
    """One figure on stdout and in the log, 'E2E name value unit'."""
    line = "E2E %s %s %s" % (name, value, unit)
    rospy.loginfo(line)
    print(line)
    sys.stdout.flush()


def launch_exits(node):
    """What roslaunch logged of node's exits, oldest first: 0 for 'finished
    cleanly', the exit code of 'process has died', None when the log is not
    found. The log is this test's parent rostest's (rostest-HOST-PID.log)."""
    logs = glob.glob(os.path.join(rospkg.get_log_dir(), "rostest-*-%d.log" % os.getppid()))
    if not logs:
        return None
    # roslaunch names a node's process after its full name: [ns/name-N]
    name = re.escape(node.strip("/"))
    pattern = re.compile(r"\[%s-\d+\] process has (finished cleanly|died \[pid \d+, "
                         r"exit code (-?\d+))" % name)
    with open(logs[0], errors="replace") as f:
        return [0 if m.group(1) == "finished cleanly" else int(m.group(2))
                for m in pattern.finditer(f.read())]


class EndToEnd(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("e2e_check", anonymous=True)
        cls.mode = rospy.get_param("~mode", "drive")
        cls.timeout_s = float(rospy.get_param("~timeout_s", 120.0))
        cls.rec = Recorder()

    def wait_until(self, done, what):
        """Spins until done(status) is true or the wall timeout (~timeout_s, s).

        :returns: the sim/status dict that satisfied done; the test fails at the timeout.
        """
        deadline = time.monotonic() + self.timeout_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            s = self.rec.last_status()
            if s is not None and done(s):
                return s
            time.sleep(0.05)
        self.fail("timed out after %.0f s (wall) waiting for %s; last status %s; %s"
                  % (self.timeout_s, what, self.rec.last_status(), self.rec.describe()))

    def test_scenario(self):
        getattr(self, "check_" + self.mode)()

    def check_drive(self):
        s = self.wait_until(lambda s: s["goal_reached"] or s["collision"] or s["left_lane"],
                            "the goal")
        goal = float(rospy.get_param("~goal_along_lane_m", 40.0))
        with self.rec.lock:
            lane = [x for x in self.rec.status if 0.0 <= x["along_lane_m"] <= goal]
        lat = rms([x["lateral_error_m"] for x in lane])
        head = math.degrees(rms([x["heading_error_rad"] for x in lane]))
        lat_max = max((abs(x["lateral_error_m"]) for x in lane), default=float("nan"))
        report("lateral_rms_m", "%.4f" % lat, "m")
        report("heading_rms_deg", "%.3f" % head, "deg")
        report("lateral_max_m", "%.4f" % lat_max, "m")
        report("duration_s", "%.2f" % s["t"], "s")
        self.assertFalse(s["collision"], "collision at %s" % s)
        self.assertFalse(s["left_lane"], "left the lane at %s" % s)
        self.assertTrue(s["goal_reached"])
        self.assertGreater(len(lane), 50, "too few status samples in the lane")
        if rospy.get_param("~no_stop", False):
            # never standing between its first move and the goal: a gap or row
            # end taken for a stop, even one it drove on from, fails the run
            with self.rec.lock:
                status = list(self.rec.status)
            moving = [i for i, x in enumerate(status) if x["speed_mps"] > 0.1]
            end = next((i for i, x in enumerate(status) if x["goal_reached"]), len(status))
            stood = [x for x in status[moving[0]:end] if abs(x["speed_mps"]) < 1e-3] \
                if moving else []
            report("stood_samples", "%d" % len(stood), "")
            self.assertFalse(stood, "stood at %.2f m along the lane (t %.2f s) before the goal"
                             % (stood[0]["along_lane_m"], stood[0]["t"]) if stood else "")
        lat_bound = float(rospy.get_param("~lateral_rms_max_m", 0.0))
        head_bound = float(rospy.get_param("~heading_rms_max_deg", 0.0))
        if lat_bound > 0.0:
            self.assertLessEqual(lat, lat_bound)
        if head_bound > 0.0:
            self.assertLessEqual(head, head_bound)

    def check_obstacle(self):
        hold = float(rospy.get_param("~hold_s", 3.0))
        obstacle_x = float(rospy.get_param("~obstacle_along_m"))
        obstacle_r = float(rospy.get_param("~obstacle_radius_m"))
        front = float(rospy.get_param("~footprint_front_m", 3.2))
        state = {"moved": False, "stopped_at": None}

        def done(s):
            if s["collision"] or s["goal_reached"] or s["left_lane"]:
                return True
            if s["speed_mps"] > 0.1:
                state["moved"] = True
                state["stopped_at"] = None
            elif state["moved"] and abs(s["speed_mps"]) < 1e-3:
                if state["stopped_at"] is None:
                    state["stopped_at"] = s["t"]
                return s["t"] - state["stopped_at"] >= hold
            return False

        s = self.wait_until(done, "the tractor to stop before the obstacle")
        clearance = obstacle_x - obstacle_r - (s["along_lane_m"] + front)
        report("obstacle_clearance_m", "%.3f" % clearance, "m")
        self.assertFalse(s["collision"], "collision at %s" % s)
        self.assertFalse(s["goal_reached"], "drove through the obstacle")
        self.assertTrue(state["moved"], "the tractor never started")
        self.assertGreater(clearance, 0.0)

    def check_unplug(self):
        at = float(rospy.get_param("~unplug_at_m", 5.0))
        unplug_s = float(rospy.get_param("~unplug_s", 3.0))
        max_age = float(rospy.get_param("~max_age", 0.3))
        topic = rospy.get_param("~unplug_topic", "lms2xx_emulator/unplug")
        pub = rospy.Publisher(topic, Float64, queue_size=1, latch=True)
        self.wait_until(lambda s: s["along_lane_m"] >= at and s["speed_mps"] > 0.1,
                        "the tractor to reach %.1f m" % at)
        t_unplug = rospy.get_time()
        pub.publish(Float64(unplug_s))
        # the tractor stops ...
        self.wait_until(lambda s: s["stamp"] > t_unplug and abs(s["speed_mps"]) < 1e-3,
                        "the tractor to stop")
        # ... and the driver reconnects: scans arrive again after the gap
        gap = unplug_s * 0.5

        def resumed(_s):
            with self.rec.lock:
                return any(b - a > gap and a >= t_unplug - 1.0 for (a, _), (b, _) in
                           zip(self.rec.scans, self.rec.scans[1:])) and \
                    self.rec.scans[-1][0] > t_unplug + unplug_s
        self.wait_until(resumed, "the scan to resume")
        t_resumed = rospy.get_time()
        self.wait_until(lambda s: any(t > t_resumed for t, _, _ in self.rec.estimates)
                        or rospy.get_time() > t_resumed + 30.0,
                        "row_estimate_filtered to resume")
        with self.rec.lock:
            scans = list(self.rec.scans)
            cmds = list(self.rec.cmds)
            estimates = list(self.rec.estimates)
        i = next(i for i, ((a, _), (b, _)) in enumerate(zip(scans, scans[1:]))
                 if b - a > gap and a >= t_unplug - 1.0)
        last_stamp = scans[i][1]
        first_after = scans[i + 1][0]
        stop = next((t for t, v, _ in cmds if t > last_stamp and v == 0.0), None)
        self.assertIsNotNone(stop, "cmd_vel never commanded zero speed after the scan stopped")
        report("stop_after_last_scan_s", "%.3f" % (stop - last_stamp), "s")
        report("scan_gap_s", "%.3f" % (first_after - scans[i][0]), "s")
        self.assertLessEqual(stop - last_stamp, max_age + 0.1)
        self.assertTrue(any(t > first_after for t, _, _ in estimates),
                        "no row_estimate_filtered after the scan resumed")
        # the stale stop is latched: the scanner is back, the tractor stays
        # at zero until the operator resumes, then it drives on
        t_back = rospy.get_time()
        rospy.sleep(2.0)
        with self.rec.lock:
            held = [v for t, v, _ in self.rec.cmds if t > t_back]
        self.assertTrue(held, "no cmd_vel after the scan resumed")
        self.assertEqual(max(held), 0.0, "drove off by itself when the scans returned")
        rospy.wait_for_service("row_controller/resume", 10.0)
        r = rospy.ServiceProxy("row_controller/resume", Trigger)()
        self.assertTrue(r.success, r.message)
        t_resume = rospy.get_time()
        s = self.wait_until(lambda s: s["stamp"] > t_resume and s["speed_mps"] > 0.1,
                            "the tractor to drive on after resume")
        report("held_before_resume_s", "%.1f" % (t_resume - t_back), "s")
        self.assertFalse(s["collision"])

    def resume_and_drive(self, since):
        """row_controller/resume, then wait until the tractor drives again."""
        rospy.wait_for_service("row_controller/resume", 10.0)
        r = rospy.ServiceProxy("row_controller/resume", Trigger)()
        self.assertTrue(r.success, r.message)
        t = rospy.get_time()
        return self.wait_until(lambda s: s["stamp"] > t and s["speed_mps"] > 0.1,
                               "the tractor to drive on after resume (%.1f s after %.1f)"
                               % (t - since, since))

    def check_node_death(self):
        nodes = [n.strip() for n in rospy.get_param("~kill_nodes").split(",") if n.strip()]
        clean = [n.strip() for n in rospy.get_param("~clean_exit_nodes", "").split(",")
                 if n.strip()]
        max_age = float(rospy.get_param("~max_age", 0.3))
        self.wait_until(lambda s: s["speed_mps"] > 0.1, "the tractor to drive")
        # Each death is a fault of its own: the next comes ~settle_s (sim) after
        # the tractor drives again. A manager that dies within about a second
        # of a nodelet loader's (re)load can leave that loader waiting on a
        # bond that never breaks, so its nodelet never comes back (the tractor
        # stays stopped): nodelet's bonds, see the sick_lms_driver README.
        settle = float(rospy.get_param("~settle_s", 5.0))
        for node in nodes:
            s = self.wait_until(lambda s: s["speed_mps"] > 0.1, "the tractor to drive before "
                                "killing %s" % node)
            self.wait_until(lambda x, t0=s["stamp"]: x["stamp"] >= t0 + settle,
                            "%.1f s of driving before killing %s" % (settle, node))
            t_kill = rospy.get_time()
            exits_before = launch_exits(node)
            self.assertTrue(rosnode.kill_nodes([node])[0], "could not kill %s" % node)
            self.wait_until(lambda s: s["stamp"] > t_kill and abs(s["speed_mps"]) < 1e-3,
                            "the tractor to stop after %s died" % node)
            with self.rec.lock:
                before = [stamp for t, stamp, _ in self.rec.estimates if t <= t_kill + max_age]
                cmds = list(self.rec.cmds)
            last = max(before)
            stop = next((t for t, v, _ in cmds if t > last and v == 0.0), None)
            self.assertIsNotNone(stop, "no zero cmd_vel after %s died" % node)
            report("stop_after_last_estimate_s[%s]" % node, "%.3f" % (stop - last), "s")
            self.assertLessEqual(stop - last, max_age + 0.1, node)
            state = self.wait_until_state(lambda m: m.latched == "stale", 5.0, since=t_kill)
            self.assertIsNotNone(state, "the controller's state did not latch stale after %s "
                                 "died" % node)
            detail = state.detail.replace(" ", "_")
            report("state_after[%s]" % node, "%s/%s: %s" % (state.state, state.reason, detail),
                   "")
            # respawned: estimates come back, the tractor stays put until resume
            t_back = rospy.get_time()
            self.wait_until(lambda s: any(t > t_back + 1.0 for t, _, valid in
                                          self.rec.estimates if valid),
                            "the estimates to return after %s was respawned" % node)
            with self.rec.lock:
                held = [v for t, v, _ in self.rec.cmds if t > t_kill + max_age + 0.2]
            self.assertTrue(held and max(held) == 0.0,
                            "drove off by itself after %s was respawned" % node)
            report("respawned_in_s[%s]" % node, "%.1f" % (rospy.get_time() - t_kill), "s")
            if node in clean:
                self.assertIsNotNone(exits_before, "no rostest log to read %s's exit from" % node)
                exits = launch_exits(node)[len(exits_before):]
                report("exit_status[%s]" % node, ",".join(map(str, exits)), "")
                self.assertEqual(exits, [0], "%s's exits after its shutdown request, as "
                                 "roslaunch logged them (0 = finished cleanly)" % node)
            self.resume_and_drive(t_kill)

    def wait_until_state(self, pred, timeout, since=0.0):
        """The newest row_controller/state received after since (sim s) satisfying
        pred within timeout (wall s), or None."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.rec.lock:
                hit = [m for t, m in self.rec.states if t > since and pred(m)]
            if hit:
                return hit[-1]
            time.sleep(0.05)
        return None


if __name__ == "__main__":
    rostest.rosrun(PKG, "e2e_check", EndToEnd, sys.argv)
