# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The simulated scanner's rate does not depend on how fast the simulation runs.

run_trials drives the default world at 1.43 m/s through sim.launch (simulator,
LMS emulator on its pty, driver, stack) for 10 s of simulated time, at time
scale 1 and 2; the driver's scans per simulated second (report.json's
scan_rate_hz, from the scan stamps) must agree within 1 % and be the LMS's
75 Hz at 500000 Bd for 180 deg at 1 deg.
"""

import json
import os
import shutil
import subprocess

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
WORLD = os.path.join(REPO, "src", "orchard_sim", "worlds", "default.yaml")
SIM_SECONDS = 10.0


def _scan_rate(out_dir, time_scale):
    """Scans per simulated second of one 10 s run at time_scale."""
    rosrun = shutil.which("rosrun")
    assert rosrun, "rosrun not on PATH (source tools/env.sh)"
    cmd = [rosrun, "orchard_sim", "run_trials", "--world", WORLD, "--speeds", "1.43",
           "--time-scale", "%g" % time_scale, "--timeout", "%g" % SIM_SECONDS,
           "--out", str(out_dir)]
    # exit 1: the run ended on the timeout before the goal, as intended
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=240, universal_newlines=True)
    assert proc.returncode in (0, 1), proc.stdout[-3000:]
    with open(os.path.join(str(out_dir), "report.json")) as f:
        run = json.load(f)["runs"][0]
    assert run["duration_s"] >= 0.8 * SIM_SECONDS, run
    return run["scan_rate_hz"]


def test_scans_per_sim_second_same_at_time_scale_1_and_2(tmp_path):
    at_1 = _scan_rate(tmp_path / "ts1", 1.0)
    at_2 = _scan_rate(tmp_path / "ts2", 2.0)
    assert abs(at_1 - 75.0) <= 0.75, at_1
    assert abs(at_2 - at_1) <= 0.01 * at_1, (at_1, at_2)
