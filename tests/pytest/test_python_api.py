# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The public Python API of every package is documented and typed, in one style.

The style is reST/Sphinx docstrings: a one-line summary, then (after a blank
line) whatever more there is to say, with reST field lists (``:param x:``,
``:returns:``) where they add to the type hints.

Every module under ``src/<pkg>/src/<package>/`` (found by walking the tree,
so a new module is covered without editing this file; ``__init__`` and
test modules aside) is imported and checked: it has a module docstring;
each public class it defines has a docstring; each public function, and
each public method of a public class, has a type hint on every parameter
(``self``/``cls`` aside), a return hint and a docstring that opens with a
one-line summary; ``__init__`` needs the parameter hints only. The
calibration modules have a stricter check of their own (a field for each
parameter and the result) in orchard_perception's test_layout.py.
"""

import ast
import importlib
import importlib.util
import inspect
import os
import sys
import textwrap

import pytest

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def package_modules(repo=REPO):
    """The dotted names of the modules of every package under ``src/*/src/``.

    :param repo: root of the tree
    :returns: sorted module names, without the packages' ``__init__`` and tests
    """
    names = []
    src = os.path.join(repo, "src")
    for pkg in sorted(os.listdir(src)):
        base = os.path.join(src, pkg, "src")
        if not os.path.isdir(base):
            continue
        for top in sorted(os.listdir(base)):
            top_dir = os.path.join(base, top)
            if not os.path.isfile(os.path.join(top_dir, "__init__.py")):
                continue
            for folder, dirs, files in os.walk(top_dir):
                dirs[:] = sorted(d for d in dirs if d not in ("test", "tests", "__pycache__"))
                for name in sorted(files):
                    if (not name.endswith(".py") or name == "__init__.py"
                            or name.startswith("test_") or name == "conftest.py"):
                        continue
                    rel = os.path.relpath(os.path.join(folder, name), base)[:-3]
                    names.append(".".join(rel.split(os.sep)))
    return sorted(names)


def summary_problem(doc):
    """What is wrong with a docstring's summary line, or None if nothing is.

    :param doc: the cleaned docstring (``inspect.getdoc``), or None
    :returns: a short description of the problem, or None
    """
    if not doc or not doc.strip():
        return "no docstring"
    lines = doc.splitlines()
    if not lines[0].strip():
        return "docstring does not open with a summary line"
    if len(lines) > 1 and lines[1].strip():
        return "docstring summary is more than one line (no blank line after it)"
    return None


def callable_problems(label, func, is_method, is_init):
    """The problems of one public function or method.

    :param label: name to report it under (``f`` or ``Class.f``)
    :param func: the plain function object
    :param is_method: whether its first parameter is ``self`` or ``cls``
    :param is_init: whether it is ``__init__`` (parameter hints only)
    :returns: one line per problem
    """
    problems = []
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return ["%s: no signature" % label]
    params = list(sig.parameters.values())
    if is_method and params and params[0].name in ("self", "cls"):
        params = params[1:]
    for p in params:
        if p.annotation is inspect.Parameter.empty:
            problems.append("%s(%s): no type hint" % (label, p.name))
    if is_init:
        return problems
    if sig.return_annotation is inspect.Signature.empty:
        problems.append("%s: no return type hint" % label)
    problem = summary_problem(inspect.getdoc(func))
    if problem:
        problems.append("%s: %s" % (label, problem))
    return problems


def own_class_doc(cls):
    """The docstring written in a class's own body (not inherited, not generated).

    ``cls.__doc__`` does not tell: a dataclass, a named tuple or an enum
    without one gets one made up, so the class's source is read.

    :param cls: the class
    :returns: the docstring, or None
    """
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    except (OSError, TypeError, SyntaxError):
        return cls.__dict__.get("__doc__")
    node = tree.body[0]
    return ast.get_docstring(node) if isinstance(node, ast.ClassDef) else None


def class_problems(cls):
    """The problems of one public class and its public methods.

    :param cls: the class
    :returns: one line per problem
    """
    problems = []
    if not own_class_doc(cls):
        problems.append("%s: no docstring" % cls.__name__)
    for name, attr in vars(cls).items():
        if name.startswith("_") and name != "__init__":
            continue
        is_method = True
        if isinstance(attr, staticmethod):
            attr, is_method = attr.__func__, False
        elif isinstance(attr, classmethod):
            attr = attr.__func__
        if not inspect.isfunction(attr):
            continue
        if name == "__init__" and getattr(attr, "__module__", None) != cls.__module__:
            continue  # generated elsewhere (a dataclass's, a NamedTuple's)
        problems += callable_problems("%s.%s" % (cls.__name__, name), attr, is_method,
                                      name == "__init__")
    return problems


def module_problems(mod):
    """The problems of one module: its docstring, its public classes and functions.

    :param mod: the imported module
    :returns: one line per problem
    """
    problems = []
    if not (mod.__doc__ or "").strip():
        problems.append("no module docstring")
    for name, obj in vars(mod).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
            continue
        if inspect.isclass(obj):
            problems += class_problems(obj)
        elif inspect.isfunction(obj):
            problems += callable_problems(name, obj, False, False)
    return problems


MODULES = package_modules()


def test_modules_are_found():
    # The walk finds the modules of each kind of package (so the check below is not empty).
    for name in ("orchard_control.row_controller_node", "orchard_control.steering",
                 "orchard_sim.sim", "orchard_tractor.model",
                 "orchard_perception.calibration.solver", "orchard_perception.mount_tf"):
        assert name in MODULES
    assert not [m for m in MODULES if m.endswith("__init__") or ".test" in m]


@pytest.mark.parametrize("module", MODULES, ids=MODULES)
def test_public_api_has_docstrings_and_type_hints(module):
    assert module_problems(importlib.import_module(module)) == []


BAD_MODULE = '''
import dataclasses


class Public:
    def __init__(self, a, b: int):
        self.a = a

    def method(self, x: int):
        """Has no return hint."""
        return x

    def undocumented(self) -> None:
        pass

    @staticmethod
    def static(y) -> int:
        """Has no hint on y."""
        return y

    @classmethod
    def make(cls, z: int) -> "Public":
        """A summary
        that runs over two lines."""
        return cls(z, z)

    def _private(self, w):
        return w


class Undocumented:
    pass


@dataclasses.dataclass
class Record:
    x: int


def function(p: int, *args, q: int = 1, **kwargs) -> int:
    """Summary."""
    return p


def typed_undocumented(p: int) -> None:
    pass


def _private(p):
    return p


from typing import List  # noqa: E402 (imported names are not this module's)
'''

GOOD_MODULE = '''
"""A module."""
import typing


class Public:
    """A class."""

    def __init__(self, a: int) -> None:
        self.a = a

    def method(self, x: int) -> int:
        """Doubles x.

        :param x: any number
        """
        return 2 * x

    @classmethod
    def make(cls, z: int) -> "Public":
        """A new one."""
        return cls(z)


def function(p: int, *args: int, **kwargs: str) -> typing.List[int]:
    """Summary."""
    return [p]
'''


def load(tmp_path, monkeypatch, name, source):
    """Imports source as module name from a file in tmp_path.

    The module stays in ``sys.modules`` for the test (``inspect`` finds a
    class's source through it).

    :param tmp_path: folder to write the module to
    :param monkeypatch: pytest's, to undo the import after the test
    :param name: the module's name
    :param source: its code
    :returns: the module
    """
    path = tmp_path / (name + ".py")
    path.write_text(textwrap.dedent(source))
    spec = importlib.util.spec_from_file_location(name, str(path))
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, name, mod)
    spec.loader.exec_module(mod)
    return mod


def test_the_check_fails_on_a_bad_module(tmp_path, monkeypatch):
    bad = load(tmp_path, monkeypatch, "api_check_bad", BAD_MODULE)
    assert sorted(module_problems(bad)) == sorted([
        "no module docstring",
        "Public: no docstring",
        "Public.__init__(a): no type hint",
        "Public.method: no return type hint",
        "Public.undocumented: no docstring",
        "Public.static(y): no type hint",
        "Public.make: docstring summary is more than one line (no blank line after it)",
        "Undocumented: no docstring",
        "Record: no docstring",
        "function(args): no type hint",
        "function(kwargs): no type hint",
        "typed_undocumented: no docstring",
    ])
    assert module_problems(load(tmp_path, monkeypatch, "api_check_good", GOOD_MODULE)) == []
