# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Headland turns: from the end of one lane into the next (no ROS).

Frame of a turn (m, rad): x along the lane just left, 0 at the row ends and
positive into the headland; y to the left; the turn starts with base_link at
``(x0, 0)`` heading +x and must end at ``(x_end, offset)`` heading -x, in
front of the next lane (``offset`` > 0: the next lane is to the left). The
headland is free ground for ``0 < x < depth``; the footprint keeps
``margin`` from its far edge, and up to ``margin`` beyond the row ends
(x < margin) it must stay ``margin`` inside the lane just left or the next
one.

A path is a list of :class:`Segment`: a length of travel (forwards or in
reverse) along which the curvature goes linearly from one value to another
(an arc when they are equal, a clothoid when not). Curvature changes while
driving are limited by the steering rate (``max_steering_rate / wheelbase``
per second, the slowest case at straight wheels), so that the path is one
the tractor can follow at the planned speed; at a cusp (a change of
direction) the tractor stands and steers.

Three kinds are tried, each from a template of segments whose lengths are
solved for the end pose (scipy.optimize.least_squares), and checked against
the headland and the row ends:

* ``u_turn``: turn towards the next lane, half a circle (or two quarters with
  a straight between), into the lane; needs an offset of at least twice the
  turning radius (a skip-row turn for this tractor).
* ``omega``: first away from the next lane, then a loop of more than 180 deg
  towards it, then away again: the bulb turn into an adjacent lane when the
  offset is less than two radii.
* ``k_turn``: forward arc, reverse arc, forward arc: a three-point turn with
  reversing for a shallow headland.

The feasible kind that takes least time wins; :class:`TurnPlan` says why the
others were not chosen. No feasible kind raises :class:`TurnInfeasible`.
"""

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.optimize import least_squares

if TYPE_CHECKING:  # for the hints only: the planner itself needs no tractor module
    from orchard_tractor import TractorModel

__all__ = ["TurnGeometry", "Segment", "TurnPlan", "TurnInfeasible", "plan_turn",
           "integrate", "KINDS"]

KINDS = ("u_turn", "omega", "k_turn")
#: Kinds that reverse (planned only where no forward kind fits).
REVERSING = ("k_turn",)
#: Spacing (m) of the poses a path is checked and followed on.
STEP_M = 0.05
#: Straight leads (m) out of the lane tried before a turn, shortest first.
LEADS_M = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)


class TurnInfeasible(ValueError):
    """No kind of turn fits; the message says why each failed."""


@dataclass(frozen=True)
class TurnGeometry:
    """What the planner needs of the tractor and the block (m, rad, m/s)."""

    wheelbase: float
    max_steering_angle: float       #: rad
    max_steering_rate: float        #: rad/s
    front: float                    #: footprint: base_link to the bumper
    rear: float                     #: footprint: base_link to the hitch
    half_width: float
    lane_width: float               #: of the lane just left and the next one
    margin: float = 0.3             #: kept from the headland's edge and the rows
    curvature_use: float = 0.9      #: share of the tightest curvature planned with

    @classmethod
    def from_tractor(cls, tractor: "TractorModel", lane_width: float,
                     **kwargs: float) -> "TurnGeometry":
        """From an :class:`orchard_tractor.TractorModel` and the lane width (m)."""
        fp = tractor.footprint
        return cls(wheelbase=tractor.wheelbase, max_steering_angle=tractor.max_steering_angle,
                   max_steering_rate=tractor.max_steering_rate, front=fp.front, rear=fp.rear,
                   half_width=fp.half_width, lane_width=lane_width, **kwargs)

    @property
    def max_curvature(self) -> float:
        """1/m, at full steering lock."""
        return math.tan(self.max_steering_angle) / self.wheelbase

    @property
    def turn_curvature(self) -> float:
        """1/m, the curvature turns are planned with (a margin for the follower)."""
        return self.curvature_use * self.max_curvature

    @property
    def min_radius(self) -> float:
        """m, the turning radius at full lock (3.0 m for wheelbase 2.10 m, 35 deg)."""
        return 1.0 / self.max_curvature


@dataclass
class Segment:
    """A length s (m) driven forwards (direction +1) or in reverse (-1),
    the curvature going linearly from k0 to k1 (1/m, + left)."""

    length: float
    k0: float
    k1: float
    direction: int = 1


@dataclass
class TurnPlan:
    """A feasible turn."""

    kind: str
    segments: List[Segment]
    poses: np.ndarray               #: (N, 4): x, y, heading (rad), direction, every STEP_M
    duration_s: float               #: at the planned speed, cusps included
    length_m: float                 #: travelled, both directions
    max_excursion_m: float          #: deepest point of the footprint into the headland
    reasons: Dict[str, str] = field(default_factory=dict)   #: why each other kind was not chosen

    @property
    def why(self) -> str:
        """One line: the kind chosen and why not the others."""
        others = "; ".join("%s: %s" % kv for kv in self.reasons.items())
        tail = (" (" + others + ")") if others else ""
        return "%s, %.1f s%s" % (self.kind, self.duration_s, tail)


def integrate(segments: Sequence[Segment], start: Tuple[float, float, float] = (0.0, 0.0, 0.0),
              step: float = STEP_M) -> np.ndarray:
    """Poses along a path: (N, 4) rows x, y (m), heading (rad), direction.

    Each segment is integrated in steps of at most ``step`` (m), each step
    the exact arc of the curvature at its middle.
    """
    ks, ds, dirs = [], [], []
    for seg in segments:
        n = max(1, int(math.ceil(abs(seg.length) / step)))
        ks.append(seg.k0 + (seg.k1 - seg.k0) * (np.arange(n) + 0.5) / n)
        ds.append(np.full(n, seg.direction * seg.length / n))
        dirs.append(np.full(n, seg.direction))
    x0, y0, th0 = start
    if not ks:
        return np.array([[x0, y0, th0, 1.0]])
    k, d, direction = np.concatenate(ks), np.concatenate(ds), np.concatenate(dirs)
    dth = k * d
    th = th0 + np.concatenate([[0.0], np.cumsum(dth)])
    # chord of an arc: d * sin(dth/2) / (dth/2) along the mean heading
    chord = d * np.sinc(dth / (2.0 * math.pi))
    mid = th[:-1] + 0.5 * dth
    x = x0 + np.concatenate([[0.0], np.cumsum(chord * np.cos(mid))])
    y = y0 + np.concatenate([[0.0], np.cumsum(chord * np.sin(mid))])
    out = np.empty((len(th), 4))
    out[:, 0], out[:, 1], out[:, 2] = x, y, th
    out[0, 3] = direction[0]
    out[1:, 3] = direction
    return out


def _footprint(poses: np.ndarray, g: TurnGeometry) -> np.ndarray:
    """Footprint corners (N*4, 2) at every pose."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    pts = []
    for fx, fy in ((g.front, g.half_width), (g.front, -g.half_width),
                   (-g.rear, -g.half_width), (-g.rear, g.half_width)):
        pts.append(np.column_stack([poses[:, 0] + c * fx - s * fy,
                                    poses[:, 1] + s * fx + c * fy]))
    return np.vstack(pts)


class _Template(object):
    """A kind of turn: segments from a few free lengths (m)."""

    def __init__(self, kind: str, g: TurnGeometry, offset: float, speed: float):
        self.kind = kind
        self.g = g
        self.side = 1.0 if offset > 0 else -1.0
        self.k = g.turn_curvature
        # curvature change per metre the steering rate allows at this speed
        self.k_rate = (g.max_steering_rate / g.wheelbase) / max(speed, 1e-3)

    def _ramp(self, k0: float, k1: float, direction: int = 1) -> Segment:
        return Segment(abs(k1 - k0) / self.k_rate, k0, k1, direction)

    def segments(self, p: Sequence[float], extra: float = 0.0,
                 lead: float = 0.0) -> List[Segment]:
        """The path for the free lengths p, the fixed one extra, after a
        straight lead (m) further out of the lane."""
        k, sd = self.k, self.side
        head = [Segment(lead, 0, 0)] if lead > 0.0 else []
        if self.kind == "u_turn":
            arc, mid = p
            return head + [self._ramp(0, sd * k), Segment(arc, sd * k, sd * k),
                           self._ramp(sd * k, 0), Segment(mid, 0, 0), self._ramp(0, sd * k),
                           Segment(arc, sd * k, sd * k), self._ramp(sd * k, 0)]
        if self.kind == "omega":
            # away at a share a of the turn curvature (a = 0: a U-turn with
            # clothoids), the loop, back at the same share
            a, away, loop, back = p
            ka = -sd * min(max(a, 0.0), 1.0) * k
            return head + [self._ramp(0, ka), Segment(away, ka, ka),
                           self._ramp(ka, sd * k), Segment(loop, sd * k, sd * k),
                           self._ramp(sd * k, ka), Segment(back, ka, ka),
                           self._ramp(ka, 0)]
        # k_turn: forwards towards the lane, reverse (extra m) the other way, forwards in
        fwd1, fwd2 = p
        return head + [self._ramp(0, sd * k), Segment(fwd1, sd * k, sd * k),
                       Segment(extra, -sd * k, -sd * k, -1), Segment(fwd2, sd * k, sd * k),
                       self._ramp(sd * k, 0)]

    def guesses(self, offset: float) -> List[Tuple[Tuple[float, float], float]]:
        """(free lengths, fixed length) to start the solver from, around the
        arcs of the same turn without clothoids."""
        r = 1.0 / self.k
        d = abs(offset)
        if self.kind == "u_turn":
            return [((0.5 * math.pi * r, max(d - 2 * r, 0.0)), 0.0)]
        if self.kind == "omega":
            xc2 = 4 * r * r - (0.5 * d + r) ** 2
            if xc2 <= 0.0:
                # wide enough for a U-turn: a loop barely swinging away
                return [((0.05, 0.0, math.pi * r, 0.0), 0.0)] if d < 2.5 * r else []
            alpha = 0.5 * math.pi - math.atan2(0.5 * d + r, math.sqrt(xc2))
            # the arc away first, longer or shorter than the symmetric one
            return [((a, f * alpha * r, (math.pi + 2 * alpha) * r, alpha * r), 0.0)
                    for a in (1.0, 0.5, 0.2) for f in (1.0, 0.5, 1.5)]
        return [((f * r, (math.pi - f + b) * r), b * r)
                for b in np.arange(0.1, 2.0, 0.15) for f in (0.6, 1.0, 1.4, 1.8)]


def plan_turn(g: TurnGeometry, offset: float, depth: float, speed: float,
              x0: float = 0.5, kinds: Sequence[str] = KINDS,
              prefer: Optional[str] = None) -> TurnPlan:
    """The quickest feasible turn into the next lane.

    :param g: the tractor and the lanes.
    :param offset: m, lateral offset of the next lane's centreline (+ left):
        the lane spacing times the lanes skipped plus one.
    :param depth: m, free headland beyond the row ends.
    :param speed: m/s, the speed the turn is driven at (sets the clothoids).
    :param x0: m, base_link beyond the row ends where the turn starts.
    :param kinds: the kinds tried.
    :param prefer: a kind to take whenever it is feasible.
    :returns: the plan; it ends heading into the next lane on its centreline,
        in the headland; its ``reasons`` say why the other kinds were not chosen.
    :raises TurnInfeasible: no kind fits (the message says why for each).
    :raises ValueError: a bad argument.
    """
    if not (math.isfinite(offset) and abs(offset) > 1e-3):
        raise ValueError("offset must be a finite non-zero distance, got %r" % offset)
    if not (math.isfinite(depth) and depth > 0.0):
        raise ValueError("depth must be > 0 m, got %r" % depth)
    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError("speed must be > 0 m/s, got %r" % speed)
    for k in kinds:
        if k not in KINDS:
            raise ValueError("kind must be one of %s, got %r" % ("|".join(KINDS), k))
    found: Dict[str, TurnPlan] = {}
    reasons: Dict[str, str] = {}
    # forward kinds first: reversing is only planned where no forward turn fits
    order = sorted(kinds, key=lambda k: (k in REVERSING, KINDS.index(k)))
    for kind in order:
        if kind in REVERSING and prefer != kind and any(k not in REVERSING for k in found):
            reasons[kind] = "not needed: a turn without reversing fits"
            continue
        plan, why = _solve(kind, g, offset, depth, speed, x0)
        if plan is None:
            reasons[kind] = why
        else:
            found[kind] = plan
    if not found:
        raise TurnInfeasible("no turn fits a %.1f m headland for a %+.1f m offset: %s"
                             % (depth, offset, "; ".join("%s: %s" % kv
                                                         for kv in reasons.items())))
    if prefer in found:
        best = found[prefer]
    else:
        best = min(found.values(), key=lambda p: p.duration_s)
    for kind, p in found.items():
        if p is not best:
            reasons[kind] = ("%s preferred" % best.kind if prefer == best.kind else
                             "slower (%.1f s)" % p.duration_s)
    best.reasons = reasons
    return best


def _solve(kind: str, g: TurnGeometry, offset: float, depth: float, speed: float,
           x0: float) -> Tuple[Optional[TurnPlan], str]:
    t = _Template(kind, g, offset, speed)
    if kind == "u_turn" and abs(offset) < 2.0 / t.k - 1e-6:
        return None, ("needs an offset of at least 2 radii (%.1f m), the next lane is %.1f m"
                      % (2.0 / t.k, abs(offset)))

    def end_error(p, extra):
        poses = integrate(t.segments(np.maximum(p, 0.0), extra), (x0, 0.0, 0.0), step=0.1)
        e_y = poses[-1, 1] - offset
        e_th = math.atan2(math.sin(poses[-1, 2] - math.pi), math.cos(poses[-1, 2] - math.pi))
        return np.array([e_y, e_th])

    guesses = t.guesses(offset)
    if not guesses:
        return None, "the offset is too wide for a loop of this radius"
    solutions = []
    for free, extra in guesses:
        upper = np.full(len(free), np.inf)
        if kind == "omega":
            upper[0] = 1.0      # the share of the curvature swinging away
        sol = least_squares(end_error, np.array(free), args=(extra,), bounds=(0.0, upper),
                            xtol=1e-10, ftol=1e-10, max_nfev=200)
        if np.max(np.abs(sol.fun)) <= 0.01:
            solutions.append((sol.x, extra))
    if not solutions:
        return None, "no solution for the end pose"
    best, best_why, closest = None, "", float("inf")
    # a straight lead further out of the lane moves the whole turn into the
    # headland (the end pose only shifts along x) and may clear the row ends
    for lead in LEADS_M:
        for free, extra in solutions:
            plan, why, reach = _check(kind, t.segments(free, extra, lead), g, offset, depth,
                                      speed, x0)
            if plan is None:
                # report the failure that came closest to fitting
                if reach < closest:
                    closest, best_why = reach, why
                continue
            if best is None or plan.duration_s < best.duration_s:
                best = plan
    return best, ("" if best else best_why)


def _check(kind: str, segments: List[Segment], g: TurnGeometry, offset: float, depth: float,
           speed: float, x0: float) -> Tuple[Optional[TurnPlan], str, float]:
    """(the plan, "", excursion) when the path fits, else (None, why, excursion m)."""
    segments = [s for s in segments if s.length > 1e-6]
    poses = integrate(segments, (x0, 0.0, 0.0))
    corners = _footprint(poses, g)
    deepest = float(np.max(corners[:, 0]))
    if deepest > depth - g.margin:
        return None, ("the footprint reaches %.1f m into the headland, %.1f m are free"
                      % (deepest, depth)), deepest
    # up to the margin beyond the row ends only inside the two lanes (the
    # rows end in trees whose canopies reach past the row-end line)
    inside = corners[:, 0] < g.margin
    if inside.any():
        y = corners[inside, 1]
        half = 0.5 * g.lane_width - g.margin
        ok = (np.abs(y) <= half) | (np.abs(y - offset) <= half)
        if not ok.all():
            return None, "the footprint sweeps over the row ends", float("inf")
    k_max = g.max_curvature
    if max(max(abs(s.k0), abs(s.k1)) for s in segments) > k_max + 1e-9:
        return None, "tighter than the steering allows", float("inf")
    length = float(sum(s.length for s in segments))
    cusps = sum(1 for a, b in zip(segments, segments[1:]) if a.direction != b.direction)
    steer_s = 0.0
    for a, b in zip(segments, segments[1:]):
        if a.direction != b.direction:
            # at a cusp the tractor stands and steers to the next curvature
            da = abs(math.atan(b.k0 * g.wheelbase) - math.atan(a.k1 * g.wheelbase))
            steer_s += da / g.max_steering_rate
    # a stop and a start at each cusp: v/a twice, at 0.5 m/s^2
    duration = length / speed + steer_s + cusps * 2.0 * speed / 0.5
    return TurnPlan(kind=kind, segments=segments, poses=poses, duration_s=duration,
                    length_m=length, max_excursion_m=deepest), "", deepest
