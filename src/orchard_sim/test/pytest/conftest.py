# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
import copy
import os

import pytest
import yaml

PKG = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))


def world_dict():
    """A small valid world (as parsed YAML)."""
    return copy.deepcopy({
        "rows": [
            {"start": [0.0, 1.5], "end": [20.0, 1.5], "tree_spacing": 1.0,
             "trunk_radius": 0.08},
            {"start": [0.0, -1.5], "end": [20.0, -1.5], "tree_spacing": 1.0,
             "trunk_radius": 0.08},
        ],
        "start_pose": [-2.0, 0.0, 0.0],
        "goal_along_lane": 15.0,
    })


@pytest.fixture
def raw_world():
    return world_dict()


#: The test tractor and calibration (this package reads no other package's config).
DATA = os.path.join(PKG, "test", "data")


@pytest.fixture
def tractor_cfg():
    from orchard_tractor import load_tractor
    return load_tractor(os.path.join(DATA, "tractor.yaml"))


@pytest.fixture
def calibration():
    with open(os.path.join(DATA, "calibration.yaml")) as f:
        return yaml.safe_load(f)
