# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""``wall_survey``: the paper's mounting calibration run in the simulator.

The tractor stands at STOPS poses in front of a wall world (a single dense
row, e.g. tests/worlds/wall.yaml), 3-8 m from its face, square-on +- 40 deg;
at each stop the simulator casts one scan, from the world's true_mount when it
has one, and the RTK-GPS antenna reports its pose at 10 Hz. The recording
(``scan``: sensor_msgs/LaserScan; ``antenna_pose``: geometry_msgs/PoseStamped
in UTM = map + UTM_OFFSET) is what ``calibrate_lms --bag`` reads, with the
wall's surveyed face printed for its ``--wall``. The stops are planned
without ROS (:func:`plan_stops`); only writing the bag needs rosbag.
"""

import argparse
import math
import sys
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np

from orchard_tractor import TractorConfigError, laser_on_base, load_laser_in_antenna, load_tractor

from .sim import Simulator
from .world import MountSpec, WorldError, WorldSpec, load_world

#: map -> UTM: the simulator's map has UTM's axes, shifted to a UTM-sized place.
UTM_OFFSET = (500000.0, 4770000.0)
STOPS = 40
SPREAD_DEG = 40.0                 # headings relative to the wall: square-on +- this
DISTANCES = (3.0, 8.0)            # m, scanner to the wall face
ALONG = (8.0, 14.0)               # m along the wall from its start
SCAN_OFFSET_S = 0.047             # scan stamp after each stop's middle pose stamp
T0 = 100.0                        # s, the first stop's stamp


@dataclass
class Stop:
    """One standstill: the antenna's pose (UTM m, yaw rad), its stamps (s),
    the scan's stamp (s) and ranges (m)."""
    antenna: Tuple[float, float, float]
    pose_stamps: List[float]
    scan_stamp: float
    ranges: np.ndarray


def wall_face(world: WorldSpec) -> Tuple[Tuple[float, float, float, float], np.ndarray]:
    """The wall's face on the right of its row (start -> end).

    The wall's face on the right of its row (start -> end): the line
    touching the posts' fronts, trunk_radius in front of their centres.

    :param world: a world with one row.
    :returns: ((x0, y0, x1, y1) m map, unit normal (2,) pointing away from the wall).
    """
    row = world.rows[0]
    d = row.direction
    normal = np.array([d[1], -d[0]])
    p0 = np.asarray(row.start) + row.trunk_radius * normal
    p1 = np.asarray(row.end) + row.trunk_radius * normal
    return (float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1])), normal


def plan_stops(sim: Simulator, stops: int = STOPS, seed: int = 17) -> List[Stop]:
    """Stand the simulated tractor at each stop and take its scan.

    :param sim: the simulator of a wall world (its tractor is moved).
    :param stops: number of standstills.
    :param seed: draws the stops' headings and places.
    :returns: the stops, in time order.
    """
    (fx0, fy0, fx1, fy1), away = wall_face(sim.world)
    u = np.array([fx1 - fx0, fy1 - fy0]) / math.hypot(fx1 - fx0, fy1 - fy0)
    facing = math.atan2(-away[1], -away[0])
    mount = sim.cast_mount
    ax, ay = sim.cfg.antenna.x, sim.cfg.antenna.y
    rng = np.random.default_rng(seed)
    e_off, n_off = UTM_OFFSET
    out = []
    for k in range(stops):
        rel = -SPREAD_DEG + 2.0 * SPREAD_DEG * k / max(1, stops - 1)
        yaw = facing + math.radians(rel + rng.normal(0.0, 1.0))
        laser = (np.array([fx0, fy0]) + rng.uniform(*ALONG) * u
                 + rng.uniform(*DISTANCES) * away)
        c, s = math.cos(yaw), math.sin(yaw)
        sim.place(laser[0] - (c * mount.x - s * mount.y), laser[1] - (s * mount.x + c * mount.y),
                  yaw)
        tr = sim.tractor
        t0 = T0 + 2.0 * k
        out.append(Stop(antenna=(tr.x + c * ax - s * ay + e_off, tr.y + s * ax + c * ay + n_off,
                                 yaw),
                        pose_stamps=[t0 + 0.1 * j for j in range(-3, 4)],
                        scan_stamp=t0 + SCAN_OFFSET_S, ranges=sim.scan()))
    return out


def write_bag(path: str, stops: Sequence[Stop], angles: np.ndarray) -> None:
    """The stops as calibrate_lms reads them (``scan``, ``antenna_pose``).

    :param path: the bag to write.
    :param stops: from plan_stops.
    :param angles: the scan's beam angles (rad).
    """
    import rosbag
    import rospy
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import LaserScan
    with rosbag.Bag(path, "w") as bag:
        for st in stops:
            e, n, yaw = st.antenna
            for stamp in st.pose_stamps:
                msg = PoseStamped()
                msg.header.stamp = rospy.Time.from_sec(stamp)
                msg.header.frame_id = "utm"
                msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = e, n, 52.0
                msg.pose.orientation.z = math.sin(0.5 * yaw)
                msg.pose.orientation.w = math.cos(0.5 * yaw)
                bag.write("antenna_pose", msg, msg.header.stamp)
            scan = LaserScan()
            scan.header.stamp = rospy.Time.from_sec(st.scan_stamp)
            scan.header.frame_id = "laser"
            scan.angle_min, scan.angle_max = float(angles[0]), float(angles[-1])
            scan.angle_increment = float(angles[1] - angles[0])
            scan.scan_time = 1.0 / 75.0
            scan.range_min, scan.range_max = 0.1, 80.0
            scan.ranges = [float(r) for r in st.ranges]
            bag.write("scan", scan, scan.header.stamp)


def _mount(text: str) -> MountSpec:
    try:
        x, y, yaw = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError("must be X,Y,YAW_DEG (m, m, deg), got %r" % text)
    return MountSpec(x=x, y=y, yaw_deg=yaw)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Survey a wall: the command line of wall_survey.

    ``rosrun orchard_sim wall_survey --world WALL.yaml --tractor-config TRACTOR.yaml
    --calibration CALIBRATION.yaml --out wall.bag``.

    Required: ``--world``, ``--out``, ``--tractor-config`` and
    ``--calibration`` (the stack's tractor model and laser calibration, given
    by the caller: this package reads no other package's files). Options:
    ``--true-mount X,Y,YAW_DEG`` (the laser's real place on the antenna,
    overriding the world's true_mount), ``--stops N``, ``--seed S``. Prints
    the ``--wall E0,N0,E1,N1`` argument of calibrate_lms. Exit status 0, 2 on
    bad arguments or files (argparse names a missing option on its error line).
    """
    ap = argparse.ArgumentParser(prog="wall_survey", description=__doc__.splitlines()[0])
    ap.add_argument("--world", required=True, help="wall world (one row)")
    ap.add_argument("--out", required=True, help="bag to write")
    ap.add_argument("--tractor-config", required=True, metavar="YAML",
                    help="tractor model (e.g. orchard_bringup's config/tractor.yaml)")
    ap.add_argument("--calibration", required=True, metavar="YAML",
                    help="laser on the antenna (e.g. orchard_bringup's config/calibration.yaml)")
    ap.add_argument("--true-mount", type=_mount, metavar="X,Y,YAW_DEG")
    ap.add_argument("--stops", type=int, default=STOPS)
    ap.add_argument("--seed", type=int, default=17)
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        world = load_world(args.world)
        tractor = load_tractor(args.tractor_config)
        mount = laser_on_base(tractor, load_laser_in_antenna(args.calibration))
    except (WorldError, TractorConfigError) as e:
        sys.stderr.write("wall_survey: %s\n" % e)
        return 2
    if len(world.rows) != 1 or args.stops < 3:
        sys.stderr.write("wall_survey: needs a world of one row (a wall) and --stops >= 3\n")
        return 2
    if args.true_mount is not None:
        world.true_mount = args.true_mount
    sim = Simulator(world, tractor, mount)
    stops = plan_stops(sim, args.stops, args.seed)
    write_bag(args.out, stops, sim.angles)
    (x0, y0, x1, y1), _ = wall_face(world)
    e, n = UTM_OFFSET
    print("--wall %.3f,%.3f,%.3f,%.3f" % (x0 + e, y0 + n, x1 + e, y1 + n))
    return 0
