"""Vectorised 2D ray-cast of an LMS 2xx scan against circles."""

import math

import numpy as np


def beam_angles(resolution_deg, fov_deg=180.0):
    """Beam angles (rad) of one scan, from -fov/2 (right) to +fov/2 (left)."""
    n = int(round(fov_deg / resolution_deg)) + 1
    return np.radians(-0.5 * fov_deg + resolution_deg * np.arange(n))


def cast(ox, oy, oyaw, angles, circles, max_range):
    """First intersection of each beam with the circles.

    @param ox, oy: scanner origin (m, map). @param oyaw: scanner heading (rad).
    @param angles: (B,) beam angles in the scanner frame (rad).
    @param circles: (N, 3) x, y, radius (m, map).
    @param max_range: beyond this (m) a beam has no return.
    @return: (B,) ranges (m); +inf where nothing is hit within max_range.
        A beam starting inside a circle returns 0.
    """
    ranges = np.full(angles.shape, np.inf)
    if len(circles) == 0:
        return ranges
    fx = circles[:, 0] - ox
    fy = circles[:, 1] - oy
    r = circles[:, 2]
    # Only circles that can be hit within range matter.
    dist2 = fx * fx + fy * fy
    near = dist2 <= (max_range + r) ** 2
    fx, fy, r, dist2 = fx[near], fy[near], r[near], dist2[near]
    if len(r) == 0:
        return ranges
    a = angles + oyaw
    dx = np.cos(a)[:, None]
    dy = np.sin(a)[:, None]
    tca = dx * fx[None, :] + dy * fy[None, :]              # (B, N)
    d2 = dist2[None, :] - tca * tca
    disc = (r * r)[None, :] - d2
    hit = disc >= 0.0
    root = np.sqrt(np.where(hit, disc, 0.0))
    t = tca - root
    inside = (dist2 <= r * r)[None, :]
    t = np.where(inside & hit, 0.0, t)
    valid = hit & (t >= 0.0)
    t = np.where(valid, t, np.inf)
    ranges = t.min(axis=1)
    ranges[ranges > max_range] = np.inf
    return ranges


def add_noise(ranges, noise_std, rng):
    """Gaussian range noise (m) on the finite ranges; no-returns stay +inf."""
    if noise_std <= 0.0:
        return ranges
    out = ranges.copy()
    finite = np.isfinite(out)
    out[finite] = np.maximum(0.0, out[finite] + rng.normal(0.0, noise_std, finite.sum()))
    return out


def scan_origin(x, y, yaw, mount):
    """Scanner pose (x, y, yaw) in the map from base_link's pose and the mount."""
    c, s = math.cos(yaw), math.sin(yaw)
    return (x + c * mount.x - s * mount.y, y + s * mount.x + c * mount.y, yaw + mount.yaw)
