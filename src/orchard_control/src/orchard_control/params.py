# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Parameter checking helpers shared by the nodes (no ROS)."""

import math

__all__ = ["ParamError", "as_int", "as_float", "as_bool"]


class ParamError(ValueError):
    """A bad parameter; str() is one line naming it."""

    def __init__(self, name, problem):
        ValueError.__init__(self, "parameter ~%s: %s" % (name, problem))
        self.name = name


def as_int(name, value, lo=None, hi=None):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParamError(name, "must be an integer, got %r" % (value,))
    if lo is not None and value < lo:
        raise ParamError(name, "must be >= %d, got %d" % (lo, value))
    if hi is not None and value > hi:
        raise ParamError(name, "must be <= %d, got %d" % (hi, value))
    return value


def as_float(name, value, lo=None, hi=None, lo_open=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParamError(name, "must be a number, got %r" % (value,))
    v = float(value)
    if not math.isfinite(v):
        raise ParamError(name, "must be finite, got %r" % (value,))
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ParamError(name, "must be %s %g, got %g" % (">" if lo_open else ">=", lo, v))
    if hi is not None and v > hi:
        raise ParamError(name, "must be <= %g, got %g" % (hi, v))
    return v


def as_bool(name, value):
    if not isinstance(value, bool):
        raise ParamError(name, "must be true or false, got %r" % (value,))
    return value
