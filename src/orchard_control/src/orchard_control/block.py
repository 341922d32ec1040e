# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A block of lanes to drive, and the headland turns between them (no ROS).

The mission format is the world format's ``rows`` (each row's ``start`` and
``end``, m, in a fixed frame; other row keys belong to the simulator and are
ignored here) and its ``block`` key::

    block:
      lanes: [0, 1, 2]     # the lanes to drive, in order
      headland_m: 8.0      # free ground beyond the row ends at both ends

Rows are sorted by their lateral offset, most negative first, looking along
+x; lane ``i`` lies between rows ``i`` and ``i + 1``. The first lane is
driven along +x (the rows' direction, turned to point along +x), the next
one back, and so on. A real block is described the same way from a survey
of its row ends.
"""

import math
from dataclasses import dataclass
from typing import Any, List, Mapping, Optional, Sequence, Tuple

__all__ = ["BlockError", "Block", "Lane", "TurnSpec", "parse_block", "MIN_HEADLAND_M",
           "PARALLEL_TOLERANCE_DEG"]

#: Least headland (m) a block may have.
MIN_HEADLAND_M = 1.0
#: Rows whose directions differ by more (deg) are not parallel.
PARALLEL_TOLERANCE_DEG = 2.0


class BlockError(ValueError):
    """A block that cannot be driven; the message names the key."""


@dataclass(frozen=True)
class Lane:
    """One lane of the block, in the block frame (m): a along the rows, c across."""

    index: int
    centre: float        #: lateral offset of the centreline
    width: float         #: between its two rows
    start: float         #: along the rows: where the first of its two rows begins
    end: float           #: where the last of its two rows ends


@dataclass(frozen=True)
class TurnSpec:
    """A headland turn between two lanes of the block, in the turn planner's frame."""

    from_lane: int
    to_lane: int
    offset: float        #: m, the next lane's centreline, + left of the direction of travel
    depth: float         #: m, free headland beyond the turn frame's origin
    lane_width: float    #: m, the narrower of the two lanes
    end_shift: float     #: m, turn origin beyond the lane just left's own row end
    at_far_end: bool     #: the turn is at the +x end of the block


@dataclass(frozen=True)
class Block:
    """The lanes to drive and the geometry of their turns."""

    lanes: Tuple[int, ...]
    headland_m: float
    direction: Tuple[float, float]     #: unit vector of the block's +x in the world frame
    lane_table: Tuple[Lane, ...]       #: every lane between two rows, by index

    def with_lanes(self, lanes: Sequence[int]) -> "Block":
        """The same block driving other lanes (a mission goal's).

        :raises BlockError: naming ``lanes[j]``, as :func:`parse_block` would.
        """
        if not lanes:
            raise BlockError("lanes: must be a non-empty list of lane indices, got %r"
                             % (list(lanes),))
        checked = _check_lanes(list(lanes), len(self.lane_table), len(self.lane_table) + 1,
                               "lanes")
        return Block(tuple(checked), self.headland_m, self.direction, self.lane_table)

    def lane(self, i: int) -> Lane:
        """The lane of index i."""
        return self.lane_table[i]

    def forward(self, k: int) -> bool:
        """Whether the k-th lane of the mission (0-based) is driven along +x."""
        return k % 2 == 0

    def turns(self, lanes: Optional[Sequence[int]] = None) -> List[TurnSpec]:
        """The turns between consecutive lanes (of ``lanes``, default the block's)."""
        lanes = list(self.lanes if lanes is None else lanes)
        a_hi = max(self.lane(i).end for i in lanes)
        a_lo = min(self.lane(i).start for i in lanes)
        out = []
        for k in range(len(lanes) - 1):
            cur, nxt = self.lane(lanes[k]), self.lane(lanes[k + 1])
            if self.forward(k):
                # turn at the +x end: x of the turn frame is +a, left is +c
                origin = max(cur.end, nxt.end)
                out.append(TurnSpec(cur.index, nxt.index, nxt.centre - cur.centre,
                                    self.headland_m + (a_hi - origin),
                                    min(cur.width, nxt.width), origin - cur.end, True))
            else:
                origin = min(cur.start, nxt.start)
                out.append(TurnSpec(cur.index, nxt.index, cur.centre - nxt.centre,
                                    self.headland_m + (origin - a_lo),
                                    min(cur.width, nxt.width), cur.start - origin, False))
        return out


def _check_lanes(lanes: Sequence[Any], n_lanes: int, n_rows: int, key: str) -> List[int]:
    checked: List[int] = []
    for j, lane in enumerate(lanes):
        if isinstance(lane, bool) or not isinstance(lane, int):
            raise BlockError("%s[%d]: must be a lane index (int), got %r" % (key, j, lane))
        if not 0 <= lane < n_lanes:
            raise BlockError("%s[%d]: lane %d needs rows %d and %d; the world has %d rows "
                             "(lanes 0..%d)" % (key, j, lane, lane, lane + 1, n_rows,
                                                n_lanes - 1))
        if checked and checked[-1] == lane:
            raise BlockError("%s[%d]: lane %d twice in a row: no turn between them"
                             % (key, j, lane))
        checked.append(lane)
    return checked


def _point(v: Any, key: str) -> Tuple[float, float]:
    if (not isinstance(v, (list, tuple)) or len(v) != 2
            or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v)
            or not all(math.isfinite(float(c)) for c in v)):
        raise BlockError("%s: must be [x, y] in m, got %r" % (key, v))
    return float(v[0]), float(v[1])


def parse_block(rows: Any, block: Any, lanes: Optional[Sequence[int]] = None) -> Block:
    """Check a mission's rows and its ``block`` mapping.

    :param rows: the world's ``rows`` list (mappings with ``start`` and ``end``).
    :param block: the ``block`` mapping.
    :param lanes: lanes that replace ``block.lanes`` (a mission goal's), or None.
    :returns: the :class:`Block`.
    :raises BlockError: naming the key: a lane without two rows, a headland
        under 1 m, rows that are not parallel, a malformed value.
    """
    if not isinstance(block, Mapping):
        raise BlockError("block: must be a mapping {lanes: [...], headland_m: m}, got %r"
                         % (block,))
    unknown = sorted(str(k) for k in block if k not in ("lanes", "headland_m"))
    if unknown:
        raise BlockError("block.%s: unknown key (block has lanes, headland_m)" % unknown[0])
    if "headland_m" not in block:
        raise BlockError("block.headland_m: required (m of free ground beyond the row ends)")
    h = block["headland_m"]
    if isinstance(h, bool) or not isinstance(h, (int, float)) or not math.isfinite(float(h)):
        raise BlockError("block.headland_m: must be a number of m, got %r" % (h,))
    if h < MIN_HEADLAND_M:
        raise BlockError("block.headland_m: %g m is less than the %g m a turn needs at least"
                         % (h, MIN_HEADLAND_M))
    key = "block.lanes"
    if lanes is None:
        if "lanes" not in block:
            raise BlockError("block.lanes: required (the lanes to drive, in order)")
        lanes = block["lanes"]
    else:
        key = "lanes"
    if not isinstance(lanes, (list, tuple)) or not lanes:
        raise BlockError("%s: must be a non-empty list of lane indices, got %r" % (key, lanes))
    if not isinstance(rows, (list, tuple)) or len(rows) < 2:
        raise BlockError("rows: a block needs at least two rows, got %r"
                         % (len(rows) if isinstance(rows, (list, tuple)) else rows,))
    pts = []
    for i, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise BlockError("rows[%d]: must be a mapping with start and end" % i)
        for k in ("start", "end"):
            if k not in row:
                raise BlockError("rows[%d].%s: required" % (i, k))
        s = _point(row["start"], "rows[%d].start" % i)
        e = _point(row["end"], "rows[%d].end" % i)
        if math.hypot(e[0] - s[0], e[1] - s[1]) < 1e-6:
            raise BlockError("rows[%d]: start and end are the same point" % i)
        pts.append((s, e))
    # the block's direction: the first row's, pointing along +x
    (s0, e0) = pts[0]
    ux, uy = e0[0] - s0[0], e0[1] - s0[1]
    n = math.hypot(ux, uy)
    ux, uy = ux / n, uy / n
    if ux < 0.0 or (ux == 0.0 and uy < 0.0):
        ux, uy = -ux, -uy
    tol = math.radians(PARALLEL_TOLERANCE_DEG)
    spans = []
    for i, (s, e) in enumerate(pts):
        dx, dy = e[0] - s[0], e[1] - s[1]
        ang = abs(math.atan2(ux * dy - uy * dx, ux * dx + uy * dy))
        ang = min(ang, math.pi - ang)
        if ang > tol:
            raise BlockError("rows[%d]: not parallel to rows[0] (%.1f deg apart, at most %.1f)"
                             % (i, math.degrees(ang), PARALLEL_TOLERANCE_DEG))
        a = sorted((ux * p[0] + uy * p[1]) for p in (s, e))
        c = 0.5 * sum(-uy * p[0] + ux * p[1] for p in (s, e))
        spans.append((c, a[0], a[1], i))
    spans.sort()
    table = []
    for k in range(len(spans) - 1):
        (c0, lo0, hi0, i0), (c1, lo1, hi1, i1) = spans[k], spans[k + 1]
        if c1 - c0 < 1e-3:
            raise BlockError("rows[%d], rows[%d]: on the same line: no lane between them"
                             % (i0, i1))
        table.append(Lane(k, 0.5 * (c0 + c1), c1 - c0, min(lo0, lo1), max(hi0, hi1)))
    checked = _check_lanes(lanes, len(table), len(spans), key)
    return Block(tuple(checked), float(h), (ux, uy), tuple(table))
