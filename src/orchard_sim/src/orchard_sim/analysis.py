# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Speed-trial analysis, free of ROS: RMS over run segments, report tables.

A run is recorded as plain arrays (see :class:`RunRecord`); this module turns
it into the ``report.json`` entry and the ``report.md`` tables.

Segments: the *complete run* is the whole lane, along-lane distance of
base_link from 0 (the rows' start) to the goal; the *specified run* is the
world's ``specified_segment`` (a stretch without gaps). The approach from the
start pose to the first trees is in neither, like the paper's runs, which
were evaluated along the rows.
"""

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

#: The paper's Tables 1-2 (Barawid et al. 2007): speed -> (lateral raw m,
#: AR4 complete m, AR4 specified m, heading raw deg, AR4 complete deg,
#: AR4 specified deg).
PAPER_TABLE = {
    0.36: (0.21, 0.19, 0.11, 2.7, 2.2, 1.5),
    0.48: (0.73, 0.44, 0.14, 11.0, 6.1, 3.3),
    0.62: (0.56, 0.49, 0.19, 7.8, 6.0, 3.4),
    0.86: (1.32, 0.76, 0.36, 7.4, 5.7, 3.3),
    1.23: (0.48, 0.22, 0.21, 8.2, 5.7, 5.3),
    1.43: (1.12, 0.83, 0.36, 12.5, 9.2, 4.9),
}
#: The paper's stationary noise floor: lateral m, heading deg.
PAPER_STATIONARY = (0.05, 0.5)


@dataclass
class Series:
    """A time series of row errors: stamps (s), lateral (m), heading (rad)."""
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lateral: np.ndarray = field(default_factory=lambda: np.zeros(0))
    heading: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @staticmethod
    def of(t: npt.ArrayLike, lateral: npt.ArrayLike, heading: npt.ArrayLike) -> "Series":
        """Build from sequences; sorted by time.

        :param t: stamps (s).
        :param lateral: lateral errors (m), one per stamp.
        :param heading: heading errors (rad), one per stamp.
        :returns: the Series, samples in stamp order (stable for equal stamps).
        """
        t = np.asarray(t, dtype=float)
        order = np.argsort(t, kind="stable")
        return Series(t[order], np.asarray(lateral, dtype=float)[order],
                      np.asarray(heading, dtype=float)[order])


@dataclass
class RunRecord:
    """What the runner recorded of one run: speed (m/s), the true and measured
    error series, outcome flags, duration (s sim), AR order, scan stamps (s)."""
    speed_mps: float
    truth: Series                 # true errors of base_link (sim/ground_truth)
    truth_along: np.ndarray       # along-lane distance (m) at truth.t
    truth_xy: np.ndarray          # (N, 2) base_link in map (m)
    raw: Series                   # row_estimate (valid samples only)
    ar: Series                    # row_estimate_filtered (valid samples only)
    completed: bool
    collision: bool
    left_lane: bool
    duration_s: float
    ar_order: int
    scan_stamps: np.ndarray       # stamps (s) of the driver's scans
    outcome: str = ""


def rms(x: npt.ArrayLike) -> float:
    """Root mean square of the finite values.

    :param x: values (any unit).
    :returns: the RMS in the unit of x; NaN when no value is finite.
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if len(x) else float("nan")


def along_at(record: RunRecord, t: npt.ArrayLike) -> np.ndarray:
    """Along-lane distance of base_link at stamps t (linear interpolation).

    :param record: the run, whose ground truth is interpolated.
    :param t: stamps (s).
    :returns: distances (m), shaped like t; NaN outside the ground truth's stamps.
    """
    if len(record.truth.t) == 0:
        return np.full(np.shape(t), np.nan)
    return np.interp(t, record.truth.t, record.truth_along, left=np.nan, right=np.nan)


def segment_mask(along: npt.ArrayLike, segment: Tuple[float, float]) -> np.ndarray:
    """Samples whose along-lane distance lies in [a, b].

    :param along: along-lane distances (m); NaN is outside every segment.
    :param segment: (a, b) along the lane (m).
    :returns: boolean mask shaped like along.
    """
    a, b = segment
    along = np.asarray(along, dtype=float)
    with np.errstate(invalid="ignore"):
        return (along >= a) & (along <= b)


def series_stats(series: Series, along: npt.ArrayLike,
                 segment: Tuple[float, float]) -> Dict[str, Any]:
    """RMS of a series over a segment.

    :param series: the errors.
    :param along: along-lane distance (m) of each sample of series.
    :param segment: (a, b) along the lane (m).
    :returns: {lateral_rms_m (m), heading_rms_deg (deg), samples (count)}.
    """
    m = segment_mask(along, segment)
    return {"lateral_rms_m": rms(series.lateral[m]),
            "heading_rms_deg": math.degrees(rms(series.heading[m])),
            "samples": int(m.sum())}


def rate_hz(stamps: npt.ArrayLike) -> float:
    """Mean rate of a series of stamps.

    :param stamps: stamps (s), in any order.
    :returns: the mean rate (Hz); 0 with fewer than two distinct stamps.
    """
    stamps = np.sort(np.asarray(stamps, dtype=float))
    if len(stamps) < 2 or stamps[-1] <= stamps[0]:
        return 0.0
    return float((len(stamps) - 1) / (stamps[-1] - stamps[0]))


def _clean(d):
    """JSON-safe: NaN -> None, numpy scalars -> float."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out[k] = _clean(v)
        elif isinstance(v, (float, np.floating)):
            out[k] = None if not math.isfinite(v) else round(float(v), 5)
        elif isinstance(v, list):
            out[k] = [None if isinstance(x, float) and not math.isfinite(x) else x for x in v]
        else:
            out[k] = v
    return out


#: Along-lane distance (m) from the first trees up to which a run is "the
#: approach" (the start offset being corrected); "steady" tracking is from
#: there to the goal.
APPROACH_M = 10.0
#: |lateral error| (m) within which a run counts as settled.
SETTLED_M = 0.05


def settle_distance(along: npt.ArrayLike, lateral: npt.ArrayLike, goal: float,
                    tolerance: float = SETTLED_M) -> float:
    """Where the run settles along the lane (m), NaN if it never does.

    Where the run settles: the along-lane distance (m) from which the true
    |lateral error| stays within tolerance (m) up to the goal (m); NaN when
    it never does."""
    along = np.asarray(along, dtype=float)
    lat = np.abs(np.asarray(lateral, dtype=float))
    m = np.isfinite(along) & (along <= goal)
    along, lat = along[m], lat[m]
    if len(lat) == 0 or lat[-1] > tolerance:
        return float("nan")
    bad = np.nonzero(lat > tolerance)[0]
    return float(along[bad[-1] + 1]) if len(bad) else float(along[0])


def run_metrics(record: RunRecord, goal_along_lane: float,
                specified_segment: Optional[Sequence[float]],
                approach_m: float = APPROACH_M) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """The report.json entry of one run (plus the sample counts under "detail").

    :param record: the run.
    :param goal_along_lane: end of the complete run along the lane (m).
    :param specified_segment: (a, b) along the lane (m), or None (then the
        specified statistics are over the complete run).
    :param approach_m: along-lane end of the approach (m): ground truth is
        also given for the approach (from the start pose to here) and for
        the steady tracking after it (to the goal).
    :returns: (run entry, detail dict); RMS in m and deg, NaN written as None.
    """
    complete = (0.0, goal_along_lane)
    specified = tuple(specified_segment) if specified_segment else complete
    gt_mask = segment_mask(record.truth_along, complete)
    gt_lat = record.truth.lateral[gt_mask]

    def truth_over(seg):
        m = segment_mask(record.truth_along, seg)
        return {"lateral_rms_m": rms(record.truth.lateral[m]),
                "heading_rms_deg": math.degrees(rms(record.truth.heading[m])),
                "from_m": seg[0], "to_m": seg[1]}

    approach_end = min(approach_m, goal_along_lane)
    gt = {"lateral_rms_m": rms(gt_lat),
          "heading_rms_deg": math.degrees(rms(record.truth.heading[gt_mask])),
          "lateral_max_m": float(np.max(np.abs(gt_lat))) if len(gt_lat) else float("nan"),
          "approach": truth_over((-float("inf"), approach_end)),
          "steady": truth_over((approach_end, goal_along_lane)),
          "settle_m": settle_distance(record.truth_along, record.truth.lateral,
                                      goal_along_lane)}
    gt["approach"]["from_m"] = None
    sp_mask = segment_mask(record.truth_along, specified)
    gt_spec = {"lateral_rms_m": rms(record.truth.lateral[sp_mask]),
               "heading_rms_deg": math.degrees(rms(record.truth.heading[sp_mask]))}
    raw_along = along_at(record, record.raw.t)
    ar_along = along_at(record, record.ar.t)
    measured = {}
    detail = {"ground_truth_specified": gt_spec}
    for seg_name, seg in (("complete", complete), ("specified", specified)):
        measured[seg_name] = {}
        for name, series, along in (("raw", record.raw, raw_along),
                                    ("ar", record.ar, ar_along)):
            st = series_stats(series, along, seg)
            detail["%s_%s_samples" % (seg_name, name)] = st.pop("samples")
            m = segment_mask(along, seg)
            st["lateral_max_m"] = (float(np.max(np.abs(series.lateral[m]))) if m.any()
                                   else float("nan"))
            st["heading_max_deg"] = (math.degrees(float(np.max(np.abs(series.heading[m]))))
                                     if m.any() else float("nan"))
            measured[seg_name][name] = st
    run = {
        "speed_mps": float(record.speed_mps),
        "completed": bool(record.completed),
        "collision": bool(record.collision),
        "duration_s": float(record.duration_s),
        "ground_truth": gt,
        "measured": measured,
        "ar_order": int(record.ar_order),
        "scan_rate_hz": rate_hz(record.scan_stamps),
        "fpe": fpe_curves(record.raw, raw_along, complete),
    }
    out = _clean(run)
    out_detail = _clean(detail)
    return out, out_detail


#: The paper's data output period (s): the AR model's time base.
SAMPLE_PERIOD_S = 0.1
#: Highest AR order of the FPE curves.
FPE_MAX_ORDER = 10


def fpe_curves(series: Series, along: npt.ArrayLike, segment: Tuple[float, float],
               period: float = SAMPLE_PERIOD_S,
               max_order: int = FPE_MAX_ORDER) -> Dict[str, Any]:
    """The paper's Fig. 9 for one run: Akaike's FPE against the AR order.

    The measured errors of the segment are sampled every ``period`` (the
    model's time base, as the AR filter node does) and FPE(k) is computed for
    k = 1..max_order by one Levinson recursion (orchard_control.ar).

    :param series: the measured errors (raw: what the model is fitted on).
    :param along: along-lane distance (m) of each sample of series.
    :param segment: (a, b) along the lane (m).
    :returns: {"k": [1..], "lateral_m2": [FPE (m^2)], "heading_deg2": [FPE
        (deg^2)], "order_lateral", "order_heading": the orders FPE picks,
        "samples": n}; empty lists with fewer than 4 max_order samples.
    """
    from orchard_control import ar
    m = segment_mask(along, segment)
    out: Dict[str, Any] = {"k": [], "lateral_m2": [], "heading_deg2": [],
                           "order_lateral": None, "order_heading": None, "samples": 0}
    if m.sum() < 2:
        return out
    t = series.t[m]
    lat = ar.resample(t, series.lateral[m], period)
    head = ar.resample(t, np.degrees(series.heading[m]), period)
    out["samples"] = int(len(lat))
    if len(lat) < 4 * max_order:
        return out
    for name, x, key in (("lateral", lat, "lateral_m2"), ("heading", head, "heading_deg2")):
        try:
            orders, values, _, _ = ar.fpe_all(x, max_order)
        except ValueError:
            continue
        out["k"] = [int(k) for k in orders]
        out[key] = [float(v) for v in values]
        out["order_" + name] = int(orders[int(np.argmin(values))])
    return out


def stationary_metrics(raw: Series, ar_series: Series,
                       truth: Tuple[float, float] = (0.0, 0.0)) -> Dict[str, Any]:
    """The paper's stationary noise floor (its Fig. 12).

    The paper's stationary noise floor (its Fig. 12): RMS of what the
    detector (raw) and the filter (AR) report about a parked tractor.

    :param raw: the measured errors while parked.
    :param ar_series: the filtered errors while parked.
    :param truth: (lateral m, heading rad) of the parked pose.
    :returns: {"raw": {lateral_rms_m, heading_rms_deg, samples}, "ar": {...}}.
    """
    out = {}
    for name, se in (("raw", raw), ("ar", ar_series)):
        out[name] = {"lateral_rms_m": rms(se.lateral - truth[0]),
                     "heading_rms_deg": math.degrees(rms(se.heading - truth[1])),
                     "samples": int(len(se.t))}
    return out


#: Speed determination (the paper chose 0.36 m/s): the completed run whose
#: specified-run AR errors, each over the paper's stationary floor, sum least.
RECOMMENDATION_RULE = ("the speed whose specified-run AR error is least: lateral RMS / "
                       "%.2f m + heading RMS / %.1f deg (each over the paper's stationary "
                       "floor), among the runs that completed" % PAPER_STATIONARY)


def recommended_speed(runs: Sequence[Mapping[str, Any]]) -> Optional[float]:
    """The speed (m/s) by :data:`RECOMMENDATION_RULE`, None when no run qualifies."""
    best, best_score = None, float("inf")
    for r in runs:
        if not r.get("completed"):
            continue
        a = r["measured"]["specified"]["ar"]
        if a.get("lateral_rms_m") is None or a.get("heading_rms_deg") is None:
            continue
        score = (a["lateral_rms_m"] / PAPER_STATIONARY[0]
                 + a["heading_rms_deg"] / PAPER_STATIONARY[1])
        if score < best_score:
            best, best_score = float(r["speed_mps"]), score
    return best


def _f(v, digits=2):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
        else ("%.*f" % (digits, v))


def paper_row(speed: float) -> Optional[Tuple[float, ...]]:
    """The paper's row for a speed.

    The paper's row for a speed (the tabulated speed within 0.02 m/s; they are 0.12 m/s
    or more apart, so at most one is).

    :param speed: m/s.
    :returns: the PAPER_TABLE row (m and deg), or None when no speed is that close.
    """
    for s, row in PAPER_TABLE.items():
        if abs(s - speed) < 0.02:
            return row
    return None


def report_markdown(report: Mapping[str, Any],
                    details: Optional[Sequence[Mapping[str, Any]]] = None,
                    notes: Sequence[str] = ()) -> str:
    """report.md text: the paper's Tables 1-2 layout with ours beside them.

    :param report: the report.json dict.
    :param details: per-run detail dicts from run_metrics (optional).
    :param notes: extra lines at the end.
    :returns: the Markdown text (m, deg, m/s, Hz as the column heads say).
    """
    runs = report["runs"]
    details = details or [{} for _ in runs]
    lines = ["# Speed trials: %s" % report["world"], ""]
    lines.append("Measured = what the row detector reported (`row_estimate`, raw) and "
                 "the AR filter made of it (`row_estimate_filtered`), as in the paper; "
                 "ground truth = the simulator's true offset of base_link from the lane "
                 "centreline and heading relative to the rows. Complete run = along-lane "
                 "0 m to the goal; specified run = the world's `specified_segment`. "
                 "Paper figures in brackets (Barawid et al. 2007, Tables 1-2; AR4 = "
                 "their AR(4)).")
    lines.append("")
    lines.append("## Runs")
    lines.append("")
    lines.append("| speed m/s | completed | collision | duration s | AR order | scan rate Hz |")
    lines.append("|---|---|---|---|---|---|")
    for r in runs:
        lines.append("| %.2f | %s | %s | %s | %d | %s |" % (
            r["speed_mps"], "yes" if r["completed"] else "**no**",
            "**yes**" if r["collision"] else "no", _f(r["duration_s"], 1), r["ar_order"],
            _f(r["scan_rate_hz"], 1)))
    for title, key, unit, digits, col in (
            ("Table 1: lateral error RMS", "lateral_rms_m", "m", 3, 0),
            ("Table 2: heading error RMS", "heading_rms_deg", "deg", 2, 3)):
        lines += ["", "## %s (%s)" % (title, unit), ""]
        lines.append("| speed m/s | measured raw [paper actual] | AR complete [paper AR4] "
                     "| AR specified [paper AR4] | raw specified | ground truth complete "
                     "| ground truth specified |")
        lines.append("|---|---|---|---|---|---|---|")
        for r, d in zip(runs, details):
            p = paper_row(r["speed_mps"])
            m = r["measured"]

            def cell(v, pv):
                return "%s [%s]" % (_f(v, digits), _f(pv, 2)) if p else _f(v, digits)
            gts = d.get("ground_truth_specified", {}).get(key)
            lines.append("| %.2f | %s | %s | %s | %s | %s | %s |" % (
                r["speed_mps"],
                cell(m["complete"]["raw"][key], p[col] if p else None),
                cell(m["complete"]["ar"][key], p[col + 1] if p else None),
                cell(m["specified"]["ar"][key], p[col + 2] if p else None),
                _f(m["specified"]["raw"][key], digits),
                _f(r["ground_truth"][key], digits), _f(gts, digits)))
    lines += ["", "## Ground truth, complete run", ""]
    lines.append("| speed m/s | lateral RMS m | lateral max m | heading RMS deg |")
    lines.append("|---|---|---|---|")
    for r in runs:
        g = r["ground_truth"]
        lines.append("| %.2f | %s | %s | %s |" % (r["speed_mps"], _f(g["lateral_rms_m"], 3),
                                                  _f(g["lateral_max_m"], 3),
                                                  _f(g["heading_rms_deg"], 2)))
    lines += ["", "## The specified run, AR (the paper's Fig. 11: 0.48 m, 7 deg maxima)", "",
              "| speed m/s | lateral RMS m | lateral max m | heading RMS deg | heading max deg |",
              "|---|---|---|---|---|"]
    for r in runs:
        a = r["measured"]["specified"]["ar"]
        lines.append("| %.2f | %s | %s | %s | %s |" % (
            r["speed_mps"], _f(a["lateral_rms_m"], 3), _f(a.get("lateral_max_m"), 3),
            _f(a["heading_rms_deg"], 2), _f(a.get("heading_max_deg"), 2)))
    lines += ["", "## AR order (the paper's Fig. 9: FPE picked 4)", "",
              "| speed m/s | online model (ar_filter) | FPE of the run, lateral | heading "
              "| samples at %.1f s |" % SAMPLE_PERIOD_S, "|---|---|---|---|---|"]
    for r in runs:
        fp = r.get("fpe", {})
        lines.append("| %.2f | %d | %s | %s | %s |" % (
            r["speed_mps"], r["ar_order"], fp.get("order_lateral", "-"),
            fp.get("order_heading", "-"), fp.get("samples", "-")))
    st = report.get("stationary")
    if st:
        lines += ["", "## Stationary (the paper's Fig. 12: 0.05 m, 0.5 deg)", "",
                  "| | lateral RMS m | heading RMS deg | samples |", "|---|---|---|---|"]
        for name in ("raw", "ar"):
            lines.append("| %s | %s | %s | %d |" % (
                name, _f(st[name]["lateral_rms_m"], 3), _f(st[name]["heading_rms_deg"], 2),
                st[name]["samples"]))
        lines.append("")
        lines.append("Parked %.0f s (sim) at along-lane %.1f m, on the centreline."
                     % (st.get("duration_s", 0.0), st.get("along_m", 0.0)))
    if "recommended_speed_mps" in report:
        lines += ["", "Recommended speed: **%s m/s** (%s)." % (
            _f(report["recommended_speed_mps"], 2), report.get("recommendation_rule", ""))]
    lines += ["", "Paper stationary noise floor: %.2f m, %.1f deg." % PAPER_STATIONARY]
    for n in notes:
        lines.append(n)
    lines.append("")
    return "\n".join(lines)


def check_floors(report: Mapping[str, Any],
                 floors: Mapping[float, Tuple[float, float]]) -> List[str]:
    """Accuracy floors on the ground truth.

    :param report: the report.json dict.
    :param floors: {speed m/s: (lateral_rms_max m, heading_rms_max deg)}.
    :returns: list of human-readable failures (empty when all hold); a run
        not completed or with a collision is a failure at any speed.
    """
    failures = []
    for r in report["runs"]:
        if not r["completed"] or r["collision"]:
            failures.append("%.2f m/s: not completed (collision=%s)"
                            % (r["speed_mps"], r["collision"]))
        for s, (lat_max, head_max) in floors.items():
            if abs(r["speed_mps"] - s) > 1e-6:
                continue
            g = r["ground_truth"]
            if g["lateral_rms_m"] is None or g["lateral_rms_m"] > lat_max:
                failures.append("%.2f m/s: lateral RMS %s m > %.2f m"
                                % (s, g["lateral_rms_m"], lat_max))
            if g["heading_rms_deg"] is None or g["heading_rms_deg"] > head_max:
                failures.append("%.2f m/s: heading RMS %s deg > %.1f deg"
                                % (s, g["heading_rms_deg"], head_max))
    return failures
