#!/usr/bin/env bash
# Builds the workspace (Release, tests enabled) with Debian's Python.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ORCHARD_WS"
catkin_make -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release \
  -DCATKIN_ENABLE_TESTING=ON "$@"
