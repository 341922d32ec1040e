# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The field keys of a world file: terrain, heights, the sensor model, the
true mount; their defaults (flat and ideal) and their errors."""
import math

import numpy as np
import pytest

from orchard_sim.world import WorldError, build_scene, parse_world


def expect_error(raw, text):
    with pytest.raises(WorldError) as e:
        parse_world(raw)
    assert str(e.value).startswith(text), str(e.value)
    assert "\n" not in str(e.value)


def test_absent_field_keys_are_flat_and_ideal(raw_world):
    w = parse_world(raw_world)
    assert w.terrain is None and w.true_mount is None
    assert math.isinf(w.clutter_height)
    r = w.rows[0]
    assert r.trunk_height == math.inf and r.canopy_top == math.inf
    assert r.canopy_bottom == -math.inf
    sc = w.scanner
    assert (sc.dropout_prob, sc.foliage_porosity, sc.beam_width_deg) == (0.0, 0.0, 0.0)
    assert sc.beam_timing == "instant"
    assert not w.needs_3d


@pytest.mark.parametrize("mutate", [
    lambda w: w.update(terrain={}),
    lambda w: w.update(terrain={"slope_deg": {"across": 3.0}}),
    lambda w: w["rows"][0].update(trunk_height=1.0),
    lambda w: w["rows"][1].update(canopy_radius=0.3, canopy_bottom=0.5),
    lambda w: w.update(clutter={"density_per_m2": 0.1, "height": 0.3}),
    lambda w: w.update(obstacles=[{"x": 5, "y": 0, "radius": 0.3, "height": 1.7}]),
    lambda w: w.update(scanner={"beam_width_deg": 0.7}),
    lambda w: w.update(scanner={"foliage_porosity": 0.3}),
    lambda w: w.update(scanner={"beam_timing": "sweep"}),
    lambda w: w.update(true_mount={"x": 2.6, "y": 0.0, "yaw_deg": 0.0, "pitch_deg": 1.0}),
])
def test_keys_that_need_the_3d_cast(raw_world, mutate):
    mutate(raw_world)
    assert parse_world(raw_world).needs_3d


@pytest.mark.parametrize("mutate", [
    lambda w: w.update(scanner={"dropout_prob": 0.1}),
    lambda w: w.update(true_mount={"x": 2.6, "y": 0.05, "yaw_deg": 1.0}),
])
def test_keys_the_planar_cast_keeps(raw_world, mutate):
    mutate(raw_world)
    assert not parse_world(raw_world).needs_3d


def test_field_values(raw_world):
    raw_world["terrain"] = {"slope_deg": {"along": 2.0, "across": -3.0},
                            "roughness": {"amplitude_m": 0.02, "wavelength_m": 1.5}}
    raw_world["rows"][0].update(trunk_height=0.9, canopy_radius=0.4, canopy_bottom=0.6,
                                canopy_top=2.5)
    raw_world["scanner"] = {"dropout_prob": 0.01, "foliage_porosity": 0.3,
                            "beam_width_deg": 0.7, "beam_timing": "sweep"}
    raw_world["true_mount"] = {"x": 2.62, "y": -0.006, "yaw_deg": 3.8, "z": -1.68}
    w = parse_world(raw_world)
    t = w.terrain
    assert (t.slope_along_deg, t.slope_across_deg) == (2.0, -3.0)
    assert (t.roughness_amplitude_m, t.roughness_wavelength_m) == (0.02, 1.5)
    r = w.rows[0]
    assert (r.trunk_height, r.canopy_bottom, r.canopy_top) == (0.9, 0.6, 2.5)
    assert w.scanner.beam_width_deg == 0.7 and w.scanner.beam_timing == "sweep"
    m = w.true_mount
    assert (m.x, m.y, m.yaw_deg, m.z, m.roll_deg, m.pitch_deg) == (2.62, -0.006, 3.8, -1.68,
                                                                   0.0, 0.0)
    scene = build_scene(w)
    n0 = len(scene.trunks) // 2
    assert np.all(scene.trunk_z[:n0] == [-np.inf, 0.9])
    assert np.all(np.isinf(scene.trunk_z[n0:]))
    assert np.all(scene.canopy_z == [0.6, 2.5])
    cyl, porous, unreadable = scene.visible_cylinders(0.0)
    assert cyl.shape == (len(scene.visible_circles(0.0)), 5)
    assert porous.sum() == len(scene.canopies) and not unreadable.any()


def test_heights_leave_the_scene_unchanged(raw_world):
    # the same seed draws the same trunks whatever their heights
    for row in raw_world["rows"]:
        row["position_jitter"] = 0.05
    raw_world["seed"] = 4
    a = build_scene(parse_world(raw_world))
    raw_world["rows"][0]["trunk_height"] = 1.0
    b = build_scene(parse_world(raw_world))
    assert np.array_equal(a.trunks, b.trunks)


@pytest.mark.parametrize("mutate, text", [
    (lambda w: w.update(terrain={"slope": 1}), "terrain.slope: unknown key"),
    (lambda w: w.update(terrain={"slope_deg": {"along": 35.0}}),
     "terrain.slope_deg.along: must be <= 30, got 35"),
    (lambda w: w.update(terrain={"slope_deg": {"sideways": 1.0}}),
     "terrain.slope_deg.sideways: unknown key"),
    (lambda w: w.update(terrain={"roughness": {"amplitude_m": 0.02}}),
     "terrain.roughness.wavelength_m: required key is missing"),
    (lambda w: w.update(terrain={"roughness": {"amplitude_m": -0.02, "wavelength_m": 1}}),
     "terrain.roughness.amplitude_m: must be >= 0, got -0.02"),
    (lambda w: w.update(terrain={"roughness": {"amplitude_m": 0.02, "wavelength_m": 0.1}}),
     "terrain.roughness.wavelength_m: must be >= 0.2, got 0.1"),
    (lambda w: w["rows"][0].update(trunk_height=0.0),
     "rows[0].trunk_height: must be > 0, got 0"),
    (lambda w: w["rows"][0].update(canopy_bottom=0.5),
     "rows[0].canopy_bottom: needs canopy_radius > 0"),
    (lambda w: w["rows"][0].update(canopy_radius=0.3, canopy_bottom=1.0, canopy_top=0.8),
     "rows[0].canopy_top: must be > canopy_bottom (1), got 0.8"),
    (lambda w: w.update(clutter={"height": -1}), "clutter.height: must be > 0, got -1"),
    (lambda w: w.update(obstacles=[{"x": 1, "y": 0, "radius": 0.2, "height": "tall"}]),
     "obstacles[0].height: must be a number"),
    (lambda w: w.update(scanner={"dropout_prob": 1.5}),
     "scanner.dropout_prob: must be <= 1, got 1.5"),
    (lambda w: w.update(scanner={"foliage_porosity": -0.1}),
     "scanner.foliage_porosity: must be >= 0, got -0.1"),
    (lambda w: w.update(scanner={"beam_width_deg": 10}),
     "scanner.beam_width_deg: must be <= 5, got 10"),
    (lambda w: w.update(scanner={"beam_timing": "late"}),
     "scanner.beam_timing: must be one of instant|sweep, got 'late'"),
    (lambda w: w.update(true_mount={"x": 2.6, "y": 0.0}),
     "true_mount.yaw_deg: required key is missing"),
    (lambda w: w.update(true_mount={"x": 2.6, "y": 0.0, "yaw_deg": 0, "tilt": 1}),
     "true_mount.tilt: unknown key"),
    (lambda w: w.update(true_mount={"x": 2.6, "y": 0.0, "yaw_deg": 0, "pitch_deg": 45}),
     "true_mount.pitch_deg: must be <= 30, got 45"),
])
def test_field_errors_name_the_key(raw_world, mutate, text):
    mutate(raw_world)
    expect_error(raw_world, text)
