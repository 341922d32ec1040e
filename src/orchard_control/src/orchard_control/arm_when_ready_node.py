# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""``arm_when_ready``: the simulated operator who arms once the lane is in sight."""

import rospy
from orchard_msgs.msg import RowEstimate
from std_srvs.srv import Trigger

from orchard_control.node_util import run_node
from orchard_control.params import as_int


class ArmWhenReady(object):
    """Arms ``~service`` once ``~valid_count`` valid estimates came in a row.

    :raises ParamError: naming a bad parameter.
    """

    def __init__(self) -> None:
        self.need = as_int("valid_count", rospy.get_param("~valid_count", 5), 1, 1000)
        self.service = rospy.get_param("~service", "row_controller/arm")
        self.seen = 0
        self.done = False
        self.sub = rospy.Subscriber("row_estimate_filtered", RowEstimate, self.estimate_cb,
                                    queue_size=5)

    def estimate_cb(self, msg: RowEstimate) -> None:
        """Counts valid estimates; arms at the ~valid_count-th in a row."""
        if self.done:
            return
        self.seen = self.seen + 1 if msg.valid else 0
        if self.seen < self.need:
            return
        self.done = True
        try:
            rospy.wait_for_service(self.service, 10.0)
            arm = rospy.ServiceProxy(self.service, Trigger)
            # the controller may not have heard the e-stop heartbeat yet
            deadline = rospy.get_time() + 10.0
            res = arm()
            while not res.success and "heartbeat" in res.message \
                    and rospy.get_time() < deadline and not rospy.is_shutdown():
                rospy.sleep(0.2)
                res = arm()
            log = rospy.loginfo if res.success else rospy.logerr
            log("arm_when_ready: %s: %s", self.service, res.message)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            rospy.logerr("arm_when_ready: %s failed: %s", self.service, exc)
        self.sub.unregister()


def main() -> None:
    """Node ``arm_when_ready``: in simulation and tests, the operator's Arm.

    Subscribed topics: ``row_estimate_filtered`` (orchard_msgs/RowEstimate).
    Services called: ``~service`` (std_srvs/Trigger, "row_controller/arm"),
    once, after ``~valid_count`` (int, 5) valid estimates in a row.
    Never run it on a tractor: arming is the operator's decision.
    Required tf: none.  Provided tf: none.
    """
    run_node("arm_when_ready", ArmWhenReady)
