#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Runs each package's benchmark script (src/<pkg>/bench/run_bench) on the
# Release build, prints every figure as 'name value unit' and writes them to
# build/bench/results.json as {"name": value, ...}.
set -euo pipefail
source "$(dirname "$0")/env.sh"
orchard_private_master
cd "$ORCHARD_WS"
mkdir -p build/bench logs
lines=build/bench/results.txt
: > "$lines"
for b in src/*/bench/run_bench tests/bench/run_bench; do
  [[ -x "$b" ]] || continue
  echo "== $b" >&2
  "$b" 2> "logs/bench-$(basename "$(dirname "$(dirname "$b")")").log" \
    | grep -E '^[a-z0-9_]+ [-+0-9.eE]+ [^ ]+$' | tee -a "$lines"
done
/usr/bin/python3 - "$lines" build/bench/results.json <<'PY'
import json, sys
out = {}
for line in open(sys.argv[1]):
    name, value, _unit = line.split()
    out[name] = float(value)
json.dump(out, open(sys.argv[2], "w"), indent=2, sort_keys=True)
print("wrote %s (%d figures)" % (sys.argv[2], len(out)), file=sys.stderr)
PY
