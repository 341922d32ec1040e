# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Every default a README's parameter table states is the default the node loads.

Each node that has a package defaults file (``config/<node>.yaml``, loaded by
the launch files before the tractor's own values) is checked both ways: every
parameter of the file is in the node's README table with the file's value,
and every row of the table that names a default names the file's value. The
Python cores' own defaults are checked against the same files in their
packages' tests.
"""

import os
import re

import pytest
import yaml

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

#: (README, heading of the node's section (regex), defaults file, table rows
#: without a file value: required or written by the node itself)
NODES = [
    ("src/orchard_control/README.md", r"^### ar_filter",
     "src/orchard_control/config/ar_filter.yaml", ()),
    ("src/orchard_control/README.md", r"^### row_controller",
     "src/orchard_control/config/row_controller.yaml",
     ("tractor_config", "future_tolerance", "e_stop_timeout", "odom_timeout", "max_dt")),
    ("src/orchard_control/README.md", r"^### block_mission",
     "src/orchard_control/config/block_mission.yaml", ("tractor_config", "mission_file")),
    ("src/orchard_perception/README.md", r"^## Node API: row_detector",
     "src/orchard_perception/config/row_detector.yaml", ()),
]


def section(text, heading):
    """The lines of the section that starts at the heading matching the regex."""
    lines = text.splitlines()
    start = next(i for i, ln in enumerate(lines) if re.match(heading, ln))
    level = len(lines[start]) - len(lines[start].lstrip("#"))
    out = []
    for ln in lines[start + 1:]:
        m = re.match(r"^(#+) ", ln)
        if m and len(m.group(1)) <= level:
            break
        out.append(ln)
    return out


def table_defaults(lines):
    """{name: default text} of the parameter table rows (`~a`, `~b` | type | d1, d2 | ...)."""
    out = {}
    for ln in lines:
        cells = [c.strip() for c in ln.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`~"):
            continue
        names = re.findall(r"`~([a-z_0-9]+)`", cells[0])
        values = [v.strip() for v in cells[2].split(",")] if len(names) > 1 else [cells[2]]
        for i, name in enumerate(names):
            out[name] = values[i] if i < len(values) else values[-1]
    return out


def same(text, value):
    """Does the README's default text state the YAML value?"""
    t = text.strip().strip("`").strip()
    if isinstance(value, bool):
        return t.lower() == str(value).lower()
    if isinstance(value, (int, float)):
        try:
            return float(t) == pytest.approx(float(value), rel=1e-9, abs=1e-12)
        except ValueError:
            return False
    return t.strip('"') == str(value)


@pytest.mark.parametrize("readme, heading, defaults, no_file_value", NODES,
                         ids=[os.path.basename(n[2]) for n in NODES])
def test_readme_table_states_the_loaded_defaults(readme, heading, defaults, no_file_value):
    with open(os.path.join(REPO, readme)) as f:
        table = table_defaults(section(f.read(), heading))
    with open(os.path.join(REPO, defaults)) as f:
        loaded = yaml.safe_load(f)
    assert table, "no parameter table under %r in %s" % (heading, readme)
    missing = sorted(set(loaded) - set(table))
    assert not missing, "%s: parameters of %s not in the README table: %s" % (
        readme, defaults, missing)
    wrong = {k: (table[k], v) for k, v in loaded.items() if not same(table[k], v)}
    assert not wrong, "%s: README default vs %s: %s" % (readme, defaults, wrong)
    undocumented = sorted(set(table) - set(loaded) - set(no_file_value))
    assert not undocumented, ("%s: README rows without a value in %s (add them to the file, "
                              "or say why they have none): %s" % (readme, defaults, undocumented))
