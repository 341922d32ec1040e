# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""World file validation, scene generation and the lane frame."""
import glob
import math
import os

import numpy as np
import pytest

from conftest import PKG
from orchard_sim.world import (Lane, WorldError, build_scene, load_world, parse_world,
                               trunk_positions)


def expect_error(raw, text):
    with pytest.raises(WorldError) as e:
        parse_world(raw)
    assert str(e.value) == text or str(e.value).startswith(text), str(e.value)
    # One line, naming the key.
    assert "\n" not in str(e.value)


def test_valid_world_defaults(raw_world):
    w = parse_world(raw_world)
    assert len(w.rows) == 2
    assert w.scanner.resolution_deg == 1.0
    assert w.scanner.max_range == pytest.approx(81.83)
    assert w.seed == 0 and w.obstacles == [] and w.specified_segment is None


def test_negative_trunk_radius(raw_world):
    raw_world["rows"][1]["trunk_radius"] = -0.1
    expect_error(raw_world, "rows[1].trunk_radius: must be >= 0, got -0.1")


def test_unknown_top_level_key(raw_world):
    raw_world["trees"] = []
    expect_error(raw_world, "trees: unknown key")


def test_unknown_row_key(raw_world):
    raw_world["rows"][0]["spacing"] = 1.0
    expect_error(raw_world, "rows[0].spacing: unknown key")


def test_unknown_scanner_key(raw_world):
    raw_world["scanner"] = {"noise": 0.1}
    expect_error(raw_world, "scanner.noise: unknown key")


def test_missing_rows(raw_world):
    del raw_world["rows"]
    expect_error(raw_world, "rows: required key is missing")


def test_empty_rows(raw_world):
    raw_world["rows"] = []
    expect_error(raw_world, "rows: must be a non-empty list")


def test_missing_row_key(raw_world):
    del raw_world["rows"][1]["end"]
    expect_error(raw_world, "rows[1].end: required key is missing")


def test_missing_goal(raw_world):
    del raw_world["goal_along_lane"]
    expect_error(raw_world, "goal_along_lane: required key is missing")


def test_bad_values_named(raw_world):
    cases = [
        (("rows", 0, "tree_spacing"), 0.0, "rows[0].tree_spacing: must be > 0, got 0"),
        (("rows", 0, "start"), [1.0], "rows[0].start: must be a list of 2 numbers"),
        (("rows", 1, "canopy_radius"), -1, "rows[1].canopy_radius: must be >= 0, got -1"),
        (("rows", 0, "position_jitter"), "a", "rows[0].position_jitter: must be a number"),
        (("rows", 0, "missing"), [[5.0, 3.0]], "rows[0].missing[0]: end must be > start"),
        (("start_pose",), [0, 0], "start_pose: must be a list of 3 numbers"),
        (("specified_segment",), [11.0, 5.0], "specified_segment: end must be > start"),
        (("scanner",), {"resolution_deg": 2.0}, "scanner.resolution_deg: must be one of"),
        (("scanner",), {"range_mode": "30m"}, "scanner.range_mode: must be one of"),
        (("scanner",), {"noise_std": -0.01}, "scanner.noise_std: must be >= 0"),
        (("clutter",), {"density_per_m2": -1.0}, "clutter.density_per_m2: must be >= 0"),
        (("obstacles",), [{"x": 1, "y": 0, "radius": -0.3}],
         "obstacles[0].radius: must be > 0, got -0.3"),
        (("obstacles",), [{"x": 1, "y": 0}], "obstacles[0].radius: required key is missing"),
        (("obstacles",), [{"x": 1, "y": 0, "radius": 0.3, "appear": 1}],
         "obstacles[0].appear: unknown key"),
        (("seed",), -3, "seed: must be an integer >= 0"),
    ]
    for path, value, text in cases:
        raw = __import__("conftest").world_dict()
        cur = raw
        for p in path[:-1]:
            cur = cur[p]
        cur[path[-1]] = value
        expect_error(raw, text)


def test_non_parallel_rows(raw_world):
    raw_world["rows"][1]["end"] = [20.0, 3.0]
    expect_error(raw_world, "rows[1]: must be parallel to rows[0]")


def test_load_world_file_errors(tmp_path):
    p = tmp_path / "w.yaml"
    p.write_text("rows: [\n")
    with pytest.raises(WorldError, match="not valid YAML"):
        load_world(str(p))
    with pytest.raises(WorldError, match="cannot read"):
        load_world(str(tmp_path / "none.yaml"))


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(PKG, "worlds", "*.yaml"))))
def test_shipped_worlds_load(path):
    w = load_world(path)
    assert build_scene(w).trunks.shape[0] > 10


def test_trunks_gaps_and_spacing(raw_world):
    raw_world["rows"][0]["missing"] = [[4.5, 7.5]]
    w = parse_world(raw_world)
    d = trunk_positions(w.rows[0])
    assert list(d) == [0, 1, 2, 3, 4, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
    scene = build_scene(w)
    assert scene.trunks.shape == (18 + 21, 3)
    assert np.allclose(scene.trunks[:18, 1], 1.5)
    assert scene.canopies.shape == (0, 3)


def test_jitter_is_seeded(raw_world):
    raw_world["rows"][0]["position_jitter"] = 0.05
    raw_world["seed"] = 5
    a = build_scene(parse_world(raw_world)).trunks
    b = build_scene(parse_world(raw_world)).trunks
    assert np.array_equal(a, b)
    off = a[:21, 1] - 1.5
    assert 0.02 < off.std() < 0.09
    raw_world["seed"] = 6
    c = build_scene(parse_world(raw_world)).trunks
    assert not np.array_equal(a, c)


def test_clutter_density_and_obstacles(raw_world):
    raw_world["clutter"] = {"density_per_m2": 2.0, "radius": 0.02}
    raw_world["obstacles"] = [{"x": 10.0, "y": 0.0, "radius": 0.3, "appear_at_s": 5.0}]
    raw_world["seed"] = 1
    scene = build_scene(parse_world(raw_world))
    k = scene.clutter.shape[0]
    area = 20.0 * (3.0 - 2 * 0.1)
    assert abs(k - 2.0 * area) < 4 * math.sqrt(2.0 * area)
    assert np.all(np.abs(scene.clutter[:, 1]) < 1.5 - 0.08)
    assert len(scene.visible_circles(4.9)) == 42 + k
    assert len(scene.visible_circles(5.0)) == 42 + k + 1
    assert len(scene.solid_circles(5.0)) == 43
    # A clear track along the midline: weeds only along the rows.
    raw_world["clutter"]["clear_width"] = 2.0
    scene = build_scene(parse_world(raw_world))
    k2 = scene.clutter.shape[0]
    area2 = 20.0 * 2 * (1.5 - 0.1 - 1.0)
    assert abs(k2 - 2.0 * area2) < 4 * math.sqrt(2.0 * area2)
    y = np.abs(scene.clutter[:, 1])
    assert np.all((y >= 1.0) & (y <= 1.5 - 0.1))
    assert (scene.clutter[:, 1] > 0).sum() > 0.3 * k2 and (scene.clutter[:, 1] < 0).sum() > 0.3 * k2


def test_lane_truth_signs(raw_world):
    lane = Lane(parse_world(raw_world))
    assert lane.width == pytest.approx(3.0)
    # base_link right of the centreline: the centreline is to its left (+).
    lat, head, s = lane.truth(4.0, -0.3, 0.0)
    assert lat == pytest.approx(0.3) and head == pytest.approx(0.0) and s == pytest.approx(4.0)
    lat, _, _ = lane.truth(4.0, 0.2, 0.0)
    assert lat == pytest.approx(-0.2)
    # Vehicle yawed right (negative yaw): the rows turn left relative to it.
    _, head, _ = lane.truth(0.0, 0.0, math.radians(-5.0))
    assert head == pytest.approx(math.radians(5.0))


def test_lane_along_rotated_rows():
    raw = {"rows": [{"start": [0.0, 0.0], "end": [0.0, 10.0], "tree_spacing": 1.0,
                     "trunk_radius": 0.1},
                    {"start": [3.0, 0.0], "end": [3.0, 10.0], "tree_spacing": 1.0,
                     "trunk_radius": 0.1}],
           "start_pose": [1.5, -1.0, 90.0], "goal_along_lane": 8.0}
    lane = Lane(parse_world(raw))
    lat, head, s = lane.truth(1.0, 4.0, math.radians(90.0))
    # Lane runs along +y with origin (1.5, 0); base_link is 0.5 m to the
    # left of the lane direction, so the centreline is to its right.
    assert s == pytest.approx(4.0)
    assert lat == pytest.approx(-0.5)
    assert head == pytest.approx(0.0, abs=1e-12)
