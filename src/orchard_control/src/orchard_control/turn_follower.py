# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Following a planned headland turn on odometry (no ROS).

The path (:class:`orchard_control.turn_planner.TurnPlan` poses) is cut into
pieces at its cusps. On each piece the rear axle (base_link) is held on the
path by the curvature law

    kappa = kappa_ref(s + |v| * preview) - e_y / L**2 - 2 * sigma * e_th / L

with e_y the signed distance to the path (+ left of it), e_th the heading
error, sigma the direction of travel (+1 forwards, -1 in reverse) and L the
distance over which an error decays (critically damped in travel, in either
direction). The preview looks ahead by the steering actuator's lag. The
speed falls to a stop at each cusp and at the end within the planned
deceleration; at a cusp the tractor stands until the wheels have had the
time to turn to the next piece's curvature.
"""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from orchard_control.turn_planner import TurnGeometry, TurnPlan

__all__ = ["FollowerParams", "FollowCommand", "TurnFollower", "wrap"]


def wrap(a: float) -> float:
    """The angle a (rad) in (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


@dataclass(frozen=True)
class FollowerParams:
    """How a turn is followed (m, s, m/s, m/s^2, rad)."""

    track_length: float = 1.5        #: L: distance over which a path error decays
    preview_s: float = 0.3           #: look-ahead on the path's curvature (actuator lag)
    decel: float = 0.4               #: planned braking into a cusp or the end
    creep_speed: float = 0.15        #: slowest speed while a stop point is not reached
    stop_tolerance: float = 0.10     #: distance short of a stop point that counts as there
    max_track_error: float = 0.8     #: off the path by more: the turn is abandoned
    max_heading_error: float = 0.6   #: rad, the same for the heading
    settle_s: float = 0.6            #: standing at a cusp beyond the steering time

    def __post_init__(self) -> None:
        for name in ("track_length", "preview_s", "decel", "creep_speed", "stop_tolerance",
                     "max_track_error", "max_heading_error", "settle_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0.0):
                raise ValueError("%s must be a finite number >= 0, got %r" % (name, v))
        for name in ("track_length", "decel", "max_track_error", "max_heading_error"):
            if getattr(self, name) <= 0.0:
                raise ValueError("%s must be > 0, got %r" % (name, getattr(self, name)))


@dataclass
class FollowCommand:
    """One control cycle's output."""

    speed: float             #: m/s, signed (negative: reverse)
    steering_angle: float    #: rad, front wheels, + left
    piece: int               #: index of the piece being driven (pieces split at cusps)
    remaining_m: float       #: path still to drive, all pieces
    cross_track_m: float     #: e_y, + left of the path
    heading_error: float     #: rad, vehicle heading minus path heading
    done: bool = False       #: the end of the path is reached
    failed: str = ""         #: why the turn was abandoned ("" while it goes on)
    standing: bool = False   #: stopped on purpose (a cusp)


class _Piece(object):
    def __init__(self, poses: np.ndarray):
        self.x = poses[:, 0].copy()
        self.y = poses[:, 1].copy()
        self.th = poses[:, 2].copy()
        self.direction = 1.0 if poses[-1, 3] >= 0 else -1.0
        ds = np.hypot(np.diff(self.x), np.diff(self.y))
        self.s = np.concatenate([[0.0], np.cumsum(ds)])
        # curvature per signed distance, at each pose
        dth = np.diff(self.th)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.where(ds > 1e-9, dth / (self.direction * ds), 0.0)
        self.k = np.concatenate([k, k[-1:]]) if len(k) else np.zeros(1)
        self.length = float(self.s[-1])


class TurnFollower(object):
    """Drives a :class:`TurnPlan` from poses in the plan's frame.

    :param plan: the turn.
    :param g: the tractor.
    :param speed: m/s, the cruising speed (> 0) the plan was made for.
    :param params: how to follow.
    :raises ValueError: a bad argument.
    """

    def __init__(self, plan: TurnPlan, g: TurnGeometry, speed: float,
                 params: Optional[FollowerParams] = None) -> None:
        if not (math.isfinite(speed) and speed > 0.0):
            raise ValueError("speed must be > 0 m/s, got %r" % speed)
        self.p = params or FollowerParams()
        self.g = g
        self.speed = float(speed)
        poses = plan.poses
        cut = [0] + [i for i in range(1, len(poses) - 1) if poses[i + 1, 3] != poses[i, 3]]
        cut.append(len(poses) - 1)
        self.pieces = [_Piece(poses[a:b + 1]) for a, b in zip(cut, cut[1:]) if b > a]
        self.total = float(sum(p.length for p in self.pieces))
        self.piece = 0
        self.index = 0
        self.stand_until = None   # time (s) until which the tractor stands at a cusp
        self.finished = False
        self.failure = ""

    def _project(self, pc: _Piece, x: float, y: float):
        """Nearest point of the piece ahead of the last one: (index, s, e_y, e_th)."""
        lo = max(0, self.index - 5)
        hi = min(len(pc.x), self.index + 80)
        d2 = (pc.x[lo:hi] - x) ** 2 + (pc.y[lo:hi] - y) ** 2
        i = lo + int(np.argmin(d2))
        self.index = i
        # position along the chord to the next pose (or from the previous one at the end)
        j = min(i, len(pc.x) - 2)
        tx, ty = pc.x[j + 1] - pc.x[j], pc.y[j + 1] - pc.y[j]
        seg = math.hypot(tx, ty)
        if seg < 1e-9:
            return i, pc.s[i], 0.0, pc.th[i]
        tx, ty = tx / seg, ty / seg
        along = (x - pc.x[j]) * tx + (y - pc.y[j]) * ty
        s = pc.s[j] + along
        # + to the left of the path's heading (the vehicle's, also in reverse)
        e_y = pc.direction * (-(x - pc.x[j]) * ty + (y - pc.y[j]) * tx)
        return i, s, e_y, pc.th[i]

    def step(self, x: float, y: float, heading: float, v: float, now: float) -> FollowCommand:
        """The command for the tractor at (x, y, heading) (m, rad, plan frame).

        :param v: m/s, the measured speed (signed), for the preview and cusps.
        :param now: s, monotonic time of the cycle.
        """
        pc = self.pieces[self.piece]
        _, s, e_y, th_ref = self._project(pc, x, y)
        e_th = wrap(heading - th_ref)
        rest = max(pc.length - s, 0.0)
        remaining = rest + sum(p.length for p in self.pieces[self.piece + 1:])
        cmd = FollowCommand(0.0, 0.0, self.piece, remaining, e_y, e_th)
        if self.failure or self.finished:
            cmd.failed, cmd.done = self.failure, self.finished
            cmd.steering_angle = self._angle(pc.k[-1])
            return cmd
        if abs(e_y) > self.p.max_track_error or abs(e_th) > self.p.max_heading_error:
            self.failure = ("off the planned path by %.2f m, %.0f deg (limits %.2f m, %.0f deg)"
                            % (e_y, math.degrees(e_th), self.p.max_track_error,
                               math.degrees(self.p.max_heading_error)))
            cmd.failed = self.failure
            return cmd
        last = self.piece == len(self.pieces) - 1
        if rest <= self.p.stop_tolerance:
            if last:
                self.finished = True
                cmd.done = True
                cmd.steering_angle = self._angle(pc.k[-1])
                return cmd
            # a cusp: stand, steer to the next piece's curvature, then go on
            nxt = self.pieces[self.piece + 1]
            if self.stand_until is None:
                if abs(v) > 0.05:
                    cmd.steering_angle = self._angle(pc.k[-1])
                    cmd.standing = True
                    return cmd
                turn = abs(math.atan(nxt.k[0] * self.g.wheelbase)
                           - math.atan(pc.k[-1] * self.g.wheelbase))
                self.stand_until = now + turn / self.g.max_steering_rate + self.p.settle_s
            if now < self.stand_until:
                cmd.steering_angle = self._angle(nxt.k[0])
                cmd.standing = True
                return cmd
            self.stand_until = None
            self.piece += 1
            self.index = 0
            return self.step(x, y, heading, v, now)
        # the curvature law, previewing the path by the actuator's lag
        ahead = s + abs(v) * self.p.preview_s
        k_ref = float(np.interp(ahead, pc.s, pc.k))
        L = self.p.track_length
        kappa = k_ref - e_y / (L * L) - 2.0 * pc.direction * e_th / L
        cmd.steering_angle = self._angle(kappa)
        # speed: the cruise, braking into the stop point, never below creep
        brake = math.sqrt(2.0 * self.p.decel * rest)
        cmd.speed = pc.direction * max(min(self.speed, brake), self.p.creep_speed)
        return cmd

    def _angle(self, kappa: float) -> float:
        lim = self.g.max_steering_angle
        return max(-lim, min(lim, math.atan(kappa * self.g.wheelbase)))
