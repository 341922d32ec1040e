# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Parameter checks shared by the nodes (the tractor.yaml reader is orchard_tractor's)."""

import pytest

from orchard_control.params import ParamError, as_bool, as_float, as_int


def test_checkers_name_the_parameter():
    assert as_int("window", 300, 22) == 300
    assert as_float("speed", 1, 0.0) == 1.0
    assert as_bool("enabled", False) is False
    cases = [
        (lambda: as_int("window", 5, 22), "~window: must be >= 22"),
        (lambda: as_int("window", 300.0), "~window: must be an integer"),
        (lambda: as_int("window", True), "~window: must be an integer"),
        (lambda: as_float("rate", 0.0, 0.0, lo_open=True), "~rate: must be > 0"),
        (lambda: as_float("rate", float("inf")), "~rate: must be finite"),
        (lambda: as_float("rate", "fast"), "~rate: must be a number"),
        (lambda: as_float("gain", 2.0, 0.0, 1.0), "~gain: must be <= 1"),
        (lambda: as_bool("enabled", 1), "~enabled: must be true or false"),
    ]
    for fn, msg in cases:
        with pytest.raises(ParamError) as err:
            fn()
        assert msg in str(err.value)
        assert "\n" not in str(err.value)
