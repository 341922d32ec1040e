#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# make test-long: the end-to-end rostests in tests/long/, each with its own
# master; the verdict from catkin_test_results, the last line
# 'N passed, N failed'.
set -uo pipefail
source "$(dirname "$0")/env.sh"
orchard_private_master
cd "$ORCHARD_WS"
results=$ORCHARD_WS/build/test_results_long
rm -rf "$results"
mkdir -p "$results" logs
for t in tests/long/*.test; do
  [[ -f "$t" ]] || continue
  name=$(basename "$t" .test)
  rostest --results-base-dir "$results/$name" --package=orchard_tests \
    --pkgdir="$ORCHARD_WS/tests" "$ORCHARD_WS/$t" > "logs/rostest-long-$name.log" 2>&1
  grep -E 'RESULT:|FAILURE' "logs/rostest-long-$name.log" | sed "s|^|[$name] |" || true
done
catkin_test_results "$results" | tee logs/test_results_long.txt
verdict=${PIPESTATUS[0]}
[[ $verdict -eq 0 ]] || /usr/bin/python3 tools/junit.py failures "$results"
/usr/bin/python3 tools/junit.py summary logs/test_results_long.txt
exit $verdict
