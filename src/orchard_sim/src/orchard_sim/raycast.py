# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Vectorised 2D ray-cast of an LMS 2xx scan against circles."""

from typing import Tuple

import numpy as np

from orchard_tractor import PlanarPose


def beam_angles(resolution_deg: float, fov_deg: float = 180.0) -> np.ndarray:
    """Beam angles of one scan, from -fov/2 (right) to +fov/2 (left).

    :param resolution_deg: angle between beams (deg).
    :param fov_deg: field of view (deg).
    :returns: (B,) angles (rad), increasing.
    """
    n = int(round(fov_deg / resolution_deg)) + 1
    return np.radians(-0.5 * fov_deg + resolution_deg * np.arange(n))


def cast(ox: float, oy: float, oyaw: float, angles: np.ndarray, circles: np.ndarray,
         max_range: float) -> np.ndarray:
    """First intersection of each beam with the circles.

    :param ox: scanner origin x (m, map).
    :param oy: scanner origin y (m, map).
    :param oyaw: scanner heading (rad, map).
    :param angles: (B,) beam angles in the scanner frame (rad), evenly spaced
        and increasing.
    :param circles: (N, 3) x, y, radius (m, map).
    :param max_range: beyond this (m) a beam has no return.
    :returns: (B,) ranges (m); +inf where nothing is hit within max_range.
        A beam starting inside a circle returns 0.
    """
    ranges = np.full(angles.shape, np.inf)
    if len(circles) == 0 or len(angles) == 0:
        return ranges
    fx = circles[:, 0] - ox
    fy = circles[:, 1] - oy
    r = circles[:, 2]
    dist2 = fx * fx + fy * fy
    dist = np.sqrt(dist2)
    inside = dist <= r
    # Each circle subtends bearings centre +- asin(r / d): only the beams in
    # that interval are tested, which keeps the work proportional to the hits.
    keep = (dist - r <= max_range) & (r > 0.0) | inside
    fx, fy, r, dist2, dist, inside = (a[keep] for a in (fx, fy, r, dist2, dist, inside))
    if len(r) == 0:
        return ranges
    bearing = np.arctan2(fy, fx) - oyaw
    bearing = (bearing + np.pi) % (2.0 * np.pi) - np.pi
    half = np.where(inside, np.pi, np.arcsin(np.minimum(1.0, r / np.maximum(dist, 1e-12))))
    a0, step, nb = angles[0], (angles[-1] - angles[0]) / max(1, len(angles) - 1), len(angles)
    if nb == 1:
        step = 1.0
    lo = np.maximum(0, np.ceil((bearing - half - a0) / step - 1e-9)).astype(np.int64)
    hi = np.minimum(nb - 1, np.floor((bearing + half - a0) / step + 1e-9)).astype(np.int64)
    count = np.maximum(0, hi - lo + 1)
    if count.sum() == 0:
        return ranges
    idx_c = np.repeat(np.arange(len(r)), count)
    starts = np.repeat(lo - np.concatenate(([0], np.cumsum(count)[:-1])), count)
    beam = starts + np.arange(len(idx_c))
    a = angles[beam] + oyaw
    dx, dy = np.cos(a), np.sin(a)
    cx, cy, cr = fx[idx_c], fy[idx_c], r[idx_c]
    tca = dx * cx + dy * cy
    disc = cr * cr - (dist2[idx_c] - tca * tca)
    hit = disc >= 0.0
    t = tca - np.sqrt(np.where(hit, disc, 0.0))
    t = np.where(inside[idx_c], 0.0, t)
    valid = hit & (t >= 0.0)
    np.minimum.at(ranges, beam[valid], t[valid])
    ranges[ranges > max_range] = np.inf
    return ranges


def add_noise(ranges: np.ndarray, noise_std: float, rng: np.random.Generator) -> np.ndarray:
    """Gaussian range noise on the finite ranges; no-returns stay +inf.

    :param ranges: (B,) ranges (m); not modified.
    :param noise_std: standard deviation of the noise (m); <= 0: no noise.
    :param rng: the random generator drawn from.
    :returns: the noisy ranges (m), clipped at 0; ranges itself when noise_std <= 0.
    """
    if noise_std <= 0.0:
        return ranges
    out = ranges.copy()
    finite = np.isfinite(out)
    out[finite] = np.maximum(0.0, out[finite] + rng.normal(0.0, noise_std, finite.sum()))
    return out


def scan_origin(x: float, y: float, yaw: float,
                mount: PlanarPose) -> Tuple[float, float, float]:
    """Scanner pose in the map.

    :param x: base_link x in the map (m).
    :param y: base_link y in the map (m).
    :param yaw: base_link heading in the map (rad).
    :param mount: base_link -> laser.
    :returns: (x m, y m, yaw rad) of the laser in the map.
    """
    p = PlanarPose(x, y, 0.0, yaw).compose(mount)
    return p.x, p.y, p.yaw
