#!/usr/bin/env bash
# Regenerates the recorded-scan regression on purpose:
#   1. drives the default world in the simulator (emulator + driver, 500k
#      baud, 1.0 m/s, time_scale 2) and records ~20 s (sim) of scan and
#      tf_static into tests/data/regression.bag;
#   2. replays that bag through the row detector and the AR filter and writes
#      the estimates they produce to tests/data/regression_estimates.csv.
# Run from the workspace root after `source devel/setup.bash`:
#   tests/record_regression.sh [duration_s]
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
here=$(cd "$(dirname "$0")" && pwd)
duration=${1:-20}
export ROS_HOME=${ROS_HOME:-$(mktemp -d)}
port=$(( 20000 + RANDOM % 20000 ))
export ROS_MASTER_URI=http://localhost:$port
roscore -p "$port" > "$ROS_HOME/roscore.log" 2>&1 &
core=$!
trap 'kill $launch $core 2>/dev/null; wait 2>/dev/null' EXIT
launch=
sleep 3
roslaunch orchard_bringup sim.launch speed:=1.0 time_scale:=2.0 baud:=500000 \
  > "$ROS_HOME/sim.log" 2>&1 &
launch=$!
# start recording once the driver publishes
timeout 30 rostopic echo -n 1 /scan > /dev/null
# a fresh bag: rosbag record on sim time, stopped after $duration sim seconds
tmp=$(mktemp -d)
rosbag record -q -O "$tmp/regression.bag" /scan /tf_static __name:=regression_record &
rec=$!
start=$(rostopic echo -n 1 /clock/clock/secs)
while :; do
  now=$(rostopic echo -n 1 /clock/clock/secs)
  (( now - start >= duration )) && break
  sleep 1
done
rosnode kill /regression_record > /dev/null
wait $rec || true
kill $launch; wait $launch 2>/dev/null || true
launch=
kill $core; wait $core 2>/dev/null || true
core=
unset ROS_MASTER_URI
mv "$tmp/regression.bag" "$here/data/regression.bag"
rosbag info "$here/data/regression.bag" >&2
# 2. the reference estimates from a replay of that bag
rostest "$here/regression.test" record:=true
echo "wrote $here/data/regression.bag and $here/data/regression_estimates.csv" >&2
