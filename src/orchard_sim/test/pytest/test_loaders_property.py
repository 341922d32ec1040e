# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Property tests of the world loader, the family loader and the odometry's
error model: any input either loads or raises the module's own error naming
the offending key; no other exception leaks out."""
import copy
import glob
import math
import os
import re

import yaml
from hypothesis import given, strategies as st

from orchard_sim.family import FamilyError, load_family, parse_family
from orchard_sim.odometry import OdometryErrors
from orchard_sim.world import WorldError, load_world, parse_world
from orchard_tractor.strategies import SETTINGS, doc_keys, doc_paths, junk

PKG = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
ROOT = os.path.realpath(os.path.join(PKG, "..", ".."))
WORLD_FILES = sorted(glob.glob(os.path.join(PKG, "worlds", "*.yaml"))
                     + glob.glob(os.path.join(ROOT, "tests", "worlds", "*.yaml")))
FAMILY_FILE = os.path.join(PKG, "families", "default.yaml")


def _load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def mutated(draw, base):
    """A copy of @p base with one value replaced by junk, one key dropped or one
    unknown key added."""
    doc = copy.deepcopy(base)
    path = draw(st.sampled_from(list(doc_paths(doc))))
    action = draw(st.sampled_from(("replace", "drop", "add")))
    if not path:
        return draw(junk) if action == "replace" else doc
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    if action == "replace":
        parent[path[-1]] = draw(junk)
    elif action == "drop" and isinstance(parent, dict):
        del parent[path[-1]]
    elif action == "drop":
        del parent[path[-1]]
    elif isinstance(parent[path[-1]], dict):
        parent[path[-1]][draw(st.text(min_size=1, max_size=6))] = draw(junk)
    else:
        parent[path[-1]] = draw(junk)
    return doc


def named_key(message):
    """The key an error message starts with: 'rows[1].end: ...' -> 'end'."""
    head = message.split(": ", 1)[0].split(", ")[0]
    leaf = head.split(".")[-1]
    return re.sub(r"(\[-?\d+\])+$", "", leaf)


def names_a_key(message, keys):
    """True when the message starts with one of keys, as its last path
    element (a key may itself hold a dot: '.: unknown key')."""
    head = message.split(": ", 1)[0].split(", ")[0]
    return named_key(message) in keys or any(
        k and (head == k or head.endswith("." + k)) for k in keys)


WORLD_BASES = [_load(p) for p in WORLD_FILES]
WORLD_KEYS = set().union(*(doc_keys(w) for w in WORLD_BASES)) | {
    "world", "rows", "start_pose", "goal_along_lane", "block", "lanes", "headland_m",
    "start", "end", "tree_spacing", "trunk_radius", "x", "y", "radius", "yaw_deg",
    "amplitude_m", "wavelength_m", "choices"}


def check_world(doc):
    try:
        w = parse_world(doc, name="prop")
    except WorldError as e:
        assert names_a_key(str(e), WORLD_KEYS | doc_keys(doc)), str(e)
        return
    assert w.rows and all(math.isfinite(c) for c in w.start_pose)


@SETTINGS
@given(st.data())
def test_world_mutations_load_or_raise_world_error(data):
    base = data.draw(st.sampled_from(WORLD_BASES))
    check_world(mutated(data.draw, base))


@SETTINGS
@given(junk)
def test_world_from_junk_raises_world_error(doc):
    check_world(doc)


@SETTINGS
@given(st.binary(max_size=200) | st.text(max_size=200))
def test_load_world_of_any_file(tmp_path_factory, content):
    path = str(tmp_path_factory.mktemp("w") / "world.yaml")
    mode = "wb" if isinstance(content, bytes) else "w"
    with open(path, mode) as f:
        f.write(content)
    try:
        load_world(path)
    except WorldError as e:
        assert str(e).startswith(path) or named_key(str(e)) in WORLD_KEYS | _keys_or_empty(path)


def _keys_or_empty(path):
    try:
        return doc_keys(_load(path))
    except Exception:
        return set()


FAMILY_BASE = _load(FAMILY_FILE)
FAMILY_KEYS = doc_keys(FAMILY_BASE) | {"family"}


def check_family(doc):
    try:
        parse_family(doc, name="prop")
    except FamilyError as e:
        assert names_a_key(str(e), FAMILY_KEYS | doc_keys(doc)), str(e)


@SETTINGS
@given(st.data())
def test_family_mutations_load_or_raise_family_error(data):
    check_family(mutated(data.draw, FAMILY_BASE))


@SETTINGS
@given(junk)
def test_family_from_junk_raises_family_error(doc):
    check_family(doc)


@SETTINGS
@given(st.text(max_size=200))
def test_load_family_of_any_file(tmp_path_factory, content):
    path = str(tmp_path_factory.mktemp("f") / "family.yaml")
    with open(path, "w") as f:
        f.write(content)
    try:
        load_family(path)
    except FamilyError as e:
        assert str(e).startswith(path)


ODOM_FIELDS = ("scale_error_std", "slip", "steering_bias_std_deg", "steering_noise_deg",
               "speed_noise_mps", "yaw_from", "gyro_bias_std_dps", "gyro_noise_dps")


@SETTINGS
@given(st.dictionaries(st.sampled_from(ODOM_FIELDS), junk | st.floats(0.0, 0.3), max_size=4))
def test_odometry_errors_accept_or_name_the_field(kwargs):
    try:
        OdometryErrors(**kwargs)
    except ValueError as e:
        assert type(e) is ValueError
        assert str(e).split(" ", 1)[0] in ODOM_FIELDS, str(e)
