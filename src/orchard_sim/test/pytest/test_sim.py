# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The simulator's referee: collisions, leaving the lane, goal, cmd timeout."""
import numpy as np
import pytest

from orchard_sim.sim import Simulator
from orchard_tractor import laser_on_base, parse_laser_in_antenna
from orchard_sim.world import parse_world


def make(raw, cfg, calibration):
    return Simulator(parse_world(raw), cfg, laser_on_base(cfg, parse_laser_in_antenna(calibration)))


def run(sim, seconds, v, omega=0.0, dt=0.005):
    for i in range(int(round(seconds / dt))):
        if i % 20 == 0:       # 10 Hz commands
            sim.command(v, omega)
        sim.step(dt)


def test_straight_run_reaches_goal(raw_world, tractor_cfg, calibration):
    sim = make(raw_world, tractor_cfg, calibration)
    run(sim, 20.0, 1.0)
    s = sim.status()
    assert s.goal_reached and not s.collision and not s.left_lane
    assert s.along_lane_m > 15.0
    assert s.lateral_error_m == pytest.approx(0.0, abs=1e-9)


def test_obstacle_collision_freezes(raw_world, tractor_cfg, calibration):
    raw_world["obstacles"] = [{"x": 8.0, "y": 0.3, "radius": 0.3}]
    sim = make(raw_world, tractor_cfg, calibration)
    run(sim, 20.0, 1.0)
    s = sim.status()
    assert s.collision and not s.goal_reached
    # Stopped where the bumper met the obstacle: front at 8 - 0.3.
    assert sim.tractor.x + tractor_cfg.footprint.front == pytest.approx(7.7, abs=0.02)


def test_obstacle_appears_later(raw_world, tractor_cfg, calibration):
    raw_world["obstacles"] = [{"x": 1.0, "y": 0.0, "radius": 0.3, "appear_at_s": 30.0}]
    sim = make(raw_world, tractor_cfg, calibration)
    run(sim, 20.0, 1.0)
    assert sim.status().goal_reached and not sim.collision


def test_turning_out_hits_trunk_or_leaves_lane(raw_world, tractor_cfg, calibration):
    sim = make(raw_world, tractor_cfg, calibration)
    run(sim, 6.0, 1.0, omega=0.15)
    s = sim.status()
    assert s.collision or s.left_lane
    assert s.heading_error_rad < 0.0          # yawed left: rows turn right
    assert s.lateral_error_m < 0.0            # moved left: centreline to the right


def test_leaving_lane_without_trees(tractor_cfg, calibration):
    # Trees only far ahead: the row lines still bound the lane here.
    raw = {"rows": [{"start": [20.0, 1.5], "end": [21.0, 1.5], "tree_spacing": 1.0,
                     "trunk_radius": 0.1},
                    {"start": [20.0, -1.5], "end": [21.0, -1.5], "tree_spacing": 1.0,
                     "trunk_radius": 0.1}],
           "start_pose": [0.0, -0.65, 0.0], "goal_along_lane": 100.0}
    sim = make(raw, tractor_cfg, calibration)
    sim.step(0.005)
    assert not sim.left_lane            # corner at -1.45
    raw["start_pose"] = [0.0, -0.75, 0.0]
    sim = make(raw, tractor_cfg, calibration)
    sim.step(0.005)
    assert sim.left_lane and not sim.collision


def test_stale_cmd_stops(raw_world, tractor_cfg, calibration):
    sim = make(raw_world, tractor_cfg, calibration)
    run(sim, 3.0, 1.0)
    sim.command(1.0, 0.0)
    assert sim.tractor.v == pytest.approx(1.0)
    for _ in range(int(0.49 / 0.005)):
        sim.step(0.005)
    assert sim.tractor.v == pytest.approx(1.0)     # held for 0.5 s
    for _ in range(int(0.2 / 0.005)):
        sim.step(0.005)
    assert sim.cmd_stale() and sim.tractor.v < 1.0
    for _ in range(int(2.0 / 0.005)):
        sim.step(0.005)
    assert sim.tractor.v == 0.0


def test_no_cmd_no_motion(raw_world, tractor_cfg, calibration):
    sim = make(raw_world, tractor_cfg, calibration)
    for _ in range(200):
        sim.step(0.005)
    assert sim.tractor.x == raw_world["start_pose"][0]


def test_scan_sees_rows_symmetrically(raw_world, tractor_cfg, calibration):
    raw_world["scanner"] = {"noise_std": 0.0}
    cal = {"laser_in_antenna": {"x": 2.57, "y": 0.0, "z": -1.7, "yaw_deg": 0.0}}
    sim = make(raw_world, tractor_cfg, cal)
    r = sim.scan()
    a = sim.angles
    assert len(r) == 181
    # Straight left / right of the scanner (laser at x = 0.87 between trees
    # at x = 0 and 1): beams at +-90 deg pass between trunks or hit one.
    finite = np.isfinite(r)
    pts_y = np.where(finite, r, 0.0) * np.sin(a)
    left = finite & (a > 0.2)
    right = finite & (a < -0.2)
    assert np.all(np.abs(pts_y[left] - 1.5) < 0.09)
    assert np.all(np.abs(pts_y[right] + 1.5) < 0.09)
    assert abs(left.sum() - right.sum()) <= 2


def test_unreadable_obstacle_reads_nan(raw_world, tractor_cfg, calibration):
    """Beams whose first hit is an unreadable obstacle read NaN; the rest are
    unchanged, and a normal obstacle in front of it still ranges."""
    raw_world["scanner"] = {"noise_std": 0.0}
    raw_world["obstacles"] = [{"x": 9.0, "y": 0.0, "radius": 0.3, "surface": "unreadable"}]
    sim = make(raw_world, tractor_cfg, calibration)
    r = sim.scan()
    del raw_world["obstacles"][0]["surface"]
    plain = make(raw_world, tractor_cfg, calibration).scan()
    hidden = np.isnan(r)
    assert hidden.sum() >= 3
    assert np.all(np.isfinite(plain[hidden]))          # those beams hit the obstacle
    assert np.array_equal(r[~hidden], plain[~hidden])
    raw_world["obstacles"] = [{"x": 9.0, "y": 0.0, "radius": 0.3, "surface": "unreadable"},
                              {"x": 6.0, "y": 0.0, "radius": 0.3}]
    both = make(raw_world, tractor_cfg, calibration).scan()
    assert not np.isnan(both[np.argmin(np.abs(sim.angles))])


def test_bad_obstacle_surface_names_the_key(raw_world):
    from orchard_sim.world import WorldError
    raw_world["obstacles"] = [{"x": 9.0, "y": 0.0, "radius": 0.3, "surface": "shiny"}]
    with pytest.raises(WorldError, match=r"obstacles\[0\]\.surface"):
        parse_world(raw_world)


def test_weeds_under_the_bumper_are_pressed_down(raw_world, tractor_cfg, calibration):
    # The scanner sits behind the front bumper: a weed the footprint reaches
    # is pressed down before the scanner could pass through it.
    raw_world["clutter"] = {"density_per_m2": 2.0, "radius": 0.01, "radius_max": 0.05}
    raw_world["seed"] = 3
    sim = make(raw_world, tractor_cfg, calibration)
    weeds = sim.scene.clutter
    # weeds on the laser's own path, which it would cross standing
    on_path = np.abs(weeds[:, 1] - sim.cast_mount.y) < weeds[:, 2]
    assert on_path.sum() >= 2
    nearest = np.inf
    for i in range(int(round(15.0 / 0.005))):
        if i % 20 == 0:
            sim.command(1.0, 0.0)
        sim.step(0.005)
        if i % 10 == 0:
            nearest = min(nearest, float(np.nanmin(sim.scan())))
    assert not sim.collision
    # pressed: every weed the swath touched, none beside it
    fp = tractor_cfg.footprint
    swept = ((np.abs(weeds[:, 1]) <= fp.half_width + weeds[:, 2])
             & (weeds[:, 0] < sim.tractor.x + fp.front)
             & (weeds[:, 0] > -2.0 - fp.rear - weeds[:, 2]))
    assert np.array_equal(sim.weeds_down, swept)
    assert sim.weeds_down[on_path].any()
    # nothing nearer than the bumper's lead over the scanner, less a weed's size
    assert nearest > fp.front - sim.cast_mount.x - 0.1
