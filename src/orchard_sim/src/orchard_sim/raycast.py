# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Vectorised ray-casts of an LMS 2xx scan: planar against circles (the
level scan plane and infinitely tall trees), and 3D against vertical
cylinders with height ranges (a tilted scan plane, trees of finite height,
each ray from its own origin), plus the sensor's noise, dropouts and mixed
pixels."""

import math
from typing import Optional, Tuple

import numpy as np

from orchard_tractor import PlanarPose

#: Rotation period of an LMS 2xx mirror (s): a 180 deg scan is taken in half of it.
LMS_ROTATION_S = 1.0 / 75.0
#: Sub-rays across a beam's footprint (mixed pixels).
FOOTPRINT_RAYS = 5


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


def dropouts(ranges: np.ndarray, prob: float, rng: np.random.Generator) -> np.ndarray:
    """Beams the scanner reads invalid (NaN).

    Beams the scanner reads invalid: NaN, as the driver reports the LMS's
    error codes (dazzle, no stop signal), each beam independently.

    :param ranges: (B,) ranges (m); modified in place.
    :param prob: probability of a dropout per beam; <= 0: none (no draw).
    :param rng: the random generator drawn from.
    :returns: ranges.
    """
    if prob > 0.0:
        ranges[rng.random(len(ranges)) < prob] = np.nan
    return ranges


def rpy_matrices(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Rotations Rz(yaw) Ry(pitch) Rx(roll) (REP 103 fixed-axis roll, pitch, yaw).

    :param roll: (n,) rad.
    :param pitch: (n,) rad, positive nose down.
    :param yaw: (n,) rad.
    :returns: (n, 3, 3) rotation matrices (child -> parent).
    """
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    m = np.empty((len(cr), 3, 3))
    m[:, 0, 0] = cy * cp
    m[:, 0, 1] = cy * sp * sr - sy * cr
    m[:, 0, 2] = cy * sp * cr + sy * sr
    m[:, 1, 0] = sy * cp
    m[:, 1, 1] = sy * sp * sr + cy * cr
    m[:, 1, 2] = sy * sp * cr - cy * sr
    m[:, 2, 0] = -sp
    m[:, 2, 1] = cp * sr
    m[:, 2, 2] = cp * cr
    return m


def footprint_offsets(beam_width_deg: float) -> np.ndarray:
    """Angles of the sub-rays across a beam's footprint, relative to its axis.

    :param beam_width_deg: full width of the beam (deg); 0: one ray on the axis.
    :returns: (K,) offsets (rad): FOOTPRINT_RAYS centres of equal slices of
        the width, or [0].
    """
    if beam_width_deg <= 0.0:
        return np.zeros(1)
    k = np.arange(FOOTPRINT_RAYS)
    return np.radians(beam_width_deg) * ((k + 0.5) / FOOTPRINT_RAYS - 0.5)


def _wrap(a):
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def cast_rays(origins: np.ndarray, dirs: np.ndarray, cylinders: np.ndarray, max_range: float,
              porous: Optional[np.ndarray] = None, porosity: float = 0.0,
              beam_of_ray: Optional[np.ndarray] = None,
              rng: Optional[np.random.Generator] = None) -> Tuple[np.ndarray, np.ndarray]:
    """First hit of each 3D ray on vertical cylinders with z ranges.

    A ray ``o + t d`` hits a cylinder (centre c, radius r, z in [z_lo,
    z_hi]) at the smallest t >= 0 where its horizontal distance to c is <= r
    and its z lies in the range: the side wall, or the top or bottom face
    for a ray that enters through them. Only the rays whose azimuth lies
    within a cylinder's bearing interval, widened for the spread of the
    origins, are tested (the work stays proportional to the hits). A ray
    that meets a porous cylinder passes through it with probability
    ``porosity``, drawn once per beam and cylinder (the sub-rays of a beam
    share the draw).

    :param origins: (R, 3) ray origins (m, map).
    :param dirs: (R, 3) unit directions.
    :param cylinders: (N, 5) x, y, r, z_lo, z_hi (m, map; +-inf: unbounded).
    :param max_range: beyond this (m) a ray has no return.
    :param porous: (N,) bool: cylinders a ray may pass through (canopies).
    :param porosity: probability of passing through a porous cylinder.
    :param beam_of_ray: (R,) the beam each ray belongs to (default: its own).
    :param rng: drawn from for the porosity.
    :returns: (t (R,) m, inf where nothing is hit within max_range;
        index (R,) of the cylinder hit, -1 for none). A ray starting inside
        a cylinder's volume returns 0.
    """
    n_rays = len(origins)
    t_best = np.full(n_rays, np.inf)
    which = np.full(n_rays, -1, dtype=np.int64)
    if len(cylinders) == 0 or n_rays == 0:
        return t_best, which
    oxy = origins[:, :2]
    ref = oxy.mean(axis=0)
    spread = float(np.sqrt(((oxy - ref) ** 2).sum(axis=1)).max())
    az = np.arctan2(dirs[:, 1], dirs[:, 0])
    yaw_ref = math.atan2(np.sin(az).sum(), np.cos(az).sum())
    az_rel = _wrap(az - yaw_ref)
    order = np.argsort(az_rel, kind="stable")
    az_sorted = az_rel[order]
    fx = cylinders[:, 0] - ref[0]
    fy = cylinders[:, 1] - ref[1]
    r = cylinders[:, 2]
    dist = np.hypot(fx, fy)
    reach = r + spread
    keep = np.flatnonzero((dist - reach <= max_range) & (r > 0.0))
    if len(keep) == 0:
        return t_best, which
    inside = dist[keep] <= reach[keep]
    bearing = _wrap(np.arctan2(fy[keep], fx[keep]) - yaw_ref)
    half = np.where(inside, np.pi,
                    np.arcsin(np.minimum(1.0, reach[keep] / np.maximum(dist[keep], 1e-12))))
    # candidate rays: az within bearing +- half, the interval also shifted by
    # +-2 pi for the ones that wrap
    cand_c, cand_lo, cand_n = [], [], []
    for shift in (0.0, 2.0 * np.pi, -2.0 * np.pi):
        lo = np.searchsorted(az_sorted, bearing + shift - half, side="left")
        hi = np.searchsorted(az_sorted, bearing + shift + half, side="right")
        lo = np.where(inside, 0 if shift == 0.0 else n_rays, lo)
        hi = np.where(inside, n_rays if shift == 0.0 else n_rays, hi)
        cand_c.append(keep)
        cand_lo.append(lo)
        cand_n.append(np.maximum(0, hi - lo))
    cyl_of = np.concatenate(cand_c)
    lo = np.concatenate(cand_lo)
    count = np.concatenate(cand_n)
    total = int(count.sum())
    if total == 0:
        return t_best, which
    pair_c = np.repeat(cyl_of, count)
    starts = np.repeat(lo - np.concatenate(([0], np.cumsum(count)[:-1])), count)
    ray = order[starts + np.arange(total)]
    ox, oy, oz = origins[ray, 0], origins[ray, 1], origins[ray, 2]
    dx, dy, dz = dirs[ray, 0], dirs[ray, 1], dirs[ray, 2]
    cx = cylinders[pair_c, 0] - ox
    cy = cylinders[pair_c, 1] - oy
    cr = cylinders[pair_c, 2]
    a = dx * dx + dy * dy
    b = dx * cx + dy * cy
    c0 = cx * cx + cy * cy - cr * cr
    disc = b * b - a * c0
    with np.errstate(divide="ignore", invalid="ignore"):
        sq = np.sqrt(np.maximum(disc, 0.0))
        t1 = (b - sq) / a
        t2 = (b + sq) / a
        z_lo = cylinders[pair_c, 3] - oz
        z_hi = cylinders[pair_c, 4] - oz
        # the t interval where the ray's z lies in [z_lo, z_hi]; a level ray:
        # all t or none
        ta, tb = z_lo / dz, z_hi / dz
        tz0, tz1 = np.minimum(ta, tb), np.maximum(ta, tb)
        flat = np.abs(dz) < 1e-12
        level_in = (z_lo <= 0.0) & (z_hi >= 0.0)
        tz0 = np.where(flat, np.where(level_in, -np.inf, np.inf), tz0)
        tz1 = np.where(flat, np.where(level_in, np.inf, -np.inf), tz1)
    t_in = np.maximum(np.maximum(t1, tz0), 0.0)
    t_out = np.minimum(t2, tz1)
    valid = (disc >= 0.0) & (a > 1e-12) & (t_in <= t_out) & (t_in <= max_range)
    if porous is not None and porosity > 0.0 and rng is not None:
        soft = valid & porous[pair_c]
        if soft.any():
            beams = ray[soft] if beam_of_ray is None else beam_of_ray[ray[soft]]
            key = beams.astype(np.int64) * len(cylinders) + pair_c[soft]
            uniq, inv = np.unique(key, return_inverse=True)
            through = rng.random(len(uniq)) < porosity
            valid[np.flatnonzero(soft)[through[inv]]] = False
    if not valid.any():
        return t_best, which
    vr, vt, vc = ray[valid], t_in[valid], pair_c[valid]
    first = np.lexsort((vt, vr))
    vr, vt, vc = vr[first], vt[first], vc[first]
    lead = np.ones(len(vr), dtype=bool)
    lead[1:] = vr[1:] != vr[:-1]
    t_best[vr[lead]] = vt[lead]
    which[vr[lead]] = vc[lead]
    return t_best, which


def footprint_ranges(t: np.ndarray, unreadable: np.ndarray) -> np.ndarray:
    """One range per beam from its footprint's sub-rays (the mixed-pixel model).

    The LMS times the echo of the whole footprint: where the footprint
    straddles an edge the echoes of the edge and of what is behind merge into
    one pulse, and the range measured is the mean of the sub-rays' ranges
    (each sub-ray a slice of equal energy), between the edge and the
    background. Sub-rays without an echo add nothing (no echo at all: +inf);
    a sub-ray on an unreadable obstacle dazzles the whole beam (NaN).

    :param t: (B, K) sub-ray ranges (m, inf: no echo).
    :param unreadable: (B, K) bool: the sub-ray's hit reads NaN.
    :returns: (B,) ranges (m).
    """
    finite = np.isfinite(t)
    n = finite.sum(axis=1)
    total = np.where(finite, t, 0.0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(n > 0, total / np.maximum(n, 1), np.inf)
    out[unreadable.any(axis=1)] = np.nan
    return out
