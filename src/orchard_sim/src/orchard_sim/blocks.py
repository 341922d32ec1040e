# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A block run's figures from its recording, free of ROS.

A block world (its ``block`` key, orchard_control.block) is driven lane by
lane with headland turns between them. The recording (orchard_sim.recorder
with ``--drive-block``) holds the ground truth of base_link, the row
controller's mode changes (row / path / hold) and the DriveBlock result.
This module splits the run by the modes:

* the k-th stretch in mode ``row`` is the k-th lane of the mission;
* the k-th turn runs from the first ``path`` after the k-th row stretch to
  the start of the next row stretch (or the end of the recording): the turn
  itself, its cusps and standing for the next lane;

and measures, for each turn, how far the footprint went beyond the row-end
line the turn starts from (:func:`excursion`), and, for the lanes, the true
errors against the lane being driven (:func:`block_record`).
"""

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .analysis import RunRecord, Series
from .world import WorldSpec, wrap_pi

#: The turn kinds in the order of the report's columns.
TURN_KINDS = ("u_turn", "omega", "k_turn")


def mode_stretches(modes: Sequence[Sequence[Any]], t_end: float) -> List[Tuple[str, float, float]]:
    """The controller's modes as stretches.

    :param modes: [[t s, mode]] at each change of the row controller's mode.
    :param t_end: end of the recording (s): the last stretch ends here.
    :returns: [(mode, t0 s, t1 s)] in time order, consecutive equal modes merged.
    """
    out: List[Tuple[str, float, float]] = []
    for i, (t, mode) in enumerate(modes):
        t1 = float(modes[i + 1][0]) if i + 1 < len(modes) else float(t_end)
        if out and out[-1][0] == mode:
            out[-1] = (mode, out[-1][1], t1)
        else:
            out.append((str(mode), float(t), t1))
    return out


def row_windows(modes: Sequence[Sequence[Any]], t_end: float) -> List[Tuple[float, float]]:
    """The lanes of the run: one (t0, t1) (s) per stretch in mode ``row``, in order."""
    return [(a, b) for m, a, b in mode_stretches(modes, t_end) if m == "row"]


def turn_windows(modes: Sequence[Sequence[Any]], t_end: float) -> List[Tuple[float, float]]:
    """The turns of the run.

    The turns of the run: for each row stretch, from the first ``path``
    after it to the start of the next row stretch (or t_end); a row stretch
    not followed by ``path`` (the last lane, a pause) gives no turn.

    :param modes: [[t s, mode]] at each change of the controller's mode.
    :param t_end: end of the recording (s).
    :returns: [(t0 s, t1 s)], one per turn, in order.
    """
    out: List[Tuple[float, float]] = []
    start = None
    seen_row = False
    for m, a, b in mode_stretches(modes, t_end):
        if m == "row":
            if start is not None:
                out.append((start, a))
            start = None
            seen_row = True
        elif m == "path" and seen_row and start is None:
            start = a
    if start is not None:
        out.append((start, float(t_end)))
    return out


def row_end_lines(world: WorldSpec, lanes: Sequence[int]) -> List[Tuple[float, bool]]:
    """Where each turn starts from, along the block's +x (m).

    Where each turn starts from, along the block's +x (m): the rows' end
    for a turn at the far end, the rows' start at the near end (the turn
    planner's origin: the later of the two lanes' ends, the earlier start).

    :param world: a block world.
    :param lanes: the lanes driven, in order.
    :returns: [(line along the block m, at the far end)], one per turn.
    """
    out = []
    for spec in world.block.turns(lanes):
        cur = world.block.lane(spec.from_lane)
        if spec.at_far_end:
            out.append((cur.end + spec.end_shift, True))
        else:
            out.append((cur.start - spec.end_shift, False))
    return out


def excursion(truth: np.ndarray, window: Tuple[float, float], footprint: Mapping[str, float],
              direction: Tuple[float, float], line: float, far_end: bool,
              front_only: bool = True) -> float:
    """How far the footprint went beyond a row-end line during a window.

    :param truth: (N, >=4) rows [t s, x m, y m, yaw rad, ...] of base_link in the map.
    :param window: (t0, t1) s, both included.
    :param footprint: {"front", "rear", "half_width"} m from base_link.
    :param direction: unit vector of the block's +x in the map.
    :param line: the row-end line, m along the block's +x.
    :param far_end: the turn is at the +x end (the headland lies at larger
        along values), else at the near end (smaller).
    :param front_only: only the front corners (the bumper), else all four.
    :returns: m beyond the line (negative: it stayed short of it); NaN when
        the window holds no sample.
    """
    tr = np.asarray(truth, dtype=float)
    if tr.size == 0:
        return float("nan")
    m = (tr[:, 0] >= window[0]) & (tr[:, 0] <= window[1])
    if not m.any():
        return float("nan")
    x, y, yaw = tr[m, 1], tr[m, 2], tr[m, 3]
    c, s = np.cos(yaw), np.sin(yaw)
    hw = float(footprint["half_width"])
    corners = [(float(footprint["front"]), hw), (float(footprint["front"]), -hw)]
    if not front_only:
        corners += [(-float(footprint["rear"]), hw), (-float(footprint["rear"]), -hw)]
    ux, uy = direction
    along = np.concatenate([(x + c * fx - s * fy) * ux + (y + s * fx + c * fy) * uy
                            for fx, fy in corners])
    return float(np.max(along) - line) if far_end else float(line - np.min(along))


def _num(v: Any) -> Optional[float]:
    return None if v is None or not math.isfinite(float(v)) else round(float(v), 3)


def block_summary(data: Mapping[str, Any], world: WorldSpec) -> Dict[str, Any]:
    """report.json's "block" of one run.

    :param data: the recording (truth, modes, status, block: {result,
        footprint}; see orchard_sim.recorder).
    :param world: the block world it drove.
    :returns: {"lanes_planned", "lanes_completed", "status", "reason",
        "left_headland", "collision", "turns": [{"from_lane", "to_lane",
        "kind", "duration_s", "planned_s", "handover_s",
        "planned_excursion_m", "max_headland_excursion_m" (the footprint's
        front), "max_footprint_excursion_m" (any corner), "window_s"}]} in s
        and m; the turns are those of the result, the measured excursions
        None for a turn the recording has no window for.
    """
    blk = data.get("block") or {}
    res = blk.get("result") or {}
    st = data.get("status") or {}
    truth = np.array(data.get("truth") or [], dtype=float).reshape(-1, 5)
    t_end = float(truth[-1, 0]) if len(truth) else 0.0
    windows = turn_windows(data.get("modes") or [], t_end)
    lanes = list(res.get("lanes") or world.block.lanes)
    lines = row_end_lines(world, lanes) if len(lanes) > 1 else []
    fp = blk.get("footprint")
    turns = []
    for i, t in enumerate(res.get("turns") or []):
        out = {"from_lane": t.get("from_lane"), "to_lane": t.get("to_lane"),
               "kind": t.get("kind"), "duration_s": _num(t.get("duration_s")),
               "planned_s": _num(t.get("planned_s")), "handover_s": _num(t.get("handover_s")),
               "planned_excursion_m": _num(t.get("planned_excursion_m")),
               "max_headland_excursion_m": None, "max_footprint_excursion_m": None,
               "window_s": None}
        if i < len(windows) and i < len(lines) and fp:
            line, far = lines[i]
            out["max_headland_excursion_m"] = _num(excursion(
                truth, windows[i], fp, world.block.direction, line, far, True))
            out["max_footprint_excursion_m"] = _num(excursion(
                truth, windows[i], fp, world.block.direction, line, far, False))
            out["window_s"] = [_num(windows[i][0]), _num(windows[i][1])]
        turns.append(out)
    return {"lanes_planned": int(res.get("lanes_planned", len(world.block.lanes))),
            "lanes_completed": int(res.get("lanes_completed", 0)),
            "status": res.get("status", "no result"), "reason": res.get("reason", ""),
            "detail": res.get("detail", ""),
            "left_headland": bool(st.get("left_headland", False)),
            "collision": bool(st.get("collision", False)), "turns": turns}


def block_completed(summary: Mapping[str, Any]) -> bool:
    """Every lane driven (the goal succeeded), no collision, never off the headland."""
    return (summary["status"] == "succeeded"
            and summary["lanes_completed"] == summary["lanes_planned"]
            and not summary["collision"] and not summary["left_headland"])


def lane_length(world: WorldSpec) -> float:
    """The longest lane of the block's mission (m): the complete run of a lane."""
    return max(world.block.lane(i).end - world.block.lane(i).start for i in world.block.lanes)


def block_record(data: Mapping[str, Any], world: WorldSpec, speed: float,
                 completed: bool) -> RunRecord:
    """RunRecord of a block run, against the lane being driven.

    RunRecord of a block run whose truth is taken against the lane being
    driven, and only while the controller follows a lane (mode ``row``):
    along-lane distance from that lane's entry end in the direction of
    travel (0 at the first trees, the lane's length at the far trees), the
    lateral and heading errors signed as orchard_msgs/RowEstimate from the
    tractor's side. Samples on the turns, and beyond a lane's last trees,
    have no along-lane distance (NaN), so the lane figures (RMS over the
    complete and specified runs) are over the row-following parts of all
    lanes together; the approach to the first lane is along < 0.

    :param data: the recording.
    :param world: the block world.
    :param speed: m/s commanded.
    :param completed: the run's completed flag (block_completed).
    :returns: the run.
    """
    tr = np.array(data.get("truth") or [], dtype=float).reshape(-1, 5)
    tr = tr[np.argsort(tr[:, 0], kind="stable")]
    t_end = float(tr[-1, 0]) if len(tr) else 0.0
    res = (data.get("block") or {}).get("result") or {}
    lanes = list(res.get("lanes") or world.block.lanes)
    ux, uy = world.block.direction
    yaw0 = math.atan2(uy, ux)
    n = len(tr)
    along, lat, head = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for k, (t0, t1) in enumerate(row_windows(data.get("modes") or [], t_end)):
        if k >= len(lanes):
            break
        ln = world.block.lane(lanes[k])
        fwd = k % 2 == 0
        m = (tr[:, 0] >= t0) & (tr[:, 0] < t1)
        a = tr[m, 1] * ux + tr[m, 2] * uy
        c = -tr[m, 1] * uy + tr[m, 2] * ux
        s = a - ln.start if fwd else ln.end - a
        s[s > ln.end - ln.start] = np.nan      # the headland beyond the lane's end
        along[m] = s
        lat[m] = -(c - ln.centre) if fwd else (c - ln.centre)
        ref = yaw0 if fwd else yaw0 + math.pi
        head[m] = [wrap_pi(ref - y) for y in tr[m, 3]]

    def est(rows):
        rows = [r for r in rows if r[1] and r[2] is not None and r[3] is not None]
        if not rows:
            return Series()
        a = np.array([[r[0], r[2], r[3]] for r in rows], dtype=float)
        return Series.of(a[:, 0], a[:, 1], a[:, 2])

    st = data.get("status") or {}
    orders = data.get("ar_order") or {}
    order = orders.get("lateral_error", max(orders.values()) if orders else 0)
    return RunRecord(
        speed_mps=speed, truth=Series(tr[:, 0], lat, head), truth_along=along,
        truth_xy=tr[:, 1:3], raw=est(data.get("raw") or []), ar=est(data.get("ar") or []),
        completed=completed, collision=bool(st.get("collision", False)), left_lane=False,
        duration_s=float(st.get("t", 0.0)), ar_order=int(order),
        scan_stamps=np.array(data.get("scan") or [], dtype=float),
        outcome=data.get("reason", ""))


def _f(v, digits=2):
    return "-" if v is None else "%.*f" % (digits, v)


def block_markdown(runs: Sequence[Mapping[str, Any]]) -> List[str]:
    """report.md lines on the block runs (empty when no run has a "block")."""
    runs = [r for r in runs if r.get("block")]
    if not runs:
        return []
    lines = ["", "## Block", "",
             "Lanes driven and the headland turns (DriveBlock result); measured excursion "
             "= how far the footprint's front went beyond the row-end line the turn starts "
             "from (ground truth, while the turn was driven), planned = the turn plan's "
             "deepest footprint point.", "",
             "| speed m/s | lanes completed | status | left headland | collision |",
             "|---|---|---|---|---|"]
    for r in runs:
        b = r["block"]
        lines.append("| %.2f | %d / %d | %s%s | %s | %s |" % (
            r["speed_mps"], b["lanes_completed"], b["lanes_planned"], b["status"],
            (" (%s)" % b["reason"]) if b["reason"] else "",
            "**yes**" if b["left_headland"] else "no", "**yes**" if b["collision"] else "no"))
    lines += ["", "| speed m/s | turn | kind | duration s (planned) | excursion m: planned "
              "/ measured front / measured any corner |", "|---|---|---|---|---|"]
    for r in runs:
        for t in r["block"]["turns"]:
            lines.append("| %.2f | %s -> %s | %s | %s (%s) | %s / %s / %s |" % (
                r["speed_mps"], t["from_lane"], t["to_lane"], t["kind"],
                _f(t["duration_s"], 1), _f(t["planned_s"], 1), _f(t["planned_excursion_m"]),
                _f(t["max_headland_excursion_m"]), _f(t["max_footprint_excursion_m"])))
    return lines
