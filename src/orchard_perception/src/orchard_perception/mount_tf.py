# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Defaults of the node ``mount_tf_publisher`` (no ROS).

The node itself is ``scripts/mount_tf_publisher``; its defaults live here so
that the README's table can be checked against them without starting it.
"""

#: The node's frame parameters (private, ~name) and their defaults;
#: ``~tractor_config`` and ``~calibration`` are required (no default).
DEFAULTS = {"base_frame": "base_link", "antenna_frame": "gps_antenna", "laser_frame": "laser"}
