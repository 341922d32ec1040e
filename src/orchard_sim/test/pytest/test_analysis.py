# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed-trial analysis: RMS over segments, report layout, floors."""
import json
import math

import numpy as np
import pytest

from orchard_sim import analysis
from orchard_sim.analysis import RunRecord, Series


def make_record(speed=0.36):
    # 0.1 s truth samples from along -2 m to 42 m at 1 m/s; lateral error
    # 0.1 m inside [5, 11], 0.2 m elsewhere on the lane, 1.0 before the rows.
    t = np.arange(0.0, 44.0, 0.1)
    along = t - 2.0
    lat = np.where((along >= 5.0) & (along <= 11.0), 0.1, 0.2)
    lat[along < 0.0] = 1.0
    head = np.radians(np.where(along < 20.0, 1.0, -2.0))
    truth = Series.of(t, lat, head)
    # Estimates at 0.05 s offset, raw = truth + alternating 0.05 m.
    te = t + 0.05
    alt = np.where(np.arange(len(te)) % 2 == 0, 0.05, -0.05)
    raw = Series.of(te[:-1], (lat + alt)[:-1], head[:-1])
    ar = Series.of(te[:-1], lat[:-1], head[:-1])
    return RunRecord(speed_mps=speed, truth=truth, truth_along=along,
                     truth_xy=np.column_stack([along, -lat]), raw=raw, ar=ar,
                     completed=True, collision=False, left_lane=False, duration_s=44.0,
                     ar_order=4, scan_stamps=np.arange(0.0, 44.0, 1.0 / 75.0))


def test_rms():
    assert analysis.rms([3.0, -4.0]) == pytest.approx(math.sqrt(12.5))
    assert analysis.rms([1.0, float("nan")]) == 1.0
    assert math.isnan(analysis.rms([]))


def test_rate_hz():
    assert analysis.rate_hz(np.arange(0.0, 10.0, 0.1)) == pytest.approx(10.0)
    assert analysis.rate_hz([1.0]) == 0.0


def test_run_metrics_segments():
    run, detail = analysis.run_metrics(make_record(), 40.0, (5.0, 11.0))
    gt = run["ground_truth"]
    # Complete run = along 0..40: 6 m at 0.1, 34 m at 0.2 (the approach at
    # 1.0 m is excluded).
    n_in = np.sum((np.arange(0, 44, 0.1) - 2 >= 5.0) & (np.arange(0, 44, 0.1) - 2 <= 11.0))
    assert gt["lateral_max_m"] == pytest.approx(0.2)
    assert 0.1 < gt["lateral_rms_m"] < 0.2
    assert gt["lateral_rms_m"] == pytest.approx(
        math.sqrt((n_in * 0.01 + (401 - n_in) * 0.04) / 401), rel=0.01)
    assert detail["ground_truth_specified"]["lateral_rms_m"] == pytest.approx(0.1)
    m = run["measured"]
    assert m["specified"]["ar"]["lateral_rms_m"] == pytest.approx(0.1)
    # Raw = 0.1 +- 0.05 alternating: RMS^2 = 0.01 + 0.0025.
    assert m["specified"]["raw"]["lateral_rms_m"] == pytest.approx(math.sqrt(0.0125), rel=0.02)
    assert m["specified"]["raw"]["heading_rms_deg"] == pytest.approx(1.0)
    assert m["complete"]["raw"]["lateral_rms_m"] > m["complete"]["ar"]["lateral_rms_m"]
    assert run["ar_order"] == 4 and run["scan_rate_hz"] == pytest.approx(75.0, rel=1e-3)
    # Exactly the keys of the issue, JSON-serialisable.
    assert set(run) == {"speed_mps", "completed", "collision", "duration_s", "ground_truth",
                        "measured", "ar_order", "scan_rate_hz", "fpe"}
    assert set(gt) == {"lateral_rms_m", "heading_rms_deg", "lateral_max_m", "approach",
                       "steady", "settle_m"}
    assert set(gt["steady"]) == {"lateral_rms_m", "heading_rms_deg", "from_m", "to_m"}
    assert set(m) == {"complete", "specified"}
    assert set(m["complete"]) == {"raw", "ar"}
    assert set(m["complete"]["raw"]) == {"lateral_rms_m", "heading_rms_deg", "lateral_max_m",
                                         "heading_max_deg"}
    json.dumps(run, allow_nan=False)


def test_run_without_estimates_is_null():
    rec = make_record()
    rec.raw = Series()
    run, _ = analysis.run_metrics(rec, 40.0, None)
    assert run["measured"]["complete"]["raw"]["lateral_rms_m"] is None
    json.dumps(run, allow_nan=False)


def test_markdown_has_paper_and_ours():
    runs = [analysis.run_metrics(make_record(s), 40.0, (5.0, 11.0)) for s in (0.36, 1.43)]
    report = {"world": "w.yaml", "runs": [r for r, _ in runs]}
    md = analysis.report_markdown(report, [d for _, d in runs])
    assert "Table 1: lateral error RMS" in md and "Table 2: heading error RMS" in md
    # Paper figures in brackets beside ours: 0.36 m/s lateral raw 0.21, AR4 0.19, 0.11.
    line = [ln for ln in md.splitlines() if ln.startswith("| 0.36 |") and "[0.21]" in ln]
    assert len(line) == 1 and "[0.19]" in line[0] and "[0.11]" in line[0]
    assert "[12.50]" in md          # 1.43 m/s heading raw
    assert "0.100 [0.11]" in md     # AR specified lateral 0.1 beside the paper's 0.11


def test_floors():
    run, _ = analysis.run_metrics(make_record(0.36), 40.0, (5.0, 11.0))
    report = {"world": "w", "runs": [run]}
    fails = analysis.check_floors(report, {0.36: (0.05, 1.0)})
    assert len(fails) == 2 and "lateral RMS" in fails[0] and "heading RMS" in fails[1]
    assert analysis.check_floors(report, {0.36: (0.5, 5.0)}) == []
    run["completed"] = False
    assert analysis.check_floors(report, {0.36: (0.5, 5.0)})[0].startswith("0.36 m/s: not")


def test_fpe_curves_on_the_time_base():
    """The paper's Fig. 9 from a run: FPE(k), k = 1..10, of the errors sampled
    every 0.1 s, whatever rate they were measured at (here 75 Hz)."""
    rng = np.random.default_rng(11)
    n10 = 600
    x = np.zeros(n10)
    for i in range(2, n10):      # an AR(2) series at 10 Hz
        x[i] = 1.2 * x[i - 1] - 0.5 * x[i - 2] + rng.normal(0, 0.02)
    t = np.arange(n10 * 7.5) / 75.0
    idx = np.minimum(((t + 0.025) / 0.1).astype(int), n10 - 1)
    se = analysis.Series.of(t, x[idx], 0.5 * x[idx])
    out = analysis.fpe_curves(se, t, (0.0, 1e9))
    assert out["k"] == list(range(1, 11))
    assert out["samples"] == pytest.approx(n10, abs=2)
    assert out["order_lateral"] == 2 and out["order_heading"] == 2
    assert np.argmin(out["lateral_m2"]) == 1


def test_recommended_speed_rule():
    def r(v, lat, head, completed=True):
        return {"speed_mps": v, "completed": completed,
                "measured": {"specified": {"ar": {"lateral_rms_m": lat, "heading_rms_deg": head}}}}
    runs = [r(0.36, 0.02, 0.3), r(0.86, 0.01, 0.2, completed=False), r(1.43, 0.03, 0.2)]
    # 0.02/0.05 + 0.3/0.5 = 1.0 vs 0.03/0.05 + 0.2/0.5 = 1.0: the first wins a tie
    assert analysis.recommended_speed(runs) == 0.36
    runs[0] = r(0.36, 0.03, 0.4)
    assert analysis.recommended_speed(runs) == 1.43
    assert analysis.recommended_speed([]) is None


def test_stationary_metrics():
    t = np.arange(100) * 0.1
    raw = analysis.Series.of(t, 0.05 * np.cos(t), np.radians(0.5) * np.ones(100))
    ar = analysis.Series.of(t, np.zeros(100), np.zeros(100))
    out = analysis.stationary_metrics(raw, ar)
    assert out["raw"]["heading_rms_deg"] == pytest.approx(0.5)
    assert out["raw"]["lateral_rms_m"] == pytest.approx(0.05 * math.sqrt(0.5), rel=0.1)
    assert out["ar"]["lateral_rms_m"] == 0.0 and out["raw"]["samples"] == 100
