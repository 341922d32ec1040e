# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Ray-cast against circles, checked analytically."""
import math

import numpy as np
import pytest

from orchard_sim.raycast import add_noise, beam_angles, cast, scan_origin
from orchard_tractor import PlanarPose


def test_beam_angles():
    for res, n in ((1.0, 181), (0.5, 361), (0.25, 721)):
        a = beam_angles(res)
        assert len(a) == n
        assert a[0] == pytest.approx(-math.pi / 2) and a[-1] == pytest.approx(math.pi / 2)


def test_one_circle_analytic():
    # Circle of radius 0.5 at distance 10 straight ahead of a scanner at
    # (1, 2) facing 30 deg.
    yaw = math.radians(30.0)
    cx, cy = 1.0 + 10.0 * math.cos(yaw), 2.0 + 10.0 * math.sin(yaw)
    angles = beam_angles(0.25)
    r = cast(1.0, 2.0, yaw, angles, np.array([[cx, cy, 0.5]]), 81.83)
    hit = np.isfinite(r)
    # Beams with |sin(phi)| * 10 <= 0.5 hit, at 10 cos(phi) - sqrt(0.25 - (10 sin phi)^2).
    expect_hit = np.abs(10.0 * np.sin(angles)) <= 0.5
    assert np.array_equal(hit, expect_hit & (np.abs(angles) < 1.0))
    phi = angles[hit]
    expect = 10.0 * np.cos(phi) - np.sqrt(0.25 - (10.0 * np.sin(phi)) ** 2)
    assert np.allclose(r[hit], expect, atol=1e-9)
    assert r[np.argmin(np.abs(angles))] == pytest.approx(9.5)


def test_nearest_circle_wins_and_range_limit():
    circles = np.array([[5.0, 0.0, 0.2], [3.0, 0.0, 0.1], [0.0, 90.0, 1.0]])
    angles = np.array([0.0, math.pi / 2])
    r = cast(0.0, 0.0, 0.0, angles, circles, 81.83)
    assert r[0] == pytest.approx(2.9)
    assert math.isinf(r[1])   # 89 m is beyond the 80 m mode's 81.83 m
    r = cast(0.0, 0.0, 0.0, angles, circles, 100.0)
    assert r[1] == pytest.approx(89.0)


def test_behind_and_inside():
    circles = np.array([[-3.0, 0.0, 0.5]])
    assert math.isinf(cast(0.0, 0.0, 0.0, np.array([0.0]), circles, 80.0)[0])
    assert cast(-3.1, 0.0, 0.0, np.array([0.0]), circles, 80.0)[0] == 0.0


def test_noise_keeps_inf_and_is_seeded():
    r = np.array([5.0] * 2000 + [np.inf])
    a = add_noise(r, 0.025, np.random.default_rng(3))
    b = add_noise(r, 0.025, np.random.default_rng(3))
    assert np.array_equal(a, b) and math.isinf(a[-1])
    assert np.std(a[:-1]) == pytest.approx(0.025, rel=0.1)


def test_scan_origin_uses_mount():
    m = PlanarPose(x=2.0, y=0.5, z=0.7, yaw=0.1)
    x, y, yaw = scan_origin(1.0, 1.0, math.pi / 2, m)
    assert (x, y, yaw) == pytest.approx((0.5, 3.0, math.pi / 2 + 0.1))


def brute_force(ox, oy, oyaw, angles, circles, max_range):
    out = []
    for a in angles:
        dx, dy = math.cos(a + oyaw), math.sin(a + oyaw)
        best = math.inf
        for cx, cy, r in circles:
            fx, fy = cx - ox, cy - oy
            tca = fx * dx + fy * dy
            disc = r * r - (fx * fx + fy * fy - tca * tca)
            if disc < 0.0:
                continue
            if fx * fx + fy * fy <= r * r:
                best = 0.0
                continue
            t = tca - math.sqrt(disc)
            if t >= 0.0:
                best = min(best, t)
        out.append(best if best <= max_range else math.inf)
    return np.array(out)


@pytest.mark.parametrize("res", [1.0, 0.5, 0.25])
def test_matches_brute_force(res):
    rng = np.random.default_rng(42)
    circles = np.column_stack([rng.uniform(-20, 20, 150), rng.uniform(-20, 20, 150),
                               rng.uniform(0.02, 0.6, 150)])
    angles = beam_angles(res)
    for ox, oy, oyaw in ((0.0, 0.0, 0.0), (3.0, -2.0, 2.5), (-5.0, 7.0, -1.0)):
        got = cast(ox, oy, oyaw, angles, circles, 25.0)
        want = brute_force(ox, oy, oyaw, angles, circles, 25.0)
        assert np.array_equal(np.isinf(got), np.isinf(want))
        fin = np.isfinite(want)
        assert np.allclose(got[fin], want[fin], atol=1e-9)
        assert fin.sum() > 20
