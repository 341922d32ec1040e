# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The driven path for rviz, from the simulator's ground truth (node ``path_recorder``)."""

import math

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path

from orchard_control.params import ParamError, as_float, as_int

#: The node's defaults (the README's table is checked against them).
DEFAULTS = {"min_spacing": 0.1, "max_poses": 5000}


class PathRecorder:
    """Appends ground-truth poses to a nav_msgs/Path (one per ~min_spacing m,
    at most ~max_poses); exits 2 on a bad parameter."""

    def __init__(self) -> None:
        try:
            def param(name):
                return rospy.get_param("~" + name, DEFAULTS[name])

            self.min_spacing = as_float("min_spacing", param("min_spacing"), 0.0)
            self.max_poses = as_int("max_poses", param("max_poses"), 2)
        except ParamError as e:
            rospy.logfatal("path_recorder: %s", e)
            raise SystemExit(2)
        self.path = Path()
        self.pub = rospy.Publisher("driven_path", Path, queue_size=1, latch=True)
        self.sub = rospy.Subscriber("sim/ground_truth", Odometry, self.on_odom, queue_size=10)

    def on_odom(self, odom: Odometry) -> None:
        """Append the pose of a sim/ground_truth message (m, map) and publish the path."""
        p = odom.pose.pose.position
        poses = self.path.poses
        if poses:
            last = poses[-1].pose.position
            if math.hypot(p.x - last.x, p.y - last.y) < self.min_spacing:
                return
            # a jump back in time means the simulator restarted: start a new path
            if odom.header.stamp < poses[-1].header.stamp:
                del poses[:]
        pose = PoseStamped(header=odom.header, pose=odom.pose.pose)
        poses.append(pose)
        if len(poses) > self.max_poses:
            del poses[0]
        self.path.header = odom.header
        self.pub.publish(self.path)


def main() -> None:
    """Node ``path_recorder``: the driven path for rviz.

    Subscribed Topics
        sim/ground_truth (nav_msgs/Odometry): base_link in the map.
    Published Topics
        driven_path (nav_msgs/Path, latched, in the odometry's frame): a pose
        every ~min_spacing metres; a jump back in time (a restarted
        simulator) starts a new path.
    Parameters
        ~min_spacing (double, 0.1, m, >= 0), ~max_poses (int, 5000, > 1).
    """
    rospy.init_node("path_recorder")
    PathRecorder()
    rospy.spin()
