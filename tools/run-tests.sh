#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Runs every test of the workspace: the lint checks (tools/lint.sh), gtests and rostests
# registered by the packages, pytest suites, the cross-package rostests in
# tests/, and the decoder fuzz smoke. The verdict comes from
# catkin_test_results over build/test_results (catkin_make run_tests exits 0
# even when tests fail); the last line is 'N passed, N failed'.
set -uo pipefail
source "$(dirname "$0")/env.sh"
orchard_private_master
cd "$ORCHARD_WS"
results=$ORCHARD_WS/build/test_results
checks=$results/_checks
rm -rf "$results"
mkdir -p "$checks" logs
junit() { /usr/bin/python3 tools/junit.py "$@"; }

# The tree's habits (tools/lint.sh): each check is one test case.
for check in catkin_lint flake8 clang-format licence; do
  echo "== lint: $check"
  if lint_out=$(tools/lint.sh "$check" 2>&1); then
    echo "$lint_out"
    junit write "$checks/lint-$check.xml" lint "$check" pass
  else
    echo "$lint_out"
    junit write "$checks/lint-$check.xml" lint "$check" fail "$lint_out"
  fi
done

echo "== catkin_make run_tests (gtest, rostest)"
catkin_make -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 run_tests > logs/run_tests.log 2>&1
grep -E '^\[ +(PASSED|FAILED) +\]|SUMMARY|RESULT:|FAILURE' logs/run_tests.log | grep -v '^-- ' | tail -n 60 || true

echo "== pytest"
for dir in src/*/test/pytest tests/pytest; do
  [[ -d "$dir" ]] || continue
  pkg=$(basename "$(dirname "$(dirname "$dir")")")
  [[ $dir == tests/pytest ]] && pkg=orchard_tests
  xml=$results/$pkg/pytest-$pkg.xml
  mkdir -p "$(dirname "$xml")"
  /usr/bin/python3 -m pytest -q -p no:cacheprovider "$dir" --junitxml="$xml" 2>&1 | tail -n 15
  rc=${PIPESTATUS[0]}
  if [[ $rc -eq 5 || $(junit count "$xml") -eq 0 ]]; then
    junit write "$checks/pytest-$pkg-collected.xml" pytest "$pkg collected tests" fail \
      "pytest collected no tests in $dir"
    echo "pytest: no tests collected in $dir (counted as a failure)"
  elif [[ $rc -ne 0 && $rc -ne 1 ]]; then
    junit write "$checks/pytest-$pkg-run.xml" pytest "$pkg run" fail "pytest exited $rc in $dir"
  fi
done

echo "== cross-package rostests (tests/)"
for t in tests/*.test; do
  [[ -f "$t" ]] || continue
  name=$(basename "$t" .test)
  out=$results/tests/$name
  # tests/ is the package orchard_tests (on ROS_PACKAGE_PATH, see env.sh):
  # the test nodes next to each .test file resolve as its executables.
  rostest --results-base-dir "$out" --package=orchard_tests \
    --pkgdir="$ORCHARD_WS/tests" "$ORCHARD_WS/$t" > "logs/rostest-$name.log" 2>&1
  rc=$?
  grep -E 'RESULT:|SUMMARY|FAILURE' "logs/rostest-$name.log" | sed "s|^|[$name] |" || true
  if [[ $rc -ne 0 ]] && [[ -z $(find "$out" -name '*.xml' 2>/dev/null) ]]; then
    junit write "$checks/rostest-$name.xml" rostest "$name" fail "rostest exited $rc, see logs/rostest-$name.log"
  fi
done

if [[ -x src/sick_lms_driver/fuzz/run.sh ]]; then
  echo "== decoder fuzz smoke"
  if src/sick_lms_driver/fuzz/run.sh 15 > logs/fuzz-smoke.log 2>&1; then
    tail -n 3 logs/fuzz-smoke.log
    junit write "$checks/fuzz_smoke.xml" fuzz lms_decoder_smoke pass
  else
    tail -n 20 logs/fuzz-smoke.log
    junit write "$checks/fuzz_smoke.xml" fuzz lms_decoder_smoke fail "$(tail -n 20 logs/fuzz-smoke.log)"
  fi
fi

echo "== verdict"
catkin_test_results "$results" | tee logs/test_results.txt
verdict=${PIPESTATUS[0]}
# Why each failure failed, before the closing line.
[[ $verdict -eq 0 ]] || /usr/bin/python3 tools/junit.py failures "$results"
# One closing line in the plain form, from the same counts as the verdict.
/usr/bin/python3 tools/junit.py summary logs/test_results.txt
exit $verdict
