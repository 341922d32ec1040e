# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Wall observations from a recording: scans paired with antenna poses by time.

The wall line in each scan comes from the C++ tool ``fit_wall_lines`` (the row
detector's Hough line finder, refined by least squares); the antenna poses
(geometry_msgs/PoseStamped in UTM) are read here with the rosbag Python API and
interpolated at each scan's stamp. rosbag and catkin are imported only by the
functions that read the bag or look for the tool, so that importing this module
(and the package) needs no ROS.
"""

import bisect
import csv
import io
import math
import os
import subprocess
from typing import List, Optional, Sequence, Tuple

from .observations import Observation, ObservationFileError

#: Name of the C++ wall line tool (devel/lib/orchard_perception or the install space).
FIT_WALL_LINES = "fit_wall_lines"
#: Default sensor_msgs/LaserScan topic.
DEFAULT_SCAN_TOPIC = "scan"
#: Default geometry_msgs/PoseStamped antenna pose topic (UTM).
DEFAULT_POSE_TOPIC = "antenna_pose"
#: Default largest gap (s) from a scan's stamp to the antenna poses around it.
DEFAULT_MAX_TIME_OFFSET_S = 0.1
#: Default largest range (m) of the returns used for the wall line.
DEFAULT_LINE_MAX_RANGE_M = 15.0
#: Longest run of fit_wall_lines (s) before it is given up.
FIT_WALL_LINES_TIMEOUT_S = 600

#: (stamp s, E m, N m, yaw rad) of one antenna pose.
Pose = Tuple[float, float, float, float]


def _damaged_bag_errors() -> tuple:
    """What rosbag and genpy raise on a damaged bag besides ROSBagException."""
    import struct
    import zlib

    import genpy
    return (ValueError, KeyError, IndexError, EOFError, struct.error, zlib.error,
            genpy.DeserializationError)


def find_fit_wall_lines() -> Optional[str]:
    """Path of the fit_wall_lines executable in the catkin workspaces.

    :returns: the path, or None if catkin or the built tool cannot be found
    """
    try:
        from catkin.find_in_workspaces import find_in_workspaces
    except ImportError:
        return None
    found = find_in_workspaces(search_dirs=["libexec"], project="orchard_perception",
                               path=FIT_WALL_LINES, first_match_only=True)
    return found[0] if found else None


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about z of a quaternion.

    :param x: quaternion x
    :param y: quaternion y
    :param z: quaternion z
    :param w: quaternion w
    :returns: yaw (rad, CCW, in [-pi, pi])
    """
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def read_poses(bag_path: str, topic: str) -> List[Pose]:
    """Every antenna pose on a topic of a bag, in stamp order.

    The header stamp is used; a zero stamp falls back to the bag's record time.

    :param bag_path: the bag
    :param topic: geometry_msgs/PoseStamped topic (position: UTM E, N in m;
        orientation: vehicle heading)
    :returns: ``(stamp s, E m, N m, yaw rad)`` per message
    :raises ObservationFileError: if the bag cannot be read or the topic carries
        another message type
    """
    import rosbag
    poses = []
    try:
        with rosbag.Bag(bag_path) as bag:
            for _, msg, t in bag.read_messages(topics=[topic]):
                if not hasattr(msg, "pose") or not hasattr(msg, "header"):
                    raise ObservationFileError(
                        "%s: topic %s is %s, expected geometry_msgs/PoseStamped"
                        % (bag_path, topic, msg._type))
                stamp = msg.header.stamp.to_sec() or t.to_sec()
                q = msg.pose.orientation
                poses.append((stamp, msg.pose.position.x, msg.pose.position.y,
                              yaw_from_quaternion(q.x, q.y, q.z, q.w)))
    except ObservationFileError:
        raise
    except (rosbag.ROSBagException, OSError) as err:
        raise ObservationFileError("cannot read bag %s: %s" % (bag_path, err)) from err
    except _damaged_bag_errors() as err:
        # rosbag reads a damaged file's headers and records as they come: what
        # it then trips over is a decoding or unpacking error of its own kind.
        raise ObservationFileError("cannot read bag %s: damaged (%s: %s)"
                                   % (bag_path, type(err).__name__, err)) from err
    poses.sort(key=lambda p: p[0])
    return poses


def run_fit_wall_lines(bag_path: str, scan_topic: str, tool: Optional[str] = None,
                       max_range: float = DEFAULT_LINE_MAX_RANGE_M
                       ) -> List[Tuple[float, float, float]]:
    """The wall line of each scan of a bag, from the fit_wall_lines tool.

    :param bag_path: the bag
    :param scan_topic: sensor_msgs/LaserScan topic
    :param tool: fit_wall_lines path (default: found in the catkin workspaces)
    :param max_range: m, returns farther from the scanner are not used for the line
    :returns: ``(stamp s, E m, kappa deg)`` per scan with a line: the scanner's
        distance from the line and the line's direction in the scanner frame
    :raises ObservationFileError: if the tool is missing, cannot run or fails (the
        message ends with the last line it wrote to stderr)
    """
    tool = tool or find_fit_wall_lines()
    if not tool:
        raise ObservationFileError("%s not found in the catkin workspace (build "
                                   "orchard_perception)" % FIT_WALL_LINES)
    try:
        proc = subprocess.run([tool, "--topic", scan_topic, "--max-range", repr(float(max_range)),
                               bag_path], capture_output=True,
                              text=True, timeout=FIT_WALL_LINES_TIMEOUT_S)
    except OSError as err:
        raise ObservationFileError("cannot run %s: %s" % (tool, err)) from err
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["exit status %d" % proc.returncode])[-1]
        raise ObservationFileError("%s: %s" % (os.path.basename(tool), last))
    lines = []
    for row in csv.DictReader(io.StringIO(proc.stdout)):
        lines.append((float(row["stamp"]), float(row["e"]), float(row["kappa_deg"])))
    return lines


def interpolate_pose(poses: Sequence[Pose], stamp: float,
                     max_offset: float) -> Optional[Tuple[float, float, float]]:
    """The antenna pose at a stamp, interpolated between the poses around it.

    Linear between the poses just before and just after stamp (yaw along the
    shorter arc); both must be within max_offset of it. A pose at the stamp
    itself (within 1 us) is used as is.

    :param poses: ``(stamp s, E m, N m, yaw rad)``, in stamp order
    :param stamp: s
    :param max_offset: s, largest gap from stamp to the pose before and after it
    :returns: ``(E m, N m, yaw rad)``, or None if stamp is not bracketed closely enough
    """
    stamps = [p[0] for p in poses]
    k = bisect.bisect_left(stamps, stamp)
    for j in (k - 1, k):
        if 0 <= j < len(poses) and abs(poses[j][0] - stamp) < 1e-6:
            return poses[j][1:]
    if k == 0 or k == len(poses):
        return None
    before, after = poses[k - 1], poses[k]
    if stamp - before[0] > max_offset or after[0] - stamp > max_offset:
        return None
    f = (stamp - before[0]) / (after[0] - before[0])
    dyaw = math.atan2(math.sin(after[3] - before[3]), math.cos(after[3] - before[3]))
    return (before[1] + f * (after[1] - before[1]),
            before[2] + f * (after[2] - before[2]),
            before[3] + f * dyaw)


def observations_from_bag(bag_path: str, wall: Tuple[float, float, float, float],
                          scan_topic: str = DEFAULT_SCAN_TOPIC,
                          pose_topic: str = DEFAULT_POSE_TOPIC,
                          max_time_offset: float = DEFAULT_MAX_TIME_OFFSET_S,
                          tool: Optional[str] = None,
                          max_range: float = DEFAULT_LINE_MAX_RANGE_M) -> List[Observation]:
    """Observations of the surveyed wall from a recording.

    :param bag_path: the bag
    :param wall: ``(E0, N0, E1, N1)``, the two surveyed wall points (UTM m)
    :param scan_topic: sensor_msgs/LaserScan topic
    :param pose_topic: geometry_msgs/PoseStamped antenna pose topic (UTM; yaw = heading)
    :param max_time_offset: s, largest gap from a scan to the poses around it
    :param tool: fit_wall_lines path (default: found in the catkin workspaces)
    :param max_range: m, returns farther from the scanner are not used for the wall line
    :returns: one observation per scan that has a wall line and a pose, in scan order
    :raises ObservationFileError: if the bag cannot be read or yields no observation
    """
    if not os.path.isfile(bag_path):
        raise ObservationFileError("cannot read bag %s: no such file" % bag_path)
    poses = read_poses(bag_path, pose_topic)
    if len(poses) < 2:
        raise ObservationFileError("%s: %d message(s) on %s, need antenna poses"
                                   % (bag_path, len(poses), pose_topic))
    lines = run_fit_wall_lines(bag_path, scan_topic, tool, max_range)
    if not lines:
        raise ObservationFileError("%s: no wall line found in the scans on %s"
                                   % (bag_path, scan_topic))
    e0, n0, e1, n1 = wall
    observations = []
    for stamp, dist, kappa in lines:
        pose = interpolate_pose(poses, stamp, max_time_offset)
        if pose is None:
            continue
        observations.append(Observation(pose[0], pose[1], math.degrees(pose[2]), e0, n0, e1, n1,
                                        dist, kappa))
    if not observations:
        raise ObservationFileError(
            "%s: none of the %d scans with a wall line has antenna poses within %.3f s"
            % (bag_path, len(lines), max_time_offset))
    return observations
