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
# Local runs talk over the loopback only: a ROS_HOSTNAME or ROS_IP of the
# shell (a name that does not resolve, another machine's address) must not
# reach the tests, the demo or the benchmarks. For rviz from another machine
# set them again after sourcing this file.
export ROS_IP=127.0.0.1
export ROS_HOSTNAME=127.0.0.1

# orchard_private_master: point ROS_MASTER_URI at a free loopback port, so that
# nothing the tools start registers with a master the user runs (11311 or the
# shell's ROS_MASTER_URI); rostest and run_trials start masters of their own,
# anything else that looks for a master finds none instead of the user's.
orchard_private_master() {
  local port
  port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://127.0.0.1:$port
}
