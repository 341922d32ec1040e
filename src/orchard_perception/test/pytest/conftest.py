# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
import os
import subprocess
import sys

import pytest

# calib_synth.py and bag_synth.py sit next to the tests.
sys.path.insert(0, os.path.dirname(__file__))

#: The calibrate_lms entry point as installed (scripts/).
SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "calibrate_lms")


class Completed:
    """Exit status and output of one calibrate_lms run."""

    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


@pytest.fixture
def run_main(capsys):
    """calibrate_lms main() in this process (argparse exits become the status)."""
    from orchard_perception.calibration.cli import main

    def call(*args):
        capsys.readouterr()
        try:
            status = main([str(a) for a in args])
        except SystemExit as done:
            status = done.code
        out, err = capsys.readouterr()
        return Completed(status, out, err)
    return call


@pytest.fixture
def run_script():
    """The installed calibrate_lms entry point, in its own process."""
    def call(*args, timeout=60):
        return subprocess.run([sys.executable, SCRIPT] + [str(a) for a in args],
                              capture_output=True, text=True, timeout=timeout)
    return call


@pytest.fixture(scope="session")
def wall_bag(tmp_path_factory):
    """A recording of calib_synth.WALL from the paper's mount (bag_synth.write_wall_bag)."""
    from orchard_perception.calibration.bag import find_fit_wall_lines
    if find_fit_wall_lines() is None:
        pytest.fail("fit_wall_lines is not built: build orchard_perception and source "
                    "devel/setup.bash")
    import bag_synth
    path = str(tmp_path_factory.mktemp("bag") / "wall.bag")
    bag_synth.write_wall_bag(path)
    return path
