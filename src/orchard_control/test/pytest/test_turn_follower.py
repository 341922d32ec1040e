# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Turn follower: closed loop on a lagged, rate-limited bicycle for each kind of turn."""

import math

import pytest

from orchard_control.turn_follower import FollowerParams, TurnFollower, wrap
from orchard_control.turn_planner import TurnGeometry, plan_turn

G = TurnGeometry(wheelbase=2.10, max_steering_angle=math.radians(35.0),
                 max_steering_rate=math.radians(30.0), front=3.20, rear=0.60,
                 half_width=0.80, lane_width=3.0)
LAG_S = 0.20


def drive(plan, speed, start=(0.5, 0.0, 0.0), accel=0.5, decel=1.0, dt=0.01, cycle=0.1,
          limit_s=200.0):
    """Closed loop; returns (follower's last command, time s, largest |e_y| m, poses)."""
    f = TurnFollower(plan, G, speed)
    x, y, th = start
    v, delta = 0.0, 0.0
    cmd_v, cmd_d = 0.0, 0.0
    worst = 0.0
    t = 0.0
    path = []
    cmd = None
    while t < limit_s:
        if int(round(t / dt)) % int(round(cycle / dt)) == 0:
            cmd = f.step(x, y, th, v, t)
            worst = max(worst, abs(cmd.cross_track_m))
            if cmd.done or cmd.failed:
                break
            cmd_v, cmd_d = cmd.speed, cmd.steering_angle
        rate = max(min((cmd_d - delta) / LAG_S, G.max_steering_rate), -G.max_steering_rate)
        delta += rate * dt
        braking = abs(cmd_v) < abs(v) or cmd_v * v < 0
        lim = (decel if braking else accel) * dt
        v += max(min(cmd_v - v, lim), -lim)
        k = math.tan(delta) / G.wheelbase
        x += v * dt * math.cos(th + 0.5 * v * dt * k)
        y += v * dt * math.sin(th + 0.5 * v * dt * k)
        th += v * dt * k
        t += dt
        path.append((x, y, th))
    return cmd, t, worst, path


@pytest.mark.parametrize("offset,depth,speed,kind", [
    (3.0, 14.5, 0.5, "omega"), (-3.0, 14.5, 0.5, "omega"),
    (3.0, 8.0, 0.5, "k_turn"), (3.0, 8.0, 1.2, "k_turn"), (-3.0, 8.0, 0.8, "k_turn"),
    (9.0, 10.0, 0.8, "u_turn"), (9.0, 10.0, 1.2, "u_turn"), (6.0, 10.0, 1.2, "omega"),
])
def test_each_kind_is_driven_to_its_end(offset, depth, speed, kind):
    plan = plan_turn(G, offset, depth, speed)
    assert plan.kind == kind
    cmd, t, worst, path = drive(plan, speed)
    assert cmd.done and not cmd.failed
    x, y, th = path[-1]
    end = plan.poses[-1]
    assert math.hypot(x - end[0], y - end[1]) < 0.25
    assert abs(wrap(th - end[2])) < math.radians(5.0)
    assert worst < 0.35
    # the time the tractor takes against the plan's (which counts the cusps)
    assert t < 1.5 * plan.duration_s


def test_starting_off_the_path_is_corrected():
    plan = plan_turn(G, 3.0, 8.0, 0.8)
    cmd, _, _, path = drive(plan, 0.8, start=(0.5, 0.25, math.radians(3.0)))
    assert cmd.done
    end = plan.poses[-1]
    assert math.hypot(path[-1][0] - end[0], path[-1][1] - end[1]) < 0.25


def test_leaving_the_path_abandons_the_turn():
    plan = plan_turn(G, 3.0, 8.0, 0.8)
    f = TurnFollower(plan, G, 0.8, FollowerParams(max_track_error=0.5))
    cmd = f.step(0.5, 0.9, 0.0, 0.0, 0.0)
    assert cmd.failed.startswith("off the planned path by")
    assert cmd.speed == 0.0
    # and stays abandoned
    assert f.step(0.5, 0.0, 0.0, 0.0, 0.1).failed


def test_reverse_pieces_command_negative_speed_after_standing():
    plan = plan_turn(G, 3.0, 8.0, 0.8)
    cmd, _, _, _ = drive(plan, 0.8)
    assert cmd.done
    f = TurnFollower(plan, G, 0.8)
    assert len(f.pieces) == 3
    assert [p.direction for p in f.pieces] == [1.0, -1.0, 1.0]


@pytest.mark.parametrize("bad", [{"track_length": 0.0}, {"decel": -1.0},
                                 {"settle_s": float("nan")}])
def test_bad_params(bad):
    with pytest.raises(ValueError) as err:
        FollowerParams(**bad)
    assert next(iter(bad)) in str(err.value)
