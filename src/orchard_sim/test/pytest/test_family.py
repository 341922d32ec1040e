# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Procedural orchards: the default family draws valid, varied, reproducible lanes."""

import copy
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import PKG
from orchard_sim.family import (FamilyError, OBSTACLE_KINDS, draw_world, load_family,
                                parse_family)
from orchard_sim.world import Lane, build_scene, load_world, parse_world

DEFAULT = os.path.join(PKG, "families", "default.yaml")
SEEDS = range(200)


@pytest.fixture(scope="module")
def family():
    return load_family(DEFAULT)


@pytest.fixture(scope="module")
def drawn(family):
    return [draw_world(family, s) for s in SEEDS]


def raw_family():
    with open(DEFAULT) as f:
        return yaml.safe_load(f)


def test_every_seed_is_a_valid_world(drawn):
    for seed, (world, _) in zip(SEEDS, drawn):
        spec = parse_world(copy.deepcopy(world), name="seed %d" % seed)
        assert build_scene(spec).trunks.shape[0] > 5, seed


def test_same_seed_same_world(family):
    assert draw_world(family, 17) == draw_world(family, 17)
    assert draw_world(family, 17)[0] != draw_world(family, 18)[0]


def test_the_family_covers_its_ranges(drawn):
    info = [i for _, i in drawn]
    widths = [i["lane_width_m"] for i in info]
    spacing = [i["tree_spacing_m"] for i in info]
    trunks = [i["trunk_radius_m"] for i in info]
    headings = [i["heading_deg"] for i in info]
    assert min(widths) < 2.6 and max(widths) > 4.8
    assert min(spacing) < 0.7 and max(spacing) > 2.8
    assert min(trunks) < 0.05 and max(trunks) > 0.18
    assert min(headings) < -150 and max(headings) > 150
    canopies = [i["canopy_radius_m"] for i in info]
    assert sum(c == 0.0 for c in canopies) >= 40            # young trees
    assert max(canopies) > 0.9                               # wide crowns
    hedges = sum(c > 0 and c >= 0.5 * s for c, s in zip(canopies, spacing))
    assert hedges >= 10                                      # crowns that touch
    at_goal = sum(i["rows_end_at_goal"] for i in info)
    assert 70 <= at_goal <= 130
    worlds = [w for w, _ in drawn]
    resolutions = {w["scanner"]["resolution_deg"] for w in worlds}
    assert resolutions == {1.0, 0.5, 0.25}
    noise = [w["scanner"]["noise_std"] for w in worlds]
    assert min(noise) < 0.015 and max(noise) > 0.035
    weeds = [w.get("clutter", {}).get("density_per_m2", 0.0) for w in worlds]
    assert max(weeds) > 0.18 and sum(d == 0.0 for d in weeds) < 20
    gaps = [len(r.get("missing", [])) for w in worlds for r in w["rows"]]
    assert sum(gaps) > 100


def test_start_pose_within_the_family(drawn):
    for world, _ in drawn:
        spec = parse_world(copy.deepcopy(world))
        lane = Lane(spec)
        x, y, yaw_deg = spec.start_pose
        lat, head, along = lane.truth(x, y, math.radians(yaw_deg))
        assert -3.0 - 1e-3 <= along <= 1e-3
        assert abs(lat) <= 0.4 + 1e-3
        assert abs(math.degrees(head)) <= 8.0 + 1e-3


def test_canopies_leave_the_swath_free(family, drawn):
    # swath_clearance_m off a centred swath, for crowns jittered 2 sigma in
    half = family["swath.half_width_m"]
    clear = family["canopy.swath_clearance_m"]
    for world, info in drawn:
        c = info["canopy_radius_m"]
        jitter = world["rows"][0]["position_jitter"]
        assert c == 0.0 or 0.5 * info["lane_width_m"] - c - 2.0 * jitter >= half + clear - 1e-3


def test_start_footprint_inside_the_lane(family, drawn, tmp_path):
    from orchard_sim.sim import Simulator
    from orchard_tractor import PlanarPose, load_tractor
    tractor = load_tractor(os.path.join(PKG, "test", "data", "tractor.yaml"))
    assert tractor.footprint.half_width == family["swath.half_width_m"]
    for seed, (world, _) in zip(SEEDS, drawn):
        sim = Simulator(parse_world(copy.deepcopy(world)), tractor, PlanarPose(2.87, 0, 0.7))
        sim.step(0.005)
        assert not sim.left_lane and not sim.collision, seed


def _footprint_clearance(spec, scene, front, rear, half):
    """m, the least distance from the start pose's footprint rectangle to a
    trunk or crown circle of the scene (negative: they overlap)."""
    x, y, yaw_deg = spec.start_pose
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    circles = np.vstack([scene.trunks, scene.canopies])
    # circle centres in the footprint's frame, then the distance to the box
    dx, dy = circles[:, 0] - x, circles[:, 1] - y
    fx, fy = c * dx + s * dy, -s * dx + c * dy
    ox = np.maximum(np.maximum(-rear - fx, fx - front), 0.0)
    oy = np.maximum(np.abs(fy) - half, 0.0)
    return float(np.min(np.hypot(ox, oy) - circles[:, 2]))


def test_the_start_footprint_keeps_off_the_crowns(family, drawn):
    # A tractor parked against a crown cannot drive off without touching it;
    # the start keeps its footprint clear of every trunk and crown (the
    # jitter is drawn per tree, so the clearance is at least 0, not margin_m).
    worst = []
    for seed, (world, info) in zip(SEEDS, drawn):
        spec = parse_world(copy.deepcopy(world))
        scene = build_scene(spec)
        clear = _footprint_clearance(spec, scene, family["swath.front_m"], family["swath.rear_m"],
                                     family["swath.half_width_m"])
        worst.append((clear, seed))
    assert min(worst)[0] >= 0.0, min(worst)
    # and the family has many lanes of wide crowns to show it on
    assert sum(1 for _, i in drawn if i["canopy_radius_m"] > 0.5) > 20


def test_facing_gaps_never_both_longer_than_the_limit(family, drawn):
    limit = family["gaps.both_sides_max_m"]
    for world, _ in drawn:
        left = world["rows"][0].get("missing", [])
        right = world["rows"][1].get("missing", [])
        for a, b in left:
            for c, d in right:
                assert min(b, d) - max(a, c) <= limit + 1e-3


def test_obstacle_when_asked(family):
    for seed in range(40):
        world, info = draw_world(family, seed, obstacle=True)
        assert info["obstacle"] in OBSTACLE_KINDS
        (o,) = world["obstacles"]
        spec = parse_world(copy.deepcopy(world))
        lat, _, along = Lane(spec).truth(o["x"], o["y"], 0.0)
        assert abs(lat) <= 0.3 + 1e-6
        assert along <= spec.goal_along_lane - 2.0 + 1e-3
        assert "obstacles" not in draw_world(family, seed, obstacle=False)[0]


@pytest.mark.parametrize("mutate, key", [
    (lambda f: f.pop("lane_width_m"), "lane_width_m: required key is missing"),
    (lambda f: f.update(lane_width_m=[3.0, 2.5]), "lane_width_m: hi must be >= lo"),
    (lambda f: f.update(lane_width_m=[1.0, 3.0]), "lane_width_m: must lie within"),
    (lambda f: f.update(lane_width_m=[2.25, 3.0]), "lane_width_m: lanes narrower than"),
    (lambda f: f.pop("swath"), "swath: must be a mapping"),
    (lambda f: f.update(bogus=1), "bogus: unknown key"),
    (lambda f: f["canopy"].update(colour=1), "canopy.colour: unknown key"),
    (lambda f: f["scanner"].update(resolution_deg={"choices": [2.0]}),
     "scanner.resolution_deg: choices must be"),
    (lambda f: f["obstacles"].update(kinds={"choices": ["cow"]}), "obstacles.kinds: choices"),
    (lambda f: f["gaps"].update(both_sides_prob=1.5), "gaps.both_sides_prob: must lie within"),
    (lambda f: f.update(heading_deg="north"), "heading_deg: must be a range"),
])
def test_bad_family_names_the_key(mutate, key):
    raw = raw_family()
    mutate(raw)
    with pytest.raises(FamilyError) as err:
        parse_family(raw)
    assert str(err.value).startswith(key)


def test_make_world_writes_a_loadable_world(tmp_path):
    out = tmp_path / "w.yaml"
    script = os.path.join(PKG, "scripts", "make_world")
    p = subprocess.run([sys.executable, script, "--family", DEFAULT, "--seed", "5", "--out",
                        str(out), "--obstacle"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    assert text.startswith("# Generated by `rosrun orchard_sim make_world")
    w = load_world(str(out))
    assert len(w.obstacles) == 1 and len(w.rows) == 2
    bad = subprocess.run([sys.executable, script, "--family", str(tmp_path / "none.yaml"),
                          "--seed", "1", "--out", str(out)], capture_output=True, text=True)
    assert bad.returncode == 2 and "cannot read" in bad.stderr


def test_weeds_of_several_sizes(family):
    world, _ = next((w, i) for w, i in (draw_world(family, s) for s in SEEDS)
                    if w.get("clutter", {}).get("density_per_m2", 0) > 0.1)
    radii = build_scene(parse_world(copy.deepcopy(world))).clutter[:, 2]
    c = world["clutter"]
    assert len(radii) > 20
    assert radii.min() >= c["radius"] - 1e-9 and radii.max() <= c["radius_max"] + 1e-9
    assert np.ptp(radii) > 0.5 * (c["radius_max"] - c["radius"])


def test_no_two_weeds_touch(drawn):
    # Two weeds that touch are one object as wide as both: a 0.14 m clump at
    # scan height is as wide as a leg, and the stack stops for it. Each weed
    # stays a plant of its own size, WEED_GAP_M clear of every other.
    from orchard_sim.world import WEED_GAP_M
    weedy = 0
    for world, _ in drawn:
        weeds = build_scene(parse_world(copy.deepcopy(world))).clutter
        if len(weeds) < 2:
            continue
        weedy += 1
        d = np.hypot(weeds[:, None, 0] - weeds[None, :, 0], weeds[:, None, 1] - weeds[None, :, 1])
        gap = d - weeds[:, None, 2] - weeds[None, :, 2]
        np.fill_diagonal(gap, np.inf)
        assert gap.min() >= WEED_GAP_M - 1e-9, world["seed"]
    assert weedy > 100


def test_the_goal_is_placed_from_the_last_trunk(drawn):
    # The stack stops base_link row_end_offset (0.5 m) past the last trunk it
    # saw; a goal placed from the row's nominal length instead could lie up to
    # a tree spacing past that trunk, beyond that stop.
    from orchard_sim.family import ROW_END_GOAL_M
    at_goal = beyond = 0
    for seed, (world, info) in zip(SEEDS, drawn):
        spec = parse_world(copy.deepcopy(world), name="seed %d" % seed)
        lane = Lane(spec)
        # the last trunk of either row, along the lane
        tr = build_scene(spec).trunks
        last = max(lane.to_lane(tr[:, 0], tr[:, 1])[0])
        jitter = 4.0 * world["rows"][0]["position_jitter"] + 1e-3
        if info["rows_end_at_goal"]:
            at_goal += 1
            assert abs(last - ROW_END_GOAL_M - spec.goal_along_lane) <= jitter, seed
        elif spec.goal_along_lane > 0.5 * info["row_length_m"] + 1e-3:
            beyond += 1
            assert last - spec.goal_along_lane >= 5.0 - jitter, seed
    assert at_goal >= 70 and beyond >= 50
