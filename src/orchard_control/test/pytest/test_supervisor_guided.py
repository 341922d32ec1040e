# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Supervisor guided by a mission: path and hold modes, and the stops in them."""

import math

import pytest

from orchard_control.steering import SteeringParams
from orchard_control.supervisor import (ControllerParams, Guidance, Reason, State,
                                        Supervisor)

from test_supervisor import DT, Rig

NAN = float("nan")


class GuidedRig(Rig):
    """A guided supervisor; guidance and odometry arrive before every cycle
    while ``guide`` / ``odom`` are set."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.sup = Supervisor(ControllerParams(**kw), SteeringParams(), guided=True)
        self.sup.set_e_stop(False, self.t)
        self.sup.arm()
        self.guide = None       # dict of Guidance keyword arguments
        self.odom = True

    def step(self, n=1, feed=None):
        cmd = None
        for _ in range(n):
            if self.guide is not None:
                self.sup.set_guidance(Guidance(self.t, **self.guide), self.t)
            if self.odom:
                self.sup.set_odometry(self.sup.speed, self.t)
            cmd = super().step(1, feed)
        return cmd


def test_guided_waits_for_its_mission():
    r = GuidedRig()
    cmd = r.step(20, feed=r.est)
    assert cmd.speed == 0.0 and cmd.state == State.WAITING and cmd.reason == Reason.HOLD


def test_path_mode_drives_the_missions_speed_and_steering():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 0.8, "steering_angle": 0.3}
    cmd = r.step(40)
    assert cmd.state == State.RUNNING and cmd.speed == pytest.approx(0.8)
    assert cmd.steering_angle == pytest.approx(0.3)
    assert cmd.angular_z == pytest.approx(0.8 * math.tan(0.3) / 2.10)


def test_path_mode_steers_standing_and_reverses_through_a_stop():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 0.0, "steering_angle": -0.4}
    cmd = r.step(30)
    assert cmd.speed == 0.0 and cmd.steering_angle == pytest.approx(-0.4)
    r.guide = {"mode": "path", "speed": 0.6, "steering_angle": -0.4}
    r.step(30)
    r.guide = {"mode": "path", "speed": -0.5, "steering_angle": 0.2}
    speeds = [r.step().speed for _ in range(40)]
    first_neg = next(i for i, v in enumerate(speeds) if v < 0.0)
    assert speeds[first_neg - 1] == 0.0          # stopped before reversing
    assert all(b <= a + 1e-9 for a, b in zip(speeds, speeds[1:first_neg]))
    assert speeds[-1] == pytest.approx(-0.5)
    # the twist of a reversing bicycle
    cmd = r.step()
    assert cmd.angular_z == pytest.approx(-0.5 * math.tan(cmd.steering_angle) / 2.10)


def test_silent_guidance_stops_at_once():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 0.8}
    r.step(30)
    r.guide = None
    cmds = [r.step() for _ in range(8)]
    stopped = [c for c in cmds if c.speed == 0.0]
    assert stopped and stopped[0].reason == Reason.STALE
    assert "guidance" in stopped[0].detail
    # within guidance_timeout (0.5 s) plus a cycle
    assert cmds.index(stopped[0]) <= int(0.5 / DT) + 1


def test_path_needs_odometry():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 0.8}
    r.step(30)
    r.odom = False
    cmd = r.step(4)
    assert cmd.speed == 0.0 and cmd.reason == Reason.STALE and "odometry" in cmd.detail


def test_e_stop_applies_in_a_turn():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 0.8, "steering_angle": 0.5}
    r.step(30)
    r.sup.set_e_stop(True, r.t)
    r.beat = False
    cmd = r.step()
    assert cmd.speed == 0.0 and cmd.reason == Reason.E_STOP
    r.beat = True
    assert r.step(10).reason == Reason.E_STOP        # latched


def test_obstacle_on_the_path_latches_and_brakes():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 1.0, "obstacle_distance": 30.0}
    r.step(40)
    assert r.sup.speed == pytest.approx(1.0)
    odo0 = r.sup.odometer
    start = 6.0

    def guide_with_obstacle():
        r.sup.set_guidance(Guidance(r.t, "path", 1.0,
                                    obstacle_distance=start - (r.sup.odometer - odo0)), r.t)

    for _ in range(100):
        cmd = r.step(feed=guide_with_obstacle)
    assert cmd.speed == 0.0 and cmd.reason == Reason.OBSTACLE
    assert start - (r.sup.odometer - odo0) >= 1.0 - 0.05      # stop_margin kept
    # a path the scanner cannot see latches as well
    r2 = GuidedRig()
    r2.guide = {"mode": "path", "speed": 0.5, "obstacle_distance": NAN}
    assert r2.step(5).reason == Reason.OBSTACLE


def test_hold_brakes_and_names_lane_not_found():
    r = GuidedRig()
    r.guide = {"mode": "path", "speed": 1.0}
    r.step(40)
    r.guide = {"mode": "hold", "reason": "lane_not_found", "detail": "no lane after the turn"}
    cmds = [r.step() for _ in range(20)]
    assert cmds[0].speed > 0.8             # braked within max_decel, not at once
    assert cmds[0].state == State.STOPPING
    assert cmds[-1].speed == 0.0 and cmds[-1].reason == Reason.LANE_NOT_FOUND
    assert cmds[-1].detail == "no lane after the turn"
    r.guide = {"mode": "hold", "reason": "paused"}
    assert r.step().reason == Reason.HOLD


def test_path_mode_takes_the_tractor_on_from_a_row_end_only():
    r = GuidedRig(row_end_offset=0.0)
    r.guide = {"mode": "row"}
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(200):
        r.step(feed=lambda: r.est(eor=3.0 - (r.sup.odometer - odo0)))
    assert r.sup.latched == Reason.ROW_END and r.sup.speed == 0.0
    r.guide = {"mode": "path", "speed": 0.5}
    assert r.step(20).speed > 0.0 and r.sup.latched == Reason.NONE
    # an obstacle latch is not the mission's to clear
    r.sup._latch(Reason.OBSTACLE, "test")
    r.guide = {"mode": "path", "speed": 0.5}
    assert r.step(30).speed == 0.0 and r.sup.latched == Reason.OBSTACLE


def test_what_the_detector_saw_on_a_turn_is_not_an_obstacle_in_the_next_lane():
    """On the headland the detector's 'corridor' runs along whatever rows are
    in view, not along the path: its obstacle distances are not the lane's."""
    r = GuidedRig(distance_window=0.3)
    r.guide = {"mode": "path", "speed": 0.8}
    # the row-end trees in a corridor fitted across the turn, 4 m ahead
    r.step(40, feed=lambda: r.est(obs=4.0))
    assert r.sup.speed == pytest.approx(0.8)          # path mode: not its stop
    r.guide = {"mode": "row"}
    cmd = r.step(20, feed=r.est)                       # the lane, clear
    assert cmd.state == State.RUNNING and cmd.speed > 0.3
    assert r.sup.latched == Reason.NONE
    # what the lane's own estimates show still stops it
    cmd = r.step(40, feed=lambda: r.est(obs=2.0))
    assert r.sup.latched == Reason.OBSTACLE


def test_row_mode_under_guidance_follows_the_lane():
    r = GuidedRig()
    r.guide = {"mode": "row"}
    cmd = r.drive(3.0)
    assert cmd.state == State.RUNNING and cmd.speed == pytest.approx(0.36)
