# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""orchard_perception Python tools: the scanner mounting calibration."""
