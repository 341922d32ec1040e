# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Block format: lanes from rows, the turns between them, and the errors."""

import math

import pytest

from orchard_control.block import BlockError, parse_block


def rows(n=5, spacing=3.0, length=40.0, ends=None, tilt_deg=0.0):
    """n parallel rows along +x, the first at y = 0 (m)."""
    out = []
    for i in range(n):
        lo, hi = (0.0, length) if ends is None else ends[i]
        t = math.radians(tilt_deg) if i == n - 1 else 0.0
        y = i * spacing
        out.append({"start": [lo, y], "end": [hi, y + math.tan(t) * (hi - lo)],
                    "tree_spacing": 1.0})
    return out


def test_lanes_sorted_from_the_right_and_turns_alternate():
    # rows listed in any order: sorted by lateral offset, most negative first
    r = rows(4)[::-1]
    b = parse_block(r, {"lanes": [0, 1, 2], "headland_m": 8.0})
    assert [lane.centre for lane in b.lane_table] == pytest.approx([1.5, 4.5, 7.5])
    t = b.turns()
    assert len(t) == 2
    # lane 0 along +x, then a left turn at the far end into lane 1
    assert t[0].at_far_end and t[0].offset == pytest.approx(3.0)
    # lane 1 back along -x, then at the near end lane 2 lies to the right
    assert not t[1].at_far_end and t[1].offset == pytest.approx(-3.0)
    assert t[0].depth == pytest.approx(8.0) and t[0].lane_width == pytest.approx(3.0)


def test_skip_lanes_and_rows_the_wrong_way_round():
    r = rows(6)
    for row in r:
        row["start"], row["end"] = row["end"], row["start"]
    b = parse_block(r, {"lanes": [0, 3, 1], "headland_m": 10})
    assert b.direction == pytest.approx((1.0, 0.0))
    t = b.turns()
    assert t[0].offset == pytest.approx(9.0) and t[1].offset == pytest.approx(6.0)


def test_rows_of_unequal_length_shift_the_turn_and_its_depth():
    # lane 0's rows end at 38 and 40, lane 1's right row at 42
    r = rows(3, ends=[(0, 38), (0, 40), (0, 42)])
    b = parse_block(r, {"lanes": [0, 1], "headland_m": 8.0})
    (t,) = b.turns()
    assert t.end_shift == pytest.approx(2.0)      # origin at 42, lane 0 ends at 40
    assert t.depth == pytest.approx(8.0)          # the block's end is 42


def test_goal_lanes_replace_the_files():
    b = parse_block(rows(5), {"lanes": [0, 1], "headland_m": 8.0}, lanes=[3, 2])
    assert b.lanes == (3, 2)


@pytest.mark.parametrize("block,lanes,rws,msg", [
    ({"lanes": [0, 4], "headland_m": 8.0}, None, None,
     "block.lanes[1]: lane 4 needs rows 4 and 5; the world has 5 rows"),
    ({"lanes": [0, 1], "headland_m": 0.5}, None, None, "block.headland_m: 0.5 m is less"),
    ({"lanes": [0, 1]}, None, None, "block.headland_m: required"),
    ({"headland_m": 8.0}, None, None, "block.lanes: required"),
    ({"lanes": [], "headland_m": 8.0}, None, None, "block.lanes: must be a non-empty list"),
    ({"lanes": [0, 0], "headland_m": 8.0}, None, None, "block.lanes[1]: lane 0 twice"),
    ({"lanes": [0, "1"], "headland_m": 8.0}, None, None, "block.lanes[1]: must be a lane"),
    ({"lanes": [0, True], "headland_m": 8.0}, None, None, "block.lanes[1]: must be a lane"),
    ({"lanes": [0, 1], "headland_m": 8.0, "speed": 1}, None, None, "block.speed: unknown"),
    ({"lanes": [0, 1], "headland_m": float("nan")}, None, None, "block.headland_m: must be"),
    ({"lanes": [0, 1], "headland_m": 8.0}, [7], None, "lanes[0]: lane 7 needs rows"),
    ({"lanes": [0, 1], "headland_m": 8.0}, None, rows(5, tilt_deg=5.0),
     "rows[4]: not parallel to rows[0] (5.0 deg apart"),
    ({"lanes": [0, 1], "headland_m": 8.0}, None, [{"start": [0, 0], "end": [1, 0]}],
     "rows: a block needs at least two rows"),
    ({"lanes": [0, 1], "headland_m": 8.0}, None, [{"start": [0, 0]}, {"end": [1, 0]}],
     "rows[0].end: required"),
    ("lanes 0 1", None, None, "block: must be a mapping"),
])
def test_errors_name_the_key(block, lanes, rws, msg):
    with pytest.raises(BlockError) as err:
        parse_block(rws if rws is not None else rows(5), block, lanes=lanes)
    assert str(err.value).startswith(msg), str(err.value)


def test_slightly_converging_rows_are_still_a_block():
    b = parse_block(rows(5, tilt_deg=1.5), {"lanes": [0, 1], "headland_m": 8.0})
    assert len(b.lane_table) == 4


def test_with_lanes_checks_a_goals_lanes():
    b = parse_block(rows(5), {"lanes": [0, 1], "headland_m": 8.0})
    assert b.with_lanes([2, 3]).lanes == (2, 3)
    with pytest.raises(BlockError) as err:
        b.with_lanes([2, 4])
    assert str(err.value).startswith("lanes[1]: lane 4 needs rows 4 and 5; the world has 5 rows")
    with pytest.raises(BlockError):
        b.with_lanes([])
