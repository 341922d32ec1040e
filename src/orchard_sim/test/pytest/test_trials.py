# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Runner pieces without ROS: argument parsing, recordings -> report files."""
import argparse
import json
import math

import pytest

from orchard_sim import trials
from orchard_sim.world import Lane, parse_world


def test_parse_speeds():
    assert trials.parse_speeds("0.36, 1.43") == [0.36, 1.43]
    with pytest.raises(argparse.ArgumentTypeError):
        trials.parse_speeds("0.36,fast")
    with pytest.raises(argparse.ArgumentTypeError):
        trials.parse_speeds("0.36,-1")


def test_free_ports_are_below_the_ephemeral_range():
    # nodes bind ephemeral ports: a master there could lose its port to a
    # node of a parallel trial between the pick and its bind
    low = trials._ephemeral_low()
    ports = [trials.free_port() for _ in range(50)]
    assert all(1024 < p < low for p in ports)
    assert len(set(ports)) == 50


def test_free_ports_differ():
    assert trials.free_port() > 1024


def fake_recording(speed):
    # base_link drives along y = 0.1 (centreline 0.1 m to its right) from
    # x = -2 to 16 at `speed`; the detector reports -0.1 m, the filter -0.09.
    truth, raw, ar = [], [], []
    t, x = 100.0, -2.0
    while x <= 16.0:
        truth.append([t, x, 0.1, 0.0, speed])
        raw.append([t + 0.01, True, -0.1, 0.0])
        ar.append([t + 0.01, True, -0.09, 0.0])
        t += 0.1
        x += 0.1 * speed
    raw.append([t, False, None, None])
    return {"truth": truth, "raw": raw, "ar": ar, "scan": [100.0 + i / 75.0 for i in range(750)],
            "status": {"t": t - 100.0, "goal_reached": True, "collision": False,
                       "left_lane": False},
            "ar_order": {"lateral_error": 4, "heading_error": 3}, "reason": "goal_reached"}


def test_record_and_report(tmp_path, raw_world):
    raw_world["specified_segment"] = [2.0, 8.0]
    world = parse_world(raw_world)
    lane = Lane(world)
    records = [trials.record_from_json(fake_recording(s), s, lane) for s in (0.5, 1.0)]
    rec = records[0]
    assert rec.completed and not rec.collision and rec.ar_order == 4
    assert rec.truth.lateral[0] == pytest.approx(-0.1)
    assert len(rec.raw.t) == len(rec.truth.t)      # the invalid estimate is dropped
    entries = [trials.entry(fake_recording(s), world, s, 10.0) for s in (0.5, 1.0)]
    report = trials.write_report("w.yaml", world, [e[0] for e in entries],
                                 [e[1] for e in entries], [e[2] for e in entries],
                                 str(tmp_path))
    on_disk = json.loads((tmp_path / "report.json").read_text())
    assert on_disk == report
    run = on_disk["runs"][1]
    assert run["speed_mps"] == 1.0 and run["completed"]
    assert run["ground_truth"]["lateral_rms_m"] == pytest.approx(0.1)
    assert run["ground_truth"]["lateral_max_m"] == pytest.approx(0.1)
    assert run["measured"]["specified"]["raw"]["lateral_rms_m"] == pytest.approx(0.1)
    assert run["measured"]["complete"]["ar"]["lateral_rms_m"] == pytest.approx(0.09)
    assert math.isclose(run["scan_rate_hz"], 75.0, rel_tol=1e-6)
    md = (tmp_path / "report.md").read_text()
    assert "| 1.00 | yes | no |" in md
    for png in ("errors_over_distance.png", "paths.png"):
        assert (tmp_path / png).stat().st_size > 10000


def test_stop_reaches_children_in_their_own_sessions():
    import os
    import subprocess
    import time
    # Like roslaunch's nodes: children that left the parent's session.
    proc = subprocess.Popen(["bash", "-c", "setsid sleep 60 & setsid sleep 60 & wait"],
                            start_new_session=True)
    deadline = time.monotonic() + 5.0
    while len(trials._descendants(proc.pid)) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    kids = trials._descendants(proc.pid)
    assert len(kids) >= 2
    trials._stop(proc, grace_s=1.0)
    assert proc.poll() is not None

    def gone(pid):
        try:
            with open("/proc/%d/stat" % pid) as f:
                return f.read().rsplit(")", 1)[1].split()[0] == "Z"
        except OSError:
            return True
    deadline = time.monotonic() + 5.0
    while not all(gone(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert all(gone(k) for k in kids)
    assert os.getpid() not in kids


def test_stop_summary_counts_stops_after_moving():
    data = {"controller": [[0.0, "waiting", "e_stop"], [0.1, "waiting", "lane_not_found"],
                           [1.0, "running", ""], [5.0, "stopping", "obstacle"],
                           [6.0, "stopped", "obstacle"], [9.0, "running", ""],
                           [12.0, "stopped", "row_end"]]}
    assert trials.stop_summary(data) == (["obstacle", "row_end"], "row_end")
    assert trials.stop_summary({"controller": [[0.0, "waiting", "lane_not_found"]]}) == (
        [], "lane_not_found")


def test_plan_prints_one_command_per_trial(capsys, tmp_path):
    import os
    fam = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "families",
                       "default.yaml")
    argv = ["--family", fam, "--seeds", "3", "--seed-start", "10", "--speeds", "0.36,1.43",
            "--out", str(tmp_path), "--jobs", "2", "--plan"]
    assert trials.main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 6
    assert all(ln.startswith("rosrun orchard_sim run_trials --family ") for ln in lines)
    assert all("--jobs" not in ln and "--plan" not in ln for ln in lines)
    assert lines[0].endswith("--only s000010_v0.36") and lines[-1].endswith("--only s000012_v1.43")
    assert trials.main(argv[:-1] + ["--only", "s000099_v0.36"]) == 2


def test_campaign_world_files_are_reproducible(tmp_path):
    import os
    fam = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "families",
                       "default.yaml")
    args = trials._args([]).parse_args(["--family", fam, "--seeds", "1", "--out", str(tmp_path),
                                        "--no-obstacle"])
    a = trials.make_trial(args, 7, 0.36)
    first = open(a.world_path).read()
    b = trials.make_trial(args, 7, 1.43)
    assert open(b.world_path).read() == first and a.trial_id != b.trial_id
    assert a.info["obstacle"] is None


def test_the_world_resolution_reaches_the_driver(raw_world):
    # The emulator samples the simulator's scan at the driver's resolution:
    # without resolution:= a 0.25 deg world would be scanned at driver.yaml's 1 deg.
    raw = dict(raw_world)
    raw["scanner"] = dict(raw.get("scanner", {}), resolution_deg=0.25)
    world = parse_world(raw)
    assert trials.world_launch_args(world, ["imu:=false"]) == ["imu:=false", "resolution:=0.25"]
    # the user's own choice is kept
    assert trials.world_launch_args(world, ["resolution:=1"]) == ["resolution:=1"]


def test_a_trial_launches_the_stack_at_its_worlds_resolution(raw_world, tmp_path, monkeypatch):
    import yaml
    raw = dict(raw_world)
    raw["scanner"] = dict(raw.get("scanner", {}), resolution_deg=0.5)
    path = tmp_path / "w.yaml"
    path.write_text(yaml.safe_dump(raw))
    seen = {}

    def fake_run_one(world_path, speed, out_dir, time_scale, baud, timeout_s, launch, extra,
                     trial_id=None, recorder_args=()):
        seen["extra"] = list(extra)
        return {"reason": "goal_reached", "status": {"t": 1.0}}

    monkeypatch.setattr(trials, "run_one", fake_run_one)
    args = trials._args([]).parse_args(["--world", str(path), "--out", str(tmp_path),
                                        "imu:=false"])
    (tmp_path / "runs").mkdir()
    trials.run_trial(args, trials.Trial("t", str(path), 0.36, None, {}),
                     ("orchard_bringup", "sim.launch"))
    assert seen["extra"] == ["imu:=false", "resolution:=0.5"]
