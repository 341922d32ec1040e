# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Every scenario world of the end-to-end tests loads and builds a scene."""

import glob
import os

import pytest

from orchard_sim.world import build_scene, load_world

WORLDS = sorted(glob.glob(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                       "worlds", "*.yaml")))


def test_there_are_scenario_worlds():
    assert len(WORLDS) >= 4


@pytest.mark.parametrize("path", WORLDS, ids=os.path.basename)
def test_scenario_world_loads(path):
    w = load_world(path)
    assert build_scene(w).trunks.shape[0] > 10
