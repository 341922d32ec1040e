# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""tests/campaigns/stop_campaign.py without ROS: the draws, the reading of a
run's JUnit files, and the k-of-n summary."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "campaigns"))
import stop_campaign  # noqa: E402

XML = """<?xml version="1.0" encoding="utf-8"?>
<testsuite errors="0" failures="%d" name="unittest.suite.TestSuite" tests="1" time="40.0">
  <testcase classname="__main__.EndToEnd" name="test_scenario" time="40.0">%s</testcase>
  <system-out><![CDATA[E2E stop_after_last_scan_s 0.312 s
E2E scan_gap_s %s s
E2E state_after[/x] stopped/stale: a b
]]></system-out>
</testsuite>
"""


def write_run(tmp_path, seed, failed, gap="3.100"):
    d = tmp_path / str(seed) / "orchard_tests"
    d.mkdir(parents=True)
    body = '<failure message="timed out" type="">trace</failure>' if failed else ""
    (d / "rosunit-e2e_unplug.xml").write_text(XML % (int(failed), body, gap))
    return str(tmp_path / str(seed))


def test_draws_are_seeded_and_in_range():
    a = stop_campaign.draw("unplug", 3)
    assert a == stop_campaign.draw("unplug", 3)
    assert a != stop_campaign.draw("unplug", 4)
    for seed in range(200):
        d = stop_campaign.draw("unplug", seed)
        for key, (lo, hi) in stop_campaign.RANGES["unplug"].items():
            assert lo <= d[key] <= hi


def test_read_result_takes_verdict_and_figures(tmp_path):
    ok = stop_campaign.read_result(write_run(tmp_path, 1, failed=False))
    assert ok["passed"] and ok["cases"] == 1
    assert ok["figures"] == {"stop_after_last_scan_s": "0.312", "scan_gap_s": "3.100"}
    bad = stop_campaign.read_result(write_run(tmp_path, 2, failed=True))
    assert not bad["passed"] and "timed out" in bad["failures"][0]
    # no JUnit file at all (rostest never ran the node) is a failed run
    assert not stop_campaign.read_result(str(tmp_path / "missing"))["passed"]


def test_summary_counts_and_reports_failed_seeds(tmp_path):
    runs = []
    for seed, failed in [(0, False), (1, True), (2, False)]:
        r = stop_campaign.read_result(write_run(tmp_path, seed, failed, gap="%d.0" % (seed + 1)))
        r.update(seed=seed, params=stop_campaign.draw("unplug", seed), rostest_exit=int(failed))
        runs.append(r)
    s = stop_campaign.summarise("unplug", runs)
    assert (s["passed"], s["n"], s["failed_seeds"]) == (2, 3, [1])
    assert 0.0 < s["ci95"][0] < 2 / 3 < s["ci95"][1] < 1.0
    assert s["figures"]["scan_gap_s"] == {"min": 1.0, "max": 3.0, "n": 2}
    md = stop_campaign.report_md(s)
    assert "2 of 3 runs passed" in md and "seed 1" in md and "timed out" in md


def test_gap_draws_keep_both_sided_gaps_below_gap_distance(tmp_path):
    sides = set()
    for seed in range(300):
        d = stop_campaign.draw("gap", seed)
        sides.add(d["side"])
        lo, hi = stop_campaign.RANGES["gap"]["gap_m"]
        assert lo <= d["gap_m"] <= (stop_campaign.BOTH_SIDES_MAX_M if d["side"] == "both" else hi)
    assert sides == {"left", "right", "both"}


def test_gap_world_replaces_the_gap(tmp_path):
    import yaml
    path = stop_campaign.gap_world({"side": "right", "gap_start_m": 7.5, "gap_m": 4.2},
                                   str(tmp_path / "w.yaml"))
    rows = yaml.safe_load(open(path))["rows"]
    assert "missing" not in rows[0]
    assert rows[1]["missing"] == [[7.5, 11.7]]
    both = yaml.safe_load(open(stop_campaign.gap_world(
        {"side": "both", "gap_start_m": 5.0, "gap_m": 2.0}, str(tmp_path / "b.yaml"))))["rows"]
    assert both[0]["missing"] == both[1]["missing"] == [[5.0, 7.0]]


def test_one_sided_lower_bound_is_the_reliability_demonstration():
    # 59 of 59: 95 % confidence that the pass rate is at least 95 %
    assert abs(stop_campaign.lower_bound(59, 59) - 0.05 ** (1 / 59)) < 1e-9
    assert stop_campaign.lower_bound(59, 59) > 0.95 > stop_campaign.lower_bound(58, 59)
    assert stop_campaign.lower_bound(0, 10) == 0.0


def test_obstacle_draws_leave_room_to_stop(tmp_path):
    import yaml
    for seed in range(300):
        d = stop_campaign.draw("obstacle", seed)
        assert abs(d["obstacle_y_m"]) <= 0.5 and 0.1 <= d["radius_m"] <= 0.4
        # where the bumper is at the appearance, driving from the start at speed
        bumper = stop_campaign.START_ALONG_M + stop_campaign.FRONT_M + d["speed"] * d["appear_at_s"]
        assert d["obstacle_x_m"] - d["radius_m"] - bumper >= stop_campaign.APPEAR_MARGIN_M - 0.02
    world = yaml.safe_load(open(stop_campaign.obstacle_world(d, str(tmp_path / "o.yaml"))))
    assert world["obstacles"] == [{"x": d["obstacle_x_m"], "y": d["obstacle_y_m"],
                                   "radius": d["radius_m"], "appear_at_s": d["appear_at_s"]}]
