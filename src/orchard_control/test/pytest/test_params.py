"""Parameter checks shared by the nodes, and the tractor.yaml reader."""

import pytest

from orchard_control.params import (ParamError, as_bool, as_float, as_int,
                                    load_tractor_config)

TRACTOR_YAML = """
tractor:
  wheelbase: 2.10
  track_width: 1.40
  max_steering_angle_deg: 35.0
  max_steering_rate_deg_s: 30.0
  steering_lag_s: 0.20
  max_speed: 2.0
  max_decel: 1.0
  footprint: {front: 3.20, rear: 0.60, half_width: 0.80}
gps_antenna: {x: 0.30, y: 0.0, z: 2.40}
"""


def test_load_tractor_config(tmp_path):
    p = tmp_path / "tractor.yaml"
    p.write_text(TRACTOR_YAML)
    cfg = load_tractor_config(str(p))
    assert cfg == {"wheelbase": 2.10, "max_steering_angle_deg": 35.0,
                   "max_steering_rate_deg_s": 30.0, "max_decel": 1.0,
                   "front_overhang": 3.20}


def test_load_tractor_config_errors(tmp_path):
    with pytest.raises(ParamError, match="~tractor_config: cannot read"):
        load_tractor_config(str(tmp_path / "missing.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("wheelbase: 2.1\n")
    with pytest.raises(ParamError, match="no 'tractor' mapping"):
        load_tractor_config(str(bad))
    broken = tmp_path / "broken.yaml"
    broken.write_text("tractor: [unclosed\n")
    with pytest.raises(ParamError, match="~tractor_config"):
        load_tractor_config(str(broken))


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
