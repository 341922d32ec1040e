# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Arming, the operator's stop and pause, and the fault latches."""

import pytest
from hypothesis import given, settings, strategies as st

from orchard_control.supervisor import FAULTS, LATCHING, Reason, State

from test_supervisor import DT, Rig

NAN = float("nan")


def test_nothing_moves_before_arming():
    r = Rig(armed=False)
    cmd = r.drive(5.0)
    assert cmd.speed == 0.0 and cmd.state == State.WAITING and cmd.reason == Reason.NOT_ARMED
    assert r.sup.resume() == (False, "not armed: arm first")
    assert r.sup.arm() == (True, "armed")
    assert r.drive(3.0).speed == pytest.approx(0.36)
    assert r.sup.arm() == (False, "already armed")


def test_arming_is_refused_with_the_e_stop_engaged():
    r = Rig(armed=False)
    r.sup.set_e_stop(True, r.t)
    assert r.sup.arm() == (False, "e_stop is still active")
    assert not r.sup.armed


def test_the_operators_stop_is_immediate_and_needs_arming_again():
    r = Rig()
    r.drive(3.0)
    assert r.sup.disarm()[0]
    cmd = r.step(feed=r.est)
    assert cmd.speed == 0.0 and cmd.reason == Reason.NOT_ARMED
    assert cmd.detail == "stopped by the operator"
    assert r.sup.resume()[0] is False                  # resume is not arming
    assert r.drive(2.0).speed == 0.0
    assert r.sup.arm()[0]
    assert r.drive(3.0).speed > 0.0


def test_pause_brakes_and_resume_goes_on():
    r = Rig()
    r.drive(3.0)
    assert r.sup.pause() == (True, "paused")
    speeds = [r.step(feed=r.est).speed for _ in range(10)]
    # braked within max_decel (1 m/s^2), not cut at once
    assert speeds[0] == pytest.approx(0.36 - 1.0 * DT)
    assert speeds[-1] == 0.0 and r.sup.reason == Reason.HOLD
    assert r.sup.resume() == (True, "resumed after hold")
    assert r.drive(3.0).speed == pytest.approx(0.36)


def fault(r, reason):
    """Cause the fault, return once stopped for it."""
    if reason == Reason.STALE:
        r.step(6)                                        # no estimates
    elif reason == Reason.GAP:
        r.step(200, feed=lambda: r.est(valid=False))     # past gap_distance
    elif reason == Reason.LANE_NOT_FOUND:
        r.step(200, feed=lambda: r.est(valid=False))     # gap stop first ...
        assert r.sup.resume()[0]
        r.step(30, feed=lambda: r.est(valid=False))      # ... then no lane at standstill
    assert r.sup.speed == 0.0 and r.sup.latched == reason, (r.sup.reason, r.sup.latched)


@pytest.mark.parametrize("reason", FAULTS)
def test_a_fault_latches_when_it_clears_and_resume_drives_on(reason):
    r = Rig(gap_distance=1.0)
    r.drive(3.0)
    fault(r, reason)
    # the fault clears: fresh valid estimates for 3 s; the tractor stays at zero
    cmds = [r.step(feed=r.est) for _ in range(30)]
    assert max(c.speed for c in cmds) == 0.0
    assert cmds[-1].state == State.STOPPED and cmds[-1].reason == reason
    assert r.sup.resume() == (True, "resumed after %s" % reason)
    assert r.drive(3.0).speed == pytest.approx(0.36)


def test_lane_not_found_after_arming_waits_acquire_timeout():
    r = Rig(armed=False, acquire_timeout=1.0)
    r.step(5, feed=lambda: r.est(valid=False))
    assert r.sup.arm()[0]
    cmds = [r.step(feed=lambda: r.est(valid=False)) for _ in range(9)]
    assert all(c.state == State.WAITING for c in cmds)
    cmds = [r.step(feed=lambda: r.est(valid=False)) for _ in range(3)]
    assert cmds[-1].state == State.STOPPED and r.sup.latched == Reason.LANE_NOT_FOUND
    assert "acquire_timeout" in cmds[-1].detail


def test_a_restarted_supervisor_starts_disarmed():
    r = Rig(armed=False, latched="obstacle")
    cmd = r.drive(2.0)
    assert cmd.speed == 0.0 and cmd.reason == Reason.NOT_ARMED
    assert r.sup.arm() == (True, "armed (latched: obstacle, resume to go on)")
    assert r.drive(1.0).speed == 0.0 and r.sup.reason == Reason.OBSTACLE
    assert r.sup.resume()[0] and r.drive(3.0).speed > 0.0


def test_every_latch_is_a_stop_reason():
    assert set(FAULTS) <= set(LATCHING)
    assert Reason.NOT_ARMED not in LATCHING


ACTIONS = st.sampled_from(["valid", "invalid", "none", "stale", "beat_off", "beat_on",
                           "e_stop", "resume", "pause", "disarm"])


@settings(max_examples=150, deadline=None, derandomize=True)
@given(st.lists(ACTIONS, min_size=1, max_size=60))
def test_without_arming_no_input_moves_the_tractor(actions):
    r = Rig(armed=False)
    for a in actions:
        if a == "beat_off":
            r.beat = False
        elif a == "beat_on":
            r.beat = True
        elif a == "e_stop":
            r.sup.set_e_stop(True, r.t)
        elif a == "resume":
            r.sup.resume()
        elif a == "pause":
            r.sup.pause()
        elif a == "disarm":
            r.sup.disarm()
        feed = {"valid": r.est, "invalid": lambda: r.est(valid=False), "none": None,
                "stale": lambda: r.est(stamp=r.t - 5.0)}.get(a, r.est)
        assert r.step(feed=feed).speed == 0.0
