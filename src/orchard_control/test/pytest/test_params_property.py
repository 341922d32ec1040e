# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Property tests of parameter validation: any value either is accepted or
raises ValueError (ParamError for the ~parameter readers) whose message names
the offending parameter; no TypeError, OverflowError or the like leaks out."""
import dataclasses
import math

from hypothesis import HealthCheck, given, settings, strategies as st

from orchard_control.mission import MissionParams
from orchard_control.params import ParamError, as_bool, as_float, as_int
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams

SETTINGS = settings(max_examples=200, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

anything = (st.none() | st.booleans() | st.integers(-10 ** 6, 10 ** 6)
            | st.integers(10 ** 300, 10 ** 400) | st.floats(allow_nan=True, allow_infinity=True)
            | st.text(max_size=6) | st.lists(st.integers(), max_size=2)
            | st.dictionaries(st.text(max_size=2), st.integers(), max_size=2))
#: Values near the allowed ranges, so that valid sets are drawn too.
plausible = st.floats(-1.0, 20.0) | st.integers(-1, 20)

CONTROLLER = ControllerParams.names()
MISSION = [f.name for f in dataclasses.fields(MissionParams)]
STEERING = ["wheelbase", "max_steering_angle", "max_steering_rate", "lookahead_min",
            "lookahead_gain"]


def first_word(e):
    return str(e).split(" ", 1)[0]


@SETTINGS
@given(st.dictionaries(st.sampled_from(CONTROLLER) | st.from_regex(r"[a-z_]{1,8}", fullmatch=True),
                       anything | plausible, max_size=4))
def test_controller_params_accept_or_name_the_parameter(kwargs):
    try:
        p = ControllerParams(**kwargs)
    except ValueError as e:
        assert type(e) is ValueError
        if first_word(e) == "unknown":
            assert str(e).split()[-1] in kwargs, str(e)
        else:
            assert first_word(e) in CONTROLLER, str(e)
    else:
        assert all(math.isfinite(getattr(p, n)) for n in CONTROLLER)


@SETTINGS
@given(st.dictionaries(st.sampled_from(MISSION), anything | plausible, max_size=4))
def test_mission_params_accept_or_name_the_parameter(kwargs):
    try:
        MissionParams(**kwargs)
    except ValueError as e:
        assert type(e) is ValueError
        assert first_word(e) in kwargs, str(e)


@SETTINGS
@given(st.dictionaries(st.sampled_from(STEERING), anything | plausible, max_size=3))
def test_steering_params_accept_or_name_the_parameter(kwargs):
    try:
        SteeringParams(**kwargs)
    except ValueError as e:
        assert type(e) is ValueError
        assert first_word(e) in kwargs, str(e)


@SETTINGS
@given(anything | plausible, st.sampled_from(("float", "int", "bool")))
def test_param_readers_accept_or_raise_param_error(value, kind):
    try:
        if kind == "float":
            v = as_float("gain", value, 0.0, 10.0)
            assert 0.0 <= v <= 10.0
        elif kind == "int":
            v = as_int("count", value, 0, 10)
            assert 0 <= v <= 10
        else:
            assert as_bool("flag", value) is value
    except ParamError as e:
        assert str(e).startswith("parameter ~%s: " % {"float": "gain", "int": "count",
                                                      "bool": "flag"}[kind]), str(e)
