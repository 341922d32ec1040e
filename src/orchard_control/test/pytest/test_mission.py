# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Block missions in closed loop: Mission + guided Supervisor + a kinematic tractor."""

import math

import numpy as np

import pytest

from orchard_control.mission import (Mission, MissionParams, Phase, compose, inverse,
                                     wide_clusters)
from orchard_control.turn_planner import TurnInfeasible

from block_sim import G, BlockSim


def check_block(sim, kinds):
    m = sim.mission
    s = m.summary()
    assert m.phase == Phase.DONE, (m.phase, m.reason, m.detail)
    assert s["lanes_completed"] == s["lanes_planned"] == len(m.lanes)
    assert [t["kind"] for t in s["turns"]] == kinds
    far, near, closest = sim.footprint_extent()
    # inside the headland at both ends, never touching a tree
    assert far <= sim.headland and near <= sim.headland
    assert closest > 0.05
    for t, plan in zip(s["turns"], sim.plans):
        assert t["duration_s"] <= 1.5 * t["planned_s"]
    # the tractor's deepest point within the plan's envelope plus 0.5 m
    deepest = max(far, near)
    assert deepest <= max(p.max_excursion_m for p in sim.plans) + 0.5
    assert sim.sup.reason == "hold" and sim.sup.speed == 0.0


def test_three_adjacent_lanes_with_omega_turns():
    sim = BlockSim(lanes=(0, 1, 2), headland=14.5, speed=0.5)
    sim.run()
    check_block(sim, ["omega", "omega"])


def test_shallow_headland_turns_with_reversing():
    sim = BlockSim(lanes=(0, 1, 2, 3), n_rows=5, headland=8.0, speed=0.8)
    sim.run()
    check_block(sim, ["k_turn"] * 3)
    assert sim.min_v < -0.3         # it reversed


def test_skip_lanes_u_turn_then_omega():
    sim = BlockSim(lanes=(0, 3, 1), n_rows=5, headland=10.0, speed=0.8)
    sim.run()
    check_block(sim, ["u_turn", "omega"])


def test_an_infeasible_turn_refuses_the_mission():
    sim = BlockSim(lanes=(0, 1), headland=14.5)
    m = Mission(sim.block, G, MissionParams(speed=0.8))
    with pytest.raises(TurnInfeasible) as err:
        m.start(0.0, lanes=[0, 1], kinds=("u_turn",))
    assert str(err.value).startswith("turn from lane 0 to lane 1: no turn fits")
    assert m.phase == Phase.IDLE
    g, _ = m.step(1.0)
    assert g.mode == "hold"


def test_an_obstacle_on_the_headland_stops_the_turn():
    plan = BlockSim(lanes=(0, 1), headland=14.5, speed=0.5).plans[0]
    # a 0.4 m post on the omega's loop, far out on the headland; the turn
    # frame's origin is lane 0's centreline (y 1.5) at the row ends (x 30)
    x, y = plan.poses[int(0.55 * len(plan.poses)), :2]
    assert x > 8.0
    sim = BlockSim(lanes=(0, 1), headland=14.5, speed=0.5,
                   obstacles=[(30.0 + x, 1.5 + y, 0.2)])
    sim.run(limit_s=200.0)
    assert sim.hits == 0
    assert sim.mission.phase == Phase.TURN
    assert sim.sup.reason == "obstacle" and sim.sup.speed == 0.0 and abs(sim.v) < 1e-6
    # stopped short of it, with the stop margin
    assert sim.mission.obstacle_distance >= 0.9


def test_weeds_on_the_headland_do_not_stop_the_turn():
    plan = BlockSim(lanes=(0, 1), headland=14.5, speed=0.5).plans[0]
    # tufts of three 2 cm weeds, 0.25 m apart, every few metres along the
    # omega's loop: driven over, as in a lane
    weeds = [(30.0 + x + dx, 1.5 + y + dy, 0.02) for x, y in plan.poses[::40, :2] if x > 1.0
             for dx, dy in ((0.0, 0.0), (0.25, 0.0), (0.0, 0.25))]
    assert len(weeds) >= 15
    for min_width, stops in ((0.12, False), (0.0, True)):
        sim = BlockSim(lanes=(0, 1), headland=14.5, speed=0.5, obstacle_min_width=min_width)
        sim.obstacles = np.array(weeds, dtype=float)
        m = sim.run(limit_s=300.0)
        if stops:
            # every return counted: the tufts fill the cells and stop it
            assert sim.sup.reason == "obstacle" and m.phase == Phase.TURN
        else:
            assert m.phase == Phase.DONE and m.lanes_completed == 2


def test_wide_clusters_keep_posts_and_drop_weeds():
    ang = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 9)
    post = np.column_stack([5.0 + 0.2 * np.cos(ang), 0.2 * np.sin(ang)])
    weed = np.column_stack([3.0 + 0.02 * np.cos(ang), 1.0 + 0.02 * np.sin(ang)])
    lone = np.array([[2.0, -1.0]])
    pts = np.vstack([lone, weed, post, lone + 1.0])
    kept = wide_clusters(pts, 0.15, 0.12)
    np.testing.assert_array_equal(kept, post)
    assert len(wide_clusters(np.zeros((0, 2)), 0.15, 0.12)) == 0
    assert len(wide_clusters(lone, 0.15, 0.12)) == 0


def test_lane_not_confirmed_after_the_turn_stops_with_lane_not_found():
    sim = BlockSim(lanes=(0, 1), headland=14.5, speed=0.5)
    real = sim.estimate

    def blind_after_first_lane():
        if sim.mission.phase in (Phase.TURN, Phase.ACQUIRE):
            return False, 0.0, 0.0, 0.0, float("nan")
        return real()

    sim.estimate = blind_after_first_lane
    m = sim.run(limit_s=300.0)
    assert m.phase == Phase.FAILED and m.reason == "lane_not_found"
    assert sim.sup.reason == "lane_not_found" and sim.sup.speed == 0.0
    assert m.lanes_completed == 1


def test_pause_and_resume_in_a_turn():
    sim = BlockSim(lanes=(0, 1), headland=8.0, speed=0.8)
    paused = {}

    def pause_mid_turn(s):
        m = s.mission
        if m.phase == Phase.TURN and "at" not in paused and m.last_cmd is not None \
                and m.last_cmd.remaining_m < 10.0:
            assert m.pause()[0]
            paused["at"] = s.t
        if "at" in paused and "resumed" not in paused and s.t > paused["at"] + 5.0:
            paused["speed"] = abs(s.v)
            paused["reason"] = str(s.sup.reason)
            assert m.resume()[0]
            paused["resumed"] = s.t

    sim.run(on_cycle=pause_mid_turn)
    assert paused["speed"] < 1e-6 and paused["reason"] == "hold"
    check_block(sim, ["k_turn"])


def test_cancel_holds_the_tractor():
    sim = BlockSim(lanes=(0, 1), headland=8.0, speed=0.8)

    def cancel_in_turn(s):
        if s.mission.phase == Phase.TURN and s.mission.last_cmd is not None:
            s.mission.cancel()

    m = sim.run(on_cycle=cancel_in_turn)
    assert m.phase == Phase.CANCELLED and m.reason == "cancelled"
    assert sim.sup.reason == "hold" and abs(sim.v) < 1e-6
    assert m.lanes_completed == 1


def test_lost_odometry_in_a_turn_is_a_stale_stop():
    sim = BlockSim(lanes=(0, 1), headland=8.0, speed=0.8)
    real = sim.sup.set_odometry

    def no_odometry_in_turn(v, t):
        if sim.mission.phase != Phase.TURN:
            real(v, t)

    sim.sup.set_odometry = no_odometry_in_turn
    sim.run(limit_s=120.0)
    assert sim.sup.reason == "stale" and "odometry" in sim.sup.detail
    assert abs(sim.v) < 1e-6


def test_se2_helpers():
    a = (1.0, 2.0, 0.5)
    b = (0.3, -0.2, 1.0)
    back = compose(inverse(a), compose(a, b))
    assert back == pytest.approx(b)
    assert compose(a, inverse(a)) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


@pytest.mark.parametrize("bad", [{"speed": 0.0}, {"confirm_count": 0}, {"curvature_use": 1.2},
                                 {"anchor_count": 2.5}, {"turn_start": float("nan")}])
def test_bad_mission_params(bad):
    with pytest.raises(ValueError) as err:
        MissionParams(**bad)
    assert next(iter(bad)) in str(err.value)


def test_feedback_names_lane_and_phase():
    sim = BlockSim(lanes=(0, 1), headland=8.0, speed=0.8)
    seen = set()

    def watch(s):
        fb = s.mission._feedback()
        seen.add((str(fb.phase), fb.lane, fb.turn_kind))

    sim.run(on_cycle=watch)
    assert ("row", 0, "") in seen and ("turn", 0, "k_turn") in seen and ("row", 1, "") in seen
    assert math.isnan(Mission(sim.block, G).step(0.0)[1].remaining_m)


def test_package_defaults_file_holds_the_mission_defaults():
    """config/block_mission.yaml states MissionParams' own defaults (and the
    README's table is checked against the file in tests/)."""
    import os

    import yaml
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config",
                        "block_mission.yaml")
    with open(path) as f:
        loaded = yaml.safe_load(f)
    core = MissionParams()
    node_only = {"rate": 10.0, "odom_frame": "odom", "base_frame": "base_link"}
    for name, value in loaded.items():
        if name in node_only:
            assert value == node_only[name], name
        else:
            assert getattr(core, name) == pytest.approx(value), name
    assert set(loaded) - set(node_only) == set(MissionParams.__dataclass_fields__)
