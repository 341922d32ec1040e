# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The tractor model: tractor.yaml and the laser mount, read and composed in one place."""

from orchard_tractor.model import (Footprint, PlanarPose, Suspension, TractorConfigError,
                                   TractorModel, corners, finite, laser_on_base,
                                   load_laser_in_antenna, load_mount, load_tractor, load_yaml,
                                   parse_laser_in_antenna, parse_tractor)

__all__ = ["Footprint", "PlanarPose", "Suspension", "TractorConfigError", "TractorModel",
           "corners", "finite", "laser_on_base", "load_laser_in_antenna", "load_mount",
           "load_tractor", "load_yaml", "parse_laser_in_antenna", "parse_tractor"]
