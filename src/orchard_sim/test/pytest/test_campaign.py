# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Campaign statistics: figures per speed, k of n with exact intervals, worst seeds."""

import pytest

from orchard_sim import campaign


def run(seed, speed, lat, head, completed=True, obstacle=False, reasons=(), at_goal=False,
        collision=False):
    return {"seed": seed, "speed_mps": speed, "completed": completed, "collision": collision,
            "left_lane": False, "obstacle": obstacle, "rows_end_at_goal": at_goal,
            "stop_reasons": list(reasons), "final_reason": reasons[-1] if reasons else "",
            "end": "goal_reached" if completed else "stalled",
            "ground_truth": {"lateral_rms_m": lat, "heading_rms_deg": head,
                             "lateral_max_m": 2 * lat, "settle_m": 4.0,
                             "steady": {"lateral_rms_m": lat, "heading_rms_deg": head},
                             "approach": {"lateral_rms_m": 3 * lat, "heading_rms_deg": head}},
            "measured": {"complete": {"raw": {"lateral_rms_m": lat, "heading_rms_deg": head}}}}


def test_clopper_pearson_known_values():
    lo, hi = campaign.clopper_pearson(59, 59)
    assert lo == pytest.approx(0.025 ** (1 / 59), abs=1e-6) and hi == 1.0
    lo, hi = campaign.clopper_pearson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 10), abs=1e-6)
    assert campaign.clopper_pearson(0, 0) == (0.0, 1.0)


def test_summary_per_speed():
    runs = [run(s, 0.36, 0.01 * (s + 1), 0.5) for s in range(10)]
    runs[3] = run(3, 0.36, 0.2, 2.5, completed=False, reasons=["obstacle"])
    runs += [run(s, 1.43, 0.05, 1.0, obstacle=True, completed=False, reasons=["obstacle"])
             for s in range(4)]
    out = campaign.summarise(runs)
    slow, fast = out["speeds"]["0.36"], out["speeds"]["1.43"]
    assert slow["runs"] == 10 and fast["runs"] == 4
    f = slow["figures"]["lateral_rms_steady"]
    assert f["n"] == 10 and f["max"] == pytest.approx(0.2) and f["unit"] == "m"
    o = slow["outcomes"]
    assert (o["completed"]["k"], o["completed"]["n"]) == (9, 10)
    assert (o["no_false_obstacle_stop"]["k"], o["no_false_obstacle_stop"]["n"]) == (9, 10)
    assert o["within_floors"]["k"] == 9
    assert o["stopped_before_obstacle"]["n"] == 0
    assert slow["worst"][0]["seed"] == 3 and slow["worst"][0]["final_reason"] == "obstacle"
    assert {x["outcome"] for x in slow["failures"] if x["seed"] == 3} >= {
        "completed", "no_false_obstacle_stop", "within_floors"}
    fo = fast["outcomes"]
    assert (fo["stopped_before_obstacle"]["k"], fo["stopped_before_obstacle"]["n"]) == (4, 4)
    assert fo["completed"]["n"] == 0               # does not apply with an obstacle
    lines = campaign.campaign_markdown(out)
    assert any("| completed | 9 of 10 |" in ln for ln in lines)


def test_floors_by_speed():
    assert campaign._within_floors(run(0, 0.36, 0.09, 1.9))
    assert not campaign._within_floors(run(0, 0.36, 0.11, 1.9))
    assert campaign._within_floors(run(0, 1.43, 0.14, 2.9))
    assert campaign._within_floors(run(0, 0.8, 0.14, 2.9))      # between: the looser
    assert not campaign._within_floors(run(0, 1.43, 0.14, 2.9, completed=False))
