# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Headland turn planner: kinds chosen by the geometry, limits, footprint, errors."""

import math

import numpy as np
import pytest
from scipy.special import fresnel

from orchard_control.turn_planner import (KINDS, Segment, TurnGeometry, TurnInfeasible,
                                          integrate, plan_turn)

# the tractor of orchard_bringup/config/tractor.yaml between 3 m lanes
G = TurnGeometry(wheelbase=2.10, max_steering_angle=math.radians(35.0),
                 max_steering_rate=math.radians(30.0), front=3.20, rear=0.60,
                 half_width=0.80, lane_width=3.0)


def corners(poses, g=G):
    """Footprint corners, computed here independently of the planner."""
    out = []
    for x, y, th, _ in poses:
        c, s = math.cos(th), math.sin(th)
        for fx, fy in ((g.front, g.half_width), (g.front, -g.half_width),
                       (-g.rear, g.half_width), (-g.rear, -g.half_width)):
            out.append((x + c * fx - s * fy, y + s * fx + c * fy))
    return np.array(out)


def assert_feasible(plan, offset, depth, speed, g=G):
    """The promises of a plan, checked from its segments and poses."""
    end = plan.poses[-1]
    assert end[1] == pytest.approx(offset, abs=0.02)
    assert math.cos(end[2]) == pytest.approx(-1.0, abs=1e-3)      # heading into the lane
    assert end[0] > 0.0                                             # ends on the headland
    # steering angle and steering rate
    k_rate = g.max_steering_rate / g.wheelbase / speed
    for seg in plan.segments:
        assert max(abs(seg.k0), abs(seg.k1)) <= g.max_curvature + 1e-9
        if seg.k0 != seg.k1:
            assert abs(seg.k1 - seg.k0) / seg.length <= k_rate * (1 + 1e-6)
    # curvature is continuous where the tractor drives on (cusps may steer standing)
    for a, b in zip(plan.segments, plan.segments[1:]):
        if a.direction == b.direction:
            assert a.k1 == pytest.approx(b.k0, abs=1e-9)
    pts = corners(plan.poses, g)
    assert pts[:, 0].max() <= depth - g.margin + 1e-9
    assert plan.max_excursion_m == pytest.approx(pts[:, 0].max(), abs=1e-6)
    behind = pts[pts[:, 0] < 0.0]
    half = 0.5 * g.lane_width - g.margin
    in_lane = (np.abs(behind[:, 1]) <= half + 1e-9) | (np.abs(behind[:, 1] - offset) <= half + 1e-9)
    assert in_lane.all(), "the footprint sweeps over a row end"
    assert plan.duration_s >= plan.length_m / speed


def test_integrate_closes_a_circle_and_follows_a_clothoid():
    r = 3.0
    p = integrate([Segment(2 * math.pi * r, 1 / r, 1 / r)])
    assert p[-1, :2] == pytest.approx([0.0, 0.0], abs=1e-9)
    assert p[-1, 2] == pytest.approx(2 * math.pi)
    # clothoid k = s/A^2 from the origin: x, y are the Fresnel integrals
    a2, s = 4.0, 2.5
    p = integrate([Segment(s, 0.0, s / a2)], step=0.005)
    f_sin, f_cos = fresnel(s / math.sqrt(math.pi * a2))
    scale = math.sqrt(math.pi * a2)
    assert p[-1, 0] == pytest.approx(scale * f_cos, abs=1e-4)
    assert p[-1, 1] == pytest.approx(scale * f_sin, abs=1e-4)
    # reversing: the same arc backwards
    p = integrate([Segment(1.0, 0.5, 0.5, -1)])
    assert p[-1, 0] < 0.0 and p[-1, 2] == pytest.approx(-0.5) and p[-1, 3] == -1


def test_minimum_radius_is_the_tractors():
    assert G.min_radius == pytest.approx(3.0, abs=0.01)


def test_adjacent_lane_deep_headland_is_an_omega_turn():
    # an adjacent lane is closer than two turning radii: no plain U-turn
    plan = plan_turn(G, 3.0, 14.5, 0.5)
    assert plan.kind == "omega"
    assert "2 radii" in plan.reasons["u_turn"]
    assert "not needed" in plan.reasons["k_turn"]
    assert_feasible(plan, 3.0, 14.5, 0.5)
    # the loop first swings away from the next lane (to the right here)
    assert plan.poses[:, 1].min() < -0.5


def test_adjacent_lane_shallow_headland_reverses():
    plan = plan_turn(G, 3.0, 8.0, 0.8)
    assert plan.kind == "k_turn"
    assert any(s.direction < 0 for s in plan.segments)
    assert "headland" in plan.reasons["omega"]
    assert_feasible(plan, 3.0, 8.0, 0.8)


def test_skip_row_u_turn():
    plan = plan_turn(G, 9.0, 10.0, 1.2)
    assert plan.kind == "u_turn"
    assert all(s.direction > 0 for s in plan.segments)
    assert_feasible(plan, 9.0, 10.0, 1.2)


def test_skip_one_lane_needs_no_reversing_in_a_deep_headland():
    plan = plan_turn(G, 6.0, 10.0, 0.8)
    assert plan.kind in ("omega", "u_turn")
    assert all(s.direction > 0 for s in plan.segments)
    assert_feasible(plan, 6.0, 10.0, 0.8)


@pytest.mark.parametrize("offset,depth,speed", [(3.0, 14.5, 0.5), (3.0, 8.0, 0.8),
                                                (9.0, 10.0, 1.2)])
def test_right_turns_mirror_left_ones(offset, depth, speed):
    left = plan_turn(G, offset, depth, speed)
    right = plan_turn(G, -offset, depth, speed)
    assert right.kind == left.kind
    assert_feasible(right, -offset, depth, speed)
    assert right.poses[:, 1] == pytest.approx(-left.poses[:, 1], abs=1e-4)
    assert right.duration_s == pytest.approx(left.duration_s, rel=1e-3)


def test_faster_turns_need_longer_clothoids():
    slow = plan_turn(G, 3.0, 8.0, 0.5)
    fast = plan_turn(G, 3.0, 8.0, 1.2)
    ramp = [s.length for s in slow.segments if s.k0 != s.k1]
    ramp_fast = [s.length for s in fast.segments if s.k0 != s.k1]
    assert max(ramp_fast) > 2.0 * max(ramp)


def test_preferred_kind_is_taken_when_it_fits():
    plan = plan_turn(G, 3.0, 14.5, 0.5, prefer="k_turn")
    assert plan.kind == "k_turn"
    assert plan.reasons["omega"] == "k_turn preferred"


def test_no_reversing_allowed_in_a_shallow_headland_is_infeasible():
    with pytest.raises(TurnInfeasible) as err:
        plan_turn(G, 3.0, 8.0, 0.8, kinds=("u_turn", "omega"))
    assert "omega" in str(err.value) and "u_turn" in str(err.value)


def test_too_shallow_a_headland_is_a_clear_error():
    with pytest.raises(TurnInfeasible) as err:
        plan_turn(G, 3.0, 5.0, 0.8)
    msg = str(err.value)
    assert msg.startswith("no turn fits a 5.0 m headland for a +3.0 m offset")
    for kind in KINDS:
        assert kind + ":" in msg


@pytest.mark.parametrize("kwargs,word", [
    ({"offset": 0.0}, "offset"), ({"offset": float("nan")}, "offset"),
    ({"depth": -1.0}, "depth"), ({"speed": 0.0}, "speed"),
    ({"kinds": ("bulb",)}, "kind"),
])
def test_bad_arguments(kwargs, word):
    args = {"offset": 3.0, "depth": 8.0, "speed": 0.8}
    args.update(kwargs)
    kinds = args.pop("kinds", KINDS)
    with pytest.raises(ValueError) as err:
        plan_turn(G, args["offset"], args["depth"], args["speed"], kinds=kinds)
    assert word in str(err.value)
    assert not isinstance(err.value, TurnInfeasible)


def test_why_names_the_kind_and_the_others():
    plan = plan_turn(G, 3.0, 8.0, 0.8)
    assert plan.why.startswith("k_turn, ")
    assert "omega:" in plan.why and "u_turn:" in plan.why


def test_geometry_from_the_tractor_file(tractor_yaml):
    from orchard_tractor import load_tractor
    g = TurnGeometry.from_tractor(load_tractor(tractor_yaml), 3.0)
    assert g == G
