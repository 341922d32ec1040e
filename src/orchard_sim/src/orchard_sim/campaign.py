# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Seeded campaigns, free of ROS: statistics over many runs of the same cases.

A campaign is many runs (report.json ``runs`` entries, each with its
``seed``) at a few speeds. Per speed it gives, for each figure, the mean,
standard deviation and 95th percentile over the runs; for each pass/fail
outcome, k of n with the 95 % Clopper-Pearson interval
(``scipy.stats.binomtest(k, n).proportion_ci()``); and the worst seeds with
their stop reasons.
"""

import math
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy import stats

__all__ = ["FIGURES", "OUTCOMES", "ROBUSTNESS_FLOORS", "figure", "clopper_pearson",
           "summarise", "campaign_markdown"]

#: Figures summarised per speed: (name, path in a run entry, unit).
FIGURES = (
    ("lateral_rms_steady", "ground_truth.steady.lateral_rms_m", "m"),
    ("heading_rms_steady", "ground_truth.steady.heading_rms_deg", "deg"),
    ("lateral_rms_approach", "ground_truth.approach.lateral_rms_m", "m"),
    ("heading_rms_approach", "ground_truth.approach.heading_rms_deg", "deg"),
    ("settle_m", "ground_truth.settle_m", "m"),
    ("lateral_max", "ground_truth.lateral_max_m", "m"),
    ("lateral_rms_complete", "ground_truth.lateral_rms_m", "m"),
    ("heading_rms_complete", "ground_truth.heading_rms_deg", "deg"),
    ("measured_raw_lateral_rms", "measured.complete.raw.lateral_rms_m", "m"),
    ("measured_raw_heading_rms", "measured.complete.raw.heading_rms_deg", "deg"),
)
#: Ground-truth floors after the approach, per speed (m/s): (lateral RMS m,
#: heading RMS deg); a speed between two is held to the looser.
ROBUSTNESS_FLOORS = {0.36: (0.10, 2.0), 1.43: (0.15, 3.0)}


def figure(run: Mapping[str, Any], path: str) -> Optional[float]:
    """The value at a dotted path of a run entry, or None when absent/null."""
    cur: Any = run
    for part in path.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            return None
        cur = cur[part]
    return float(cur) if isinstance(cur, (int, float)) and not isinstance(cur, bool) else None


def _floors(speed: float) -> Tuple[float, float]:
    keys = sorted(ROBUSTNESS_FLOORS)
    above = [k for k in keys if k >= speed - 1e-9]
    return ROBUSTNESS_FLOORS[above[0] if above else keys[-1]]


def _within_floors(run: Mapping[str, Any]) -> Optional[bool]:
    lat = figure(run, "ground_truth.steady.lateral_rms_m")
    head = figure(run, "ground_truth.steady.heading_rms_deg")
    if not run.get("completed") or lat is None or head is None:
        return False
    lat_max, head_max = _floors(run["speed_mps"])
    return lat <= lat_max and head <= head_max


#: Pass/fail outcomes: (name, meaning, test(run) -> True/False, or None when it does not apply).
OUTCOMES: Tuple[Tuple[str, str, Callable[[Mapping[str, Any]], Optional[bool]]], ...] = (
    ("completed", "goal reached without collision or leaving the lane",
     lambda r: None if r.get("obstacle") else bool(r.get("completed"))),
    ("no_collision", "no collision", lambda r: not r.get("collision")),
    ("lane_kept", "the footprint stayed in the lane", lambda r: not r.get("left_lane")),
    ("no_false_obstacle_stop", "no obstacle stop in a lane without an obstacle",
     lambda r: None if r.get("obstacle") else "obstacle" not in r.get("stop_reasons", [])),
    ("row_end_reached", "rows ending at the goal: the goal reached (not stopped for a gap)",
     lambda r: bool(r.get("completed")) if r.get("rows_end_at_goal") and not r.get("obstacle")
     else None),
    ("within_floors", "ground-truth RMS after the approach within the floors",
     lambda r: None if r.get("obstacle") else _within_floors(r)),
    ("stopped_before_obstacle", "a lane with an obstacle: stopped before it, no collision",
     lambda r: (not r.get("collision") and not r.get("completed")
                and "obstacle" in r.get("stop_reasons", [])) if r.get("obstacle") else None),
)


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> Tuple[float, float]:
    """The exact (Clopper-Pearson) interval of a proportion k of n.

    :returns: (low, high) in [0, 1]; (0, 1) when n is 0.
    """
    if n <= 0:
        return 0.0, 1.0
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=confidence, method="exact")
    return float(ci.low), float(ci.high)


def _stats(values: Sequence[float]) -> Dict[str, Any]:
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if len(v) == 0:
        return {"n": 0, "mean": None, "sd": None, "p95": None, "max": None}
    return {"n": int(len(v)), "mean": round(float(np.mean(v)), 5),
            "sd": round(float(np.std(v, ddof=1)), 5) if len(v) > 1 else 0.0,
            "p95": round(float(np.percentile(v, 95)), 5), "max": round(float(np.max(v)), 5)}


def summarise(runs: Sequence[Mapping[str, Any]], worst: int = 5) -> Dict[str, Any]:
    """The campaign section of report.json.

    :param runs: run entries (with ``speed_mps`` and ``seed``).
    :param worst: how many of the worst seeds to name per speed.
    :returns: {"speeds": {"0.36": {"runs": n, "figures": {name: {n, mean, sd,
        p95, max, unit}}, "outcomes": {name: {k, n, ci95: [lo, hi],
        meaning}}, "failures": [{seed, outcome, final_reason, ...}], "worst":
        [{seed, lateral_rms_steady, heading_rms_steady, final_reason}]}}}.
    """
    out: Dict[str, Any] = {"speeds": {}}
    for speed in sorted({round(r["speed_mps"], 4) for r in runs}):
        rs = [r for r in runs if abs(r["speed_mps"] - speed) < 1e-6]
        figs = {}
        for name, path, unit in FIGURES:
            figs[name] = dict(_stats([figure(r, path) for r in rs]), unit=unit)
        outs = {}
        failures: List[Dict[str, Any]] = []
        for name, meaning, test in OUTCOMES:
            verdicts = [(r, test(r)) for r in rs]
            applicable = [(r, v) for r, v in verdicts if v is not None]
            k = sum(1 for _, v in applicable if v)
            lo, hi = clopper_pearson(k, len(applicable))
            outs[name] = {"k": k, "n": len(applicable), "ci95": [round(lo, 4), round(hi, 4)],
                          "meaning": meaning}
            for r, v in applicable:
                if not v:
                    failures.append({"seed": r.get("seed"), "outcome": name,
                                     "final_reason": r.get("final_reason"),
                                     "stop_reasons": r.get("stop_reasons", []),
                                     "end": r.get("end")})
        ranked = sorted(rs, key=lambda r: -(figure(r, "ground_truth.steady.lateral_rms_m")
                                            or float("inf")))
        worst_runs = [{"seed": r.get("seed"),
                       "lateral_rms_steady": figure(r, "ground_truth.steady.lateral_rms_m"),
                       "heading_rms_steady": figure(r, "ground_truth.steady.heading_rms_deg"),
                       "completed": bool(r.get("completed")),
                       "final_reason": r.get("final_reason"), "end": r.get("end")}
                      for r in ranked[:worst]]
        out["speeds"]["%.2f" % speed] = {"runs": len(rs), "figures": figs, "outcomes": outs,
                                         "failures": failures, "worst": worst_runs}
    return out


def _f(v: Optional[float], digits: int) -> str:
    return "-" if v is None else "%.*f" % (digits, v)


def campaign_markdown(campaign: Mapping[str, Any]) -> List[str]:
    """The campaign section of report.md (lines)."""
    lines = ["## Campaign", ""]
    for speed, s in campaign["speeds"].items():
        lines += ["### %s m/s: %d runs" % (speed, s["runs"]), "",
                  "| figure | mean | sd | p95 | max | n |", "|---|---|---|---|---|---|"]
        for name, f in s["figures"].items():
            d = 3 if f["unit"] == "m" else 2
            lines.append("| %s (%s) | %s | %s | %s | %s | %d |" % (
                name, f["unit"], _f(f["mean"], d), _f(f["sd"], d), _f(f["p95"], d),
                _f(f["max"], d), f["n"]))
        lines += ["", "| outcome | k of n | 95 % CI (Clopper-Pearson) | meaning |",
                  "|---|---|---|---|"]
        for name, o in s["outcomes"].items():
            if o["n"]:
                lines.append("| %s | %d of %d | %.3f-%.3f | %s |" % (
                    name, o["k"], o["n"], o["ci95"][0], o["ci95"][1], o["meaning"]))
        if s["failures"]:
            lines += ["", "Failures: " + "; ".join(
                "seed %s %s (%s)" % (f["seed"], f["outcome"], f["final_reason"] or f["end"])
                for f in s["failures"])]
        lines += ["", "Worst seeds (steady lateral RMS): " + "; ".join(
            "%s: %s m / %s deg (%s)" % (
                w["seed"], _f(w["lateral_rms_steady"], 3), _f(w["heading_rms_steady"], 2),
                "completed" if w["completed"] else w["final_reason"])
            for w in s["worst"]), ""]
    return lines
