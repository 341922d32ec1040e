# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The calibration package's layout: who imports whom, and what the ROS-free parts load.

Each check runs in a fresh interpreter, so that nothing another test imported
hides a missing or forbidden import.
"""
import ast
import os
import subprocess
import sys
import textwrap

import pytest

SOURCE_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "src", "orchard_perception")
TOP = "orchard_perception"
PACKAGE = "orchard_perception.calibration"
MODULES = ["observations", "solver", "bag", "cli"]

#: Top-level ROS modules (and catkin's) that the ROS-free parts must never load.
ROS_MODULES = ("rosbag", "rospy", "roslib", "rosgraph", "rospkg", "roslaunch", "genpy",
               "genmsg", "catkin", "catkin_pkg", "tf2_ros", "tf2_py", "std_msgs", "sensor_msgs",
               "geometry_msgs")

#: Installs an import hook that makes every ROS module unimportable, then
#: checks that the hook works.
BLOCK_ROS = textwrap.dedent("""
    import sys

    at_start = set(sys.modules)  # what the interpreter loads before any code (site, .pth)

    class BlockRos:
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in %r:
                raise ImportError("blocked for the test: " + name)
            return None

    sys.meta_path.insert(0, BlockRos())
    try:
        import rosbag
    except ImportError:
        pass
    else:
        raise SystemExit("the import hook does not block rosbag")
""" % (ROS_MODULES,))


def run_python(code):
    """code in a fresh interpreter with this environment: (status, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def python_modules():
    """{dotted name: file} of every module of the orchard_perception Python package."""
    modules = {}
    for folder, _, files in os.walk(SOURCE_DIR):
        for name in files:
            if not name.endswith(".py"):
                continue
            rel = os.path.relpath(os.path.join(folder, name), SOURCE_DIR)[:-3].split(os.sep)
            if rel[-1] == "__init__":
                rel = rel[:-1]
            modules[".".join(rel)] = os.path.join(folder, name)
    return modules


def imports_of(name, path, known):
    """The modules among known that module name imports, anywhere in its code."""
    with open(path) as stream:
        tree = ast.parse(stream.read())
    package = name if path.endswith("__init__.py") else name.rpartition(".")[0]
    found = set()

    def add(target):
        # The deepest known module that target names ("a.b.c" -> "a.b" if c is no module).
        while target and target not in known:
            target = target.rpartition(".")[0]
        if target and target != name:
            found.add(target)

    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1])
                base = ".".join(p for p in (base, node.module) if p)
            elif node.module and (node.module + ".").startswith(TOP + "."):
                base = ".".join(node.module.split(".")[1:])
            else:
                continue
            for alias in node.names:
                add(".".join(p for p in (base, alias.name) if p))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith(TOP + "."):
                    add(alias.name[len(TOP) + 1:])
    return found


def import_graph():
    """{module: modules of the package it imports}, names relative to orchard_perception."""
    modules = python_modules()
    return {name: imports_of(name, path, modules) for name, path in modules.items()}


def test_module_dependencies_are_layered():
    # Every import counts, also the ones inside functions: a cycle through a
    # lazy import is still a cycle.
    graph = import_graph()
    assert {m: d for m, d in graph.items() if m.startswith("calibration.")} == {
        "calibration.observations": set(),
        "calibration.solver": {"calibration.observations"},
        "calibration.bag": {"calibration.observations"},
        "calibration.cli": {"calibration.observations", "calibration.solver",
                            "calibration.bag"},
    }


def test_no_import_cycle_in_the_package():
    graph = import_graph()
    assert "calibration" in graph and "calibration.cli" in graph
    done, active = set(), []

    def visit(m):
        assert m not in active, "import cycle: " + " -> ".join(active + [m])
        if m in done:
            return
        active.append(m)
        for dep in sorted(graph[m]):
            visit(dep)
        active.pop()
        done.add(m)

    for m in sorted(graph):
        visit(m)


@pytest.mark.parametrize("module", [PACKAGE] + [PACKAGE + "." + m for m in MODULES])
def test_each_module_imports_alone(module):
    status, _, err = run_python("import %s" % module)
    assert status == 0, err


def test_no_old_module_left():
    status, _, err = run_python("import orchard_perception.bag_observations")
    assert status != 0 and "No module named 'orchard_perception.bag_observations'" in err


@pytest.mark.parametrize("module", ["solver", "observations"])
def test_core_modules_load_no_ros(module):
    # The solver and the observation file work where ROS is not installed,
    # and load nothing from the site packages but numpy.
    code = BLOCK_ROS + textwrap.dedent("""
        import os
        import %s.%s
        from %s.solver import simulate_observation, solve
        wall = (10.0, 0.0, 30.0, 5.0)
        obs = [simulate_observation(15.0 + k, 8.0, -80.0 + 8.0 * k, wall, (2.0, -0.1, 1.5))
               for k in range(6)]
        r = solve(obs)
        print("%%.9f %%.9f %%.9f" %% (r.x, r.y, r.yaw_deg))
        outside = sorted({name.split(".")[0] for name, mod in list(sys.modules.items())
                          if name not in at_start
                          and "-packages" in (getattr(mod, "__file__", None) or "")}
                         - {"numpy", "orchard_perception"})
        print(" ".join(outside))
    """ % (PACKAGE, module, PACKAGE))
    status, out, err = run_python(code)
    assert status == 0, err
    mount, outside = (out.splitlines() + [""])[:2]
    assert [float(v) for v in mount.split()] == pytest.approx([2.0, -0.1, 1.5], abs=1e-9)
    assert outside == ""


def test_public_api_of_the_former_module_is_still_importable():
    import orchard_perception.calibration as calibration
    names = ["CSV_COLUMNS", "MIN_OBSERVATIONS", "DEFAULT_MAX_CONDITION", "DEFAULT_REJECT_SIGMA",
             "MIN_DISTANCE_SCALE_M", "MIN_ANGLE_SCALE_DEG", "MIN_WALL_LENGTH_M",
             "MIN_ANTENNA_WALL_DISTANCE_M", "CalibrationError", "ObservationFileError",
             "Observation", "Rejection", "CalibrationResult", "wrap_half_turn", "wrap_pi",
             "observation_terms", "solve", "simulate_observation", "read_observations_csv",
             "write_observations_csv", "format_result_yaml", "plot_residuals", "DEFAULT_Z_M",
             "EXIT_OK", "EXIT_UNDETERMINED", "EXIT_BAD_INPUT", "build_arg_parser", "main"]
    missing = [n for n in names if not hasattr(calibration, n)]
    assert missing == []
    assert sorted(calibration.__all__) == sorted(set(calibration.__all__))
    assert set(names) <= set(calibration.__all__)


@pytest.mark.parametrize("module", MODULES)
def test_public_api_is_documented_and_typed(module):
    # Every public function: type hints on each parameter and the return, and a
    # reST field for each parameter and the result; every public class: a docstring.
    import importlib
    import inspect
    mod = importlib.import_module(PACKAGE + "." + module)
    assert mod.__doc__
    problems = []
    for name, obj in vars(mod).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
            continue
        if inspect.isclass(obj):
            if not inspect.getdoc(obj):
                problems.append("%s: no docstring" % name)
            continue
        if not inspect.isfunction(obj):
            continue
        doc = inspect.getdoc(obj) or ""
        sig = inspect.signature(obj)
        for p in sig.parameters.values():
            if p.annotation is inspect.Parameter.empty:
                problems.append("%s(%s): no type hint" % (name, p.name))
            if ":param %s:" % p.name not in doc:
                problems.append("%s(%s): no :param: field" % (name, p.name))
        if sig.return_annotation is inspect.Signature.empty:
            problems.append("%s: no return type hint" % name)
        elif sig.return_annotation is not None and ":returns:" not in doc:
            problems.append("%s: no :returns: field" % name)
    assert problems == []
