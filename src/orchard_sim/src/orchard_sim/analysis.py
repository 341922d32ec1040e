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
    """Where the run settles: the along-lane distance (m) from which the true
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
    }
    out = _clean(run)
    out_detail = _clean(detail)
    return out, out_detail


def _f(v, digits=2):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
        else ("%.*f" % (digits, v))


def paper_row(speed: float) -> Optional[Tuple[float, ...]]:
    """The paper's row for a speed (the tabulated speed within 0.02 m/s; they are 0.12 m/s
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
