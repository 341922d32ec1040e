#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# make demo: the paper's speed trials (Barawid et al. 2007, Tables 1-2) in the
# orchard simulator. For each of the six speeds the whole stack runs: the
# simulator ray-casts worlds/field.yaml (a paper-like field: rough, sloping
# ground under a suspended chassis, trees with heights, a sensor with
# dropouts, porous foliage and mixed pixels), the LMS emulator turns the ranges
# into telegrams on a pseudo-terminal at 500000 baud, the real driver decodes
# them, the row detector, AR filter and controller steer the simulated
# tractor. Then it drives the block world (worlds/block.yaml: four lanes,
# headland turns between them) once at 0.8 m/s through one DriveBlock goal.
# Prints the report tables, the block's summary and where the plots are.
#   DEMO_WORLD       world of the speed trials (default worlds/field.yaml;
#                    worlds/default.yaml, the ideal lane, is also checked
#                    against its accuracy floors)
#   DEMO_OUT         output directory (default out/demo)
#   DEMO_TIME_SCALE  sim seconds per wall second (default 3)
#   DEMO_JOBS        speed trials run at once, each with its own master (default 2)
#   DEMO_BLOCK       0: leave the block run out (default 1)
set -euo pipefail
source "$(dirname "$0")/env.sh"
orchard_private_master
cd "$ORCHARD_WS"

out=${DEMO_OUT:-$ORCHARD_WS/out/demo}
time_scale=${DEMO_TIME_SCALE:-3}
jobs=${DEMO_JOBS:-2}
speeds=0.36,0.48,0.62,0.86,1.23,1.43

if [[ ! -f devel/setup.bash ]]; then
  echo "demo: no devel space; run 'make build' first" >&2
  exit 1
fi

mkdir -p "$ROS_HOME"
# Every component must be there: a partial stack would drive blind.
missing=()
for exe in orchard_sim/orchard_sim orchard_sim/run_trials \
           sick_lms_driver/lms2xx_emulator orchard_control/ar_filter \
           orchard_control/row_controller orchard_perception/mount_tf_publisher; do
  catkin_find --first-only --libexec "${exe%%/*}" "${exe#*/}" > /dev/null 2>&1 || missing+=("$exe")
done
plugins=$(rospack plugins --attrib=plugin nodelet 2>/dev/null | awk '{print $2}' | xargs cat 2>/dev/null || true)
for cls in sick_lms_driver/LmsDriverNodelet orchard_perception/RowDetectorNodelet; do
  grep -q "\"$cls\"" <<< "$plugins" || missing+=("nodelet $cls")
done
[[ -f "$(rospack find orchard_bringup 2>/dev/null)/launch/sim.launch" ]] ||
  missing+=("orchard_bringup/launch/sim.launch")
if (( ${#missing[@]} )); then
  echo "demo: FAILED: missing components (build them first): ${missing[*]}" >&2
  exit 1
fi

world=${DEMO_WORLD:-$(rospack find orchard_sim)/worlds/field.yaml}
# The accuracy floors are the ideal lane's (worlds/default.yaml); any other
# world's figures are reported as they are.
floors=()
[[ $(basename "$world") == default.yaml ]] && floors=(--check-floors)
block_world=$(rospack find orchard_sim)/worlds/block.yaml
rm -rf "$out"
mkdir -p "$out"
echo "demo: speed trials on $world at $speeds m/s, time scale $time_scale, 500000 baud, $jobs at once"
start=$(date +%s)
set +e
rosrun orchard_sim run_trials --world "$world" --speeds "$speeds" --out "$out" \
  --time-scale "$time_scale" --baud 500000 --jobs "$jobs" "${floors[@]}"
rc=$?
set -e
trials_wall=$(( $(date +%s) - start ))
block_rc=0
if [[ ${DEMO_BLOCK:-1} != 0 ]]; then
  echo "demo: the block $block_world at 0.8 m/s, time scale $time_scale"
  block_start=$(date +%s)
  set +e
  rosrun orchard_sim run_trials --world "$block_world" --speeds 0.8 --out "$out/block" \
    --time-scale "$time_scale" --baud 500000
  block_rc=$?
  set -e
  block_wall=$(( $(date +%s) - block_start ))
fi
wall=$(( $(date +%s) - start ))
if [[ -f $out/report.md ]]; then
  echo
  cat "$out/report.md"
  echo
  echo "demo: report  $out/report.md, $out/report.json"
  echo "demo: plots   $out/errors_over_distance.png (raw vs AR error over distance, Fig. 10)"
  echo "              $out/paths.png (driven paths over the orchard map)"
fi
if [[ -f $out/block/report.md ]]; then
  echo
  # the block's lanes, turn kinds, durations and headland excursions
  sed -n '/^## Block$/,$p' "$out/block/report.md"
  echo
  echo "demo: block   $out/block/report.json, $out/block/paths.png (the whole block)"
fi
if [[ ${DEMO_BLOCK:-1} != 0 ]]; then
  echo "demo: wall time ${wall} s (speed trials ${trials_wall} s, block ${block_wall} s)"
else
  echo "demo: wall time ${wall} s"
fi
if (( rc != 0 )); then
  echo "demo: FAILED (run_trials exit $rc: a run did not complete or missed its accuracy floor;" \
       "logs in $out/logs)" >&2
fi
if (( block_rc != 0 )); then
  echo "demo: FAILED (the block run did not drive every lane, or left the headland or" \
       "collided; logs in $out/block/logs)" >&2
  (( rc != 0 )) || rc=$block_rc
fi
exit $rc
