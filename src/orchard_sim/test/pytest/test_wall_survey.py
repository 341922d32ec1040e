# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""wall_survey's command line: the tractor model and the calibration are
required options (no default read from another package), a missing one is
named on argparse's error line with exit status 2, and given files make a bag.
"""
import os

import pytest
import rosbag
import yaml

from orchard_sim.wall_survey import main

from conftest import DATA

TRACTOR = os.path.join(DATA, "tractor.yaml")
CALIBRATION = os.path.join(DATA, "calibration.yaml")


@pytest.fixture
def wall_world(tmp_path):
    """A one-row world of dense posts (a wall) along x at y = 3 m."""
    path = tmp_path / "wall.yaml"
    path.write_text(yaml.safe_dump({
        "rows": [{"start": [-10.0, 3.0], "end": [20.0, 3.0], "tree_spacing": 0.05,
                  "trunk_radius": 0.03}],
        "start_pose": [0.0, 0.0, 0.0],
        "goal_along_lane": 1000.0,
        "scanner": {"noise_std": 0.01, "resolution_deg": 1.0, "range_mode": "80m"},
        "seed": 3,
    }))
    return str(path)


def error_line(capsys):
    """The last line wall_survey wrote to stderr (argparse's error line)."""
    err = capsys.readouterr().err.strip().splitlines()
    assert err, "nothing on stderr"
    return err[-1]


@pytest.mark.parametrize("drop, named", [
    (("--tractor-config",), "--tractor-config"),
    (("--calibration",), "--calibration"),
    (("--tractor-config", "--calibration"), "--tractor-config, --calibration"),
])
def test_a_missing_config_option_is_named_and_exits_2(tmp_path, wall_world, capsys, drop, named):
    opts = {"--world": wall_world, "--out": str(tmp_path / "wall.bag"),
            "--tractor-config": TRACTOR, "--calibration": CALIBRATION}
    argv = [a for k, v in opts.items() if k not in drop for a in (k, v)]
    assert main(argv) == 2
    assert error_line(capsys) == \
        "wall_survey: error: the following arguments are required: " + named
    assert not (tmp_path / "wall.bag").exists()


def test_a_missing_config_file_is_one_line_and_exits_2(tmp_path, wall_world, capsys):
    missing = str(tmp_path / "no_tractor.yaml")
    argv = ["--world", wall_world, "--out", str(tmp_path / "wall.bag"),
            "--tractor-config", missing, "--calibration", CALIBRATION]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("wall_survey: "), err
    assert missing in err[0]


def test_given_files_make_a_bag_and_print_the_wall(tmp_path, wall_world, capsys):
    out = tmp_path / "wall.bag"
    argv = ["--world", wall_world, "--out", str(out), "--tractor-config", TRACTOR,
            "--calibration", CALIBRATION, "--stops", "3"]
    assert main(argv) == 0
    # The posts' face (y = 3 m less the 3 cm radius) from x -10 to 20 m, in UTM.
    assert capsys.readouterr().out.split() == \
        ["--wall", "499990.000,4770002.970,500020.000,4770002.970"]
    with rosbag.Bag(str(out)) as bag:
        counts = {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}
    assert counts == {"scan": 3, "antenna_pose": 3 * 7}
