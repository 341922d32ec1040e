"""Wall observations from a recording: scans paired with antenna poses by time.

The wall line in each scan comes from the C++ tool ``fit_wall_lines`` (the row
detector's Hough line finder, refined by least squares); the antenna poses
(geometry_msgs/PoseStamped in UTM) are read here with the rosbag Python API and
interpolated at each scan's stamp.
"""

import bisect
import csv
import io
import math
import os
import subprocess
from typing import List, Optional, Sequence, Tuple

from orchard_perception.calibration import Observation, ObservationFileError

#: Name of the C++ wall line tool (devel/lib/orchard_perception or the install space).
FIT_WALL_LINES = "fit_wall_lines"


def find_fit_wall_lines() -> Optional[str]:
    """Path of the fit_wall_lines executable in the catkin workspaces, or None."""
    try:
        from catkin.find_in_workspaces import find_in_workspaces
    except ImportError:
        return None
    found = find_in_workspaces(search_dirs=["libexec"], project="orchard_perception",
                               path=FIT_WALL_LINES, first_match_only=True)
    return found[0] if found else None


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about z (rad) of a quaternion."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def read_poses(bag_path: str, topic: str) -> List[Tuple[float, float, float, float]]:
    """(stamp s, E m, N m, yaw rad) of every PoseStamped on topic, in stamp order.

    The header stamp is used; a zero stamp falls back to the bag's record time.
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
    except (rosbag.ROSBagException, OSError) as err:
        raise ObservationFileError("cannot read bag %s: %s" % (bag_path, err)) from err
    poses.sort(key=lambda p: p[0])
    return poses


def run_fit_wall_lines(bag_path: str, scan_topic: str, tool: Optional[str] = None,
                       max_range: float = 15.0):
    """Wall line of each scan: list of (stamp s, E m, kappa deg) from fit_wall_lines.

    Only returns within max_range (m) of the scanner are used for the line.
    """
    tool = tool or find_fit_wall_lines()
    if not tool:
        raise ObservationFileError("%s not found in the catkin workspace (build "
                                   "orchard_perception)" % FIT_WALL_LINES)
    try:
        proc = subprocess.run([tool, "--topic", scan_topic, "--max-range", repr(float(max_range)),
                               bag_path], capture_output=True,
                              text=True, timeout=600)
    except OSError as err:
        raise ObservationFileError("cannot run %s: %s" % (tool, err)) from err
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["exit status %d" % proc.returncode])[-1]
        raise ObservationFileError("%s: %s" % (os.path.basename(tool), last))
    lines = []
    for row in csv.DictReader(io.StringIO(proc.stdout)):
        lines.append((float(row["stamp"]), float(row["e"]), float(row["kappa_deg"])))
    return lines


def interpolate_pose(poses: Sequence[Tuple[float, float, float, float]], stamp: float,
                     max_offset: float):
    """Antenna (E, N, yaw rad) at stamp, or None.

    Linear between the poses just before and just after stamp (yaw along the
    shorter arc); both must be within max_offset s of it. A pose at the stamp
    itself (within 1 us) is used as is.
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
                          scan_topic: str = "scan", pose_topic: str = "antenna_pose",
                          max_time_offset: float = 0.1,
                          tool: Optional[str] = None,
                          max_range: float = 15.0) -> List[Observation]:
    """Observations of the surveyed wall from a recording.

    @param bag_path the bag
    @param wall (E0, N0, E1, N1), UTM m
    @param scan_topic sensor_msgs/LaserScan topic
    @param pose_topic geometry_msgs/PoseStamped antenna pose topic (UTM; yaw = heading)
    @param max_time_offset s, largest gap from a scan to the poses around it
    @param tool fit_wall_lines path (default: found in the catkin workspaces)
    @param max_range m, returns farther from the scanner are not used for the wall line
    @return one observation per scan that has a wall line and a pose
    @raise ObservationFileError if the bag cannot be read or yields no observation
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
