# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Hypothesis strategies and helpers for the property tests of this tree's
YAML loaders (the tractor and calibration files here, the world and family
files of orchard_sim): junk documents, and walks over a parsed document.

Only tests import this module (it needs python3-hypothesis)."""

from typing import Any, Iterator, Set, Tuple

from hypothesis import HealthCheck, settings, strategies as st

__all__ = ["SETTINGS", "scalars", "junk", "doc_paths", "doc_keys"]

#: 200 examples, the same on every run (a verdict is reproducible), no deadline.
SETTINGS = settings(max_examples=200, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

#: Any YAML scalar, integers beyond the float range, NaN and infinities included.
scalars = (st.none() | st.booleans() | st.integers(-10 ** 6, 10 ** 6)
           | st.integers(10 ** 300, 10 ** 400)
           | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=6))

#: Any small YAML document: scalars, lists and mappings (text or integer keys).
junk = st.recursive(
    scalars, lambda c: st.lists(c, max_size=4)
    | st.dictionaries(st.text(max_size=6) | st.integers(-3, 3), c, max_size=4), max_leaves=6)


def doc_paths(doc: Any, prefix: Tuple = (), into_lists: bool = True) -> Iterator[Tuple]:
    """Every path in a parsed YAML document, the root () included.

    :param doc: the document.
    :param prefix: the path of doc itself.
    :param into_lists: also walk into the items of lists (their index as key).
    :returns: each path as a tuple of mapping keys and list indices.
    """
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from doc_paths(v, prefix + (k,), into_lists)
    elif isinstance(doc, list) and into_lists:
        for i, v in enumerate(doc):
            yield from doc_paths(v, prefix + (i,), into_lists)


def doc_keys(doc: Any) -> Set[str]:
    """Every mapping key in a document (inside lists too), as text."""
    out = set()
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.add(str(k))
            out |= doc_keys(v)
    elif isinstance(doc, list):
        for v in doc:
            out |= doc_keys(v)
    return out
