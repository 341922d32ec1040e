# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Property tests of the tractor.yaml and calibration.yaml loaders: any input
either loads or raises TractorConfigError naming the offending key; no other
exception leaks out."""
import copy
import math
import os

import yaml
from hypothesis import given, strategies as st

from orchard_tractor import (TractorConfigError, load_tractor, parse_laser_in_antenna,
                             parse_tractor)
from orchard_tractor.strategies import SETTINGS, doc_keys, doc_paths, junk

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")

with open(os.path.join(DATA, "tractor.yaml")) as _f:
    BASE = yaml.safe_load(_f)
BASE["tractor"]["suspension"] = {"natural_frequency_hz": 2.0, "damping_ratio": 0.4}
BASE["tractor"]["steering_deadband_deg"] = 0.5
with open(os.path.join(DATA, "calibration.yaml")) as _f:
    CALIBRATION = yaml.safe_load(_f)


def mutated(draw, base):
    """@p base with one value replaced by junk, one key dropped or one unknown key added."""
    doc = copy.deepcopy(base)
    path = draw(st.sampled_from([p for p in doc_paths(doc, into_lists=False) if p]))
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    action = draw(st.sampled_from(("replace", "drop", "add")))
    if action == "replace":
        parent[path[-1]] = draw(junk)
    elif action == "drop":
        del parent[path[-1]]
    elif isinstance(parent[path[-1]], dict):
        parent[path[-1]][draw(st.text(min_size=1, max_size=6) | st.integers(0, 3))] = draw(junk)
    return doc


def check(parse, doc, known):
    try:
        parse(doc, "prop.yaml")
    except TractorConfigError as e:
        msg = str(e)
        assert msg.startswith("prop.yaml: "), msg
        key = msg[len("prop.yaml: "):].split(": ", 1)[0].split(".")[-1]
        assert key in known or key in doc_keys(doc), msg


@SETTINGS
@given(st.data())
def test_tractor_mutations_load_or_name_the_key(data):
    doc = mutated(data.draw, BASE)
    check(parse_tractor, doc, doc_keys(BASE))


@SETTINGS
@given(st.dictionaries(st.sampled_from(("tractor", "gps_antenna")), junk, max_size=2))
def test_tractor_from_junk_names_the_key(doc):
    check(parse_tractor, doc, doc_keys(BASE))


@SETTINGS
@given(st.data())
def test_calibration_mutations_load_or_name_the_key(data):
    doc = mutated(data.draw, CALIBRATION)
    check(parse_laser_in_antenna, doc, doc_keys(CALIBRATION))


@SETTINGS
@given(st.binary(max_size=200) | st.text(max_size=200))
def test_load_tractor_of_any_file(tmp_path_factory, content):
    path = str(tmp_path_factory.mktemp("t") / "tractor.yaml")
    with open(path, "wb" if isinstance(content, bytes) else "w") as f:
        f.write(content)
    try:
        t = load_tractor(path)
    except TractorConfigError as e:
        assert path in str(e)
    else:
        assert math.isfinite(t.wheelbase)
