# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Every default a README's parameter table states is the default the node loads.

Each node that has a package defaults file (``config/<node>.yaml``, loaded by
the launch files before the tractor's own values) is checked both ways: every
parameter of the file is in the node's README table with the file's value,
and every row of the table that names a default names the file's value. The
cores' own defaults are checked against the same files in their packages'
tests (pytest for the Python cores, the driver's and the emulator's rostest
gtests for the C++ nodes). The Python nodes without such a file keep their
defaults in one dict of their module (``DEFAULTS``, which the node reads),
and the table is checked against that dict the same way.
"""

import importlib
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
     ("tractor_config",)),
    ("src/orchard_control/README.md", r"^### block_mission",
     "src/orchard_control/config/block_mission.yaml", ("tractor_config", "mission_file")),
    ("src/orchard_perception/README.md", r"^## Node API: row_detector",
     "src/orchard_perception/config/row_detector.yaml", ()),
    ("src/sick_lms_driver/README.md", r"^### Parameters",  # the driver's (first)
     "src/sick_lms_driver/config/lms_driver.yaml", ()),
    ("src/sick_lms_driver/README.md", r"^### As a ROS node",
     "src/sick_lms_driver/config/lms2xx_emulator.yaml", ("link",)),
]

#: (README, heading of the node's section (regex), module holding DEFAULTS,
#: table rows without a value there: required or derived at start-up)
CODE_NODES = [
    ("src/orchard_control/README.md", r"^### e_stop_source",
     "orchard_control.e_stop_source_node", ()),
    ("src/orchard_perception/README.md", r"^### Node API: mount_tf_publisher",
     "orchard_perception.mount_tf", ("tractor_config", "calibration")),
    ("src/orchard_sim/README.md", r"^### Node API: orchard_sim",
     "orchard_sim.sim_node", ("world", "tractor_config", "calibration", "publish_clock")),
    ("src/orchard_sim/README.md", r"^### Node API: path_recorder",
     "orchard_sim.path_recorder_node", ()),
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
    """Does the README's default text state the YAML value?

    Inside backticks a string is taken as it is (a trailing space counts).
    """
    t = text.strip()
    if len(t) > 1 and t[0] == t[-1] == "`":
        t = t[1:-1]
    else:
        t = t.strip()
    if isinstance(value, str):
        return (t[1:-1] if t[:1] == t[-1:] == '"' and len(t) > 1 else t) == value
    t = t.strip()
    if isinstance(value, bool):
        return t.lower() == str(value).lower()
    if isinstance(value, (int, float)):
        try:
            return float(t) == pytest.approx(float(value), rel=1e-9, abs=1e-12)
        except ValueError:
            return False
    return t == str(value)


def check_table(readme, heading, defaults, loaded, no_file_value):
    """The table under heading in readme states exactly the defaults loaded
    (a dict) from defaults (a name for the messages)."""
    with open(os.path.join(REPO, readme)) as f:
        table = table_defaults(section(f.read(), heading))
    assert table, "no parameter table under %r in %s" % (heading, readme)
    missing = sorted(set(loaded) - set(table))
    assert not missing, "%s: parameters of %s not in the README table: %s" % (
        readme, defaults, missing)
    wrong = {k: (table[k], v) for k, v in loaded.items() if not same(table[k], v)}
    assert not wrong, "%s: README default vs %s: %s" % (readme, defaults, wrong)
    undocumented = sorted(set(table) - set(loaded) - set(no_file_value))
    assert not undocumented, ("%s: README rows without a value in %s (add them to it, "
                              "or say why they have none): %s" % (readme, defaults, undocumented))


@pytest.mark.parametrize("readme, heading, defaults, no_file_value", NODES,
                         ids=[os.path.basename(n[2]) for n in NODES])
def test_readme_table_states_the_loaded_defaults(readme, heading, defaults, no_file_value):
    with open(os.path.join(REPO, defaults)) as f:
        loaded = yaml.safe_load(f)
    check_table(readme, heading, defaults, loaded, no_file_value)


@pytest.mark.parametrize("readme, heading, module, no_value", CODE_NODES,
                         ids=[n[2] for n in CODE_NODES])
def test_readme_table_states_the_code_defaults(readme, heading, module, no_value):
    defaults = importlib.import_module(module).DEFAULTS
    check_table(readme, heading, module + ".DEFAULTS", defaults, no_value)


def test_a_wrong_readme_default_fails():
    """The check catches a changed default, a missing row and a row too many."""
    readme, heading, module, no_value = CODE_NODES[0]
    defaults = dict(importlib.import_module(module).DEFAULTS)
    with pytest.raises(AssertionError, match="README default"):
        check_table(readme, heading, module, dict(defaults, rate=20.0), no_value)
    with pytest.raises(AssertionError, match="not in the README table"):
        check_table(readme, heading, module, dict(defaults, extra=1), no_value)
    del defaults["rate"]
    with pytest.raises(AssertionError, match="without a value"):
        check_table(readme, heading, module, defaults, no_value)


def demo_table(path):
    """The rows of the speed trials' table (headed ``| speed m/s | lateral: ...``) in path."""
    with open(os.path.join(REPO, path)) as f:
        lines = f.read().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("| speed m/s | lateral:"))
    rows = []
    for ln in lines[start:]:
        if not ln.startswith("|"):
            break
        rows.append(ln)
    return rows


def test_top_level_demo_table_is_orchard_sims():
    """The top-level README's demo figures are a copy of orchard_sim's, which owns them."""
    ours = demo_table("src/orchard_sim/README.md")
    assert len(ours) == 8, ours          # header, rule, six speeds
    assert demo_table("README.md") == ours
