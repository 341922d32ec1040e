# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""calibrate_lms --bag: a synthetic recording of a wall from a known mount (bag_synth)."""
import pytest
import yaml

from calib_synth import PAPER_MOUNT, WALL
from orchard_perception.calibration.observations import read_observations_csv

rosbag = pytest.importorskip("rosbag")  # Debian's python3-rosbag; always present in the workspace
import bag_synth  # noqa: E402  (needs rosbag)

WALL_ARG = ",".join("%.3f" % v for v in WALL)


def assert_paper_mount(out):
    mount = yaml.safe_load(out.read_text())["laser_in_antenna"]
    x, y, yaw = PAPER_MOUNT
    assert abs(mount["x"] - x) < 0.01, mount
    assert abs(mount["y"] - y) < 0.01, mount
    assert abs(mount["yaw_deg"] - yaw) < 0.1, mount


def test_bag_recovers_the_mount(tmp_path, run_script, wall_bag):
    out = tmp_path / "calibration.yaml"
    obs_csv = tmp_path / "obs.csv"
    p = run_script("--bag", wall_bag, "--wall", WALL_ARG, "--out", out,
                   "--save-observations", obs_csv, timeout=120)
    assert p.returncode == 0, p.stderr
    assert_paper_mount(out)
    data = yaml.safe_load(out.read_text())
    # Two scans per stop pair with poses; the third, 0.25 s from any pose, does not.
    observations = read_observations_csv(str(obs_csv))
    assert len(observations) == 2 * bag_synth.STOPS
    assert data["observations_used"] + len(data["observations_rejected"]) == 2 * bag_synth.STOPS
    assert data["residual_rms_m"] < 0.01


def test_bag_of_a_post_fence_recovers_the_mount(tmp_path, run_main, wall_bag):
    # wall_bag only checks that fit_wall_lines is built.
    path = str(tmp_path / "fence.bag")
    bag_synth.write_wall_bag(path, seed=8, posts=bag_synth.post_fence(WALL))
    out = tmp_path / "calibration.yaml"
    p = run_main("--bag", path, "--wall", WALL_ARG, "--out", out)
    assert p.returncode == 0, p.stderr
    assert_paper_mount(out)


def test_bag_errors_are_one_line(tmp_path, run_main, wall_bag):
    cases = [
        (["--bag", str(tmp_path / "none.bag"), "--wall", WALL_ARG], "no such file"),
        (["--bag", wall_bag, "--wall", WALL_ARG, "--pose-topic", "gps"], "0 message(s) on gps"),
        (["--bag", wall_bag, "--wall", "1,2,3"], "E0,N0,E1,N1"),
    ]
    not_a_bag = tmp_path / "text.bag"
    not_a_bag.write_text("not a bag\n")
    cases.append((["--bag", str(not_a_bag), "--wall", WALL_ARG], "cannot read bag"))
    for args, message in cases:
        p = run_main(*(args + ["--out", str(tmp_path / "c.yaml")]))
        assert p.returncode == 2, (args, p.stderr)
        lines = p.stderr.splitlines()
        assert len(lines) == 1, (args, p.stderr)
        assert message in lines[0], (args, p.stderr)
    assert not (tmp_path / "c.yaml").exists()


def test_bag_options_reach_the_pairing(tmp_path, run_main, wall_bag):
    # Each scan is 13-63 ms from its nearest poses, 37-87 ms from the farther:
    # with --max-time-offset 0.05 none pairs. --scan-topic and --line-max-range
    # reach fit_wall_lines.
    out = tmp_path / "c.yaml"
    cases = [
        (["--max-time-offset", "0.05"], "none of the %d scans with a wall line has antenna "
                                        "poses within 0.050 s" % (3 * bag_synth.STOPS)),
        (["--scan-topic", "nope"], "no wall line found in the scans on nope"),
        (["--line-max-range", "2"], "no wall line found in the scans on scan"),
    ]
    for args, message in cases:
        p = run_main("--bag", wall_bag, "--wall", WALL_ARG, "--out", out, *args)
        assert p.returncode == 2, (args, p.stderr)
        assert p.stderr.splitlines() == ["calibrate_lms: error: %s: %s" % (wall_bag, message)]
    assert not out.exists()
