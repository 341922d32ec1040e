# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Property test of the antenna-pose bag reader: a bag cut short or with bytes
changed either reads or raises ObservationFileError naming the bag; no
rosbag, struct or decoding error leaks out."""
import math
import os

import rosbag
import rospy  # rospy.Time only; no master is used
from geometry_msgs.msg import PoseStamped
from hypothesis import HealthCheck, given, settings, strategies as st

from orchard_perception.calibration.bag import read_poses
from orchard_perception.calibration.observations import ObservationFileError

SETTINGS = settings(max_examples=200, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


def _bag_bytes(tmp_dir):
    """A small valid bag: 20 antenna poses on /antenna_pose."""
    path = os.path.join(tmp_dir, "good.bag")
    with rosbag.Bag(path, "w") as bag:
        for k in range(20):
            m = PoseStamped()
            m.header.stamp = rospy.Time(100 + 0.1 * k)
            m.pose.position.x = 500000.0 + k
            m.pose.position.y = 4000000.0
            m.pose.orientation.w = 1.0
            bag.write("/antenna_pose", m, m.header.stamp)
    with open(path, "rb") as f:
        return f.read()


_GOOD = {}


def good_bag(tmp_path_factory):
    if "bytes" not in _GOOD:
        _GOOD["bytes"] = _bag_bytes(str(tmp_path_factory.mktemp("bag")))
    return _GOOD["bytes"]


@SETTINGS
@given(st.data())
def test_damaged_bag_reads_or_names_the_bag(tmp_path_factory, data):
    raw = bytearray(good_bag(tmp_path_factory))
    cut = data.draw(st.integers(0, len(raw)))
    for _ in range(data.draw(st.integers(0, 4))):
        i = data.draw(st.integers(0, len(raw) - 1))
        raw[i] = data.draw(st.integers(0, 255))
    if data.draw(st.booleans()):
        del raw[cut:]
    path = os.path.join(str(tmp_path_factory.mktemp("b")), "damaged.bag")
    with open(path, "wb") as f:
        f.write(bytes(raw))
    try:
        poses = read_poses(path, "/antenna_pose")
    except ObservationFileError as e:
        assert path in str(e), str(e)
    else:
        assert all(len(p) == 4 for p in poses)
        assert [p[0] for p in poses] == sorted(p[0] for p in poses)
        assert all(math.isfinite(p[0]) for p in poses)
