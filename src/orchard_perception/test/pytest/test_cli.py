"""calibrate_lms: arguments, malformed input, exit status, the YAML it writes, the plot."""
import pytest
import yaml

from calib_synth import noisy_observations
from orchard_perception.calibration.cli import DEFAULT_Z_M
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
    from orchard_perception.mounts import laser_in_antenna
    pose = laser_in_antenna(data)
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
