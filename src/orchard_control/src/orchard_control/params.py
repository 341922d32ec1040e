# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Parameter checking helpers shared by the nodes (no ROS)."""

import math
from typing import Any, Optional

__all__ = ["ParamError", "as_int", "as_float", "as_bool"]


class ParamError(ValueError):
    """A bad parameter; str() is one line naming it: ``parameter ~name: problem``.

    :param name: the private parameter's name, without ``~``.
    :param problem: what is wrong with its value.
    """

    def __init__(self, name: str, problem: str) -> None:
        ValueError.__init__(self, "parameter ~%s: %s" % (name, problem))
        self.name = name


def as_int(name: str, value: Any, lo: Optional[int] = None, hi: Optional[int] = None) -> int:
    """A parameter value that must be an integer (not a bool) in [lo, hi].

    :param name: the parameter's name, for the message.
    :param value: the value read from the parameter server.
    :param lo: smallest allowed value, or None.
    :param hi: largest allowed value, or None.
    :returns: value, unchanged.
    :raises ParamError: value is not an integer or out of range.
    """
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParamError(name, "must be an integer, got %r" % (value,))
    if lo is not None and value < lo:
        raise ParamError(name, "must be >= %d, got %d" % (lo, value))
    if hi is not None and value > hi:
        raise ParamError(name, "must be <= %d, got %d" % (hi, value))
    return value


def as_float(name: str, value: Any, lo: Optional[float] = None, hi: Optional[float] = None,
             lo_open: bool = False) -> float:
    """A parameter value that must be a finite number (not a bool) in [lo, hi].

    :param name: the parameter's name, for the message.
    :param value: the value read from the parameter server (int or float).
    :param lo: smallest allowed value, or None.
    :param hi: largest allowed value, or None.
    :param lo_open: lo itself is not allowed (> lo instead of >= lo).
    :returns: value as a float (the parameter's unit).
    :raises ParamError: value is not a finite number or out of range.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParamError(name, "must be a number, got %r" % (value,))
    try:
        v = float(value)
    except OverflowError:  # an integer beyond the float range
        v = math.inf
    if not math.isfinite(v):
        raise ParamError(name, "must be finite, got %r" % (value,))
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ParamError(name, "must be %s %g, got %g" % (">" if lo_open else ">=", lo, v))
    if hi is not None and v > hi:
        raise ParamError(name, "must be <= %g, got %g" % (hi, v))
    return v


def as_bool(name: str, value: Any) -> bool:
    """A parameter value that must be a bool.

    :param name: the parameter's name, for the message.
    :param value: the value read from the parameter server.
    :returns: value, unchanged.
    :raises ParamError: value is not true or false.
    """
    if not isinstance(value, bool):
        raise ParamError(name, "must be true or false, got %r" % (value,))
    return value
