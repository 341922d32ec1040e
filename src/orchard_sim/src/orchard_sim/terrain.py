# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The ground of a world: a sloped plane plus a seeded roughness.

Height above the map's z = 0 (m) at a map point p::

    h(p) = tan(slope_along) * s(p) + tan(slope_across) * n(p) + rho(p)

with s, n the lane coordinates (along the rows, to the lane's left, from the
lane origin; package README, "Writing a world file"), so the plane passes
z = 0 at the lane origin. The roughness rho is a sum of N_WAVES plane waves
``a cos(k_i . p + phi_i)`` of equal amplitude ``a = A sqrt(2 / N_WAVES)``
(A the RMS height, ``roughness.amplitude_m``), random directions, phases,
and wavelengths log-uniform in [L / 2, 2 L] (L ``roughness.wavelength_m``),
drawn from the world's seed: a smooth, isotropic, stationary field whose RMS
height is A and whose bumps are about L apart.
"""

import math
from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

from .world import Lane, TerrainSpec

#: Plane waves summed for the roughness.
N_WAVES = 24
#: Ray marching step along the ground, as a share of the shortest wavelength.
MARCH_SHARE = 1.0 / 8.0
#: Samples per ray evaluated at a time (the rays that met the ground stop).
MARCH_CHUNK = 32
#: Bisection steps refining a ground crossing (the bracket shrinks 2^-n),
#: then a secant step.
REFINE_STEPS = 10
#: Points sampled for the roughness's largest excursion from the plane, over
#: a square of BOUND_AREA_M about the lane origin, with a BOUND_MARGIN.
BOUND_SAMPLES = 20000
BOUND_AREA_M = 400.0
BOUND_MARGIN = 1.2


class Terrain:
    """Height, slope and ray intersection of a world's ground (map frame, m).

    :param spec: the world's terrain; None: the flat ground z = 0.
    :param lane: the world's lane frame (the slopes' directions).
    :param seed: the world's seed (the roughness).
    """

    def __init__(self, spec: Optional[TerrainSpec], lane: Lane, seed: int) -> None:
        spec = spec or TerrainSpec()
        self.spec = spec
        ta = math.tan(math.radians(spec.slope_along_deg))
        tc = math.tan(math.radians(spec.slope_across_deg))
        self.grad = ta * np.asarray(lane.u) + tc * np.asarray(lane.nrm)
        self.h0 = -float(np.dot(self.grad, lane.origin))
        amp = spec.roughness_amplitude_m
        if amp > 0.0:
            rng = np.random.default_rng([int(seed), 3])
            lam = spec.roughness_wavelength_m * 2.0 ** rng.uniform(-1.0, 1.0, N_WAVES)
            theta = rng.uniform(0.0, 2.0 * math.pi, N_WAVES)
            k = 2.0 * math.pi / lam
            self.kx, self.ky = k * np.cos(theta), k * np.sin(theta)
            self.phase = rng.uniform(0.0, 2.0 * math.pi, N_WAVES)
            self.a = amp * math.sqrt(2.0 / N_WAVES)
            # The roughness's excursion from the plane: the sum of the
            # amplitudes bounds it (about 7 A), but the field reaches about
            # 4 A; the sampled maximum with a margin keeps the slab a ray is
            # marched through half as deep. (A bump beyond it would be met
            # where the slab starts instead of slightly before.)
            p = lane.origin + rng.uniform(-0.5, 0.5, (BOUND_SAMPLES, 2)) * BOUND_AREA_M
            peak = float(np.abs(self._rho(p[:, 0], p[:, 1])).max())
            self.bound = min(self.a * N_WAVES, BOUND_MARGIN * peak)
            self.step = MARCH_SHARE * float(lam.min())
        else:
            self.kx = self.ky = self.phase = np.zeros(0)
            self.a = self.bound = 0.0
            self.step = math.inf

    @property
    def rough(self) -> bool:
        """True when the ground has a roughness (else it is a plane)."""
        return self.a > 0.0

    def _rho(self, x, y):
        if not self.rough:
            return np.zeros(np.broadcast(x, y).shape)
        arg = (np.multiply.outer(x, self.kx) + np.multiply.outer(y, self.ky) + self.phase)
        return self.a * np.cos(arg).sum(axis=-1)

    def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> np.ndarray:
        """Ground height (m, map z) at map points; arrays broadcast.

        :param x: map x (m).
        :param y: map y (m).
        :returns: h(x, y) (m), shaped like x and y broadcast.
        """
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return self.h0 + self.grad[0] * x + self.grad[1] * y + self._rho(x, y)

    def gradient(self, x: npt.ArrayLike, y: npt.ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
        """Slope of the ground (dh/dx, dh/dy, dimensionless) at map points.

        :param x: map x (m).
        :param y: map y (m).
        :returns: (dh/dx, dh/dy), shaped like x and y broadcast.
        """
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        gx = np.full(np.broadcast(x, y).shape, self.grad[0])
        gy = np.full(gx.shape, self.grad[1])
        if self.rough:
            s = -self.a * np.sin(np.multiply.outer(x, self.kx) + np.multiply.outer(y, self.ky)
                                 + self.phase)
            gx = gx + (s * self.kx).sum(axis=-1)
            gy = gy + (s * self.ky).sum(axis=-1)
        return gx, gy

    def first_hit(self, origins: np.ndarray, dirs: np.ndarray, t_max: np.ndarray) -> np.ndarray:
        """Where rays first meet the ground, up to t_max along each.

        A ray above the ground meets it where ``f(t) = z(t) - h(x(t), y(t))``
        first reaches 0. On a plane that is solved exactly. With roughness,
        f is sampled every MARCH_SHARE of the shortest wavelength (along the
        ground) within the slab where the plane +- the roughness's bound can
        be met, and the first sign change is refined by bisection and a
        secant step; bumps
        narrower than a sampling step may be missed by a grazing ray.

        :param origins: (R, 3) ray origins (m, map).
        :param dirs: (R, 3) unit directions.
        :param t_max: (R,) search no further than this (m); inf allowed.
        :returns: (R,) distance (m) along each ray to the ground, inf if not
            met before t_max; 0 for an origin on or below the ground.
        """
        ox, oy, oz = origins[:, 0], origins[:, 1], origins[:, 2]
        dx, dy, dz = dirs[:, 0], dirs[:, 1], dirs[:, 2]
        f0 = oz - (self.h0 + self.grad[0] * ox + self.grad[1] * oy)
        fs = dz - (self.grad[0] * dx + self.grad[1] * dy)   # df/dt of the plane part
        out = np.full(len(ox), np.inf)
        down = fs < -1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            if not self.rough:
                t = np.where(down, f0 / -fs, np.inf)
                t = np.where(f0 <= 0.0, 0.0, t)
                return np.where(t <= t_max, t, np.inf)
            b = self.bound
            t_lo = np.where(f0 > b, np.where(down, (f0 - b) / -fs, np.inf), 0.0)
            t_hi = np.minimum(np.where(down, (f0 + b) / -fs, np.inf), t_max)
        active = np.flatnonzero(t_lo <= t_hi)
        if len(active) == 0:
            return out
        horiz = np.hypot(dx[active], dy[active])
        lo, hi = t_lo[active], t_hi[active]
        # samples at most a step apart along the ground, the last one at hi
        n_ray = np.ceil((hi - lo) * np.maximum(horiz, 1e-6) / self.step).astype(np.int64) + 1
        n_ray = np.maximum(n_ray, 2)
        dt = (hi - lo) / (n_ray - 1)
        o = origins[active]
        d = dirs[active]
        # the waves' phases where each ray's samples start and from one sample
        # to the next (the samples are evenly spaced along each ray)
        p0x, p0y = o[:, 0] + lo * d[:, 0], o[:, 1] + lo * d[:, 1]
        phase0 = (np.multiply.outer(p0x, self.kx) + np.multiply.outer(p0y, self.ky)
                  + self.phase)
        dphase = (np.multiply.outer(d[:, 0] * dt, self.kx)
                  + np.multiply.outer(d[:, 1] * dt, self.ky))
        # f at the samples of the rays still searching, MARCH_CHUNK samples
        # per ray at a time: most rays meet the ground (or leave the slab)
        # in the first chunks
        todo = np.arange(len(active))
        first_j = np.full(len(active), -1, dtype=np.int64)
        j0 = 0
        ones = np.ones(N_WAVES)
        while len(todo):
            j = j0 + np.arange(MARCH_CHUNK, dtype=float)
            arg = dphase[todo, None, :] * j[None, :, None]
            arg += phase0[todo, None, :]
            np.cos(arg, out=arg)
            rho = self.a * (arg @ ones)
            ts = lo[todo, None] + dt[todo, None] * j[None, :]
            fv = (f0[active[todo], None] + ts * fs[active[todo], None]) - rho
            below = (fv <= 0.0) & (j[None, :] < n_ray[todo, None])
            met = below.any(axis=1)
            first_j[todo[met]] = j0 + np.argmax(below[met], axis=1)
            j0 += MARCH_CHUNK
            todo = todo[~met & (n_ray[todo] > j0)]

        def f(idx, t):
            # f at distances t (m,) along the active rays idx (m,)
            x, y = o[idx, 0] + t * d[idx, 0], o[idx, 1] + t * d[idx, 1]
            return o[idx, 2] + t * d[idx, 2] - self.height(x, y)

        rows = np.flatnonzero(first_j >= 0)
        if len(rows) == 0:
            return out
        j = first_j[rows]
        t_b = lo[rows] + dt[rows] * j
        t_a = np.where(j > 0, t_b - dt[rows], t_b)
        first = j == 0          # at or below the ground where the slab starts
        for _ in range(REFINE_STEPS):
            mid = 0.5 * (t_a + t_b)
            under = f(rows, mid) <= 0.0
            t_b = np.where(under, mid, t_b)
            t_a = np.where(under, t_a, mid)
        # the secant through the bracket's ends: f is all but straight there
        f_a, f_b = f(rows, t_a), f(rows, t_b)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_sec = t_a + f_a * (t_b - t_a) / (f_a - f_b)
        t_sec = np.where(np.isfinite(t_sec) & (t_sec >= t_a) & (t_sec <= t_b), t_sec, t_b)
        t_hit = np.where(first, t_b, t_sec)
        out[active[rows]] = t_hit
        return out


def ground_attitude(terrain: Terrain, x: float, y: float, yaw: float, wheelbase: float,
                    track: float) -> Tuple[float, float, float]:
    """The ground's pose under the four wheels of a tractor.

    :param terrain: the ground.
    :param x: base_link (rear-axle centre) x (m, map).
    :param y: base_link y (m, map).
    :param yaw: heading (rad, map).
    :param wheelbase: rear to front axle (m).
    :param track: between the left and right wheels (m).
    :returns: (z m: the ground under the rear axle, the mean of its wheels;
        roll rad: atan of the left wheels' rise over the right ones across
        the track, positive left side up; pitch rad: atan of the rear axle's
        rise over the front one along the wheelbase, positive nose down;
        REP 103 signs).
    """
    c, s = math.cos(yaw), math.sin(yaw)
    h = 0.5 * track
    # rear left, rear right, front left, front right
    px = np.array([x - s * h, x + s * h, x + c * wheelbase - s * h, x + c * wheelbase + s * h])
    py = np.array([y + c * h, y - c * h, y + s * wheelbase + c * h, y + s * wheelbase - c * h])
    rl, rr, fl, fr = terrain.height(px, py)
    roll = math.atan2(0.5 * (rl + fl) - 0.5 * (rr + fr), track)
    pitch = math.atan2(0.5 * (rl + rr) - 0.5 * (fl + fr), wheelbase)
    return float(0.5 * (rl + rr)), roll, pitch
