# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A block run's figures from a recording: the turns' time windows, the
headland excursion beyond the row-end line, the lanes' ground truth."""
import math
import os

import numpy as np
import pytest

from orchard_sim import blocks, trials
from orchard_sim.world import load_world

from conftest import PKG

FP = {"front": 3.2, "rear": 0.6, "half_width": 0.8}

#: hold before the goal, lane 0, a turn (path, hold while the next lane is
#: confirmed), lane 1, a turn, lane 2, hold at the end.
MODES = [[0.0, "hold"], [2.0, "row"], [30.0, "path"], [45.0, "hold"], [47.0, "row"],
         [75.0, "path"], [90.0, "row"], [118.0, "hold"]]


def test_turn_windows_one_per_turn_from_path_to_the_next_row():
    assert blocks.turn_windows(MODES, 120.0) == [(30.0, 47.0), (75.0, 90.0)]
    assert blocks.row_windows(MODES, 120.0) == [(2.0, 30.0), (47.0, 75.0), (90.0, 118.0)]


def test_a_turn_cut_short_ends_with_the_recording_and_a_pause_is_no_turn():
    modes = [[0.0, "row"], [10.0, "hold"], [12.0, "row"], [20.0, "path"]]
    assert blocks.turn_windows(modes, 33.0) == [(20.0, 33.0)]
    # a repeated mode (state changes in between) is one stretch
    assert blocks.mode_stretches([[0.0, "row"], [5.0, "row"], [6.0, "path"]], 9.0) == \
        [("row", 0.0, 6.0), ("path", 6.0, 9.0)]


def test_excursion_of_the_front_beyond_the_far_row_ends():
    # heading +x with base_link 1 m beyond the rows' end at 24 m: the bumper
    # is 4.2 m beyond; then across the headland (yaw 90 deg) at 26 m: the
    # front corners are 0.8 m either side of it, 2.8 m beyond.
    truth = np.array([[10.0, 25.0, 0.0, 0.0, 0.8],
                      [11.0, 26.0, 1.0, math.pi / 2, 0.8]])
    assert blocks.excursion(truth, (10.0, 10.0), FP, (1.0, 0.0), 24.0, True) == \
        pytest.approx(4.2)
    assert blocks.excursion(truth, (10.5, 12.0), FP, (1.0, 0.0), 24.0, True) == \
        pytest.approx(2.8)
    # both samples: the deeper one
    assert blocks.excursion(truth, (0.0, 20.0), FP, (1.0, 0.0), 24.0, True) == \
        pytest.approx(4.2)
    assert math.isnan(blocks.excursion(truth, (50.0, 60.0), FP, (1.0, 0.0), 24.0, True))


def test_excursion_at_the_near_end_and_of_the_rear_when_reversing():
    # the near end: heading -x, base_link at -2 m, the rows start at 0 m
    truth = np.array([[0.0, -2.0, 3.0, math.pi, 0.8]])
    assert blocks.excursion(truth, (0.0, 1.0), FP, (1.0, 0.0), 0.0, False) == \
        pytest.approx(5.2)
    # reversing into the far headland (heading -x, base_link at 26 m): the
    # front stays 1.2 m short of the row ends, the hitch is 2.6 m beyond
    truth = np.array([[0.0, 26.0, 0.0, math.pi, -0.5]])
    assert blocks.excursion(truth, (0.0, 1.0), FP, (1.0, 0.0), 24.0, True) == \
        pytest.approx(-1.2)
    assert blocks.excursion(truth, (0.0, 1.0), FP, (1.0, 0.0), 24.0, True,
                            front_only=False) == pytest.approx(2.6)


def test_excursion_along_a_block_that_is_not_along_x():
    # rows along +y: the along-block coordinate is map y
    truth = np.array([[0.0, 0.3, 21.0, math.pi / 2, 0.8]])
    assert blocks.excursion(truth, (0.0, 0.0), FP, (0.0, 1.0), 20.0, True) == \
        pytest.approx(4.2)


def block_world():
    return load_world(os.path.join(PKG, "worlds", "block.yaml"))


def recording(world):
    """Lane 0 along +x on y = -4.4 (0.1 m left of its centreline), a turn
    into lane 1 whose bumper reaches 27 m, lane 1 back along -x on -1.4,
    a turn at the near end whose bumper reaches -6 m, part of lane 2."""
    truth = []
    t = 0.0

    def add(x, y, yaw):
        nonlocal t
        truth.append([t, x, y, yaw, 0.8])
        t += 0.5
    for x in np.arange(-4.0, 25.0, 0.5):          # lane 0, row mode from t = 0
        add(x, -4.4, 0.0)
    t_turn0 = t
    add(27.0 - 3.2, -4.0, 0.0)                     # deepest: bumper at 27.0
    add(25.0, -2.0, math.pi)
    t_row1 = t
    for x in np.arange(24.0, -1.0, -0.5):         # lane 1
        add(x, -1.4, math.pi)
    t_turn1 = t
    add(-6.0 + 3.2, -1.0, math.pi)                 # bumper at -6.0
    add(-1.0, 1.5, 0.0)
    t_row2 = t
    for x in np.arange(0.0, 10.0, 0.5):           # lane 2, 0.1 m left of its centre
        add(x, 1.6, 0.0)
    modes = [[0.0, "row"], [t_turn0, "path"], [t_row1, "row"], [t_turn1, "path"],
             [t_turn1 + 0.6, "hold"], [t_row2, "row"]]
    turns = [{"from_lane": 0, "to_lane": 1, "kind": "k_turn", "planned_s": 30.0,
              "duration_s": 31.5, "handover_s": 33.0, "planned_excursion_m": 2.9},
             {"from_lane": 1, "to_lane": 2, "kind": "k_turn", "planned_s": 30.0,
              "duration_s": float("nan"), "handover_s": 35.0, "planned_excursion_m": 5.5}]
    raw = [[r[0] + 0.01, True, -0.1, 0.0] for r in truth]
    return {"truth": truth, "modes": modes, "raw": raw, "ar": raw, "scan": [],
            "status": {"t": t, "collision": False, "left_headland": False},
            "ar_order": {}, "controller": [], "reason": "block aborted",
            "block": {"footprint": FP,
                      "result": {"status": "aborted", "lanes_planned": 4,
                                 "lanes_completed": 2, "reason": "lane_not_found",
                                 "detail": "", "turns": turns}}}


def test_row_end_lines_alternate_far_and_near():
    w = block_world()
    assert blocks.row_end_lines(w, [0, 1, 2, 3]) == [(24.0, True), (0.0, False), (24.0, True)]


def test_block_summary_measures_each_turn_against_its_row_end():
    w = block_world()
    s = blocks.block_summary(recording(w), w)
    assert (s["lanes_planned"], s["lanes_completed"], s["status"]) == (4, 2, "aborted")
    assert not blocks.block_completed(s)
    t0, t1 = s["turns"]
    assert (t0["from_lane"], t0["to_lane"], t0["kind"]) == (0, 1, "k_turn")
    assert t0["max_headland_excursion_m"] == pytest.approx(3.0, abs=1e-3)
    assert t0["planned_excursion_m"] == 2.9
    assert t1["max_headland_excursion_m"] == pytest.approx(6.0, abs=1e-3)
    assert t1["duration_s"] is None        # NaN in the result
    done = dict(s, status="succeeded", lanes_completed=4)
    assert blocks.block_completed(done)
    assert not blocks.block_completed(dict(done, left_headland=True))


def test_block_record_truth_against_the_lane_driven():
    w = block_world()
    rec = blocks.block_record(recording(w), w, 0.8, False)
    lane = {i: np.isfinite(rec.truth_along) & (rec.truth_xy[:, 1] == y)
            for i, y in ((0, -4.4), (1, -1.4))}
    # lane 0 (+x, centre -4.5): the centreline is 0.1 m to the right
    assert rec.truth.lateral[lane[0]] == pytest.approx(-0.1)
    # lane 1 (-x, centre -1.5): looking along -x the centreline (at -y) is
    # to the tractor's left
    assert rec.truth.lateral[lane[1]] == pytest.approx(0.1)
    assert rec.truth.heading[lane[1]] == pytest.approx(0.0, abs=1e-9)
    # along from the lane's entry end: lane 1 is entered at x = 24
    al1 = rec.truth_along[lane[1]]
    assert al1[0] == pytest.approx(0.0) and al1[-1] == pytest.approx(24.0)
    # the approach is before 0, the turns have no along-lane distance
    assert np.nanmin(rec.truth_along) == pytest.approx(-4.0)
    data = recording(w)
    t_turn, t_row = data["modes"][1][0], data["modes"][2][0]
    in_turn = (rec.truth.t >= t_turn) & (rec.truth.t < t_row)
    assert in_turn.sum() == 2 and np.isnan(rec.truth_along[in_turn]).all()


def test_entry_of_a_block_run(tmp_path):
    w = block_world()
    data = recording(w)
    run, _det, rec = trials.entry(data, w, 0.8, 10.0)
    assert run["block"]["lanes_completed"] == 2 and not run["completed"]
    # lateral RMS over the row-following parts: 0.1 m everywhere in a lane
    assert run["ground_truth"]["lateral_rms_m"] == pytest.approx(0.1, abs=1e-6)
    report = trials.write_report("block.yaml", w, [run], [_det], [rec], str(tmp_path))
    assert report["runs"][0]["block"]["turns"][0]["kind"] == "k_turn"
    md = (tmp_path / "report.md").read_text()
    assert "## Block" in md and "| 0.80 | 0 -> 1 | k_turn |" in md
    assert (tmp_path / "paths.png").stat().st_size > 0
