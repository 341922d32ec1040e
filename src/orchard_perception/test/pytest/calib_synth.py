# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Synthetic wall observations from a known scanner mount (shared by the tests)."""
import math

import numpy as np

from orchard_perception.calibration.solver import simulate_observation

#: The paper's mount (a = -0.056, b = 2.57, delta = 2.8 deg) in REP 103 terms.
PAPER_MOUNT = (2.57, -0.056, 2.8)
#: A wall in UTM, about 20 m long, not aligned with the grid.
WALL = (512340.25, 4767012.80, 512358.90, 4767019.55)


def wall_direction(wall=WALL):
    e0, n0, e1, n1 = wall
    return math.atan2(n1 - n0, e1 - e0)


def poses_facing_wall(count, rng, wall=WALL, mount=PAPER_MOUNT, spread_deg=40.0,
                      side=1.0, distances=(3.0, 8.0)):
    """(antenna_e, antenna_n, yaw_deg) with the scanner 3-8 m from the wall, facing it.

    side +1: vehicle to the left of W0 -> W1, -1: to the right.
    """
    e0, n0, e1, n1 = wall
    nu = wall_direction(wall)
    normal = np.array([-math.sin(nu), math.cos(nu)]) * side
    along = np.array([math.cos(nu), math.sin(nu)])
    x, y, _ = mount
    poses = []
    for k in range(count):
        rel = -spread_deg + 2.0 * spread_deg * k / max(count - 1, 1)
        # Facing the wall: the forward axis points along -normal, turned by rel.
        facing = math.atan2(-normal[1], -normal[0]) + math.radians(rel)
        dist = rng.uniform(*distances)
        s = rng.uniform(0.3, 0.7) * math.hypot(e1 - e0, n1 - n0)
        laser = np.array([e0, n0]) + s * along + dist * normal
        offset = np.array([x * math.cos(facing) - y * math.sin(facing),
                           x * math.sin(facing) + y * math.cos(facing)])
        antenna = laser - offset
        poses.append((float(antenna[0]), float(antenna[1]), math.degrees(facing)))
    return poses


def noisy_observations(count=30, seed=5, sigma_e=0.01, sigma_kappa_deg=0.1, **kwargs):
    """Observations of WALL with Gaussian noise on E and kappa (seeded)."""
    rng = np.random.default_rng(seed)
    wall = kwargs.pop("wall", WALL)
    mount = kwargs.pop("mount", PAPER_MOUNT)
    obs = []
    for e, n, yaw in poses_facing_wall(count, rng, wall=wall, mount=mount, **kwargs):
        ob = simulate_observation(e, n, yaw, wall, mount)
        ob.laser_wall_distance += rng.normal(0.0, sigma_e)
        ob.laser_wall_angle_deg = (ob.laser_wall_angle_deg
                                   + rng.normal(0.0, sigma_kappa_deg)) % 180.0
        obs.append(ob)
    return obs
