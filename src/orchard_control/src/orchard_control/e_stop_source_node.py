# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The operator's e-stop heartbeat: publishes ``e_stop`` at a steady rate."""


import rospy
from std_msgs.msg import Bool
from std_srvs.srv import SetBool, SetBoolRequest, SetBoolResponse

from orchard_control.node_util import run_node
from orchard_control.params import as_bool, as_float

#: The node's defaults (the README's table is checked against them).
DEFAULTS = {"rate": 10.0, "engaged": False}


class EStopSourceNode(object):
    """Publishes the e-stop state at ``~rate`` (Hz); ``~engage`` changes it.

    :raises ParamError: naming the first bad parameter.
    """

    def __init__(self) -> None:
        self.rate = as_float("rate", rospy.get_param("~rate", DEFAULTS["rate"]), 10.0, 1000.0)
        self.engaged = as_bool("engaged", rospy.get_param("~engaged", DEFAULTS["engaged"]))
        self.pub = rospy.Publisher("e_stop", Bool, queue_size=1)
        self.srv = rospy.Service("~engage", SetBool, self.engage_cb)
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate), self.beat, reset=True)

    def engage_cb(self, req: SetBoolRequest) -> SetBoolResponse:
        """Service ~engage: set the state and publish it at once."""
        self.engaged = bool(req.data)
        self.pub.publish(Bool(self.engaged))   # at once, not at the next beat
        rospy.logwarn("e_stop_source: %s", "ENGAGED" if self.engaged else "released")
        return SetBoolResponse(success=True, message="engaged" if self.engaged else "released")

    def beat(self, _event: rospy.timer.TimerEvent) -> None:
        """Timer: one heartbeat."""
        self.pub.publish(Bool(self.engaged))


def main() -> None:
    """Node ``e_stop_source``: the e-stop heartbeat the row controller needs.

    Run it where the operator is (the operator's laptop, or the bridge of a
    radio e-stop): the row controller stops and latches when it is silent
    for longer than its ``~e_stop_timeout``, so a crashed source or a lost
    link stops the tractor. Supervisory only: the hardwired e-stop of the
    tractor stays outside the stack.

    Published topics:
        ``e_stop`` (std_msgs/Bool): the e-stop state, at ``~rate``.
    Services:
        ``~engage`` (std_srvs/SetBool): true engages the e-stop, false
        releases it (the controller then still needs ``~resume``).
    Parameters:
        ``~rate`` (double, 10, Hz, >= 10): heartbeat rate.
        ``~engaged`` (bool, false): the state at start-up.
    Required tf: none.  Provided tf: none.
    """
    run_node("e_stop_source", EStopSourceNode)
