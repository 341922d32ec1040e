#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""rostest client for row_controller: each stop measured on cmd_vel.

Run with one scenario name as argument: stale, gap, e_stop, heartbeat,
restart, obstacle, clock_jump, lane_not_found, arming. The rig is the
operator: it publishes the e_stop heartbeat at 20 Hz unless told otherwise
and arms the controller (~arm) before each drive. Each fault latch is shown
the same way: the fault clears, cmd_vel stays at zero, ~resume drives on. With the
private parameter ~clock_scale (> 0) the test publishes /clock itself at that
many simulated seconds per wall second (run it with use_sim_time).
"""

import sys
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from orchard_msgs.msg import ControllerState, RowEstimate
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

PKG = "orchard_control"
INF = float("inf")


class ControllerRig(object):
    """Publishes RowEstimate at 10 Hz and records cmd_vel."""

    def __init__(self):
        self.lock = threading.Lock()
        self.cmds = []           # (receive time s, linear.x, angular.z, wall time s)
        self.publishing = True
        self.valid = True
        self.lateral = 0.1
        self.obstacle = INF
        self.last_stamp = None
        self.beating = True      # publish the e-stop heartbeat
        self.e_stop = False      # what the heartbeat says
        self.est_pub = rospy.Publisher("row_estimate_filtered", RowEstimate, queue_size=10)
        self.estop_pub = rospy.Publisher("e_stop", Bool, queue_size=10)
        rospy.Subscriber("cmd_vel", Twist, self.cmd_cb, queue_size=50)
        # reset=True: the clock_jump scenario steps /clock back
        self.timer = rospy.Timer(rospy.Duration(0.1), self.publish, reset=True)
        self.beat_timer = rospy.Timer(rospy.Duration(0.05), self.beat, reset=True)

    def cmd_cb(self, msg):
        with self.lock:
            self.cmds.append((rospy.Time.now().to_sec(), msg.linear.x, msg.angular.z,
                              time.monotonic()))

    def beat(self, _event):
        with self.lock:
            if not self.beating:
                return
            state = self.e_stop
        self.estop_pub.publish(Bool(state))

    def publish(self, _event):
        with self.lock:
            if not self.publishing:
                return
            m = RowEstimate()
            m.header.stamp = rospy.Time.now()
            m.header.frame_id = "base_link"
            m.valid = self.valid
            m.left_valid = m.right_valid = self.valid
            m.lateral_error = self.lateral if self.valid else float("nan")
            m.heading_error = 0.0 if self.valid else float("nan")
            m.confidence = 0.9 if self.valid else 0.0
            m.row_width = 3.0
            m.end_of_row_distance = INF if self.valid else float("nan")
            m.obstacle_distance = self.obstacle
            # as the detector sends it: readable, or (invalid) nothing known
            m.unknown_distance = INF if self.valid else float("nan")
            self.last_stamp = m.header.stamp.to_sec()
        self.est_pub.publish(m)

    def wait_for(self, pred, timeout, since=None):
        """First cmd_vel (time, v, wz) after since satisfying pred, or None."""
        end = rospy.Time.now().to_sec() + timeout
        since = rospy.Time.now().to_sec() if since is None else since
        while rospy.Time.now().to_sec() < end and not rospy.is_shutdown():
            with self.lock:
                for c in self.cmds:
                    if c[0] >= since and pred(c):
                        return c
            rospy.sleep(0.01)
        return None

    def cmds_between(self, t0, t1):
        with self.lock:
            return [c for c in self.cmds if t0 <= c[0] <= t1]

    def stays_zero(self, test, seconds, what):
        """cmd_vel is zero (and published) for the next seconds."""
        t0 = rospy.Time.now().to_sec()
        rospy.sleep(seconds)
        cmds = self.cmds_between(t0, rospy.Time.now().to_sec())
        test.assertTrue(len(cmds) >= 5, "no cmd_vel while " + what)
        test.assertTrue(all(v == 0.0 for _, v, _, _ in cmds), "moved while " + what)

    def resume_drives(self, test):
        """~resume succeeds and the tractor drives again."""
        t2 = rospy.Time.now().to_sec()
        r = operator_service("resume")()
        test.assertTrue(r.success, r.message)
        test.assertIsNotNone(self.wait_for(lambda c: c[1] > 0.0, 2.0, since=t2),
                             "did not drive again after resume")

    def drive_up(self, test):
        """Arm, wait for the controller and for full speed."""
        r = arm_when_heard(test)
        test.assertTrue(r.success, r.message)
        c = self.wait_for(lambda c: c[1] > 0.35, 10.0)
        test.assertIsNotNone(c, "controller never reached the speed set-point")
        test.assertGreater(c[2], 0.0, "lateral_error > 0 (centreline left) must turn left")
        return c


class TestStale(unittest.TestCase):
    def test_scan_loss_stops_within_max_age(self):
        rig = ControllerRig()
        rig.drive_up(self)
        with rig.lock:
            rig.publishing = False
            t_last = rig.last_stamp
        c = rig.wait_for(lambda c: c[1] == 0.0, 3.0, since=t_last)
        self.assertIsNotNone(c, "cmd_vel never went to zero after the estimates stopped")
        latency = c[0] - t_last
        rospy.loginfo("MEASURED stale stop: zero cmd_vel %.3f s after the last estimate "
                      "(max_age 0.3 s)", latency)
        print("MEASURED stale stop latency %.3f s" % latency)
        self.assertLessEqual(latency, 0.3 + 0.1 + 0.02)
        self.assertGreater(latency, 0.25)   # not before the age limit
        # stays zero while nothing comes in
        rig.stays_zero(self, 1.0, "no estimates come in")
        # the scanner is back: the stop is latched
        with rig.lock:
            rig.publishing = True
        rig.stays_zero(self, 1.5, "fresh estimates came back without a resume")
        rig.resume_drives(self)


class TestGap(unittest.TestCase):
    def test_gap_drives_then_stops_after_gap_distance(self):
        gap = rospy.get_param("~gap_distance")
        speed = rospy.get_param("~speed")
        rig = ControllerRig()
        rig.drive_up(self)
        with rig.lock:
            rig.valid = False
            t0 = rospy.Time.now().to_sec()
        c = rig.wait_for(lambda c: c[1] == 0.0, gap / speed + 3.0, since=t0)
        self.assertIsNotNone(c, "never stopped in the gap")
        elapsed = c[0] - t0
        rospy.loginfo("MEASURED gap stop after %.2f s (gap_distance/speed %.2f s)",
                      elapsed, gap / speed)
        print("MEASURED gap stop after %.3f s, expected %.3f s" % (elapsed, gap / speed))
        during = rig.cmds_between(t0 + 0.2, c[0] - 0.05)
        self.assertTrue(during)
        self.assertTrue(all(v > 0.35 for _, v, _, _ in during), "kept driving in the gap")
        self.assertAlmostEqual(elapsed, gap / speed, delta=0.25)
        with rig.lock:
            rig.valid = True             # the rows are back: latched
        rig.stays_zero(self, 1.5, "valid estimates came back without a resume")
        rig.resume_drives(self)


def operator_service(name):
    """The row controller's ~arm, ~stop, ~pause or ~resume."""
    rospy.wait_for_service("row_controller/" + name, 10.0)
    return rospy.ServiceProxy("row_controller/" + name, Trigger)


def resume_service():
    return operator_service("resume")


def arm_when_heard(test):
    """~arm, retried until the controller has heard the heartbeat (<= 5 s)."""
    arm = operator_service("arm")
    deadline = time.monotonic() + 5.0
    r = arm()
    while not r.success and "heartbeat" in r.message and time.monotonic() < deadline:
        time.sleep(0.1)
        r = arm()
    return r


class TestEStop(unittest.TestCase):
    def test_e_stop_latched_until_resume(self):
        rig = ControllerRig()
        rig.drive_up(self)
        t0 = rospy.Time.now().to_sec()
        with rig.lock:
            rig.e_stop = True
        rig.estop_pub.publish(Bool(True))
        c = rig.wait_for(lambda c: c[1] == 0.0, 1.0, since=t0)
        self.assertIsNotNone(c, "e_stop did not stop")
        print("MEASURED e_stop stop latency %.3f s" % (c[0] - t0))
        self.assertLessEqual(c[0] - t0, 0.15)
        resume = resume_service()
        r = resume()
        self.assertFalse(r.success, "resume must be refused while e_stop is true")
        t1 = rospy.Time.now().to_sec()
        with rig.lock:
            rig.e_stop = False
        rospy.sleep(1.5)
        after_release = rig.cmds_between(c[0], rospy.Time.now().to_sec())
        self.assertTrue(len(after_release) >= 10)
        self.assertTrue(all(v == 0.0 for _, v, _, _ in after_release),
                        "moved after release without resume")
        self.assertGreater(rospy.Time.now().to_sec() - t1, 1.4)
        t2 = rospy.Time.now().to_sec()
        r = resume()
        self.assertTrue(r.success, r.message)
        c = rig.wait_for(lambda c: c[1] > 0.0, 1.0, since=t2)
        self.assertIsNotNone(c, "did not drive again after resume")


class TestHeartbeat(unittest.TestCase):
    def test_silent_e_stop_source_stops_and_latches(self):
        timeout = rospy.get_param("~e_stop_timeout")
        rig = ControllerRig()
        rig.drive_up(self)
        with rig.lock:
            rig.beating = False          # the operator's machine crashed
        t0 = rospy.Time.now().to_sec()
        c = rig.wait_for(lambda c: c[1] == 0.0, timeout + 2.0, since=t0)
        self.assertIsNotNone(c, "cmd_vel never went to zero with the e-stop source silent")
        latency = c[0] - t0
        print("MEASURED heartbeat silence -> zero cmd_vel %.3f s (e_stop_timeout %.2f s)"
              % (latency, timeout))
        self.assertLessEqual(latency, timeout + 0.05 + 0.02)
        self.assertGreater(latency, timeout - 0.06)
        resume = resume_service()
        self.assertFalse(resume().success, "resume must be refused without a heartbeat")
        with rig.lock:
            rig.beating = True           # link back: stays latched
        rospy.sleep(1.0)
        back = rig.cmds_between(c[0], rospy.Time.now().to_sec())
        self.assertTrue(back and all(v == 0.0 for _, v, _, _ in back),
                        "drove off when the heartbeat came back")
        t2 = rospy.Time.now().to_sec()
        r = resume()
        self.assertTrue(r.success, r.message)
        self.assertIsNotNone(rig.wait_for(lambda c: c[1] > 0.0, 1.0, since=t2),
                             "did not drive again after resume")


class TestRestart(unittest.TestCase):
    def test_restarted_controller_keeps_the_latch(self):
        rig = ControllerRig()
        rig.drive_up(self)
        with rig.lock:
            rig.e_stop = True
        rig.estop_pub.publish(Bool(True))
        self.assertIsNotNone(rig.wait_for(lambda c: c[1] == 0.0, 1.0))
        with rig.lock:
            rig.e_stop = False           # released, not resumed
        rospy.sleep(0.5)
        # the controller dies; roslaunch respawns it
        self.assertTrue(rosnode.kill_nodes(["/row_controller"])[0])
        t_kill = rospy.Time.now().to_sec()
        deadline = time.monotonic() + 20.0
        restarted = False
        while time.monotonic() < deadline and not restarted:
            time.sleep(0.2)
            try:
                restarted = rosnode.rosnode_ping("/row_controller", max_count=1)
            except rosnode.ROSNodeIOException:
                restarted = False
        self.assertTrue(restarted, "row_controller was not respawned")
        rospy.sleep(2.0)
        after = rig.cmds_between(t_kill, rospy.Time.now().to_sec())
        self.assertTrue(len(after) >= 10, "the restarted controller publishes nothing")
        self.assertTrue(all(v == 0.0 for _, v, _, _ in after),
                        "the restarted controller forgot the e-stop latch")
        # a respawned controller starts disarmed: resume alone does not move it
        self.assertFalse(resume_service()().success, "resume must need arming after a restart")
        rig.stays_zero(self, 1.0, "not armed after the restart")
        r = arm_when_heard(self)
        self.assertTrue(r.success, r.message)
        rig.stays_zero(self, 1.0, "armed, but the restored e-stop latch not resumed")
        rig.resume_drives(self)


class TestClockJump(unittest.TestCase):
    def test_backward_clock_keeps_the_loop_alive(self):
        rig = ControllerRig()
        rig.drive_up(self)
        wall_jump = time.monotonic()
        CLOCK.jump(-5.0)                 # the simulator restarted / a bag looped
        time.sleep(3.0)
        with rig.lock:
            after = [c for c in rig.cmds if c[3] >= wall_jump]
        self.assertTrue(len(after) >= 20, "cmd_vel stopped after the clock jumped back (%d)"
                        % len(after))
        zero = [c for c in after if c[1] == 0.0]
        self.assertTrue(zero, "no stop for the clock jump")
        self.assertTrue(all(c[1] == 0.0 for c in after if c[3] > zero[0][3]),
                        "drove on after the clock jump without a resume (a stale fault)")
        gaps = [b[3] - a[3] for a, b in zip(after, after[1:])]
        print("MEASURED clock jump: %d commands in 3 s, longest gap %.3f s, first zero %.3f s "
              "after the jump" % (len(after), max(gaps), zero[0][3] - wall_jump))
        self.assertLess(zero[0][3] - wall_jump, 0.15)
        self.assertLess(max(gaps), 0.5)
        rig.resume_drives(self)


class TestObstacle(unittest.TestCase):
    def test_obstacle_inside_stopping_distance_stops(self):
        rig = ControllerRig()
        rig.drive_up(self)
        # front_overhang 3.2 + stop_margin 1.0 + v^2/2a 0.065 = 4.265 m
        t0 = rospy.Time.now().to_sec()
        with rig.lock:
            rig.obstacle = 4.0
        c = rig.wait_for(lambda c: c[1] == 0.0, 2.0, since=t0)
        self.assertIsNotNone(c, "obstacle did not stop the tractor")
        print("MEASURED obstacle stop after %.3f s (median over 0.3 s of estimates, "
              "then 0.36 m/s at 1.0 m/s^2: 0.36 s)" % (c[0] - t0))
        # median confirmation (3 of 4 estimates at 10 Hz: 0.2 s) + braking in
        # 4 cycles (0.4 s) + cycle alignment 0.1 s + 0.1 s timer/transport jitter
        self.assertLessEqual(c[0] - t0, 0.2 + 0.4 + 0.1 + 0.1)
        # braking within max_decel (1.0 m/s^2): from the last full-speed
        # command to the first zero (0.36 m/s needs >= 0.36 s; an immediate
        # stop would take one cycle), 0.05 m/s for the arrival-time jitter
        full = [cmd for cmd in rig.cmds_between(t0 - 1.0, c[0]) if cmd[1] > 0.35]
        self.assertTrue(full, "no full-speed command before the stop")
        t_full, v_full, _, _ = full[-1]
        print("MEASURED obstacle braking %.3f m/s in %.3f s" % (v_full, c[0] - t_full))
        self.assertLessEqual(v_full, 1.0 * (c[0] - t_full) + 0.05, "braked harder than max_decel")
        with rig.lock:
            rig.obstacle = INF
        rig.stays_zero(self, 1.0, "the obstacle went away without a resume")
        rig.resume_drives(self)


class TestLaneNotFound(unittest.TestCase):
    def test_no_lane_at_standstill_latches(self):
        timeout = rospy.get_param("~acquire_timeout")
        rig = ControllerRig()
        with rig.lock:
            rig.valid = False            # armed at standstill, no lane in sight
        t0 = rospy.Time.now().to_sec()
        r = arm_when_heard(self)
        self.assertTrue(r.success, r.message)
        state = wait_state(lambda m: m.latched == "lane_not_found", timeout + 3.0)
        self.assertIsNotNone(state, "no lane_not_found latch at standstill")
        waited = state.header.stamp.to_sec() - t0
        print("MEASURED lane_not_found latched %.2f s after arming (acquire_timeout %.1f s)"
              % (waited, timeout))
        self.assertGreater(waited, timeout - 0.2)
        with rig.lock:
            rig.valid = True             # the lane is found: latched
        rig.stays_zero(self, 1.5, "the lane came into sight without a resume")
        rig.resume_drives(self)


class TestArming(unittest.TestCase):
    def test_nothing_moves_until_armed_and_stop_disarms(self):
        rig = ControllerRig()
        rig.stays_zero(self, 2.0, "valid estimates, not armed")
        state = wait_state(lambda m: True, 2.0)
        self.assertEqual((state.reason, state.armed), ("not_armed", False))
        rig.drive_up(self)
        # pause: brakes within max_decel, stands; resume goes on
        t0 = rospy.Time.now().to_sec()
        self.assertTrue(operator_service("pause")().success)
        c = rig.wait_for(lambda c: c[1] == 0.0, 2.0, since=t0)
        self.assertIsNotNone(c, "pause did not stop")
        self.assertGreater(c[0] - t0, 0.25, "pause cut the speed instead of braking")
        rig.stays_zero(self, 0.5, "paused")
        rig.resume_drives(self)
        # stop: zero at once, disarmed; resume is not enough
        t1 = rospy.Time.now().to_sec()
        self.assertTrue(operator_service("stop")().success)
        c = rig.wait_for(lambda c: c[1] == 0.0, 1.0, since=t1)
        self.assertIsNotNone(c, "stop did not stop")
        print("MEASURED operator stop -> zero cmd_vel %.3f s" % (c[0] - t1))
        self.assertLess(c[0] - t1, 0.15)
        self.assertFalse(operator_service("resume")().success)
        rig.stays_zero(self, 1.0, "stopped by the operator")
        rig.drive_up(self)


class TestReconfigure(unittest.TestCase):
    def test_speed_change_mid_lane(self):
        import dynamic_reconfigure.client
        rig = ControllerRig()
        rig.drive_up(self)
        client = dynamic_reconfigure.client.Client("row_controller", timeout=10.0)
        t0 = rospy.Time.now().to_sec()
        cfg = client.update_configuration({"speed": 0.8})
        self.assertAlmostEqual(cfg["speed"], 0.8)
        c = rig.wait_for(lambda c: c[1] > 0.37, 1.0, since=t0)
        self.assertIsNotNone(c, "the new speed never reached cmd_vel")
        print("MEASURED speed change -> first faster cmd_vel %.3f s" % (c[0] - t0))
        # within one control cycle (0.1 s) plus the service round trip
        self.assertLess(c[0] - t0, 0.1 + 0.1)
        top = rig.wait_for(lambda c: c[1] >= 0.8 - 1e-6, 3.0, since=t0)
        self.assertIsNotNone(top, "never reached 0.8 m/s")
        ramp = rig.cmds_between(t0, top[0])
        # within max_accel (0.5 m/s^2): 0.44 m/s take at least 0.88 s
        print("MEASURED 0.36 -> 0.8 m/s in %.2f s (max_accel 0.5 m/s^2: >= 0.88 s)"
              % (top[0] - c[0]))
        self.assertGreater(top[0] - c[0], 0.88 - 0.1 - 0.05)
        for (_, va, _, wa), (_, vb, _, wb) in zip(ramp, ramp[1:]):
            # a cycle ramps max_accel x its own length (10 % timer jitter)
            self.assertLessEqual(vb - va, 0.5 * 0.1 * 1.1, "faster than max_accel")
        # above tractor.yaml's max_speed (2.0 m/s): clamped to it
        cfg = client.update_configuration({"speed": 5.0})
        self.assertAlmostEqual(cfg["speed"], 2.0)
        cfg = client.update_configuration({"speed": 0.36, "stop_margin": 1.5,
                                           "lookahead_min": 3.0})
        self.assertEqual((cfg["stop_margin"], cfg["lookahead_min"]), (1.5, 3.0))
        self.assertIsNotNone(rig.wait_for(lambda c: abs(c[1] - 0.36) < 1e-6, 5.0),
                             "did not slow back to 0.36 m/s")


class SimClock(object):
    """Publishes /clock from the wall clock, scale sim s per wall s, at 500 Hz
    wall; jump() steps it by a number of simulated seconds."""

    def __init__(self, scale):
        self.scale = scale
        self.offset = 1000.0
        self.pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.t0 = time.time()
        th = threading.Thread(target=self.run)
        th.daemon = True
        th.start()

    def jump(self, seconds):
        self.offset += seconds

    def run(self):
        while not rospy.is_shutdown():
            now = self.offset + self.scale * (time.time() - self.t0)
            try:
                self.pub.publish(Clock(clock=rospy.Time.from_sec(now)))
            except rospy.ROSException:
                return     # shutting down
            time.sleep(0.002)


CLOCK = None


def wait_state(pred, timeout):
    """The first row_controller/state message satisfying pred within timeout, or None."""
    got = []

    def cb(msg):
        if not got and pred(msg):
            got.append(msg)
    sub = rospy.Subscriber("row_controller/state", ControllerState, cb, queue_size=20)
    end = time.monotonic() + timeout
    while not got and time.monotonic() < end and not rospy.is_shutdown():
        time.sleep(0.02)
    sub.unregister()
    return got[0] if got else None


SCENARIOS = {"stale": TestStale, "gap": TestGap, "e_stop": TestEStop, "heartbeat": TestHeartbeat,
             "restart": TestRestart, "obstacle": TestObstacle, "clock_jump": TestClockJump,
             "lane_not_found": TestLaneNotFound, "arming": TestArming,
             "reconfigure": TestReconfigure}

if __name__ == "__main__":
    rospy.init_node("controller_stops_test")
    scale = rospy.get_param("~clock_scale", 0.0)
    if scale > 0.0:
        CLOCK = SimClock(scale)
        while rospy.Time.now().to_sec() < 1000.0 and not rospy.is_shutdown():
            time.sleep(0.01)
    names = [a for a in sys.argv[1:] if a in SCENARIOS]
    if len(names) != 1:
        sys.exit("usage: controller_stops_test.py {%s}" % "|".join(SCENARIOS))
    # the suite's name as its .test file's (controller_timing_*: wall-clock latencies)
    name = names[0]
    if name == "stale" and scale > 0.0:
        suite = "controller_stale_sim_time"
    elif name == "restart":
        suite = "controller_restart"
    else:
        suite = "controller_timing_" + name
    rostest.rosrun(PKG, suite, SCENARIOS[name])
