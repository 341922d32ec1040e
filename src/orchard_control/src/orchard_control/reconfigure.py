# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Runtime settings for dynamic_reconfigure, described at run time.

dynamic_reconfigure's server takes a config type: the module a ``.cfg``
file generates. Here the type is built from a list of :class:`Setting`
when the node starts, so that a bound can come from the tractor (the
speed's from ``tractor.yaml``'s ``max_speed``). Every setting is a double.
"""

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Sequence

__all__ = ["Setting", "config_type"]


@dataclass(frozen=True)
class Setting:
    """One double setting: its name, default, bounds and a description with its unit."""

    name: str
    default: float
    min: float
    max: float
    description: str

    def __post_init__(self) -> None:
        if not (self.min <= self.default <= self.max):
            raise ValueError("setting %s: default %g outside %g..%g"
                             % (self.name, self.default, self.min, self.max))


def config_type(settings: Sequence[Setting]) -> SimpleNamespace:
    """A config type for ``dynamic_reconfigure.server.Server``.

    :param settings: the settings, in the order a GUI shows them.
    :returns: an object with the attributes of a generated ``XConfig`` module.
    """
    params = [{"name": s.name, "type": "double", "default": float(s.default), "level": 1,
               "description": s.description, "min": float(s.min), "max": float(s.max),
               "srcline": 0, "srcfile": "", "edit_method": "", "ctype": "double",
               "cconsttype": "const double"} for s in settings]
    description = {"name": "Default", "type": "", "state": True, "cstate": "true", "id": 0,
                   "parent": 0, "parameters": params, "groups": [], "srcline": 0,
                   "srcfile": "", "class": "DEFAULT", "parentclass": "",
                   "parentname": "Default", "field": "default", "upper": "DEFAULT",
                   "lower": "groups"}
    return SimpleNamespace(
        config_description=description,
        min={s.name: float(s.min) for s in settings},
        max={s.name: float(s.max) for s in settings},
        defaults={s.name: float(s.default) for s in settings},
        level={s.name: 1 for s in settings},
        type={s.name: "double" for s in settings},
        all_level=1)
