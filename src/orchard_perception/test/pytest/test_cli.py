# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""calibrate_lms: arguments, malformed input, exit status, the YAML it writes, the plot."""
import argparse

import pytest
import yaml

from calib_synth import noisy_observations
from orchard_perception.calibration.cli import (DEFAULT_Z_M, build_arg_parser, existing_z,
                                                format_result_yaml, parse_wall)
from orchard_perception.calibration.observations import CSV_COLUMNS, write_observations_csv
from orchard_perception.calibration.solver import solve


@pytest.fixture
def good_csv(tmp_path):
    obs = noisy_observations(count=30, seed=5)
    obs[7].laser_wall_distance += 0.5
    path = tmp_path / "obs.csv"
    write_observations_csv(str(path), obs)
    return path, obs


def good_rows():
    obs = noisy_observations(count=5, seed=1)
    return [",".join("%.6f" % getattr(o, c) for c in CSV_COLUMNS) for o in obs]


MALFORMED = {
    "missing_column": (",".join(CSV_COLUMNS[:-1]) + "\n"
                       + "\n".join(r.rsplit(",", 1)[0] for r in good_rows()) + "\n",
                       "missing column(s) laser_wall_angle_deg"),
    "unknown_column": (",".join(CSV_COLUMNS) + ",note\n"
                       + "\n".join(r + ",x" for r in good_rows()) + "\n",
                       "unknown column(s) note"),
    "non_numeric": (",".join(CSV_COLUMNS) + "\n" + "\n".join(good_rows()[:2]) + "\n"
                    + good_rows()[2].replace(good_rows()[2].split(",")[7], "abc") + "\n",
                    "line 4: column laser_wall_distance: 'abc' is not a number"),
    "short_row": (",".join(CSV_COLUMNS) + "\n" + "\n".join(good_rows()[:3]) + "\n1,2,3\n",
                  "line 5: 3 cells, the header has 9"),
    "two_rows": (",".join(CSV_COLUMNS) + "\n" + "\n".join(good_rows()[:2]) + "\n",
                 "2 observation row(s), at least 3 are needed"),
    "empty": ("", "empty file"),
    "nan_cell": (",".join(CSV_COLUMNS) + "\n" + "\n".join(good_rows()[:3]) + "\n"
                 + good_rows()[3].replace(good_rows()[3].split(",")[0], "nan") + "\n",
                 "is not finite"),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_csv_exit_2_one_line(tmp_path, run_main, case):
    text, message = MALFORMED[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    out = tmp_path / "calibration.yaml"
    p = run_main("--observations", path, "--out", out)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("calibrate_lms: error: ")
    assert message in lines[0]
    assert not out.exists()


@pytest.mark.parametrize("what", ["missing", "directory", "binary"])
def test_unreadable_file_exit_2_one_line(tmp_path, run_main, what):
    path = tmp_path / "obs.csv"
    if what == "directory":
        path.mkdir()
    elif what == "binary":
        path.write_bytes(b"\xff\xfe\x00\x81" * 50)
    p = run_main("--observations", path, "--out", tmp_path / "c.yaml")
    assert p.returncode == 2
    assert len(p.stderr.splitlines()) == 1
    assert "calibrate_lms: error:" in p.stderr


def test_degenerate_csv_exit_1_one_line(tmp_path, run_main):
    path = tmp_path / "same_heading.csv"
    write_observations_csv(str(path), noisy_observations(count=10, seed=3, spread_deg=0.0))
    p = run_main("--observations", path, "--out", tmp_path / "c.yaml")
    assert p.returncode == 1
    assert len(p.stderr.splitlines()) == 1
    assert "condition number" in p.stderr


def test_good_csv_writes_yaml_that_round_trips(tmp_path, run_script, good_csv):
    path, obs = good_csv
    out = tmp_path / "calibration.yaml"
    png = tmp_path / "residuals.png"
    p = run_script("--observations", path, "--out", out, "--plot", png)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    data = yaml.safe_load(out.read_text())
    want = solve(obs)
    mount = data["laser_in_antenna"]
    assert set(mount) == {"x", "y", "z", "yaw_deg"}
    assert mount["x"] == pytest.approx(want.x, abs=1e-4)
    assert mount["y"] == pytest.approx(want.y, abs=1e-4)
    assert mount["yaw_deg"] == pytest.approx(want.yaw_deg, abs=1e-3)
    assert mount["z"] == pytest.approx(DEFAULT_Z_M)
    assert abs(mount["x"] - 2.57) < 0.01 and abs(mount["y"] + 0.056) < 0.01
    assert abs(mount["yaw_deg"] - 2.8) < 0.1
    assert data["paper"] == {"a": mount["y"], "b": mount["x"], "delta_deg": mount["yaw_deg"]}
    assert data["residual_rms_m"] == pytest.approx(want.residual_rms_m, abs=1e-4)
    assert data["observations_used"] == 29
    assert [r["index"] for r in data["observations_rejected"]] == [7]
    assert "distance residual" in data["observations_rejected"][0]["reason"]
    assert "rejected observation 7" in p.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10000

    # The written file is a valid calibration input for the mount tf.
    from orchard_tractor import parse_laser_in_antenna
    pose = parse_laser_in_antenna(data)
    assert pose.x == mount["x"] and pose.z == mount["z"]


def test_z_is_carried_over_or_given(tmp_path, run_main, good_csv):
    path, _ = good_csv
    out = tmp_path / "calibration.yaml"
    out.write_text("laser_in_antenna: {x: 0.0, y: 0.0, z: -1.234, yaw_deg: 0.0}\n")
    assert run_main("--observations", path, "--out", out).returncode == 0
    assert yaml.safe_load(out.read_text())["laser_in_antenna"]["z"] == pytest.approx(-1.234)
    assert run_main("--observations", path, "--out", out, "--z", "-0.9").returncode == 0
    assert yaml.safe_load(out.read_text())["laser_in_antenna"]["z"] == pytest.approx(-0.9)


def test_bag_needs_wall(tmp_path, run_main):
    p = run_main("--bag", tmp_path / "x.bag", "--out", tmp_path / "c.yaml")
    assert p.returncode == 2
    assert "--wall" in p.stderr and len(p.stderr.splitlines()) == 1


def test_script_malformed_exit_2_one_line(tmp_path, run_script):
    path = tmp_path / "bad.csv"
    path.write_text(MALFORMED["non_numeric"][0])
    p = run_script("--observations", path, "--out", tmp_path / "c.yaml")
    assert p.returncode == 2
    assert p.stderr.splitlines() == ["calibrate_lms: error: %s line 4: column "
                                     "laser_wall_distance: 'abc' is not a number" % path]


def test_bad_option_exit_2_one_line(tmp_path, run_main):
    p = run_main("--observations", tmp_path / "x.csv")
    assert p.returncode == 2
    assert len(p.stderr.splitlines()) == 1 and "--out" in p.stderr


def test_defaults_and_help_come_from_the_modules(run_main):
    from orchard_perception.calibration import bag, solver
    args = build_arg_parser().parse_args(["--observations", "o.csv", "--out", "c.yaml"])
    assert (args.scan_topic, args.pose_topic) == (bag.DEFAULT_SCAN_TOPIC, bag.DEFAULT_POSE_TOPIC)
    assert args.max_time_offset == bag.DEFAULT_MAX_TIME_OFFSET_S
    assert args.line_max_range == bag.DEFAULT_LINE_MAX_RANGE_M
    assert args.reject_sigma == solver.DEFAULT_REJECT_SIGMA
    assert args.max_condition == solver.DEFAULT_MAX_CONDITION
    assert args.z is None
    p = run_main("--help")
    assert p.returncode == 0
    text = " ".join(p.stdout.split())
    for phrase in ["LaserScan topic (default: scan)", "(default: antenna_pose)",
                   "poses around it (default 0.1 s)", "wall line (default 15 m)",
                   "file, else -1.70)", "0 disables (default 3.5)",
                   "normal matrix (default 1000)"]:
        assert phrase in text


def test_parse_wall():
    assert parse_wall("1,2.5,-3,4e3") == (1.0, 2.5, -3.0, 4000.0)
    for bad in ["1,2,3", "1,2,3,4,5", "1,2,x,4", "1,2,nan,4", ""]:
        with pytest.raises(argparse.ArgumentTypeError, match="expected E0,N0,E1,N1"):
            parse_wall(bad)


def test_yaml_without_rejections():
    r = solve(noisy_observations(count=12, seed=2), reject_sigma=0.0)
    text = format_result_yaml(r, -1.25, "walk.csv")
    assert "# Solved from walk.csv." in text.splitlines()
    data = yaml.safe_load(text)
    assert data["laser_in_antenna"] == {"x": round(r.x, 4), "y": round(r.y, 4), "z": -1.25,
                                        "yaw_deg": round(r.yaw_deg, 3)}
    assert data["standard_error"] == {"x": round(r.x_std, 4), "y": round(r.y_std, 4),
                                      "yaw_deg": round(r.yaw_std_deg, 3)}
    assert data["observations_used"] == 12 and data["observations_rejected"] == []
    assert "Solved from" not in format_result_yaml(r, -1.25)


def test_existing_z_only_from_a_finite_value(tmp_path):
    path = tmp_path / "c.yaml"
    assert existing_z(str(path)) is None
    for text, want in [("laser_in_antenna: {x: 0, y: 0, z: -0.8, yaw_deg: 0}\n", -0.8),
                       ("laser_in_antenna: {z: .nan}\n", None),
                       ("laser_in_antenna: {x: 1}\n", None),
                       ("laser_in_antenna: [\n", None),
                       ("- 1\n", None)]:
        path.write_text(text)
        assert existing_z(str(path)) == want, text


def test_options_reach_the_solver(tmp_path, run_main, good_csv):
    path, _ = good_csv
    out = tmp_path / "c.yaml"
    assert run_main("--observations", path, "--out", out, "--reject-sigma", 0).returncode == 0
    data = yaml.safe_load(out.read_text())
    assert data["observations_used"] == 30 and data["observations_rejected"] == []
    p = run_main("--observations", path, "--out", tmp_path / "d.yaml", "--max-condition", 1)
    assert p.returncode == 1 and "limit 1)" in p.stderr and len(p.stderr.splitlines()) == 1


def test_unwritable_output_exit_1_one_line(tmp_path, run_main, good_csv):
    path, _ = good_csv
    p = run_main("--observations", path, "--out", tmp_path / "no" / "c.yaml")
    assert p.returncode == 1
    assert p.stderr.splitlines() == [
        "calibrate_lms: error: cannot write output: [Errno 2] No such file or directory: "
        "'%s'" % (tmp_path / "no" / "c.yaml")]
    assert p.stdout == ""
