# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The 3D ray-cast against cylinders with heights, checked analytically and
against a brute-force reference, and the sensor model: a tilted scan plane on
the ground, roll and a wall, mixed pixels, porosity, dropouts, the sweep."""
import copy
import math

import numpy as np
import pytest

from orchard_sim import raycast
from orchard_sim.raycast import cast, cast_rays, footprint_ranges, rpy_matrices
from orchard_sim.sim import Simulator
from orchard_sim.world import parse_world
from orchard_tractor import laser_on_base, parse_laser_in_antenna

INF = np.inf


def ray(elev_deg=0.0, az_deg=0.0):
    e, a = math.radians(elev_deg), math.radians(az_deg)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def one(origin, d, cyl, max_range=80.0):
    t, which = cast_rays(np.array([origin], dtype=float), np.array([d]), np.array([cyl]),
                         max_range)
    return t[0], which[0]


def test_over_and_under_one_cylinder():
    # trunk r 0.1 at 5 m, 0.8 m tall; a canopy r 0.5 from 1.0 to 2.5 m
    trunk = [5.0, 0.0, 0.1, -INF, 0.8]
    canopy = [5.0, 0.0, 0.5, 1.0, 2.5]
    assert one([0, 0, 0.7], ray(), trunk) == (pytest.approx(4.9), 0)
    assert math.isinf(one([0, 0, 0.9], ray(), trunk)[0])           # over the trunk
    assert math.isinf(one([0, 0, 0.9], ray(), canopy)[0])          # under the canopy
    # a shallow rising ray meets the canopy's side, at its horizontal distance
    e = math.radians(3.0)
    t, _ = one([0, 0, 0.9], ray(3.0), canopy)
    assert t == pytest.approx(4.5 / math.cos(e))
    # from under the canopy, rising through its bottom face: z = 1.0 at 0.1 / sin(e)
    t, _ = one([4.8, 0, 0.9], ray(30.0), canopy)
    assert t == pytest.approx(0.1 / math.sin(math.radians(30.0)))
    # dipping onto the trunk's top: z = 0.8 at t = 0.2 / sin(e), inside r
    t, _ = one([3.2, 0.0, 1.0], ray(-math.degrees(math.atan(0.2 / 1.8))), trunk)
    assert t == pytest.approx(math.hypot(1.8, 0.2))
    # a steep ray clearing the canopy's side but entering through the top
    t, _ = one([4.0, 0.0, 3.0], ray(-30.0), canopy)
    assert t == pytest.approx(0.5 / math.sin(math.radians(30.0)))
    # a rising ray passing over the trunk: side at z 0.7 + 4.9 tan(e) > 0.8
    assert math.isinf(one([0, 0, 0.7], ray(2.0), trunk)[0])


def test_side_hit_of_a_tilted_ray_is_at_the_horizontal_distance():
    # a ray rising at e meets the side where its horizontal run is D - r
    e = math.radians(10.0)
    t, _ = one([0, 0, 0.5], ray(10.0, 0.0), [6.0, 0.0, 0.3, -INF, INF])
    assert t * math.cos(e) == pytest.approx(5.7)


def brute(origins, dirs, cyl, max_range, step=2e-4):
    out = np.full(len(origins), np.inf)
    s = np.arange(0.0, max_range, step)
    for i, (o, d) in enumerate(zip(origins, dirs)):
        p = o[None, :] + s[:, None] * d[None, :]
        for c in cyl:
            inside = ((p[:, 0] - c[0]) ** 2 + (p[:, 1] - c[1]) ** 2 <= c[2] ** 2) \
                & (p[:, 2] >= c[3]) & (p[:, 2] <= c[4])
            k = np.flatnonzero(inside)
            if len(k):
                out[i] = min(out[i], s[k[0]])
    return out


def test_against_brute_force():
    rng = np.random.default_rng(5)
    n = 24
    cyl = np.column_stack([rng.uniform(1, 8, n), rng.uniform(-4, 4, n), rng.uniform(0.05, 0.6, n),
                           rng.uniform(-0.5, 1.0, n), rng.uniform(0.4, 2.0, n)])
    cyl[:, 4] = np.maximum(cyl[:, 4], cyl[:, 3] + 0.1)
    m = 300
    az = rng.uniform(-1.4, 1.4, m)
    el = np.radians(rng.uniform(-12, 12, m))
    dirs = np.column_stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    origins = np.column_stack([rng.normal(0, 0.05, m), rng.normal(0, 0.05, m),
                               rng.uniform(0.3, 1.2, m)])
    got, _ = cast_rays(origins, dirs, cyl, 10.0)
    ref = brute(origins, dirs, cyl, 10.0)
    assert np.array_equal(np.isinf(got), np.isinf(ref))
    assert np.isfinite(ref).sum() > 100 and np.isinf(ref).sum() > 20
    f = np.isfinite(ref)
    assert np.allclose(got[f], ref[f], atol=5e-4)


def test_level_rays_equal_the_planar_cast():
    rng = np.random.default_rng(6)
    circles = np.column_stack([rng.uniform(-10, 10, 60), rng.uniform(-10, 10, 60),
                               rng.uniform(0.05, 0.5, 60)])
    angles = raycast.beam_angles(0.5)
    yaw = 0.4
    dirs = np.column_stack([np.cos(angles + yaw), np.sin(angles + yaw), np.zeros_like(angles)])
    origins = np.tile([0.3, -0.2, 0.7], (len(angles), 1))
    cyl = np.column_stack([circles, np.full(60, -INF), np.full(60, INF)])
    got, _ = cast_rays(origins, dirs, cyl, 81.83)
    ref = cast(0.3, -0.2, yaw, angles, circles, 81.83)
    assert np.array_equal(np.isinf(got), np.isinf(ref))
    f = np.isfinite(ref)
    assert np.allclose(got[f], ref[f], atol=1e-9)


def test_rpy_matrices_are_rep103():
    r = rpy_matrices(np.array([0.0]), np.array([math.radians(10.0)]), np.array([0.0]))[0]
    assert r @ [1, 0, 0] == pytest.approx([math.cos(0.1745329), 0, -math.sin(0.1745329)])
    r = rpy_matrices(np.array([math.radians(10.0)]), np.array([0.0]), np.array([0.0]))[0]
    assert r @ [0, 1, 0] == pytest.approx([0, math.cos(0.1745329), math.sin(0.1745329)])


# --- the simulator's scan geometry -------------------------------------------------------


def sim_of(raw, cfg, calibration):
    return Simulator(parse_world(raw), cfg, laser_on_base(cfg, parse_laser_in_antenna(calibration)))


def open_field(raw_world):
    """No trees near: one far row, the ground alone in view."""
    raw_world["rows"] = [{"start": [200.0, 150.0], "end": [210.0, 150.0], "tree_spacing": 1.0,
                          "trunk_radius": 0.1}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["scanner"] = {"noise_std": 0.0}
    return raw_world


def test_pitched_scan_plane_meets_the_ground_at_the_expected_range(
        raw_world, tractor_cfg, calibration):
    raw = open_field(raw_world)
    mount = laser_on_base(tractor_cfg, parse_laser_in_antenna(calibration))
    h = mount.z
    for pitch in (1.0, 3.0):
        raw["true_mount"] = {"x": calibration["laser_in_antenna"]["x"],
                             "y": calibration["laser_in_antenna"]["y"], "yaw_deg": 0.0,
                             "pitch_deg": pitch}
        sim = sim_of(copy.deepcopy(raw), tractor_cfg, calibration)
        r = sim.scan()
        a = sim.angles
        # a beam at a in the plane pitched by p falls at sin(p) cos(a) per metre
        expect = h / (math.sin(math.radians(pitch)) * np.cos(a))
        near = expect < sim.world.scanner.max_range
        assert near.sum() > 100
        assert np.allclose(r[near], expect[near], rtol=1e-9)
        assert np.all(np.isinf(r[~near]))


def test_roll_lengthens_the_apparent_distance_of_a_wall_by_1_over_cos(
        raw_world, tractor_cfg, calibration):
    # a dense wall of posts along x, 3 m to the left of base_link
    raw_world["rows"] = [{"start": [-10.0, 3.0], "end": [20.0, 3.0], "tree_spacing": 0.05,
                          "trunk_radius": 0.03}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["scanner"] = {"noise_std": 0.0}
    lia = calibration["laser_in_antenna"]
    # the laser square to base_link: its 90 deg beam points straight left
    raw_world["true_mount"] = {"x": lia["x"], "y": lia["y"], "yaw_deg": 0.0}
    level = sim_of(copy.deepcopy(raw_world), tractor_cfg, calibration)
    left = int(np.argmin(np.abs(level.angles - math.radians(90.0))))
    # the posts' face (less the scallops between them, up to 14 mm deep)
    assert level.scan()[left] == pytest.approx(3.0 - 0.03 - lia["y"], abs=0.015)
    for roll in (5.0, 15.0):
        raw_world["true_mount"]["roll_deg"] = roll
        rolled = sim_of(copy.deepcopy(raw_world), tractor_cfg, calibration)
        ratio = rolled.scan()[left] / level.scan()[left]
        assert ratio == pytest.approx(1.0 / math.cos(math.radians(roll)), rel=1e-9)


def test_mixed_pixels_lie_between_the_edge_and_the_background(raw_world, tractor_cfg,
                                                              calibration):
    # a trunk 4 m ahead of the laser, a dense wall 8 m ahead behind it
    lia = calibration["laser_in_antenna"]
    mount = laser_on_base(tractor_cfg, parse_laser_in_antenna(calibration))
    lx = mount.x
    raw_world["rows"] = [{"start": [lx + 8.0, -20.0], "end": [lx + 8.0, 20.0],
                          "tree_spacing": 0.02, "trunk_radius": 0.01}]
    raw_world["obstacles"] = [{"x": lx + 4.0, "y": mount.y + 0.11, "radius": 0.15}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["scanner"] = {"noise_std": 0.0, "resolution_deg": 0.25}
    raw_world["true_mount"] = {"x": lia["x"], "y": lia["y"], "yaw_deg": 0.0}
    sharp = sim_of(copy.deepcopy(raw_world), tractor_cfg, calibration).scan()
    raw_world["scanner"]["beam_width_deg"] = 1.0
    sim = sim_of(copy.deepcopy(raw_world), tractor_cfg, calibration)
    wide = sim.scan()
    ahead = np.abs(sim.angles) < math.radians(12.0)
    # a line beam sees the trunk (~3.85 m) or the wall (~7.99 m), nothing between
    assert not np.any(ahead & (sharp > 4.2) & (sharp < 7.9))
    between = ahead & (wide > 4.0) & (wide < 7.9)
    assert between.sum() >= 4                    # both edges, a few beams each
    # each one is the mean of its footprint's sub-rays (cast one by one)
    offsets = raycast.footprint_offsets(1.0)
    assert len(offsets) == raycast.FOOTPRINT_RAYS
    sub = []
    for off in offsets:
        w = copy.deepcopy(raw_world)
        w["scanner"]["beam_width_deg"] = 0.0
        w["true_mount"]["yaw_deg"] = math.degrees(off)
        sub.append(sim_of(w, tractor_cfg, calibration).scan())
    sub = np.array(sub)
    assert np.allclose(wide[between], sub[:, between].mean(axis=0), atol=1e-9)
    assert np.all(sub[:, between].min(axis=0) < 4.0) and np.all(sub[:, between].max(axis=0) > 7.9)


def test_footprint_ranges_rules():
    t = np.array([[3.0, 3.0, 5.0], [INF, 3.0, INF], [INF, INF, INF], [3.0, 5.0, 5.0]])
    unread = np.zeros_like(t, dtype=bool)
    unread[3, 0] = True
    r = footprint_ranges(t, unread)
    assert r[0] == pytest.approx(11.0 / 3.0)
    assert r[1] == 3.0                       # no echo adds nothing
    assert math.isinf(r[2])
    assert math.isnan(r[3])                  # dazzled


def canopy_in_front(raw_world, calibration, porosity):
    """A wide canopy 5 m ahead, a wall 10 m ahead, a level scan at 0.25 deg."""
    lx = 0.3 + calibration["laser_in_antenna"]["x"]
    raw_world["rows"] = [{"start": [lx + 10.0, -30.0], "end": [lx + 10.0, 30.0],
                          "tree_spacing": 0.02, "trunk_radius": 0.01},
                         {"start": [lx + 5.0, -0.01], "end": [lx + 5.0, 0.01],
                          "tree_spacing": 1.0, "trunk_radius": 0.0, "canopy_radius": 1.5}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["scanner"] = {"noise_std": 0.0, "resolution_deg": 0.25,
                            "foliage_porosity": porosity}
    return raw_world


def test_foliage_porosity_rate(raw_world, tractor_cfg, calibration):
    p = 0.3
    sim = sim_of(canopy_in_front(raw_world, calibration, p), tractor_cfg, calibration)
    through = hits = 0
    for _ in range(200):
        r = sim.scan()
        behind = np.abs(sim.angles - math.radians(-2.8)) < math.radians(12.0)
        hits += behind.sum()
        through += np.sum(behind & (r > 8.0))
    rate = through / hits
    sd = math.sqrt(p * (1 - p) / hits)
    assert abs(rate - p) < 4 * sd, (rate, hits)
    opaque = sim_of(canopy_in_front(raw_world, calibration, 0.0), tractor_cfg, calibration)
    assert not np.any(behind & (opaque.scan() > 8.0))


def test_dropout_rate_reads_nan(raw_world, tractor_cfg, calibration):
    raw_world["scanner"] = {"dropout_prob": 0.05}
    sim = sim_of(raw_world, tractor_cfg, calibration)
    n = nan = 0
    for _ in range(300):
        r = sim.scan()
        n += len(r)
        nan += np.isnan(r).sum()
    sd = math.sqrt(0.05 * 0.95 / n)
    assert abs(nan / n - 0.05) < 4 * sd
    raw_world["scanner"] = {"dropout_prob": 0.0}
    assert not np.isnan(sim_of(raw_world, tractor_cfg, calibration).scan()).any()


def test_sweep_takes_each_beam_at_its_time(raw_world, tractor_cfg, calibration):
    raw = open_field(raw_world)
    raw["scanner"] = {"beam_timing": "sweep", "resolution_deg": 1.0}
    sim = sim_of(raw, tractor_cfg, calibration)
    for i in range(400):
        sim.command(1.5, 0.3)
        sim.step(0.005)
    origins, rot = sim.beam_poses()
    n = len(sim.angles)
    assert origins.shape == (n, 3) and rot.shape == (n, 3, 3)
    assert sim.beam_dt == pytest.approx((1.0 / 75.0) / 360.0)
    span = (n - 1) * sim.beam_dt                   # 6.67 ms for 180 deg
    assert span == pytest.approx(0.5 / 75.0)
    # the last beam is now, the first one span earlier: moved by v span, turned
    # by the yaw rate times span
    tr = sim.tractor
    sim.world.scanner.beam_timing = "instant"
    now = sim.beam_poses()
    assert np.allclose(origins[-1], now[0][0], atol=1e-12)
    assert np.allclose(rot[-1], now[1][0], atol=1e-12)
    # the laser, mx ahead and my to the side of base_link, moves at v along
    # the heading plus the yaw rate times its arm
    m = sim.cast_mount
    c, s = math.cos(tr.yaw), math.sin(tr.yaw)
    arm = (c * m.x - s * m.y, s * m.x + c * m.y)
    v_laser = (tr.v * c - tr.yaw_rate * arm[1], tr.v * s + tr.yaw_rate * arm[0])
    moved = np.linalg.norm(origins[-1, :2] - origins[0, :2])
    assert moved == pytest.approx(math.hypot(*v_laser) * span, rel=0.02)
    yaw_first = math.atan2(rot[0, 1, 0], rot[0, 0, 0])
    yaw_last = math.atan2(rot[-1, 1, 0], rot[-1, 0, 0])
    assert yaw_last - yaw_first == pytest.approx(tr.yaw_rate * span, rel=0.02)
    # evenly in between
    d = np.linalg.norm(np.diff(origins[:, :2], axis=0), axis=1)
    assert np.allclose(d, d.mean(), rtol=0.05)
