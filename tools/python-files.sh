#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Prints every tracked Python file of the tree: *.py and the scripts whose
# first line names python3.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files -z | while IFS= read -r -d '' f; do
  [[ -f $f ]] || continue
  if [[ $f == *.py ]] || head -n 1 "$f" | grep -q '^#!.*python3'; then
    echo "$f"
  fi
done
