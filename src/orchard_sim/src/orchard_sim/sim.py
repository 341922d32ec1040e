# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The orchard simulator, free of ROS: world + tractor + scanner + referee."""

import math
from dataclasses import dataclass
from typing import Any, Dict, Tuple

import numpy as np

from orchard_tractor import PlanarPose, TractorModel

from . import raycast
from .vehicle import Bicycle, footprint_hits
from .world import Lane, WorldSpec, build_scene

#: A cmd_vel older than this (s, sim time) no longer drives the tractor.
CMD_TIMEOUT_S = 0.5


@dataclass
class Status:
    """Outcome flags and progress of a run: sim time (s), along-lane distance
    (m), true lateral (m) and heading (rad) errors, speed (m/s)."""
    t: float
    along_lane_m: float
    lateral_error_m: float
    heading_error_rad: float
    collision: bool
    left_lane: bool
    goal_reached: bool
    cmd_stale: bool
    speed_mps: float

    def as_dict(self) -> Dict[str, Any]:
        """JSON-ready dict of the fields (t rounded to 0.1 ms).

        :returns: {t s, along_lane_m, lateral_error_m, heading_error_rad,
            collision, left_lane, goal_reached, cmd_stale, speed_mps}.
        """
        return {"t": round(self.t, 4), "along_lane_m": self.along_lane_m,
                "lateral_error_m": self.lateral_error_m,
                "heading_error_rad": self.heading_error_rad,
                "collision": self.collision, "left_lane": self.left_lane,
                "goal_reached": self.goal_reached, "cmd_stale": self.cmd_stale,
                "speed_mps": self.speed_mps}


class Simulator:
    """Steps the tractor through the world and ray-casts scans.

    The tractor keeps the last cmd_vel for CMD_TIMEOUT_S and then brakes to a
    stop. Collision, leaving the lane and reaching the goal latch; after a
    collision the tractor is frozen where it hit.
    """

    def __init__(self, world: WorldSpec, tractor_cfg: TractorModel,
                 mount: PlanarPose) -> None:
        """
        :param world: the world to drive in.
        :param tractor_cfg: the tractor's geometry and limits.
        :param mount: base_link -> laser (from orchard_tractor.laser_on_base).
        """
        self.world = world
        self.cfg = tractor_cfg
        self.mount = mount
        self.scene = build_scene(world)
        self.lane = Lane(world)
        self.lane_bounds = tuple(sorted(self.lane.row_n))
        c = tractor_cfg
        fp = c.footprint
        self.reach = math.hypot(max(fp.front, fp.rear), fp.half_width) + 1.0
        x, y, yaw_deg = world.start_pose
        self.tractor = Bicycle(tractor_cfg, x, y, math.radians(yaw_deg))
        self.angles = raycast.beam_angles(world.scanner.resolution_deg)
        self.rng = np.random.default_rng(world.seed + 1)
        self.t = 0.0
        self.last_cmd_t = None
        self.collision = False
        self.left_lane = False
        self.goal_reached = False

    def command(self, v: float, omega: float) -> None:
        """A cmd_vel, received at the current sim time.

        :param v: speed (m/s).
        :param omega: yaw rate (rad/s).
        """
        self.tractor.command_twist(v, omega)
        self.last_cmd_t = self.t

    def cmd_stale(self) -> bool:
        """:returns: True when no cmd_vel younger than CMD_TIMEOUT_S (s) drives the tractor."""
        return self.last_cmd_t is None or self.t - self.last_cmd_t > CMD_TIMEOUT_S

    def step(self, dt: float) -> None:
        """Advance the tractor and the referee.

        :param dt: time step (s, sim time).
        """
        if self.cmd_stale():
            self.tractor.command(0.0, self.tractor.steer_cmd)
        if not self.collision:
            self.tractor.step(dt)
        self.t += dt
        self._referee()

    def _referee(self):
        tr = self.tractor
        solid = self.scene.solid_circles(self.t)
        # Only circles within reach of the footprint need the exact test.
        near = solid[(np.abs(solid[:, 0] - tr.x) < self.reach)
                     & (np.abs(solid[:, 1] - tr.y) < self.reach)]
        if len(near) and footprint_hits(self.cfg, tr.x, tr.y, tr.yaw, near).any():
            self.collision = True
        lane = self.lane
        if len(self.world.rows) >= 2:
            ox, oy = lane.origin
            nx, ny = lane.nrm
            lo, hi = self.lane_bounds
            for cx, cy in tr.footprint():
                n = (cx - ox) * nx + (cy - oy) * ny
                if n <= lo or n >= hi:
                    self.left_lane = True
        s = (tr.x - lane.origin[0]) * lane.u[0] + (tr.y - lane.origin[1]) * lane.u[1]
        if s >= self.world.goal_along_lane:
            self.goal_reached = True

    def scan(self) -> np.ndarray:
        """One scan from the current pose.

        :returns: (B,) ranges (m), +inf = no return, NaN = unreadable obstacle.
        """
        tr = self.tractor
        ox, oy, oyaw = raycast.scan_origin(tr.x, tr.y, tr.yaw, self.mount)
        max_range = self.world.scanner.max_range
        clean = raycast.cast(ox, oy, oyaw, self.angles, self.scene.visible_circles(self.t),
                             max_range)
        r = raycast.add_noise(clean, self.world.scanner.noise_std, self.rng)
        unreadable = self.scene.unreadable_circles(self.t)
        if len(unreadable):
            # a beam whose first hit is an unreadable obstacle has no range
            ru = raycast.cast(ox, oy, oyaw, self.angles, unreadable, max_range)
            r[np.isfinite(ru) & (ru <= clean + 1e-9)] = np.nan
        return r

    def truth(self) -> Tuple[float, float, float]:
        """:returns: (lateral_error m, heading_error rad, along_lane m) of base_link now."""
        tr = self.tractor
        return self.lane.truth(tr.x, tr.y, tr.yaw)

    def status(self) -> Status:
        """:returns: the current Status."""
        lat, head, s = self.truth()
        return Status(t=self.t, along_lane_m=float(s), lateral_error_m=float(lat),
                      heading_error_rad=float(head), collision=self.collision,
                      left_lane=self.left_lane, goal_reached=self.goal_reached,
                      cmd_stale=self.cmd_stale(), speed_mps=self.tractor.v)
