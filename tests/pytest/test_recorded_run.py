# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A simulated run recorded as on the tractor (record:=true: the stack's own
topics and a surveyed pose, no topic of the simulator) and evaluated from the
bag gives the measured figures of the live report."""

import glob
import json
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
WORLD = os.path.join(HERE, "..", "worlds", "gap.yaml")


def run_trials(*args):
    p = subprocess.run(["rosrun", "orchard_sim", "run_trials"] + list(args),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return p


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("recorded")
    bags = out / "bags"
    bags.mkdir()
    run_trials("--world", WORLD, "--speeds", "1.43", "--out", str(out / "live"),
               "--time-scale", "3", "record:=true", "bag:=%s" % (bags / "run"))
    (bag,) = glob.glob(str(bags / "*.bag"))
    rows = out / "rows.yaml"
    rows.write_text("rows:\n  - {start: [0.0, 1.5], end: [36.0, 1.5]}\n"
                    "  - {start: [0.0, -1.5], end: [36.0, -1.5]}\n"
                    "goal_along_lane: 28.0\nspecified_segment: [3.0, 12.0]\n")
    return out, bag, rows


def report(path):
    with open(os.path.join(path, "report.json")) as f:
        return json.load(f)


def test_bag_holds_no_simulator_topic(recorded):
    import rosbag
    _, bag, _ = recorded
    with rosbag.Bag(bag) as b:
        topics = set(b.get_type_and_topic_info().topics)
    assert not any(t.startswith("/sim/") for t in topics), topics
    assert {"/scan", "/row_estimate", "/row_estimate_filtered", "/cmd_vel",
            "/row_controller/state", "/gps/odometry"} <= topics


def test_same_figures_as_the_live_report(recorded):
    out, bag, rows = recorded
    run_trials("--from-bag", bag, "--pose-topic", "gps/odometry", "--rows", str(rows),
               "--out", str(out / "bag"))
    live, fromb = report(out / "live")["runs"][0], report(out / "bag")["runs"][0]
    for seg in ("complete", "specified"):
        for kind in ("raw", "ar"):
            for key in ("lateral_rms_m", "heading_rms_deg", "lateral_max_m"):
                assert fromb["measured"][seg][kind][key] == pytest.approx(
                    live["measured"][seg][kind][key], abs=1e-6), (seg, kind, key)
    assert fromb["ground_truth"]["lateral_rms_m"] == pytest.approx(
        live["ground_truth"]["lateral_rms_m"], abs=1e-6)
    assert fromb["fpe"]["order_lateral"] == live["fpe"]["order_lateral"]
    assert fromb["speed_mps"] == pytest.approx(1.43)
    for png in ("errors_over_distance.png", "fpe.png", "fig11.png"):
        assert os.path.getsize(out / "bag" / png) > 10000


def test_without_a_pose_source(recorded):
    out, bag, _ = recorded
    run_trials("--from-bag", bag, "--specified", "4,12", "--out", str(out / "nopose"))
    r = report(out / "nopose")["runs"][0]
    assert r["ground_truth"]["lateral_rms_m"] is None          # nothing to compare with
    m = r["measured"]
    assert 0.0 < m["complete"]["raw"]["lateral_rms_m"] < 0.5
    assert m["specified"]["ar"]["lateral_rms_m"] is not None
    assert r["fpe"]["k"] == list(range(1, 11))
