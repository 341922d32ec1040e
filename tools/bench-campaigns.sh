#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# make bench-campaigns: the seeded campaigns over the default orchard family
# (src/orchard_sim/families/default.yaml), each trial the whole stack in the
# simulator with its own master, at 0.36 and 1.43 m/s:
#   default    worlds/default.yaml, the six speeds, accuracy floors checked
#   dev        lanes without an obstacle, seeds 0 .. N-1 (development seeds)
#   heldout    lanes without an obstacle, seeds 1000 .. 1000+N-1 (never tuned on)
#   obstacle   a person, post or bin in every lane, seeds 0 .. M-1
#   unplug     the scanner unplugged at a drawn place for a drawn time at a
#              drawn speed, seeds 0 .. U-1 (tests/campaigns/stop_campaign.py
#              over tests/e2e_unplug.test)
#   gap        a gap of drawn side, place and length in the rows at a drawn
#              speed, seeds 0 .. G-1 (stop_campaign.py over tests/e2e_gap.test)
#   appear     an obstacle of drawn place and size appearing at a drawn time
#              in the lane at a drawn speed, seeds 0 .. A-1 (stop_campaign.py
#              obstacle over tests/e2e_obstacle.test)
# Each writes DIR/<name>/report.json and report.md (k of n with 95 %
# Clopper-Pearson intervals, figures per speed, the worst seeds).
#   CAMPAIGN_OUT       output directory (default out/campaigns)
#   CAMPAIGN_SEEDS     N lanes per robustness campaign (default 100)
#   CAMPAIGN_OBSTACLE  M lanes with an obstacle (default 100)
#   CAMPAIGN_UNPLUG    U unplug runs (default 59: 59 of 59 is the 95 %/95 %
#                      reliability demonstration)
#   CAMPAIGN_GAP       G gap runs (default 59)
#   CAMPAIGN_APPEAR    A runs with an appearing obstacle (default 59)
#   CAMPAIGN_JOBS      trials at once (default 2)
#   CAMPAIGN_ONLY      space-separated subset of: default dev heldout obstacle unplug gap appear
set -euo pipefail
source "$(dirname "$0")/env.sh"
orchard_private_master
cd "$ORCHARD_WS"
out=${CAMPAIGN_OUT:-$ORCHARD_WS/out/campaigns}
n=${CAMPAIGN_SEEDS:-100}
m=${CAMPAIGN_OBSTACLE:-100}
u=${CAMPAIGN_UNPLUG:-59}
g=${CAMPAIGN_GAP:-59}
a=${CAMPAIGN_APPEAR:-59}
jobs=${CAMPAIGN_JOBS:-2}
only=${CAMPAIGN_ONLY:-default dev heldout obstacle unplug gap appear}
family=$(rospack find orchard_sim)/families/default.yaml
mkdir -p "$out"
rc=0
run() {  # run NAME ARGS...: one campaign, its wall time and verdict line
  local name=$1
  shift
  local t0
  t0=$(date +%s)
  echo "bench-campaigns: $name: rosrun orchard_sim run_trials $* --out $out/$name" >&2
  # run_trials exits non-zero when a trial fails its outcome: the campaign
  # still has its report, and the verdict is the k of n lines below
  local trc=0
  rosrun orchard_sim run_trials "$@" --out "$out/$name" > "$out/$name.log" 2>&1 || trc=$?
  if [[ ! -f $out/$name/report.json ]]; then
    echo "bench-campaigns: $name: no report (exit $trc; see $out/$name.log)" >&2
    rc=1
  elif (( trc )); then
    echo "bench-campaigns: $name: not every trial passed (exit $trc)" >&2
  fi
  echo "campaign_${name}_wall_s $(( $(date +%s) - t0 )) s"
}
stops() {  # stops NAME CAMPAIGN RUNS: a seeded stop campaign (tests/campaigns/stop_campaign.py)
  local name=$1 campaign=$2 runs=$3 t0 src=0
  t0=$(date +%s)
  echo "bench-campaigns: $name: tests/campaigns/stop_campaign.py $campaign --runs $runs" >&2
  tests/campaigns/stop_campaign.py "$campaign" --runs "$runs" --jobs "$jobs" --out "$out/$name" \
    > "$out/$name.log" 2>&1 || src=$?
  if [[ ! -f $out/$name/report.json ]]; then
    echo "bench-campaigns: $name: no report (exit $src; see $out/$name.log)" >&2
    rc=1
  fi
  tail -n 1 "$out/$name.log"
  echo "campaign_${name}_wall_s $(( $(date +%s) - t0 )) s"
}
for c in $only; do
  case $c in
    default) run default --world "$(rospack find orchard_sim)/worlds/default.yaml" \
               --speeds 0.36,0.48,0.62,0.86,1.23,1.43 --time-scale 3 --check-floors ;;
    dev) run dev --family "$family" --seeds "$n" --seed-start 0 --speeds 0.36,1.43 \
           --time-scale 3 --jobs "$jobs" --no-obstacle ;;
    heldout) run heldout --family "$family" --seeds "$n" --seed-start 1000 --speeds 0.36,1.43 \
               --time-scale 3 --jobs "$jobs" --no-obstacle ;;
    obstacle) run obstacle --family "$family" --seeds "$m" --seed-start 0 --speeds 0.36,1.43 \
                --time-scale 3 --jobs "$jobs" --obstacle ;;
    unplug) stops unplug unplug "$u" ;;
    gap) stops gap gap "$g" ;;
    appear) stops appear obstacle "$a" ;;
    *) echo "bench-campaigns: unknown campaign '$c'" >&2; exit 2 ;;
  esac
done
/usr/bin/python3 - "$out" $only <<'PY'
import json, os, sys
out = sys.argv[1]
for name in sys.argv[2:]:
    path = os.path.join(out, name, "report.json")
    if not os.path.exists(path):
        continue
    rep = json.load(open(path))
    if not isinstance(rep.get("campaign"), dict):
        continue  # a stop campaign: its k of n line was printed above
    camp = rep["campaign"].get("speeds", {})
    for speed, c in sorted(camp.items()):
        for outcome, o in sorted(c.get("outcomes", {}).items()):
            lo, hi = o["ci95"]
            print("campaign_%s_v%s_%s %d/%d ci95 %.3f-%.3f" % (name, speed, outcome, o["k"], o["n"], lo, hi))
PY
exit $rc
