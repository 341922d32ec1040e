#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Seeded stop campaigns: one end-to-end rostest per seed, with the scenario's
parameters drawn from the seed, and k of n with a 95 % Clopper-Pearson
interval over the seeds.

  stop_campaign.py unplug|gap|obstacle --runs N [--seed-start S] [--jobs J] --out DIR

A run passes when its rostest exits 0 and its JUnit file has no failure.

unplug: tests/e2e_unplug.test (the simulated stack on the lane with a gap)
with the speed (0.36-1.43 m/s), the place along the lane (1-18 m) and the
length (0.5-6 s) of the scanner's unplug drawn per seed. A run passes when
its rostest passes: zero speed commanded within max_age + 0.1 s of the last
scan, the driver reconnected, the stop latched until row_controller/resume,
and the tractor drove on after it.

gap: tests/e2e_gap.test on tests/worlds/gap.yaml with its gap redrawn per
seed: the side (left row, right row or both), where it starts (4-18 m along
the rows) and its length (1-5 m one-sided; 1-2.5 m on both sides, below the
controller's gap_distance of 3 m), and the speed (0.36-1.43 m/s). A run
passes when the tractor drives to the goal and never stands between its
first move and the goal.

obstacle: tests/e2e_obstacle.test on tests/worlds/obstacle.yaml with its
obstacle redrawn per seed: where it stands (10-25 m along the lane, its
centre up to 0.5 m off the centreline, so that it is in the tractor's path),
its radius (0.1-0.4 m), when it appears (from the start up to the last
moment that leaves the tractor, driving at the drawn speed from its start
pose, 4 m between its bumper and the obstacle), and the speed (0.36-1.43
m/s). A run passes when the tractor starts, then stops before the obstacle
with a positive clearance and stays stopped, without collision.

Writes DIR/report.json and DIR/report.md; each run's rostest results, log
(and world) are under DIR/<seed>/. Exits 0 when every run passed.
"""
import argparse
import concurrent.futures
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from typing import Any, Callable, Dict, List, NamedTuple, Optional

import yaml
from orchard_sim.campaign import clopper_pearson
from scipy import stats

#: what each campaign draws per seed: name -> (low, high), uniform
RANGES = {
    "unplug": {"speed": (0.36, 1.43), "unplug_at_m": (1.0, 18.0), "unplug_s": (0.5, 6.0)},
    "gap": {"speed": (0.36, 1.43), "gap_start_m": (4.0, 18.0), "gap_m": (1.0, 5.0)},
    "obstacle": {"speed": (0.36, 1.43), "obstacle_x_m": (10.0, 25.0),
                 "obstacle_y_m": (-0.5, 0.5), "radius_m": (0.1, 0.4), "appear_frac": (0.0, 1.0)},
}
#: a gap on both rows at one place stays this long at most (m): below the
#: controller's gap_distance (3 m), so that the lane must be driven through
BOTH_SIDES_MAX_M = 2.5
WORLDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "worlds")
GAP_WORLD = os.path.join(WORLDS, "gap.yaml")
OBSTACLE_WORLD = os.path.join(WORLDS, "obstacle.yaml")
#: the obstacle world's start (m along the lane) and the tractor's bumper
#: ahead of base_link (m, orchard_bringup config/tractor.yaml)
START_ALONG_M = -3.0
FRONT_M = 3.20
#: an obstacle appears no later than when the bumper, driving at the drawn
#: speed from the start, is this far from it (m)
APPEAR_MARGIN_M = 4.0

_FIGURE = re.compile(r"^E2E (\S+) (\S+) (\S*)$", re.M)


def _edited_world(src: str, path: str, edit: Callable[[Dict[str, Any]], None]) -> str:
    """Writes the world file src, changed in place by edit, to path; returns path."""
    with open(src) as f:
        world = yaml.safe_load(f)
    edit(world)
    with open(path, "w") as f:
        yaml.safe_dump(world, f, sort_keys=False)
    return path


def obstacle_world(params: Dict[str, Any], path: str) -> str:
    """Writes tests/worlds/obstacle.yaml with its obstacle replaced by the
    drawn one to path and returns path."""
    def edit(world):
        world["obstacles"] = [{"x": params["obstacle_x_m"], "y": params["obstacle_y_m"],
                               "radius": params["radius_m"],
                               "appear_at_s": params["appear_at_s"]}]
    return _edited_world(OBSTACLE_WORLD, path, edit)


def gap_world(params: Dict[str, Any], path: str) -> str:
    """Writes tests/worlds/gap.yaml with its gap replaced by the drawn one
    (rows[0] is the left row, at +1.5 m) to path and returns path."""
    start = params["gap_start_m"]
    rows = {"left": [0], "right": [1], "both": [0, 1]}[params["side"]]

    def edit(world):
        for i, row in enumerate(world["rows"]):
            row.pop("missing", None)
            if i in rows:
                row["missing"] = [[start, round(start + params["gap_m"], 2)]]
    return _edited_world(GAP_WORLD, path, edit)


def _finish_obstacle(d: Dict[str, Any], _rng: random.Random) -> None:
    # latest appearance: the bumper APPEAR_MARGIN_M short of the obstacle at
    # the drawn speed from the start (the start-up delay only adds)
    room = d["obstacle_x_m"] - d["radius_m"] - APPEAR_MARGIN_M - (START_ALONG_M + FRONT_M)
    d["appear_at_s"] = round(d.pop("appear_frac") * max(0.0, room) / d["speed"], 2)


def _finish_gap(d: Dict[str, Any], rng: random.Random) -> None:
    d["side"] = rng.choice(["left", "right", "both"])
    if d["side"] == "both":
        lo, hi = RANGES["gap"]["gap_m"]
        d["gap_m"] = round(lo + (d["gap_m"] - lo) * (BOTH_SIDES_MAX_M - lo) / (hi - lo), 2)


class Campaign(NamedTuple):
    """What a campaign runs (its rostest in orchard_tests), what the draws
    still need after the uniform ranges (finish), and the rostest arguments
    of one seed's parameters in its run directory (args)."""
    test: str
    finish: Optional[Callable[[Dict[str, Any], random.Random], None]]
    args: Callable[[Dict[str, Any], str], Dict[str, Any]]


CAMPAIGNS = {
    "unplug": Campaign("e2e_unplug.test", None, lambda p, _d: dict(p)),
    "gap": Campaign("e2e_gap.test", _finish_gap, lambda p, d: {
        "speed": p["speed"], "world": gap_world(p, os.path.join(d, "world.yaml"))}),
    "obstacle": Campaign("e2e_obstacle.test", _finish_obstacle, lambda p, d: {
        "speed": p["speed"], "world": obstacle_world(p, os.path.join(d, "world.yaml")),
        "obstacle_along_m": p["obstacle_x_m"], "obstacle_radius_m": p["radius_m"]}),
}


def draw(campaign: str, seed: int) -> Dict[str, float]:
    """The scenario parameters of one seed: a value per key of RANGES[campaign],
    uniform in its range, rounded to 0.01 (units as the rostest's arguments),
    then what the campaign derives from them (CAMPAIGNS[campaign].finish)."""
    rng = random.Random("%s-%d" % (campaign, seed))
    d: Dict[str, Any] = {k: round(rng.uniform(lo, hi), 2)
                         for k, (lo, hi) in sorted(RANGES[campaign].items())}
    finish = CAMPAIGNS[campaign].finish
    if finish is not None:
        finish(d, rng)
    return d


def read_result(results_dir: str) -> Dict[str, Any]:
    """The verdict and the 'E2E name value unit' figures of one rostest run
    from its JUnit files under results_dir: passed only when a file of the
    test node exists and no case failed or erred."""
    cases, bad, messages, figures = 0, 0, [], {}
    for root, _, files in os.walk(results_dir):
        for name in files:
            if not (name.startswith("rosunit-") and name.endswith(".xml")):
                continue
            try:
                tree = ET.parse(os.path.join(root, name)).getroot()
            except (ET.ParseError, OSError):
                continue
            for tc in tree.iter("testcase"):
                cases += 1
                for f in list(tc.iter("failure")) + list(tc.iter("error")):
                    bad += 1
                    messages.append(((f.get("message") or "") + " " + (f.text or "")).strip()[:400])
            for out in tree.iter("system-out"):
                for m in _FIGURE.finditer(out.text or ""):
                    figures[m.group(1)] = m.group(2)
    return {"passed": cases > 0 and bad == 0, "cases": cases, "failures": messages,
            "figures": figures}


def run_one(campaign: str, seed: int, out: str) -> Dict[str, Any]:
    """Runs the campaign's rostest for one seed (its own master, on a port
    rostest picks) and returns its parameters, verdict, figures and wall time."""
    params = draw(campaign, seed)
    run_dir = os.path.join(out, str(seed))
    # a result left from an earlier campaign in the same place must not count
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    c = CAMPAIGNS[campaign]
    args = c.args(params, run_dir)
    cmd = ["rostest", "--results-base-dir", run_dir, "orchard_tests", c.test] + \
        ["%s:=%s" % kv for kv in sorted(args.items())]
    t0 = time.monotonic()
    with open(os.path.join(run_dir, "rostest.log"), "w") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    result = read_result(run_dir)
    result["passed"] = result["passed"] and rc == 0
    result.update(seed=seed, params=params, rostest_exit=rc,
                  wall_s=round(time.monotonic() - t0, 1))
    return result


def lower_bound(k: int, n: int, confidence: float = 0.95) -> float:
    """The one-sided Clopper-Pearson lower confidence bound of a proportion k
    of n (0.05 ** (1 / n) when k == n: 0.9505 for 59 of 59, the 95 %/95 %
    reliability demonstration); 0 when k is 0 or n is 0."""
    if n <= 0 or k <= 0:
        return 0.0
    return float(stats.beta.ppf(1.0 - confidence, k, n - k + 1))


def summarise(campaign: str, runs: List[Dict[str, Any]]) -> Dict[str, Any]:
    """k of n passed with its two-sided 95 % Clopper-Pearson interval and its
    one-sided 95 % lower bound, the failed seeds, and per figure its min and
    max over the passed runs. The proportion is over the campaign's draws
    (uniform in RANGES), not a property of any one scenario."""
    runs = sorted(runs, key=lambda r: r["seed"])
    k = sum(1 for r in runs if r["passed"])
    low, high = clopper_pearson(k, len(runs))
    figures: Dict[str, List[float]] = {}
    for r in runs:
        if not r["passed"]:
            continue
        for name, value in r["figures"].items():
            try:
                figures.setdefault(name, []).append(float(value))
            except ValueError:
                pass
    return {"campaign": campaign, "ranges": RANGES[campaign], "n": len(runs), "passed": k,
            "ci95": [round(low, 4), round(high, 4)],
            "lower95_one_sided": round(lower_bound(k, len(runs)), 4),
            "failed_seeds": [r["seed"] for r in runs if not r["passed"]],
            "figures": {n: {"min": min(v), "max": max(v), "n": len(v)}
                        for n, v in sorted(figures.items())},
            "runs": runs}


def report_md(s: Dict[str, Any]) -> str:
    """The summary as Markdown."""
    lines = ["# %s campaign" % s["campaign"], "",
             "%d of %d runs passed (95 %% Clopper-Pearson %.3f-%.3f; one-sided 95 %% lower "
             "bound %.3f)." % (s["passed"], s["n"], s["ci95"][0], s["ci95"][1],
                               s["lower95_one_sided"]), "",
             "Drawn per seed: " + ", ".join("%s %.2f-%.2f" % (k, lo, hi)
                                            for k, (lo, hi) in sorted(s["ranges"].items()))
             + ("; side left, right or both (both at most %.1f m)" % BOTH_SIDES_MAX_M
                if s["campaign"] == "gap" else ""),
             "", "| figure (passed runs) | min | max | n |", "|---|---|---|---|"]
    for name, f in s["figures"].items():
        lines.append("| %s | %g | %g | %d |" % (name, f["min"], f["max"], f["n"]))
    for r in s["runs"]:
        if not r["passed"]:
            lines.append("")
            lines.append("- seed %d %s: %s" % (r["seed"], json.dumps(r["params"]),
                                               "; ".join(r["failures"]) or
                                               "no result (rostest exit %d)" % r["rostest_exit"]))
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    """Runs the campaign the command line names; 0 when every run passed."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("campaign", choices=sorted(RANGES))
    ap.add_argument("--runs", type=int, required=True, help="seeds to run")
    ap.add_argument("--seed-start", type=int, default=0, help="first seed (default 0)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    ap.add_argument("--out", required=True, help="output directory")
    a = ap.parse_args(argv)
    if a.runs < 1 or a.jobs < 1:
        ap.error("--runs and --jobs must be at least 1")
    os.makedirs(a.out, exist_ok=True)
    seeds = range(a.seed_start, a.seed_start + a.runs)
    runs = []
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for r in pool.map(lambda s: run_one(a.campaign, s, a.out), seeds):
            verdict = "passed" if r["passed"] else "FAILED"
            print("%s seed %d %s %s (%.0f s)" % (a.campaign, r["seed"], json.dumps(r["params"]),
                                                 verdict, r["wall_s"]), flush=True)
            runs.append(r)
    s = summarise(a.campaign, runs)
    with open(os.path.join(a.out, "report.json"), "w") as f:
        json.dump(s, f, indent=2)
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write(report_md(s))
    print("%s_passed %d of %d (95 %% CI %.3f-%.3f, one-sided lower bound %.3f)"
          % (a.campaign, s["passed"], s["n"], s["ci95"][0], s["ci95"][1],
             s["lower95_one_sided"]))
    return 0 if s["passed"] == s["n"] else 1


if __name__ == "__main__":
    sys.exit(main())
