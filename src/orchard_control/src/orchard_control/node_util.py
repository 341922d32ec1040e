# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Start-up of the package's nodes."""

import sys
from typing import Callable

import rospy

from orchard_control.params import ParamError


def run_node(name: str, make: Callable[[], object]) -> None:
    """Init node ``name``, build it with ``make()`` and spin.

    A bad parameter (:class:`ParamError` from ``make``) is one FATAL line
    ``<name>: parameter ~<param>: <problem>`` and exit status 2.
    """
    rospy.init_node(name)
    try:
        node = make()
    except ParamError as exc:
        rospy.logfatal("%s: %s", name, exc)
        sys.exit(2)
    rospy.spin()
    del node
