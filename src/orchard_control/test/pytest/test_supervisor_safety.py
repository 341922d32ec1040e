# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Supervisor: the paths on which a tractor could move when it should not.

Each test drives the ROS-free Supervisor with a fake clock through one
scenario of the stop-logic review: resume, e-stop liveness, clock steps and
future stamps, unreadable corridors, the odometer, NaN inputs.
"""

import math

import pytest
from hypothesis import given, settings, strategies as st

from orchard_control.steering import SteeringParams
from orchard_control.supervisor import (ControllerParams, Estimate, Reason, State,
                                        Supervisor)

from test_supervisor import DT, Rig

NAN = float("nan")
INF = float("inf")
FRONT = 3.2      # front_overhang default, m
MARGIN = 1.0     # stop_margin default, m


def see_obstacle(r, d0, cycles):
    """Valid estimates of a static obstacle d0 m ahead (at the start) for cycles."""
    odo0 = r.sup.odometer
    for _ in range(cycles):
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(obs=d0 - moved))
    return odo0


# --- resume -----------------------------------------------------------------

def test_resume_in_a_gap_keeps_the_remembered_obstacle():
    """An obstacle 5.5 m ahead, then the rows hidden: a resume must not erase it."""
    r = Rig(gap_distance=3.0)
    r.drive(3.0)
    odo0 = see_obstacle(r, 5.5, 5)
    ok, msg = r.sup.resume()
    assert not ok and "nothing" in msg
    cmd = None
    for _ in range(100):
        cmd = r.step(feed=lambda: r.est(valid=False, obs=NAN))
        if cmd.state == State.STOPPED:
            break
    assert cmd.reason == Reason.OBSTACLE
    bumper_gap = 5.5 - (r.sup.odometer - odo0) - FRONT
    assert bumper_gap >= MARGIN - 0.05


def test_resume_short_of_a_hidden_obstacle_does_not_move():
    """Stopped before an obstacle that hides the rows: resume leaves it stopped."""
    r = Rig()
    r.drive(3.0)
    odo0 = see_obstacle(r, 4.4, 12)
    assert r.sup.state == State.STOPPED and r.sup.reason == Reason.OBSTACLE
    ok, _ = r.sup.resume()
    assert ok
    speeds = [r.step(feed=lambda: r.est(valid=False, obs=NAN)).speed for _ in range(50)]
    assert max(speeds) == 0.0
    assert r.sup.odometer - odo0 < 4.4 - FRONT - MARGIN + 0.05


def test_stale_stop_in_a_gap_latches_and_never_restarts_blind():
    """Scanner unplugged in a gap, back with invalid estimates: never restarts blind."""
    r = Rig(gap_distance=3.0)
    r.drive(3.0)
    r.step(5, feed=lambda: r.est(valid=False))           # in a gap, still driving
    assert r.sup.state == State.GAP and r.sup.speed > 0.0
    r.step(6)                                           # no estimates: stale
    assert r.sup.reason == Reason.STALE and r.sup.speed == 0.0
    cmds = [r.step(feed=lambda: r.est(valid=False)) for _ in range(30)]
    assert r.sup.latched == Reason.STALE                # held although estimates are back
    ok, _ = r.sup.resume()
    cmds += [r.step(feed=lambda: r.est(valid=False)) for _ in range(10)]
    assert ok
    # resumed but no lane: waits acquire_timeout (2 s) at standstill, then latches
    assert cmds[-1].reason == Reason.LANE_NOT_FOUND and cmds[-1].state == State.WAITING
    cmds += [r.step(feed=lambda: r.est(valid=False)) for _ in range(20)]
    assert max(c.speed for c in cmds) == 0.0
    assert cmds[-1].state == State.STOPPED and r.sup.latched == Reason.LANE_NOT_FOUND
    assert r.drive(1.0).speed == 0.0                    # a valid estimate alone: still held
    assert r.sup.resume()[0]
    assert r.drive(1.0).speed > 0.0


def test_start_up_on_invalid_estimates_does_not_move():
    r = Rig()
    cmds = [r.step(feed=lambda: r.est(valid=False)) for _ in range(30)]
    assert max(c.speed for c in cmds) == 0.0
    assert cmds[-1].reason == Reason.LANE_NOT_FOUND


def test_resume_after_an_obstacle_stop_drives_once_valid_estimates_show_it_gone():
    r = Rig()
    r.drive(3.0)
    see_obstacle(r, 4.4, 12)
    assert r.sup.reason == Reason.OBSTACLE
    r.sup.resume()
    # still seen: stays stopped (creeps no closer than the margin)
    odo = r.sup.odometer
    for _ in range(20):
        moved = r.sup.odometer - odo
        r.step(feed=lambda: r.est(obs=4.4 - 0.13 - moved))
    assert r.sup.speed == 0.0 or r.sup.obstacle_clearance > 0.0
    assert r.sup.latched == Reason.OBSTACLE or r.sup.obstacle_clearance >= 0.0
    r.step(5, feed=r.est)                                # gone
    r.sup.resume()
    assert r.drive(3.0).speed == pytest.approx(0.36)


# --- e-stop liveness ----------------------------------------------------------

def test_no_heartbeat_no_motion():
    r = Rig(armed=False)
    r.beat = False
    assert r.sup.arm() == (False, "no e-stop heartbeat")
    cmds = [r.step(feed=r.est) for _ in range(30)]
    assert max(c.speed for c in cmds) == 0.0
    assert cmds[-1].reason == Reason.E_STOP and cmds[-1].state == State.WAITING


def test_heartbeat_silence_stops_at_once_and_latches():
    r = Rig(e_stop_timeout=0.5)
    r.drive(3.0)
    r.beat = False
    t_last = r.t - DT
    cmd = None
    for _ in range(50):
        cmd = r.step(feed=r.est)
        if cmd.speed == 0.0:
            break
    assert cmd.reason == Reason.E_STOP and "silent" in cmd.detail
    assert r.t - DT - t_last <= 0.5 + DT + 1e-9
    ok, msg = r.sup.resume()
    assert not ok and "heartbeat" in msg
    r.beat = True
    assert r.drive(1.0).speed == 0.0        # heartbeat back: still latched
    ok, _ = r.sup.resume()
    assert ok and r.drive(2.0).speed > 0.0


def test_heartbeat_not_required_when_timeout_zero():
    r = Rig(e_stop_timeout=0.0)
    r.beat = False
    assert r.drive(3.0).speed == pytest.approx(0.36)


def test_latch_restored_after_restart():
    r = Rig(latched="e_stop")
    assert r.drive(2.0).speed == 0.0
    assert r.sup.reason == Reason.E_STOP
    ok, _ = r.sup.resume()
    assert ok and r.drive(2.0).speed > 0.0
    with pytest.raises(ValueError):
        Supervisor(ControllerParams(), SteeringParams(), latched="hold")


# --- clock steps and stamps ---------------------------------------------------

def test_estimate_slightly_in_the_future_is_accepted_beyond_tolerance_stale():
    r = Rig(future_tolerance=0.05)
    r.drive(2.0)
    assert r.step(feed=lambda: r.est(stamp=r.t + 0.03)).speed > 0.0
    cmd = r.step(feed=lambda: r.est(stamp=r.t + 0.2))
    assert cmd.speed == 0.0 and cmd.reason == Reason.STALE and "future" in cmd.detail


def test_backward_clock_step_stops_and_latches():
    r = Rig()
    r.drive(3.0)
    old = r.t
    r.t -= 30.0                                         # /clock restarted
    cmd = r.step(feed=r.est)                            # even with a fresh estimate
    assert cmd.speed == 0.0 and cmd.reason == Reason.STALE and "back" in cmd.detail
    assert r.sup.clock_steps == 1
    assert r.drive(1.0).speed == 0.0 and r.sup.latched == Reason.STALE
    assert r.sup.resume()[0]
    assert r.drive(3.0).speed == pytest.approx(0.36)
    assert r.t < old


def test_obstacle_window_survives_a_backward_clock_step():
    """75 estimates per second; after a 3 s backward step an obstacle seen in
    every scan stops the tractor as fast as without the step."""
    def scans(r, obs):
        for k in range(7):
            t = r.t - DT + (k + 1) / 75.0
            r.sup.set_estimate(Estimate(t, True, 0.0, 0.0, 0.9, INF, obs), t)

    def run(step_back):
        r = Rig()
        r.drive(3.0)
        for _ in range(5):           # the window full of "clear" at 75 Hz
            r.step(feed=lambda: scans(r, INF))
        if step_back:
            r.t -= 3.0
        t0 = r.t
        for _ in range(30):
            r.step(feed=lambda: scans(r, 4.0))
            if r.sup.latched:
                return r.t - t0
        return INF

    plain = run(False)
    stepped = run(True)
    assert plain <= 0.3
    assert stepped <= plain + 1e-9


# --- unreadable corridor --------------------------------------------------------

def test_valid_estimate_with_unknown_obstacle_distance_brakes_to_a_stop():
    r = Rig()
    r.drive(3.0)
    speeds = [r.step(feed=lambda: r.est(obs=NAN)).speed for _ in range(10)]
    assert speeds[-1] == 0.0 and r.sup.reason == Reason.OBSTACLE
    assert "unknown" in r.sup.detail
    prev = 0.36
    for v in speeds:
        assert prev - v <= 1.0 * DT + 1e-9     # braking within max_decel
        prev = v


def test_single_unknown_corridor_scan_does_not_stop():
    r = Rig()
    r.drive(3.0)
    for i in range(40):
        obs = NAN if i % 3 == 0 else INF
        cmd = r.step(feed=lambda: r.est(obs=obs))
        assert cmd.state == State.RUNNING and cmd.speed == pytest.approx(0.36)


def test_invalid_estimate_with_inf_obstacle_does_not_clear_memory():
    """Only a valid estimate knows the corridor: +Inf from an invalid one is not 'clear'."""
    r = Rig(gap_distance=5.0)
    r.drive(3.0)
    odo0 = see_obstacle(r, 7.0, 4)
    cmd = None
    for _ in range(100):
        cmd = r.step(feed=lambda: r.est(valid=False, obs=INF))
        if cmd.speed == 0.0:
            break
    assert cmd.reason == Reason.OBSTACLE
    assert 7.0 - (r.sup.odometer - odo0) - FRONT >= MARGIN - 0.05


# --- odometer ----------------------------------------------------------------------

def test_rate_bounded_to_what_the_supervisor_assumes():
    with pytest.raises(ValueError, match="rate"):
        ControllerParams(rate=1.0)
    with pytest.raises(ValueError, match="max_dt"):
        ControllerParams(rate=5.0, max_dt=0.2)
    ControllerParams(rate=5.0)


def test_stalled_cycle_counts_all_travel():
    r = Rig()
    r.drive(3.0)
    odo = r.sup.odometer
    r.sup.set_e_stop(False, r.t + 1.9)
    r.sup.set_estimate(Estimate(r.t + 1.9, True, 0.0, 0.0, 0.9), r.t + 1.9)
    r.t += 1.9                               # the timer thread stalled for 2 s
    r.step()
    assert r.sup.odometer - odo == pytest.approx(0.36 * 2.0, rel=1e-6)


def test_coasting_after_an_immediate_stop_is_counted():
    r = Rig(speed=1.43, max_decel=1.0)
    r.drive(8.0)
    assert r.sup.speed == pytest.approx(1.43)
    odo = r.sup.odometer
    cmd = r.step(25)                         # no estimates: stale, zero at once
    assert cmd.reason == Reason.STALE
    # the stale stop comes after max_age at full speed, then v^2 / 2a of braking
    travelled = r.sup.odometer - odo
    coast = 1.43 ** 2 / 2.0
    assert travelled >= coast + 1.43 * 0.3 - 1e-6
    assert r.sup.v_model == 0.0


def test_estimate_marked_at_its_stamp_not_its_arrival():
    r = Rig(speed=1.43, distance_window=0.0, slowdown_decel=0.5)
    r.drive(8.0)
    # an obstacle 12 m ahead, in a scan taken 0.25 s before the cycle and
    # received 0.2 s after it was taken
    r.sup.set_e_stop(False, r.t)
    r.sup.set_estimate(Estimate(r.t - 0.25, True, 0.0, 0.0, 0.9, INF, 12.0), r.t - 0.05)
    r.step()
    expected = 12.0 - 1.43 * 0.25 - FRONT - MARGIN
    assert r.sup.obstacle_clearance == pytest.approx(expected, abs=1e-6)


def test_measured_odometry_faster_than_commanded_is_counted():
    r = Rig(speed=0.5)
    r.drive(4.0)
    odo = r.sup.odometer
    for _ in range(10):
        r.sup.set_odometry(-1.2, r.t)        # reversing sign is speed too
        r.step(feed=r.est)
    assert r.sup.odometer - odo == pytest.approx(1.2 * 10 * DT, rel=1e-6)


def test_stale_odometry_falls_back_to_the_model():
    r = Rig(speed=0.5, odom_timeout=0.2)
    r.drive(4.0)
    r.sup.set_odometry(1.2, r.t)
    odo = r.sup.odometer
    r.step(10, feed=r.est)
    # the measurement covers the cycle it ends and odom_timeout after it
    # (3 cycles), then the model: from the last measured speed towards the
    # command at max_decel (1 m/s^2) for 0.7 s
    travelled = r.sup.odometer - odo
    assert travelled == pytest.approx(1.2 * 0.3 + (1.2 + 0.5) / 2 * 0.7, rel=1e-6)


# --- NaN guard -----------------------------------------------------------------------

def test_rate_limiter_recovers_from_nan():
    from orchard_control.steering import RateLimiter
    rl = RateLimiter(0.5, 0.6)
    assert rl.step(NAN, 0.1) == 0.0
    assert rl.step(0.3, NAN) == 0.0
    assert rl.step(0.3, 0.1) == pytest.approx(0.05)
    assert rl.step(INF, 0.1) == pytest.approx(0.05)


floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                   st.sampled_from([NAN, INF, -INF, 0.0, 1e308, -1e308]))
event = st.one_of(
    st.tuples(st.just("est"), st.booleans(), floats, floats, floats, floats, floats, floats),
    st.tuples(st.just("estop"), st.booleans()),
    st.tuples(st.just("odom"), floats),
    st.tuples(st.just("step"), st.one_of(st.floats(-5.0, 5.0), floats)),
    st.tuples(st.just("resume")),
)


@settings(max_examples=300, deadline=None, database=None, derandomize=True)
@given(st.lists(event, min_size=1, max_size=80))
def test_commands_always_finite(events):
    sp = SteeringParams()
    sup = Supervisor(ControllerParams(), sp)
    t = 100.0
    for ev in events:
        kind = ev[0]
        if kind == "est":
            _, valid, stamp_off, lat, head, conf, eor, obs = ev
            stamp = t + stamp_off if math.isfinite(stamp_off) else stamp_off
            sup.set_estimate(Estimate(stamp, valid, lat, head, conf, eor, obs), t)
        elif kind == "estop":
            sup.set_e_stop(ev[1], t)
        elif kind == "odom":
            sup.set_odometry(ev[1], t)
        elif kind == "resume":
            sup.resume()
        else:
            dt = ev[1]
            now = t + dt if math.isfinite(dt) else dt
            cmd = sup.step(now)
            if math.isfinite(now):
                t = now
            for v in (cmd.speed, cmd.steering_angle, cmd.angular_z):
                assert math.isfinite(v)
            assert cmd.speed >= 0.0
            assert abs(cmd.steering_angle) <= sp.max_steering_angle + 1e-12
            assert cmd.state in State and cmd.reason in Reason
            assert math.isfinite(sup.odometer)
