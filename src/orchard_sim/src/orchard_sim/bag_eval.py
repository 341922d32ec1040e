# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Recorded runs (``tractor.launch record:=true``) as trial recordings.

A bag written by orchard_bringup's ``launch/include/record.launch`` holds
what the stack published: ``row_estimate``, ``row_estimate_filtered``,
``scan``, ``cmd_vel``, ``row_controller/state``, ``/diagnostics``, tf, and
where the tractor has them ``odom``, ``imu/data`` and a surveyed pose of
base_link (an RTK-GPS: nav_msgs/Odometry or geometry_msgs/PoseStamped).
:func:`read_bag` turns it into the same recording dict run_trials' recorder
writes, so the same analysis (Tables 1-2, Figs. 9-12) applies; no topic of
the simulator is read.

Along-lane distance: from the surveyed pose and the row lines of a small
YAML (:func:`load_rows`) when the bag has the pose; otherwise from the
controller's odometer, 0 at the first valid estimate while moving (the
rows in view).
"""

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import yaml

from .world import RowSpec, WorldError, WorldSpec, _fail, _interval, _mapping, _number, _vector

__all__ = ["BagError", "load_rows", "read_bag", "along_from_odometer"]


class BagError(ValueError):
    """A bag that cannot be evaluated; the message names the bag and why."""


def load_rows(path: str) -> WorldSpec:
    """The surveyed row lines of a field run.

    YAML: ``rows: [{start: [x, y], end: [x, y]}, {start, end}]`` (the two rows
    of the lane, in the frame of the surveyed pose, metres),
    ``goal_along_lane`` (m, the end of the complete run) and optionally
    ``specified_segment: [a, b]``.

    :returns: a WorldSpec holding just these (no trees).
    :raises WorldError: naming the first bad key.
    """
    try:
        with open(path) as f:
            raw = yaml.safe_load(f)
    except OSError as e:
        raise WorldError("%s: cannot read: %s" % (path, e.strerror))
    _mapping(raw, "", ("rows", "goal_along_lane", "specified_segment"),
             ("rows", "goal_along_lane"))
    if not isinstance(raw["rows"], list) or len(raw["rows"]) != 2:
        _fail("rows", "must be the two rows of the lane")
    rows = []
    for i, r in enumerate(raw["rows"]):
        p = "rows[%d]" % i
        _mapping(r, p, ("start", "end"), ("start", "end"))
        rows.append(RowSpec(start=_vector(r["start"], p + ".start", 2),
                            end=_vector(r["end"], p + ".end", 2), tree_spacing=1.0,
                            trunk_radius=0.0))
    w = WorldSpec(rows=rows, start_pose=(0.0, 0.0, 0.0),
                  goal_along_lane=_number(raw["goal_along_lane"], "goal_along_lane", 0.0,
                                          strict=True), name=path)
    if raw.get("specified_segment") is not None:
        w.specified_segment = _interval(raw["specified_segment"], "specified_segment")
    return w


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def read_bag(path: str, pose_topic: Optional[str] = None) -> Dict[str, Any]:
    """A recorded run as a recording dict (see orchard_sim.recorder).

    :param path: the bag.
    :param pose_topic: the surveyed pose of base_link (Odometry or
        PoseStamped), or None for none.
    :returns: {truth: [[t, x, y, yaw, v]] (empty without a pose), raw, ar:
        [[t, valid, lateral m, heading rad]], scan: [t], controller: [[t,
        state, reason, odometer m, speed m/s, set-point m/s]], cmd: [[t, v
        m/s]], ar_order,
        status: {t}, reason: "recorded"}; stamps in s.
    :raises BagError: unreadable, or without row estimates.
    """
    import rosbag
    out: Dict[str, Any] = {"truth": [], "raw": [], "ar": [], "scan": [], "controller": [],
                           "cmd": [], "ar_order": {}, "reason": "recorded"}
    topics = {"/row_estimate": "raw", "/row_estimate_filtered": "ar"}
    pose = None
    if pose_topic:
        pose = pose_topic if pose_topic.startswith("/") else "/" + pose_topic
    last_t = 0.0
    try:
        bag = rosbag.Bag(path)
    except Exception as e:   # noqa: BLE001 - rosbag raises its own and OS errors
        raise BagError("%s: cannot read: %s" % (path, e))
    with bag:
        for topic, m, bag_t in bag.read_messages():
            if topic in topics:
                t = m.header.stamp.to_sec()
                out[topics[topic]].append([t, bool(m.valid), m.lateral_error, m.heading_error])
            elif topic == "/scan":
                out["scan"].append(m.header.stamp.to_sec())
            elif topic == "/row_controller/state":
                out["controller"].append([m.header.stamp.to_sec(), m.state, m.reason,
                                          m.odometer, m.speed, m.speed_setpoint])
            elif topic == "/cmd_vel":
                out["cmd"].append([bag_t.to_sec(), m.linear.x])
            elif topic == "/diagnostics":
                for st in m.status:
                    if "ar filter" in st.name.lower():
                        for kv in st.values:
                            if kv.key.endswith(" order"):
                                try:
                                    out["ar_order"][kv.key[:-len(" order")]] = int(kv.value)
                                except ValueError:
                                    pass
            elif pose and topic == pose:
                p = m.pose.pose if hasattr(m.pose, "pose") else m.pose
                v = m.twist.twist.linear.x if hasattr(m, "twist") else float("nan")
                out["truth"].append([m.header.stamp.to_sec(), p.position.x, p.position.y,
                                     _yaw(p.orientation), v])
            last_t = max(last_t, bag_t.to_sec())
    if not out["raw"]:
        raise BagError("%s: no /row_estimate in the bag" % path)
    if pose and not out["truth"]:
        raise BagError("%s: no %s in the bag (the surveyed pose)" % (path, pose))
    for k in ("raw", "ar", "controller", "truth"):
        out[k].sort(key=lambda r: r[0])
    out["scan"].sort()
    t0 = out["raw"][0][0]
    out["status"] = {"t": max(r[0] for r in out["raw"]) - t0}
    return out


def along_from_odometer(data: Dict[str, Any]) -> Tuple[np.ndarray, np.ndarray]:
    """Along-lane distance from the controller's odometer.

    Along-lane distance without a pose source: the controller's odometer,
    0 at the first valid estimate while the tractor moves.

    :returns: (stamps s, along m) of the controller's states; empty when the
        bag has none.
    """
    c = np.array([[r[0], r[3], r[4]] for r in data.get("controller", [])], dtype=float)
    if len(c) == 0:
        return np.zeros(0), np.zeros(0)
    valid_t = [r[0] for r in data["raw"] if r[1]]
    moving = c[c[:, 2] > 0.0]
    start_t = valid_t[0] if valid_t else c[0, 0]
    if len(moving):
        start_t = max(start_t, moving[0, 0])
    odo0 = float(np.interp(start_t, c[:, 0], c[:, 1]))
    return c[:, 0], c[:, 1] - odo0


def commanded_speed(data: Dict[str, Any]) -> float:
    """The run's speed set-point (m/s).

    The run's speed set-point (m/s): the controller's set-point while it
    runs (the median, should it change), else the median nonzero command;
    0 for a parked run."""
    c = data.get("controller", [])
    v = [r[5] for r in c if len(r) > 5 and r[1] in ("running", "gap") and r[5] > 1e-3]
    if not v:
        v = [r[1] for r in data.get("cmd", []) if r[1] > 1e-3]
    return float(np.median(v)) if v else 0.0


def stamps_within(data: Dict[str, Any], names: Sequence[str] = ("raw", "ar")) -> List[float]:
    """All stamps (s) of the estimate series, sorted (for the along-lane table)."""
    return sorted(r[0] for n in names for r in data.get(n, []))
