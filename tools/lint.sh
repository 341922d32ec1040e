#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# The tree's habits, one check per argument (all of them without one):
#   catkin_lint   catkin_lint -W2 --strict over src/
#   flake8        every Python file (tools/python-files.sh) against .flake8
#   clang-format  every C++ file against .clang-format (clang-format 14)
#   licence       every source file carries the SPDX licence line
# Prints what is wrong and exits 1 when a check fails.
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
cd "$(dirname "$0")/.."

cpp_files() { git ls-files '*.cpp' '*.h' '*.hpp'; }

# Source files: code and build scripts, not data, docs or generated files.
source_files() {
  { cpp_files; tools/python-files.sh; git ls-files '*.sh' '*CMakeLists.txt' '*.cmake' \
      'tools/*' '*/run_bench' '*/run.sh' '.ci/run'; } | sort -u | while read -r f; do
    [[ -f $f ]] || continue
    case $f in *.md|*.txt|*.yaml|*.xml|*.json|*.csv) [[ $f == *CMakeLists.txt ]] || continue ;; esac
    echo "$f"
  done
}

check() {
  case $1 in
    catkin_lint) catkin_lint -W2 --strict src 2>&1 ;;
    flake8) mapfile -t py < <(tools/python-files.sh); flake8 "${py[@]}" ;;
    clang-format)
      mapfile -t cc < <(cpp_files)
      clang-format --dry-run -Werror "${cc[@]}" 2>&1 | grep -E '^[^ ]+:[0-9]+:[0-9]+: (error|warning)' \
        | sed 's/: error: code should be clang-formatted.*//' | sort -u
      return "${PIPESTATUS[0]}" ;;
    licence)
      local bad=0
      while read -r f; do
        if ! head -n 5 "$f" | grep -q 'SPDX-License-Identifier: BSD-3-Clause'; then
          echo "$f: no SPDX-License-Identifier line in its first 5 lines"
          bad=1
        fi
      done < <(source_files)
      return $bad ;;
    *) echo "lint: unknown check $1" >&2; return 2 ;;
  esac
}

checks=("$@")
(( ${#checks[@]} )) || checks=(catkin_lint flake8 clang-format licence)
rc=0
for c in "${checks[@]}"; do
  if out=$(check "$c"); then
    echo "lint: $c: clean"
  else
    echo "lint: $c: FAILED"
    echo "$out" | head -n 50
    rc=1
  fi
done
exit $rc
