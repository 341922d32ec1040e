# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""``drive_block``: send a DriveBlock goal, print its feedback and result."""

import argparse
import json
import math
import sys
import time
from typing import List, Optional

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from orchard_msgs.msg import DriveBlockAction, DriveBlockGoal, DriveBlockResult

_STATUS = {getattr(GoalStatus, k): k.lower() for k in dir(GoalStatus) if k.isupper()}


def result_dict(state_text: str, result: DriveBlockResult) -> dict:
    """The result as a JSON-ready dict (floats that are NaN become None)."""
    def num(v):
        return v if math.isfinite(v) else None
    return {
        "status": state_text,
        "lanes_planned": result.lanes_planned,
        "lanes_completed": result.lanes_completed,
        "reason": result.reason,
        "detail": result.detail,
        "turns": [{"from_lane": t.from_lane, "to_lane": t.to_lane, "kind": t.kind,
                   "planned_s": num(t.planned_s), "duration_s": num(t.duration_s),
                   "handover_s": num(t.handover_s),
                   "planned_excursion_m": num(t.planned_excursion_m)} for t in result.turns],
    }


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point; returns 0 when every lane was driven."""
    ap = argparse.ArgumentParser(prog="drive_block", description=__doc__)
    ap.add_argument("--lanes", type=int, nargs="*", default=[],
                    help="lanes to drive in order (default: the mission file's)")
    ap.add_argument("--prefer", default="", choices=["", "u_turn", "omega", "k_turn"],
                    help="a kind of turn taken wherever it fits")
    ap.add_argument("--no-reversing", action="store_true", help="never plan a K-turn")
    ap.add_argument("--speed", type=float, default=0.0, help="m/s on the turns (0: the node's)")
    ap.add_argument("--timeout", type=float, default=0.0,
                    help="s of ROS time to wait for the result (0: no limit); "
                         "the goal is cancelled then")
    ap.add_argument("--server", default="drive_block", help="action name")
    args = ap.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    rospy.init_node("drive_block", anonymous=True)
    # on sim time the clock reads 0 until /clock arrives: a deadline taken
    # then would expire at the clock's first jump
    deadline = time.monotonic() + 30.0
    while rospy.Time.now().is_zero() and time.monotonic() < deadline and not rospy.is_shutdown():
        time.sleep(0.05)
    client = actionlib.SimpleActionClient(args.server, DriveBlockAction)
    if not client.wait_for_server(rospy.Duration(30.0)):
        print("drive_block: no action server %s" % args.server, file=sys.stderr)
        return 2
    last = [None]

    def feedback(fb):
        key = (fb.phase, fb.lane, fb.turn_kind, fb.controller_reason)
        if key != last[0]:
            last[0] = key
            kind = (" " + fb.turn_kind) if fb.turn_kind else ""
            why = (" (controller: %s)" % fb.controller_reason) if fb.controller_reason else ""
            print("drive_block: %s lane %d%s%s" % (fb.phase, fb.lane, kind, why), flush=True)

    goal = DriveBlockGoal(lanes=args.lanes, prefer_turn=args.prefer,
                          forbid_reversing=args.no_reversing, speed=args.speed)
    client.send_goal(goal, feedback_cb=feedback)
    if not client.wait_for_result(rospy.Duration(args.timeout)):
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(5.0))
    state = client.get_state()
    text = _STATUS.get(state, str(state))
    res = client.get_result()
    if res is None:
        print("drive_block: no result (%s)" % text, file=sys.stderr)
        return 1
    print(json.dumps(result_dict(text, res), indent=1))
    return 0 if state == GoalStatus.SUCCEEDED else 1
