#!/usr/bin/env bash
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Builds the workspace (Release, tests enabled) with Debian's Python.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ORCHARD_WS"
catkin_make -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release \
  -DCATKIN_ENABLE_TESTING=ON "$@"
