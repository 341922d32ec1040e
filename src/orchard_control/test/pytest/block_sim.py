# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A closed-loop block simulation for the tests: Mission + guided Supervisor.

Rows of trees along +x, a kinematic bicycle with a lagged, rate-limited
steering actuator, odometry with a scale error and a heading drift, and a
geometric row detector: the lane the scanner is in, its lateral and
heading errors, the distance to the row end ahead, with white noise; valid
while the scanner is inside a lane's along-extent (or up to ``see_ahead`` m
before it, facing it) and roughly aligned with the rows.
"""

import math

import numpy as np

from orchard_control.block import parse_block
from orchard_control.mission import Mission, MissionParams
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams, Supervisor
from orchard_control.turn_planner import TurnGeometry

WHEELBASE = 2.10
G = TurnGeometry(wheelbase=WHEELBASE, max_steering_angle=math.radians(35.0),
                 max_steering_rate=math.radians(30.0), front=3.20, rear=0.60,
                 half_width=0.80, lane_width=3.0)
LASER_X = 1.5     # m ahead of base_link


def block_rows(n_rows=4, spacing=3.0, length=30.0):
    return [{"start": [0.0, i * spacing], "end": [length, i * spacing]} for i in range(n_rows)]


class BlockSim(object):
    """Drive a block; ``run()`` returns when the mission stops driving."""

    def __init__(self, lanes=(0, 1, 2), headland=14.5, speed=0.5, n_rows=4, length=30.0,
                 spacing=3.0, seed=1, odom_scale=1.005, odom_drift=0.0005, noise=0.02,
                 obstacles=(), see_ahead=4.0, mission=None, **mission_kw):
        self.rows = block_rows(n_rows, spacing, length)
        self.block = parse_block(self.rows, {"lanes": list(lanes), "headland_m": headland})
        self.length, self.spacing, self.headland = length, spacing, headland
        self.rng = np.random.default_rng(seed)
        self.mission = mission or Mission(self.block, G, MissionParams(speed=speed, **mission_kw))
        sp = SteeringParams(wheelbase=WHEELBASE, max_steering_angle=G.max_steering_angle,
                            max_steering_rate=G.max_steering_rate)
        self.sup = Supervisor(ControllerParams(speed=speed), sp, guided=True)
        self.sup.set_e_stop(False, 0.0)
        self.sup.arm()
        self.trees = np.array([(x, i * spacing) for i in range(n_rows)
                               for x in np.arange(0.0, length + 1e-9, 1.0)])
        self.obstacles = np.array(obstacles, dtype=float).reshape(-1, 3)   # x, y, r
        self.odom_scale, self.odom_drift, self.noise = odom_scale, odom_drift, noise
        self.see_ahead = see_ahead
        first = self.block.lane(self.block.lanes[0])
        self.x, self.y, self.th = -3.0, first.centre, 0.0
        self.v, self.delta = 0.0, 0.0
        self.ox, self.oy, self.oth = 0.0, 0.0, 0.0    # odometry
        self.t = 0.0
        self.path = []
        self.events = []
        self.hits = 0
        self.plans = self.mission.start(0.0)

    # the detector ----------------------------------------------------------
    def estimate(self):
        """(valid, lateral, heading, confidence, end_of_row) from the true pose."""
        lx = self.x + LASER_X * math.cos(self.th)
        ly = self.y + LASER_X * math.sin(self.th)
        k = int(math.floor(ly / self.spacing))
        along = math.cos(self.th)
        if k < 0 or k >= len(self.rows) - 1 or abs(along) < math.cos(math.radians(30.0)):
            return False, 0.0, 0.0, 0.0, float("nan")
        fwd = along > 0
        if fwd and not (-self.see_ahead <= lx <= self.length + 0.5):
            return False, 0.0, 0.0, 0.0, float("nan")
        if not fwd and not (-0.5 <= lx <= self.length + self.see_ahead):
            return False, 0.0, 0.0, 0.0, float("nan")
        centre = (k + 0.5) * self.spacing
        rows_dir = 0.0 if fwd else math.pi
        psi = math.atan2(math.sin(rows_dir - self.th), math.cos(rows_dir - self.th))
        # the centreline relative to base_link, + left
        lat = (centre - self.y) * math.cos(self.th)
        end = (self.length - self.x) if fwd else self.x
        eor = end if end <= 20.0 else float("inf")
        n = self.noise
        return (True, lat + self.rng.normal(0, n), psi + self.rng.normal(0, n * 0.1), 0.9,
                max(eor + self.rng.normal(0, n), 0.0))

    def scan_points(self):
        """Returns (N, 2) in base_link of trees and obstacles within 10 m
        ahead: a trunk as one return, an obstacle as the half of its outline
        that faces the tractor, each in order around it (as a scan's beams)."""
        objs = [self.trees[:, :2]]
        if len(self.obstacles):
            for ox, oy, r in self.obstacles:
                facing = math.atan2(self.y - oy, self.x - ox)
                ang = facing + np.linspace(-0.5 * math.pi, 0.5 * math.pi, 13)
                objs.append(np.column_stack([ox + r * np.cos(ang), oy + r * np.sin(ang)]))
        pts = np.vstack(objs)
        c, s = math.cos(self.th), math.sin(self.th)
        dx, dy = pts[:, 0] - self.x, pts[:, 1] - self.y
        bx, by = c * dx + s * dy, -s * dx + c * dy
        keep = (bx > LASER_X) & (np.hypot(bx - LASER_X, by) < 10.0)
        return np.column_stack([bx[keep], by[keep]])

    # the loop -----------------------------------------------------------------
    def run(self, limit_s=600.0, dt=0.01, on_cycle=None):
        m, sup = self.mission, self.sup
        cycle = int(round(0.1 / dt))
        i = 0
        while self.t < limit_s:
            if i % cycle == 0:
                t = self.t
                sup.set_e_stop(False, t)
                sup.set_odometry(self.v, t)
                m.set_odometry(t, (self.ox, self.oy, self.oth), self.v)
                valid, lat, head, conf, eor = self.estimate()
                from orchard_control.supervisor import Estimate
                sup.set_estimate(Estimate(t, valid, lat, head, conf, eor,
                                          float("inf") if valid else float("nan")), t)
                m.set_estimate(t, valid, lat, head, conf, eor)
                m.set_points(t, self.scan_points())
                m.set_controller(str(sup.state), str(sup.reason), str(sup.latched))
                if on_cycle is not None:
                    on_cycle(self)
                g, fb = m.step(t)
                sup.set_guidance(g, t)
                cmd = sup.step(t)
                self.events.append((t, str(fb.phase), str(cmd.reason), g.mode))
                if not m.active and abs(self.v) < 1e-3:
                    break
                self.cmd_v, self.cmd_d = cmd.speed, cmd.steering_angle
            self._move(dt)
            i += 1
        return m

    def _move(self, dt):
        lag = 0.2
        cmd_v = getattr(self, "cmd_v", 0.0)
        cmd_d = getattr(self, "cmd_d", 0.0)
        rate = max(min((cmd_d - self.delta) / lag, G.max_steering_rate), -G.max_steering_rate)
        self.delta = max(min(self.delta + rate * dt, G.max_steering_angle),
                         -G.max_steering_angle)
        braking = abs(cmd_v) < abs(self.v) or cmd_v * self.v < 0
        lim = (1.0 if braking else 0.5) * dt
        self.v += max(min(cmd_v - self.v, lim), -lim)
        self.min_v = min(getattr(self, "min_v", 0.0), self.v)
        k = math.tan(self.delta) / WHEELBASE
        ds = self.v * dt
        mid = self.th + 0.5 * ds * k
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self.th += ds * k
        # odometry: scale error on distance, a slow heading drift
        ods = ds * self.odom_scale
        omid = self.oth + 0.5 * ds * k
        self.ox += ods * math.cos(omid)
        self.oy += ods * math.sin(omid)
        self.oth += ds * k + self.odom_drift * abs(ds)
        self.t += dt
        self.path.append((self.t, self.x, self.y, self.th))
        if len(self.obstacles) and self._touches(self.obstacles):
            self.hits += 1

    def _touches(self, circles):
        c, s = math.cos(self.th), math.sin(self.th)
        dx, dy = circles[:, 0] - self.x, circles[:, 1] - self.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        qx = np.clip(lx, -G.rear, G.front)
        qy = np.clip(ly, -G.half_width, G.half_width)
        return bool(np.any((lx - qx) ** 2 + (ly - qy) ** 2 <= circles[:, 2] ** 2))

    def footprint_extent(self):
        """(deepest x beyond the far row end, deepest before the near row start,
        nearest approach of the footprint to a tree) over the drive (m)."""
        far, near, closest = -1e9, -1e9, 1e9
        for _, x, y, th in self.path[::10]:
            c, s = math.cos(th), math.sin(th)
            for fx, fy in ((G.front, G.half_width), (G.front, -G.half_width),
                           (-G.rear, G.half_width), (-G.rear, -G.half_width)):
                px = x + c * fx - s * fy
                far = max(far, px - self.length)
                near = max(near, -px)
            dx, dy = self.trees[:, 0] - x, self.trees[:, 1] - y
            lx, ly = c * dx + s * dy, -s * dx + c * dy
            qx = np.clip(lx, -G.rear, G.front)
            qy = np.clip(ly, -G.half_width, G.half_width)
            closest = min(closest, float(np.min(np.hypot(lx - qx, ly - qy))))
        return far, near, closest
