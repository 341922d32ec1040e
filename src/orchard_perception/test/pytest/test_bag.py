"""calibrate_lms --bag: a synthetic recording of a wall from a known mount.

The bag is written here with the rosbag Python API: LaserScans ray-cast
against the surveyed wall segment from the scanner at the known mount, and the
antenna's PoseStamped in UTM at 10 Hz, the vehicle stopping at 30 places and
headings in front of the wall (a flat face, and a fence of 3 cm posts 5 cm
apart like the simulator's wall world). The wall lines come from the C++ fit_wall_lines
(the row detector's Hough line finder), so the workspace must be built.
"""
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from calib_synth import PAPER_MOUNT, WALL, poses_facing_wall
from orchard_perception import bag_observations
from orchard_perception.calibration import main, read_observations_csv

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "calibrate_lms")
rosbag = pytest.importorskip("rosbag")  # Debian's python3-rosbag; always present in the workspace
from geometry_msgs.msg import PoseStamped  # noqa: E402
from sensor_msgs.msg import LaserScan  # noqa: E402

import rospy  # noqa: E402  (rospy.Time only; no master is used)

STOPS = 30
SCAN_OFFSETS = (0.037, 0.113)   # s after each stop's reference time, between pose stamps
STALE_SCAN_OFFSET = 0.55        # s: a scan with no pose within the tolerance


def run_main(capsys, args):
    """calibrate_lms main() in this process: (status, stdout, stderr)."""
    capsys.readouterr()
    try:
        status = main([str(a) for a in args])
    except SystemExit as done:
        status = done.code
    out, err = capsys.readouterr()
    return status, out, err


def ray_cast(laser_e, laser_n, laser_yaw, wall, angles, rng, noise=0.01):
    """Ranges (m) from the laser to the wall segment; +Inf where a beam misses it."""
    e0, n0, e1, n1 = wall
    length = math.hypot(e1 - e0, n1 - n0)
    u = np.array([(e1 - e0) / length, (n1 - n0) / length])
    n = np.array([-u[1], u[0]])
    rel = np.array([laser_e - e0, laser_n - n0])
    s = float(n @ rel)
    ranges = np.full(len(angles), np.inf)
    for k, a in enumerate(angles):
        d = np.array([math.cos(laser_yaw + a), math.sin(laser_yaw + a)])
        nd = float(n @ d)
        if abs(nd) < 1e-9:
            continue
        t = -s / nd
        if t <= 0.0:
            continue
        along = float(u @ (rel + t * d))
        if 0.0 <= along <= length:
            # LMS 80 m mode: centimetre units.
            ranges[k] = round(t + rng.normal(0.0, noise), 2)
    return ranges


def post_fence(wall, radius=0.03, spacing=0.05, side=1.0):
    """Centres of round posts whose faces touch the wall line from behind.

    Like the simulator's wall world (3 cm posts, 5 cm apart): the surveyed line
    is the fence's face on the vehicle's side (side +1: left of W0 -> W1).
    """
    e0, n0, e1, n1 = wall
    length = math.hypot(e1 - e0, n1 - n0)
    u = np.array([(e1 - e0) / length, (n1 - n0) / length])
    n = np.array([-u[1], u[0]]) * side
    along = np.arange(0.0, length + 1e-9, spacing)
    return np.array([e0, n0]) + along[:, None] * u - radius * n, radius


def ray_cast_posts(laser_e, laser_n, laser_yaw, posts, angles, rng, noise=0.01):
    """Ranges (m) from the laser to the nearest post; +Inf where a beam hits none."""
    centres, radius = posts
    rel = centres - np.array([laser_e, laser_n])          # laser -> centre
    d = np.stack([np.cos(laser_yaw + angles), np.sin(laser_yaw + angles)], axis=1)
    b = d @ rel.T                                           # beams x posts
    disc = b ** 2 - (np.sum(rel ** 2, axis=1)[None, :] - radius ** 2)
    t = np.where(disc >= 0.0, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
    t = np.where(t > 0.0, t, np.inf).min(axis=1)
    hit = np.isfinite(t)
    t[hit] = np.round(t[hit] + rng.normal(0.0, noise, hit.sum()), 2)
    return t


def pose_msg(stamp, e, n, yaw):
    msg = PoseStamped()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = "utm"
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = e, n, 52.0
    msg.pose.orientation.z, msg.pose.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
    return msg


def scan_msg(stamp, ranges, angle_min, increment):
    msg = LaserScan()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = "laser"
    msg.angle_min = angle_min
    msg.angle_increment = increment
    msg.angle_max = angle_min + increment * (len(ranges) - 1)
    msg.time_increment = 0.0
    msg.scan_time = 0.013
    msg.range_min = 0.1
    msg.range_max = 80.0
    msg.ranges = [float(r) for r in ranges]
    return msg


def write_wall_bag(path, mount=PAPER_MOUNT, seed=21, posts=None):
    """Stops in front of WALL (a flat face, or the post fence given by posts)."""
    rng = np.random.default_rng(seed)
    x, y, yaw_deg = mount
    increment = math.radians(0.5)
    angles = -math.pi / 2.0 + increment * np.arange(361)
    with rosbag.Bag(path, "w") as bag:
        for k, (e, n, heading_deg) in enumerate(poses_facing_wall(STOPS, rng, mount=mount)):
            t0 = 100.0 + 2.0 * k
            eta = math.radians(heading_deg)
            for j in range(-3, 4):
                stamp = t0 + 0.1 * j
                bag.write("antenna_pose", pose_msg(stamp, e, n, eta), rospy.Time.from_sec(stamp))
            le = e + x * math.cos(eta) - y * math.sin(eta)
            ln = n + x * math.sin(eta) + y * math.cos(eta)
            for dt in SCAN_OFFSETS + (STALE_SCAN_OFFSET,):
                if posts is None:
                    ranges = ray_cast(le, ln, eta + math.radians(yaw_deg), WALL, angles, rng)
                else:
                    ranges = ray_cast_posts(le, ln, eta + math.radians(yaw_deg), posts, angles,
                                            rng)
                stamp = t0 + dt
                bag.write("scan", scan_msg(stamp, ranges, angles[0], increment),
                          rospy.Time.from_sec(stamp))


@pytest.fixture(scope="module")
def wall_bag(tmp_path_factory):
    if bag_observations.find_fit_wall_lines() is None:
        pytest.fail("fit_wall_lines is not built: build orchard_perception and source "
                    "devel/setup.bash")
    path = str(tmp_path_factory.mktemp("bag") / "wall.bag")
    write_wall_bag(path)
    return path


def test_interpolate_pose_between_stamps():
    poses = [(1.0, 10.0, 20.0, math.radians(170.0)), (1.1, 11.0, 19.0, math.radians(-170.0))]
    e, n, yaw = bag_observations.interpolate_pose(poses, 1.025, 0.1)
    assert (e, n) == pytest.approx((10.25, 19.75))
    assert math.degrees(yaw) == pytest.approx(175.0)  # along the shorter arc
    assert bag_observations.interpolate_pose(poses, 1.1, 0.01)[0] == 11.0
    assert bag_observations.interpolate_pose(poses, 1.2, 0.5) is None
    assert bag_observations.interpolate_pose(poses, 1.05, 0.04) is None


def test_bag_recovers_the_mount(tmp_path, wall_bag):
    out = tmp_path / "calibration.yaml"
    obs_csv = tmp_path / "obs.csv"
    wall = ",".join("%.3f" % v for v in WALL)
    p = subprocess.run([sys.executable, SCRIPT, "--bag", wall_bag, "--wall", wall,
                        "--out", str(out), "--save-observations", str(obs_csv)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    data = yaml.safe_load(out.read_text())
    mount = data["laser_in_antenna"]
    x, y, yaw = PAPER_MOUNT
    assert abs(mount["x"] - x) < 0.01, mount
    assert abs(mount["y"] - y) < 0.01, mount
    assert abs(mount["yaw_deg"] - yaw) < 0.1, mount
    # Two scans per stop pair with poses; the third, 0.25 s from any pose, does not.
    observations = read_observations_csv(str(obs_csv))
    assert len(observations) == 2 * STOPS
    assert data["observations_used"] + len(data["observations_rejected"]) == 2 * STOPS
    assert data["residual_rms_m"] < 0.01


def test_bag_of_a_post_fence_recovers_the_mount(tmp_path, capsys, wall_bag):
    # wall_bag only checks that fit_wall_lines is built.
    path = str(tmp_path / "fence.bag")
    write_wall_bag(path, seed=8, posts=post_fence(WALL))
    out = tmp_path / "calibration.yaml"
    wall = ",".join("%.3f" % v for v in WALL)
    status, stdout, stderr = run_main(capsys, ["--bag", path, "--wall", wall, "--out", out])
    assert status == 0, stderr
    mount = yaml.safe_load(out.read_text())["laser_in_antenna"]
    x, y, yaw = PAPER_MOUNT
    assert abs(mount["x"] - x) < 0.01, mount
    assert abs(mount["y"] - y) < 0.01, mount
    assert abs(mount["yaw_deg"] - yaw) < 0.1, mount


def test_fit_wall_lines_distance_and_angle(wall_bag):
    lines = bag_observations.run_fit_wall_lines(wall_bag, "scan")
    assert len(lines) == 3 * STOPS
    obs = bag_observations.observations_from_bag(wall_bag, WALL, max_time_offset=0.1)
    from orchard_perception.calibration import simulate_observation
    for ob in obs:
        want = simulate_observation(ob.antenna_e, ob.antenna_n, ob.vehicle_yaw_deg, WALL,
                                    PAPER_MOUNT)
        assert ob.laser_wall_distance == pytest.approx(want.laser_wall_distance, abs=0.01)
        dk = (ob.laser_wall_angle_deg - want.laser_wall_angle_deg + 90.0) % 180.0 - 90.0
        assert abs(dk) < 0.3


def test_bag_errors_are_one_line(tmp_path, capsys, wall_bag):
    wall = ",".join("%.3f" % v for v in WALL)
    cases = [
        (["--bag", str(tmp_path / "none.bag"), "--wall", wall], "no such file"),
        (["--bag", wall_bag, "--wall", wall, "--pose-topic", "gps"], "0 message(s) on gps"),
        (["--bag", wall_bag, "--wall", "1,2,3"], "E0,N0,E1,N1"),
    ]
    not_a_bag = tmp_path / "text.bag"
    not_a_bag.write_text("not a bag\n")
    cases.append((["--bag", str(not_a_bag), "--wall", wall], "cannot read bag"))
    for args, message in cases:
        status, _, stderr = run_main(capsys, args + ["--out", str(tmp_path / "c.yaml")])
        assert status == 2, (args, stderr)
        lines = stderr.splitlines()
        assert len(lines) == 1, (args, stderr)
        assert message in lines[0], (args, stderr)
