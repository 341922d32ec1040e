# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Driving a block of lanes: row following, headland turns, re-acquisition (no ROS).

:class:`Mission` is stepped once per control cycle. It tells the row
controller's supervisor what to do through a
:class:`orchard_control.supervisor.Guidance`:

* ``row`` while a lane is followed; the supervisor's own row-end stop ends
  the lane. On the way the mission anchors the coming turn: each valid
  estimate that sees the row end (``end_of_row_distance`` within
  ``anchor_range``) places the lane's centreline and its row end in the
  odometry frame; the median of the newest ``anchor_count`` is the turn's
  frame (x along the lane just left, 0 at the row end, y to the left).
* ``path`` through the turn, planned for the block's geometry when the
  mission starts (an infeasible turn refuses the mission: the tractor stays
  stopped), followed on odometry, then ``entry_length`` metres straight into
  the next lane. While in the next lane the detector must confirm it
  (``confirm_count`` estimates in a row: valid, confident, lateral and
  heading errors within limits and agreeing with where odometry puts the
  tractor) before row following takes over, moving.
* ``hold`` when paused, cancelled, done, or when the lane is not confirmed
  within ``acquire_timeout`` of standing at the end of the entry (reason
  ``lane_not_found``).

Obstacles on the turn: the returns of every scan are cut into clusters where
consecutive returns lie more than ``obstacle_cluster_radius`` apart; the
clusters at least ``obstacle_min_width`` wide (weeds are not, as in the row
detector) are kept, in the turn frame, on a 0.1 m grid for the turn; the
first pose of the remaining path whose footprint (grown by ``path_margin``)
holds ``obstacle_min_cells`` of them gives the guidance's obstacle distance.
The scanner looks forwards: what lies behind the tractor when it reverses is
known only from what it saw before.
"""

import bisect
import collections
import enum
import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from orchard_tractor import finite

from orchard_control.block import Block, TurnSpec
from orchard_control.supervisor import Guidance
from orchard_control.turn_follower import FollowerParams, TurnFollower, wrap
from orchard_control.turn_planner import (KINDS, Segment, TurnGeometry, TurnPlan, integrate,
                                          plan_turn)

__all__ = ["Phase", "MissionParams", "Mission", "Feedback", "TurnRecord", "OdomHistory", "Pose",
           "compose", "inverse", "with_entry"]

Pose = Tuple[float, float, float]    #: x, y (m), heading (rad)


def compose(a: Pose, b: Pose) -> Pose:
    """The pose b given in frame a, expressed in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(a: Pose) -> Pose:
    """The pose of the parent frame in frame a."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], wrap(-a[2]))


def with_entry(plan: TurnPlan, length: float, x0: float) -> TurnPlan:
    """The plan followed by ``length`` m straight ahead (into the next lane).

    :param x0: m, where the plan starts (its first pose's x; y = 0, heading 0).
    """
    segments = list(plan.segments) + [Segment(length, 0.0, 0.0)]
    return TurnPlan(kind=plan.kind, segments=segments,
                    poses=integrate(segments, (x0, 0.0, 0.0)), duration_s=plan.duration_s,
                    length_m=plan.length_m, max_excursion_m=plan.max_excursion_m,
                    reasons=plan.reasons)


def wide_clusters(points: np.ndarray, split: float, min_width: float) -> np.ndarray:
    """The returns of the clusters at least min_width wide.

    :param points: (N, 2) returns in beam order (m).
    :param split: m, a larger gap between consecutive returns starts a new cluster.
    :param min_width: m, the least diagonal of a cluster's bounding box.
    :returns: (M, 2) the returns of the wide clusters, in order.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) < 2:
        return points[:0]
    gaps = np.hypot(*np.diff(points, axis=0).T)
    starts = np.concatenate([[0], np.flatnonzero(gaps > split) + 1])
    lo = np.minimum.reduceat(points, starts, axis=0)
    hi = np.maximum.reduceat(points, starts, axis=0)
    wide = np.hypot(*(hi - lo).T) >= min_width
    keep = np.repeat(wide, np.diff(np.concatenate([starts, [len(points)]])))
    return points[keep]


class Phase(str, enum.Enum):
    """Where the mission is (compares equal to its string value)."""

    IDLE = "idle"            #: no mission
    ROW = "row"              #: following a lane
    TURN = "turn"            #: on the headland turn and the entry into the next lane
    ACQUIRE = "acquire"      #: standing at the end of the entry, waiting for the lane
    PAUSED = "paused"
    DONE = "done"            #: every lane driven
    FAILED = "failed"        #: stopped for good; the result's reason says why
    CANCELLED = "cancelled"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class MissionParams:
    """How a block is driven (m, s, rad, m/s)."""

    speed: float = 0.8               #: m/s, in the lanes and on the turns
    turn_start: float = 0.5          #: m past the row end a turn begins (the row-end stop)
    entry_length: float = 4.0        #: m driven straight into the next lane on odometry
    acquire_timeout: float = 5.0     #: s standing at the end of the entry for the lane
    confirm_count: int = 3           #: estimates in a row that confirm the next lane
    max_lateral: float = 0.5         #: m, lateral error a confirming estimate may have
    max_heading: float = math.radians(10.0)     #: rad, heading error of one
    min_confidence: float = 0.3
    max_disagreement: float = 0.75   #: m, between its lateral error and odometry's
    anchor_range: float = 15.0       #: m, row-end sightings nearer than this anchor a turn
    anchor_count: int = 9            #: newest sightings whose median anchors it
    path_margin: float = 0.1         #: m, the footprint grown by this on the path check
    obstacle_min_cells: int = 3      #: grid cells (0.1 m) a return must fill to count
    obstacle_cluster_radius: float = 0.15  #: m, a larger jump between returns splits clusters
    obstacle_min_width: float = 0.12  #: m, a cluster this wide is an obstacle (weeds are not)
    obstacle_lookahead: float = 10.0  #: m of remaining path checked
    curvature_use: float = 0.9       #: share of full lock turns are planned with
    margin: float = 0.3              #: m kept from the headland's edge and the row ends

    def __post_init__(self) -> None:
        for name in ("speed", "entry_length", "acquire_timeout", "max_lateral", "max_heading",
                     "max_disagreement", "anchor_range", "obstacle_lookahead", "curvature_use",
                     "obstacle_cluster_radius"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    finite(v) and v > 0.0):
                raise ValueError("%s must be a finite number > 0, got %r" % (name, v))
        for name in ("turn_start", "path_margin", "margin", "min_confidence",
                     "obstacle_min_width"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    finite(v) and v >= 0.0):
                raise ValueError("%s must be a finite number >= 0, got %r" % (name, v))
        for name in ("confirm_count", "anchor_count", "obstacle_min_cells"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError("%s must be an integer >= 1, got %r" % (name, v))
        if self.curvature_use > 1.0:
            raise ValueError("curvature_use must be at most 1, got %r" % self.curvature_use)
        if self.min_confidence > 1.0:
            raise ValueError("min_confidence must be at most 1, got %r" % self.min_confidence)


@dataclass
class Feedback:
    """What the mission reports each cycle (the action's feedback)."""

    phase: Phase
    lane_k: int                  #: position in the mission's lane list (-1: none)
    lane: int                    #: lane index (-1: none)
    distance_m: float            #: travelled in this lane or turn
    remaining_m: float           #: of the turn and entry (NaN outside them)
    turn_kind: str = ""
    detail: str = ""


@dataclass
class TurnRecord:
    """One turn as driven."""

    from_lane: int
    to_lane: int
    kind: str
    planned_s: float             #: the plan's duration at the mission's speed
    planned_excursion_m: float   #: the plan's deepest footprint point beyond the row ends
    entry_m: float = 0.0         #: the straight into the next lane after the turn
    start: float = float("nan")  #: s, the turn began (the tractor left the row end)
    end: float = float("nan")    #: s, the turn's path ended (the entry straight begins)
    handover: float = float("nan")   #: s, the next lane was confirmed
    why: str = ""

    @property
    def duration_s(self) -> float:
        """s, from leaving the row end to the end of the turn's path."""
        return self.end - self.start

    @property
    def handover_s(self) -> float:
        """s, from leaving the row end to following the next lane."""
        return self.handover - self.start


class OdomHistory(object):
    """Recent odometry poses, looked up at an estimate's stamp."""

    def __init__(self, seconds: float = 5.0) -> None:
        self.seconds = seconds
        self.t: collections.deque = collections.deque()
        self.p: collections.deque = collections.deque()

    def add(self, stamp: float, pose: Pose) -> None:
        """Keep the pose (x m, y m, yaw rad) at ROS time stamp (s)."""
        if self.t and stamp < self.t[-1]:
            # the clock stepped back: start again
            self.t.clear()
            self.p.clear()
        self.t.append(stamp)
        self.p.append(pose)
        while self.t and self.t[0] < stamp - self.seconds:
            self.t.popleft()
            self.p.popleft()

    def at(self, stamp: float) -> Optional[Pose]:
        """The pose at stamp (interpolated), None outside the history."""
        if not self.t or stamp < self.t[0] - 0.05 or stamp > self.t[-1] + 0.2:
            return None
        i = bisect.bisect_left(list(self.t), stamp)
        if i <= 0:
            return self.p[0]
        if i >= len(self.t):
            return self.p[-1]
        t0, t1 = self.t[i - 1], self.t[i]
        a, b = self.p[i - 1], self.p[i]
        f = (stamp - t0) / (t1 - t0) if t1 > t0 else 1.0
        return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]),
                wrap(a[2] + f * wrap(b[2] - a[2])))

    @property
    def newest(self) -> Optional[Pose]:
        return self.p[-1] if self.p else None


class Mission(object):
    """A block driven lane by lane.

    :param block: the block (lanes, headland, geometry).
    :param g: the tractor (footprint, steering) as the turn planner needs it,
        with the block's lane width.
    :param params: how to drive it.
    :param follower: how turns are followed.
    """

    def __init__(self, block: Block, g: TurnGeometry, params: Optional[MissionParams] = None,
                 follower: Optional[FollowerParams] = None) -> None:
        self.block = block
        self.g0 = g
        self.p = params or MissionParams()
        self.fp = follower or FollowerParams()
        self.phase = Phase.IDLE
        self.lanes: List[int] = []
        self.k = -1
        self.completed = 0
        self.plans: List[TurnPlan] = []
        self.specs: List[TurnSpec] = []
        self.records: List[TurnRecord] = []
        self.reason = ""
        self.detail = ""
        self.odom = OdomHistory()
        self.v = 0.0
        self.anchors: collections.deque = collections.deque(maxlen=self.p.anchor_count)
        self.frame: Optional[Pose] = None      # turn frame in odom
        self.follower: Optional[TurnFollower] = None
        self.confirmed = 0
        self.acquire_since: Optional[float] = None
        self.paused_from: Optional[Phase] = None
        self.controller = ("", "", "")          # state, reason, latched
        self.phase_odo = 0.0                    # travel since the phase began
        self._last_pose: Optional[Pose] = None
        self.grid: Dict[Tuple[int, int], int] = {}
        self.last_cmd = None
        self.obstacle_distance = float("inf")
        self.obstacle_at: Optional[Tuple[float, float]] = None   # turn frame, m

    # --- mission ----------------------------------------------------------
    def start(self, now: float, lanes: Optional[Sequence[int]] = None,
              kinds: Sequence[str] = KINDS, prefer: Optional[str] = None) -> List[TurnPlan]:
        """Plan every turn and begin with the first lane.

        The tractor is in the first lane, facing along the block's +x.

        :param lanes: lane indices replacing the block's (already checked
            against the block by :func:`orchard_control.block.parse_block`).
        :param kinds: the kinds of turn allowed.
        :param prefer: a kind taken wherever it fits.
        :returns: the plans, one per turn.
        :raises orchard_control.turn_planner.TurnInfeasible: a turn does not
            fit; nothing starts.
        """
        lanes = list(self.block.lanes if lanes is None else lanes)
        specs = self.block.turns(lanes)
        plans = []
        for spec in specs:
            g = TurnGeometry(**{**self.g0.__dict__, "lane_width": spec.lane_width,
                                "curvature_use": self.p.curvature_use,
                                "margin": self.p.margin})
            try:
                plan = plan_turn(g, spec.offset, spec.depth, self.p.speed, x0=self.p.turn_start,
                                 kinds=kinds, prefer=prefer)
            except ValueError as exc:
                raise type(exc)("turn from lane %d to lane %d: %s"
                                % (spec.from_lane, spec.to_lane, exc))
            plans.append(with_entry(plan, self.p.entry_length + plan.poses[-1, 0],
                                    self.p.turn_start))
        self.lanes, self.specs, self.plans = lanes, specs, plans
        self.records = [TurnRecord(s.from_lane, s.to_lane, p.kind, p.duration_s,
                                   p.max_excursion_m, p.segments[-1].length, why=p.why)
                        for s, p in zip(specs, plans)]
        self.k = 0
        self.completed = 0
        self.reason = ""
        self.detail = ""
        self._enter(Phase.ROW)
        return plans

    def pause(self) -> Tuple[bool, str]:
        """Hold the tractor where it is; :meth:`resume` goes on."""
        if self.phase not in (Phase.ROW, Phase.TURN, Phase.ACQUIRE):
            return False, "nothing to pause (%s)" % self.phase
        self.paused_from = self.phase
        self.phase = Phase.PAUSED
        return True, "paused in %s" % self.paused_from

    def resume(self) -> Tuple[bool, str]:
        """Go on after :meth:`pause`."""
        if self.phase != Phase.PAUSED:
            return False, "not paused (%s)" % self.phase
        self.phase = self.paused_from
        self.paused_from = None
        if self.phase == Phase.ACQUIRE:
            self.acquire_since = None
        return True, "resumed in %s" % self.phase

    def cancel(self) -> None:
        """Stop the mission: the tractor is held."""
        if self.phase in (Phase.DONE, Phase.FAILED, Phase.CANCELLED, Phase.IDLE):
            return
        self.phase = Phase.CANCELLED
        self.reason = "cancelled"

    @property
    def active(self) -> bool:
        """Whether the mission still drives (or is paused)."""
        return self.phase in (Phase.ROW, Phase.TURN, Phase.ACQUIRE, Phase.PAUSED)

    @property
    def lanes_completed(self) -> int:
        """Lanes driven to their row end."""
        return self.completed

    def _enter(self, phase: Phase) -> None:
        self.phase = phase
        self.phase_odo = 0.0
        if phase == Phase.ROW:
            self.anchors.clear()
            self.frame = None
            self.follower = None

    def _fail(self, reason: str, detail: str) -> None:
        self.phase = Phase.FAILED
        self.reason = reason
        self.detail = detail

    # --- inputs -----------------------------------------------------------
    def set_odometry(self, stamp: float, pose: Pose, v: float) -> None:
        """Odometry: base_link in the odom frame at ROS time stamp (m, rad), speed (m/s)."""
        if self._last_pose is not None:
            self.phase_odo += math.hypot(pose[0] - self._last_pose[0],
                                         pose[1] - self._last_pose[1])
        self._last_pose = pose
        self.odom.add(stamp, pose)
        self.v = float(v)

    def set_controller(self, state: str, reason: str, latched: str) -> None:
        """The row controller's state, reason and latch (ControllerState)."""
        self.controller = (state, reason, latched)

    def set_estimate(self, stamp: float, valid: bool, lateral: float, heading: float,
                     confidence: float, end_of_row: float) -> None:
        """A row estimate (RowEstimate fields, base_link frame; stamp s)."""
        if not valid or not (math.isfinite(lateral) and math.isfinite(heading)):
            if self.phase in (Phase.TURN, Phase.ACQUIRE):
                self.confirmed = 0
            return
        pose = self.odom.at(stamp)
        if pose is None:
            return
        if self.phase == Phase.ROW and math.isfinite(end_of_row) \
                and 0.0 <= end_of_row <= self.p.anchor_range:
            # the row end on the centreline, in odom
            c, s = math.cos(heading), math.sin(heading)
            end = (-lateral * s + end_of_row * c, lateral * c + end_of_row * s, heading)
            self.anchors.append(compose(pose, end))
        elif self.phase in (Phase.TURN, Phase.ACQUIRE) and self.frame is not None:
            self._confirm(pose, lateral, heading, confidence)

    def _confirm(self, pose, lateral, heading, confidence):
        """Count an estimate that shows the next lane where odometry expects it."""
        if self.follower is None or self.follower.piece < len(self.follower.pieces) - 1:
            self.confirmed = 0
            return
        spec = self.specs[self.k]
        x, y, th = compose(inverse(self.frame), pose)
        predicted = (spec.offset - y) * math.cos(th)
        ok = (confidence >= self.p.min_confidence and abs(lateral) <= self.p.max_lateral
              and abs(heading) <= self.p.max_heading
              and abs(lateral - predicted) <= self.p.max_disagreement
              and abs(wrap(th - math.pi)) < math.radians(30.0))
        self.confirmed = self.confirmed + 1 if ok else 0

    def set_points(self, stamp: float, points: np.ndarray) -> None:
        """Keep a scan's wide clusters while a turn is driven.

        Scan returns (N, 2) in base_link (m), in beam order, at ROS time
        stamp: the wide clusters among them are kept, in the turn frame,
        while a turn is driven."""
        if self.phase not in (Phase.TURN, Phase.ACQUIRE, Phase.PAUSED) or self.frame is None:
            return
        pose = self.odom.at(stamp)
        if pose is None:
            return
        points = wide_clusters(points, self.p.obstacle_cluster_radius, self.p.obstacle_min_width)
        if len(points) == 0:
            return
        x, y, th = compose(inverse(self.frame), pose)
        c, s = math.cos(th), math.sin(th)
        px = x + c * points[:, 0] - s * points[:, 1]
        py = y + s * points[:, 0] + c * points[:, 1]
        # one dict update per distinct 0.1 m cell, not per return
        cells = np.unique(np.floor(np.stack((px, py), axis=1) / 0.1).astype(int), axis=0)
        self.grid.update(dict.fromkeys(map(tuple, cells.tolist()), 1))

    # --- cycle --------------------------------------------------------------
    def _anchor(self) -> Optional[Pose]:
        """The turn frame in odom from the row-end sightings (median)."""
        if not self.anchors:
            return None
        a = np.array(self.anchors)
        ref = a[-1, 2]
        th = ref + float(np.median([wrap(t - ref) for t in a[:, 2]]))
        origin = (float(np.median(a[:, 0])), float(np.median(a[:, 1])), wrap(th))
        # the turn frame's origin lies beyond this lane's row end by end_shift
        return compose(origin, (self.specs[self.k].end_shift, 0.0, 0.0))

    def _path_obstacle(self, x, y) -> float:
        """m along the remaining path to the first pose whose grown footprint
        holds obstacle_min_cells grid cells; +Inf when clear. Sets
        obstacle_at to the centre of those cells (turn frame, m), else None."""
        self.obstacle_at = None
        f = self.follower
        if f is None or not self.grid:
            return float("inf")
        cells = np.array(list(self.grid.keys()), dtype=float) * 0.1 + 0.05
        near = np.hypot(cells[:, 0] - x, cells[:, 1] - y) <= self.p.obstacle_lookahead + 4.0
        cells = cells[near]
        if len(cells) == 0:
            return float("inf")
        g, m = self.g0, self.p.path_margin
        travelled = 0.0
        for k in range(f.piece, len(f.pieces)):
            pc = f.pieces[k]
            i0 = f.index if k == f.piece else 0
            s0 = pc.s[i0]
            for i in range(i0, len(pc.x), 2):
                d = travelled + pc.s[i] - s0
                if d > self.p.obstacle_lookahead:
                    return float("inf")
                c, s = math.cos(pc.th[i]), math.sin(pc.th[i])
                dx, dy = cells[:, 0] - pc.x[i], cells[:, 1] - pc.y[i]
                lx, ly = c * dx + s * dy, -s * dx + c * dy
                inside = ((lx <= g.front + m) & (lx >= -g.rear - m)
                          & (np.abs(ly) <= g.half_width + m))
                if int(np.count_nonzero(inside)) >= self.p.obstacle_min_cells:
                    self.obstacle_at = (float(np.mean(cells[inside, 0])),
                                        float(np.mean(cells[inside, 1])))
                    return d
            travelled += pc.length - s0
        return float("inf")

    def step(self, now: float) -> Tuple[Guidance, Feedback]:
        """One cycle at ROS time now (s): the guidance and the feedback."""
        ph = self.phase
        if ph in (Phase.IDLE, Phase.DONE, Phase.FAILED, Phase.CANCELLED, Phase.PAUSED):
            reason = self.reason if ph == Phase.FAILED else "hold"
            detail = {Phase.IDLE: "no mission", Phase.DONE: "mission complete",
                      Phase.CANCELLED: "mission cancelled", Phase.PAUSED: "mission paused"}
            return (Guidance(now, "hold", reason=reason,
                             detail=self.detail if ph == Phase.FAILED else detail[ph]),
                    self._feedback())
        if ph == Phase.ROW:
            state, reason, latched = self.controller
            if latched == "row_end" and state == "stopped":
                self.completed = self.k + 1
                if self.k >= len(self.lanes) - 1:
                    self.phase = Phase.DONE
                    return Guidance(now, "hold", reason="hold",
                                    detail="mission complete"), self._feedback()
                self.frame = self._anchor()
                if self.frame is None:
                    self._fail("lane_not_found", "the row end of lane %d was never seen"
                               % self.lanes[self.k])
                    return Guidance(now, "hold", reason=self.reason,
                                    detail=self.detail), self._feedback()
                self.follower = TurnFollower(self.plans[self.k], self.g0, self.p.speed, self.fp)
                self.grid = {}
                self.confirmed = 0
                self.acquire_since = None
                self.records[self.k].start = now
                self._enter(Phase.TURN)
                return self.step(now)
            return Guidance(now, "row"), self._feedback()
        # a turn, its entry, or standing for the lane
        pose = self.odom.newest
        if pose is None:
            return Guidance(now, "hold", reason="hold", detail="no odometry"), self._feedback()
        x, y, th = compose(inverse(self.frame), pose)
        if self.confirmed >= self.p.confirm_count:
            # the next lane is seen where odometry expects it: follow it
            rec = self.records[self.k]
            rec.handover = now
            if not math.isfinite(rec.end):
                rec.end = now
            self.k += 1
            self._enter(Phase.ROW)
            return Guidance(now, "row"), self._feedback()
        cmd = self.follower.step(x, y, th, self.v, now)
        self.last_cmd = cmd
        rec = self.records[self.k]
        if not math.isfinite(rec.end) and cmd.remaining_m <= rec.entry_m:
            rec.end = now
        if cmd.failed:
            self._fail("off_path", cmd.failed)
            return Guidance(now, "hold", reason="off_path", detail=cmd.failed), self._feedback()
        if cmd.done:
            if self.acquire_since is None:
                self.acquire_since = now
                self.phase = Phase.ACQUIRE
            if now - self.acquire_since > self.p.acquire_timeout:
                self._fail("lane_not_found", "lane %d not confirmed %.1f s after the turn"
                           % (self.lanes[self.k + 1], self.p.acquire_timeout))
                return (Guidance(now, "hold", reason=self.reason, detail=self.detail),
                        self._feedback())
            return (Guidance(now, "hold", reason="hold", detail="waiting for lane %d"
                             % self.lanes[self.k + 1]), self._feedback())
        self.obstacle_distance = self._path_obstacle(x, y)
        return (Guidance(now, "path", cmd.speed, cmd.steering_angle,
                         obstacle_distance=self.obstacle_distance), self._feedback())

    def _feedback(self) -> Feedback:
        lane = self.lanes[self.k] if 0 <= self.k < len(self.lanes) else -1
        rem = float("nan")
        kind = ""
        if self.phase in (Phase.TURN, Phase.ACQUIRE) and self.last_cmd is not None:
            rem = self.last_cmd.remaining_m
        if 0 <= self.k < len(self.records) and self.phase in (Phase.TURN, Phase.ACQUIRE):
            kind = self.records[self.k].kind
        return Feedback(self.phase, self.k, lane, self.phase_odo, rem, kind, self.detail)

    def summary(self) -> dict:
        """The mission as driven: lanes planned and completed, the turns."""
        return {
            "lanes_planned": len(self.lanes),
            "lanes_completed": self.lanes_completed,
            "reason": self.reason,
            "turns": [{"from_lane": r.from_lane, "to_lane": r.to_lane, "kind": r.kind,
                       "planned_s": r.planned_s, "duration_s": r.duration_s,
                       "planned_excursion_m": r.planned_excursion_m,
                       "handover_s": r.handover_s}
                      for r in self.records if math.isfinite(r.handover)],
        }
