# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Records one speed trial from a running stack (used by run_trials).

Run as ``python3 -m orchard_sim.recorder --out FILE --timeout S`` with
ROS_MASTER_URI pointing at the trial's master. It records sim/ground_truth,
sim/status, row_estimate, row_estimate_filtered, the stamps of scan, the
row controller's state and mode changes and the AR filter's order from
/diagnostics until the simulator reports the goal, a collision, leaving the
lane or the headland, the tractor stalls, or the timeout (sim time) passes,
then writes everything as JSON and exits. With ``--drive-block`` (a block
world, sim.launch mission:=true) it sends the DriveBlock goal of the
world's lanes itself and the run ends with its result.
"""

import argparse
import json
import math
import struct
import sys
import threading
import time
from typing import Any, Dict, Optional, Sequence

import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from orchard_msgs.msg import ControllerState, RowEstimate
from std_msgs.msg import String

#: After the end condition, keep recording this long (sim s) for the tail.
TAIL_S = 0.3


class Recorder:
    """Collects the samples of one run (stamps in s, sim time; m, rad, m/s)."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.truth = []       # [t, x, y, yaw, v]
        self.raw = []         # [t, valid, lateral, heading]
        self.ar = []
        self.scan = []        # t
        self.status = {}
        self.ar_order = {}
        self.controller = []  # [t, state, reason] at each change of the controller's state
        self.modes = []       # [t, mode] at each change of the controller's mode
        self.subs = [
            rospy.Subscriber("sim/ground_truth", Odometry, self._truth, queue_size=100),
            rospy.Subscriber("sim/status", String, self._status, queue_size=10),
            rospy.Subscriber("row_estimate", RowEstimate, self._est, self.raw, queue_size=100),
            rospy.Subscriber("row_estimate_filtered", RowEstimate, self._est, self.ar,
                             queue_size=100),
            # Only the stamps of the scans matter: read them from the raw
            # bytes instead of deserialising every range.
            rospy.Subscriber("scan", rospy.AnyMsg, self._scan, queue_size=100),
            rospy.Subscriber("/diagnostics", DiagnosticArray, self._diag, queue_size=20),
            rospy.Subscriber("row_controller/state", ControllerState, self._controller,
                             queue_size=50),
        ]

    def _truth(self, m):
        q = m.pose.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        with self.lock:
            self.truth.append([m.header.stamp.to_sec(), m.pose.pose.position.x,
                               m.pose.pose.position.y, yaw, m.twist.twist.linear.x])

    def _status(self, m):
        with self.lock:
            self.status = json.loads(m.data)

    def _est(self, m, store):
        with self.lock:
            store.append([m.header.stamp.to_sec(), bool(m.valid), m.lateral_error,
                          m.heading_error])

    def _controller(self, m):
        state = (m.state, m.reason)
        with self.lock:
            if not self.controller or tuple(self.controller[-1][1:]) != state:
                self.controller.append([m.header.stamp.to_sec(), m.state, m.reason])
            if not self.modes or self.modes[-1][1] != m.mode:
                self.modes.append([m.header.stamp.to_sec(), m.mode])

    def _scan(self, m):
        # std_msgs/Header starts the message: uint32 seq, uint32 secs, uint32 nsecs.
        _seq, secs, nsecs = struct.unpack_from("<III", m._buff, 0)
        with self.lock:
            self.scan.append(secs + 1e-9 * nsecs)

    def _diag(self, m):
        for st in m.status:
            if "ar filter" not in st.name.lower() and "ar_filter" not in st.name.lower():
                continue
            for kv in st.values:
                if kv.key.endswith(" order"):
                    try:
                        self.ar_order[kv.key[:-len(" order")]] = int(kv.value)
                    except ValueError:
                        pass

    def dump(self) -> Dict[str, Any]:
        """Everything recorded, as a JSON-ready dict.

        :returns: {truth: [[t s, x m, y m, yaw rad, v m/s]], raw and ar:
            [[t s, valid, lateral m, heading rad]], scan: [t s], status: the
            last sim/status, ar_order: {variable: order}, controller:
            [[t s, state, reason]] at each change of the row controller's
            state (row_controller/state), modes: [[t s, mode]] at each
            change of its mode (row / path / hold)}.
        """
        with self.lock:
            return {"truth": list(self.truth), "raw": list(self.raw), "ar": list(self.ar),
                    "scan": list(self.scan), "status": dict(self.status),
                    "ar_order": dict(self.ar_order), "controller": list(self.controller),
                    "modes": list(self.modes)}


class BlockDriver:
    """Sends the DriveBlock goal of the world's lanes (an empty goal) once
    the action server is up, and keeps its result."""

    def __init__(self, server: str = "drive_block") -> None:
        import actionlib
        from orchard_msgs.msg import DriveBlockAction
        self.client = actionlib.SimpleActionClient(server, DriveBlockAction)
        self.sent = False
        self.result: Optional[Dict[str, Any]] = None

    def poll(self) -> None:
        """Send the goal as soon as the server answers (non-blocking)."""
        from orchard_msgs.msg import DriveBlockGoal
        if not self.sent and self.client.wait_for_server(rospy.Duration(0.01)):
            self.client.send_goal(DriveBlockGoal(), done_cb=self._done)
            self.sent = True

    def _done(self, state, result):
        from orchard_control.drive_block_cli import result_dict
        text = {getattr(GoalStatus, k): k.lower() for k in dir(GoalStatus)
                if k.isupper()}.get(state, str(state))
        self.result = result_dict(text, result) if result is not None else {"status": text}

    def finish(self, wait_s: float = 5.0) -> Optional[Dict[str, Any]]:
        """Cancel a goal still running and wait for its result.

        Cancel a goal still running, wait up to wait_s (wall) for its
        result.

        :returns: the result dict (drive_block_cli.result_dict) or None."""
        if self.sent and self.result is None:
            self.client.cancel_goal()
            deadline = time.monotonic() + wait_s
            while self.result is None and time.monotonic() < deadline:
                time.sleep(0.05)
        return self.result


def footprint_of_sim() -> Optional[Dict[str, float]]:
    """The footprint of the tractor the simulator drives.

    The footprint (m from base_link) of the tractor the simulator drives
    (its ~tractor_config), None when it cannot be read."""
    from orchard_tractor import load_tractor
    try:
        fp = load_tractor(rospy.get_param("/orchard_sim/tractor_config")).footprint
    except Exception:   # the figure is then left out, the run still recorded
        return None
    return {"front": fp.front, "rear": fp.rear, "half_width": fp.half_width}


def _nan_safe(v):
    """Non-finite floats -> None, recursively (strict JSON)."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _nan_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_nan_safe(x) for x in v]
    return v


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Record one run and write it as JSON (see the module docstring).

    :param argv: command-line arguments (default: sys.argv[1:]).
    :returns: exit status: 0 after writing the file, 2 when no ROS master
        answers within 30 s (wall time).
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="JSON file to write")
    ap.add_argument("--timeout", type=float, required=True, help="sim seconds")
    ap.add_argument("--wall-timeout", type=float, default=600.0, help="wall seconds")
    ap.add_argument("--stall", type=float, default=20.0,
                    help="sim seconds standing still (after moving) that end the run")
    ap.add_argument("--no-estimate", type=float, default=30.0,
                    help="sim seconds without any row_estimate that end the run")
    ap.add_argument("--start", type=float, default=30.0,
                    help="sim seconds without moving at all that end the run")
    ap.add_argument("--stationary", action="store_true",
                    help="a parked run: only the timeout ends it")
    ap.add_argument("--drive-block", action="store_true",
                    help="send the DriveBlock goal (the world's lanes); its result ends the run")
    args = ap.parse_args(argv)
    wall0 = time.monotonic()
    while not rosgraph.is_master_online():
        if time.monotonic() - wall0 > 30.0:
            sys.stderr.write("recorder: no ROS master at %s\n" % rosgraph.get_master_uri())
            return 2
        time.sleep(0.2)
    rospy.init_node("trial_recorder", disable_signals=True)
    rec = Recorder()
    driver = BlockDriver() if args.drive_block else None
    end_t = None
    reason = "timeout"
    moved_t = None
    while True:
        time.sleep(0.05)
        wall = time.monotonic() - wall0
        st = rec.status
        t = st.get("t", 0.0)
        if wall > args.wall_timeout:
            reason = "wall timeout"
            break
        if not st:
            continue
        if driver is not None:
            driver.poll()
        if st.get("speed_mps", 0.0) > 0.05:
            moved_t = t
        if end_t is None and args.stationary:
            if t > args.timeout:
                reason, end_t = "timeout", t
        elif end_t is None:
            for flag in ("collision", "left_lane", "left_headland", "goal_reached"):
                if st.get(flag):
                    reason, end_t = flag, t
                    break
            if end_t is None and driver is not None and driver.result is not None:
                reason, end_t = "block " + str(driver.result.get("status")), t
            if end_t is None and t > args.timeout:
                reason, end_t = "timeout", t
            if end_t is None and moved_t is not None and t - moved_t > args.stall:
                reason, end_t = "stalled", t
            if end_t is None and t > args.no_estimate and not rec.raw:
                reason, end_t = "no row_estimate", t
            if end_t is None and moved_t is None and t > args.start:
                reason, end_t = "never started", t
        elif t >= end_t + TAIL_S:
            break
    data = rec.dump()
    if driver is not None:
        data["block"] = {"result": driver.finish(), "footprint": footprint_of_sim()}
    data["reason"] = reason
    data["wall_s"] = time.monotonic() - wall0
    with open(args.out, "w") as f:
        json.dump(_nan_safe(data), f)
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
