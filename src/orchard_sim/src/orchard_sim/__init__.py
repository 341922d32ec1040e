# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The orchard simulator: world files, ray-cast LMS scans, the tractor, the
speed-trial runner and its analysis (Tables 1-2, the paper's figures)."""
