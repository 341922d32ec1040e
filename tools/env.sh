# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Sourced by the tools/ scripts: Debian's interpreters first, the workspace's
# devel space when it exists, and ROS logs inside the workspace.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ORCHARD_WS=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export ORCHARD_WS
export ROS_HOME=${ROS_HOME:-$ORCHARD_WS/logs/ros}
export ROS_LOG_DIR=${ROS_LOG_DIR:-$ROS_HOME/log}
export PYTHONDONTWRITEBYTECODE=1
if [[ -f "$ORCHARD_WS/devel/setup.bash" ]]; then
  set +u
  # shellcheck disable=SC1091
  source "$ORCHARD_WS/devel/setup.bash"
fi
# tests/ is the package orchard_tests (cross-package suites): not built by
# catkin, found by rostest on the package path.
case ":${ROS_PACKAGE_PATH:-}:" in
  *":$ORCHARD_WS/tests:"*) ;;
  *) export ROS_PACKAGE_PATH=$ORCHARD_WS/tests${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH} ;;
esac
