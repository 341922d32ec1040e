# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
import os
import sys

# lane_sim.py sits beside the tests
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
