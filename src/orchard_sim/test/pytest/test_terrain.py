# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The ground: height and slope of the plane and the roughness, the ray's
ground hit against a brute-force march, the ground's attitude under the
wheels."""
import math

import numpy as np
import pytest

from orchard_sim.terrain import Terrain, ground_attitude
from orchard_sim.world import Lane, TerrainSpec, parse_world


def lane_at(heading_deg, raw_world):
    """The test world's lane turned to heading_deg about the map origin."""
    c, s = math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))
    for row in raw_world["rows"]:
        for key in ("start", "end"):
            x, y = row[key]
            row[key] = [c * x - s * y, s * x + c * y]
    return Lane(parse_world(raw_world))


def test_plane_height_and_slope(raw_world):
    lane = lane_at(30.0, raw_world)
    t = Terrain(TerrainSpec(slope_along_deg=4.0, slope_across_deg=-2.0), lane, 0)
    s, n = np.meshgrid(np.linspace(-5, 40, 7), np.linspace(-3, 3, 5))
    p = lane.origin[:, None, None] + s * lane.u[:, None, None] + n * lane.nrm[:, None, None]
    h = t.height(p[0], p[1])
    expect = math.tan(math.radians(4.0)) * s + math.tan(math.radians(-2.0)) * n
    assert np.allclose(h, expect, atol=1e-12)
    gx, gy = t.gradient(p[0], p[1])
    assert np.allclose(gx * lane.u[0] + gy * lane.u[1], math.tan(math.radians(4.0)))
    assert np.allclose(gx * lane.nrm[0] + gy * lane.nrm[1], math.tan(math.radians(-2.0)))
    assert t.height(*lane.origin) == pytest.approx(0.0, abs=1e-12)


def test_roughness_rms_wavelength_and_seed(raw_world):
    lane = lane_at(0.0, raw_world)
    spec = TerrainSpec(roughness_amplitude_m=0.03, roughness_wavelength_m=1.2)
    t = Terrain(spec, lane, 7)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-200, 200, 40000), rng.uniform(-200, 200, 40000)
    h = t.height(x, y)
    assert np.sqrt(np.mean(h ** 2)) == pytest.approx(0.03, rel=0.1)
    assert abs(np.mean(h)) < 0.003
    # bumps about a wavelength apart: heights decorrelate within ~L/4, and
    # the roughness never leaves the slab the ray march searches
    lag = t.height(x + 0.3, y)
    corr = np.corrcoef(h, lag)[0, 1]
    assert 0.0 < corr < 0.8
    assert np.abs(h).max() <= t.bound
    assert np.corrcoef(h, t.height(x + 0.02, y))[0, 1] > 0.99
    # the world's seed draws the ground: same seed same ground
    assert np.array_equal(h[:50], Terrain(spec, lane, 7).height(x[:50], y[:50]))
    assert not np.allclose(h[:50], Terrain(spec, lane, 8).height(x[:50], y[:50]))


def test_roughness_gradient_is_the_heights_slope(raw_world):
    lane = lane_at(10.0, raw_world)
    t = Terrain(TerrainSpec(slope_along_deg=1.0, roughness_amplitude_m=0.02,
                            roughness_wavelength_m=0.8), lane, 3)
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-20, 20, 200), rng.uniform(-20, 20, 200)
    e = 1e-6
    gx, gy = t.gradient(x, y)
    assert np.allclose(gx, (t.height(x + e, y) - t.height(x - e, y)) / (2 * e), atol=1e-7)
    assert np.allclose(gy, (t.height(x, y + e) - t.height(x, y - e)) / (2 * e), atol=1e-7)


def brute_force_hit(t, o, d, t_max, step=1e-3):
    s = np.arange(0.0, t_max, step)
    p = o[None, :] + s[:, None] * d[None, :]
    below = np.flatnonzero(p[:, 2] - t.height(p[:, 0], p[:, 1]) <= 0.0)
    return s[below[0]] if len(below) else np.inf


def test_ray_hits_on_the_plane_analytically(raw_world):
    lane = lane_at(0.0, raw_world)
    t = Terrain(TerrainSpec(slope_along_deg=3.0), lane, 0)
    o = np.array([[5.0, 0.0, 0.7], [5.0, 0.0, 0.7], [5.0, 0.0, 0.7], [5.0, 0.0, -0.1]])
    dip, steep = math.radians(2.0), math.radians(5.0)
    d = np.array([[math.cos(dip), 0.0, -math.sin(dip)],       # along the rows, into the slope
                  [-math.cos(steep), 0.0, -math.sin(steep)],  # back, down the 3 deg slope
                  [1.0, 0.0, 0.0],                            # level: meets the rising ground
                  [1.0, 0.0, 0.0],
                  [-math.cos(dip), 0.0, -math.sin(dip)]])     # back, less steep than the slope
    o = np.vstack([o, o[:1]])
    got = t.first_hit(o, d, np.full(5, 100.0))
    g = math.tan(math.radians(3.0))
    z0 = 0.7 - g * 5.0
    # z0 - t sin(dip) = g t cos(dip)  =>  t = z0 / (sin(dip) + g cos(dip))
    assert got[0] == pytest.approx(z0 / (math.sin(dip) + g * math.cos(dip)))
    assert got[1] == pytest.approx(z0 / (math.sin(steep) - g * math.cos(steep)))
    assert got[2] == pytest.approx(z0 / g)
    assert got[3] == 0.0          # starts under the ground
    assert math.isinf(got[4])     # the ground falls away faster than the beam
    assert math.isinf(t.first_hit(o[:1], d[:1], np.array([5.0]))[0])  # beyond t_max


def test_ray_hits_on_rough_ground_match_a_fine_march(raw_world):
    lane = lane_at(20.0, raw_world)
    t = Terrain(TerrainSpec(slope_across_deg=2.0, roughness_amplitude_m=0.03,
                            roughness_wavelength_m=1.0), lane, 5)
    rng = np.random.default_rng(4)
    n = 40
    az = rng.uniform(-math.pi, math.pi, n)
    dip = np.radians(rng.uniform(0.5, 8.0, n))
    o = np.column_stack([rng.uniform(-5, 5, n), rng.uniform(-5, 5, n), np.full(n, 0.7)])
    d = np.column_stack([np.cos(az) * np.cos(dip), np.sin(az) * np.cos(dip), -np.sin(dip)])
    t_max = np.full(n, 30.0)
    got = t.first_hit(o, d, t_max)
    ref = np.array([brute_force_hit(t, o[i], d[i], 30.0) for i in range(n)])
    assert np.array_equal(np.isinf(got), np.isinf(ref))
    finite = np.isfinite(ref)
    assert finite.sum() > 30
    assert np.allclose(got[finite], ref[finite], atol=2e-3)
    # each hit lies on the ground
    p = o[finite] + got[finite, None] * d[finite]
    assert np.allclose(p[:, 2], t.height(p[:, 0], p[:, 1]), atol=1e-5)


def test_ground_attitude_on_a_plane(raw_world):
    lane = lane_at(0.0, raw_world)
    t = Terrain(TerrainSpec(slope_along_deg=5.0, slope_across_deg=3.0), lane, 0)
    z, roll, pitch = ground_attitude(t, 2.0, 0.0, 0.0, 2.1, 1.4)
    # uphill along the rows: the front is higher, nose up (pitch < 0);
    # rising to the left: the left side up (roll > 0)
    assert pitch == pytest.approx(-math.radians(5.0), abs=1e-9)
    assert roll == pytest.approx(math.radians(3.0), abs=1e-9)
    assert z == pytest.approx(2.0 * math.tan(math.radians(5.0)))
    # facing back down the rows the signs turn
    _, roll, pitch = ground_attitude(t, 2.0, 0.0, math.pi, 2.1, 1.4)
    assert pitch == pytest.approx(math.radians(5.0), abs=1e-9)
    assert roll == pytest.approx(-math.radians(3.0), abs=1e-9)
