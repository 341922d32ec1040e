# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
import os
import sys

# lane_sim.py sits beside the tests
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pytest  # noqa: E402


@pytest.fixture
def tractor_yaml():
    """The controller tests' tractor.yaml (m, deg)."""
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "tractor.yaml")
