#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Regenerates the recorded-scan regression on purpose:
#   1. drives tests/worlds/gap.yaml in the simulator (emulator + driver, 500k
#      baud, 1.0 m/s, real time) and records the first ~30 s (sim) of scan
#      and tf_static into tests/data/regression.bag (bz2; scans at least
#      66 ms apart, bag time = stamp);
#   2. replays that bag through the row detector and the AR filter and writes
#      the estimates they produce to tests/data/regression_estimates.csv.
# Run from the workspace root after `source devel/setup.bash`:
#   tests/record_regression.sh [duration_s [world]]
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
here=$(cd "$(dirname "$0")" && pwd)
duration=${1:-30}
world=${2:-$here/worlds/gap.yaml}
export ROS_HOME=${ROS_HOME:-$(mktemp -d)}
port=$(( 20000 + RANDOM % 20000 ))
# the loopback only, and a master of its own (never one the user runs on 11311)
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
roscore -p "$port" > "$ROS_HOME/roscore.log" 2>&1 &
core=$!
trap 'kill $launch $core 2>/dev/null; wait 2>/dev/null' EXIT
launch=
sleep 3
roslaunch orchard_bringup sim.launch world:="$world" speed:=1.0 time_scale:=1.0 baud:=500000 \
  > "$ROS_HOME/sim.log" 2>&1 &
launch=$!
# start recording once the driver publishes
timeout 30 rostopic echo -n 1 /scan > /dev/null
# a fresh bag; rosbag record runs on sim time, so --duration is sim seconds
tmp=$(mktemp -d)
rosbag record -q --bz2 --duration="$duration" -O "$tmp/regression.bag" /scan /tf_static \
  __name:=regression_record
kill -INT $launch; wait $launch 2>/dev/null || true
launch=
kill $core; wait $core 2>/dev/null || true
core=
unset ROS_MASTER_URI
# Scans in order of their stamps, the bag time of each its stamp, at most one
# per 66 ms (~450 scans: the replay steps one scan at a time); the
# static transforms at the start.
/usr/bin/python3 - "$tmp/regression.bag" "$here/data/regression.bag" <<'PY'
import sys
import rosbag
src, dst = sys.argv[1:]
with rosbag.Bag(src) as bag:
    msgs = list(bag.read_messages(topics=["/scan", "/tf_static"]))
scans = sorted((m for topic, m, _ in msgs if topic == "/scan"), key=lambda m: m.header.stamp)
kept = [scans[0]]
for m in scans[1:]:
    if (m.header.stamp - kept[-1].header.stamp).to_sec() >= 0.066:
        kept.append(m)
with rosbag.Bag(dst, "w", compression=rosbag.Compression.BZ2) as out:
    for topic, m, _ in msgs:
        if topic == "/tf_static":
            out.write(topic, m, kept[0].header.stamp)
    for m in kept:
        out.write("/scan", m, m.header.stamp)
PY
rosbag info "$here/data/regression.bag" >&2
# 2. the reference estimates from a replay of that bag
rostest --package orchard_tests --pkgdir "$here" "$here/regression.test" record:=true
echo "wrote $here/data/regression.bag and $here/data/regression_estimates.csv" >&2
