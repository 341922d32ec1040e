"""Parameter checking helpers shared by the nodes (no ROS)."""

import math

__all__ = ["ParamError", "as_int", "as_float", "as_bool", "load_tractor_config"]


class ParamError(ValueError):
    """A bad parameter; str() is one line naming it."""

    def __init__(self, name, problem):
        ValueError.__init__(self, "parameter ~%s: %s" % (name, problem))
        self.name = name


def as_int(name, value, lo=None, hi=None):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParamError(name, "must be an integer, got %r" % (value,))
    if lo is not None and value < lo:
        raise ParamError(name, "must be >= %d, got %d" % (lo, value))
    if hi is not None and value > hi:
        raise ParamError(name, "must be <= %d, got %d" % (hi, value))
    return value


def as_float(name, value, lo=None, hi=None, lo_open=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParamError(name, "must be a number, got %r" % (value,))
    v = float(value)
    if not math.isfinite(v):
        raise ParamError(name, "must be finite, got %r" % (value,))
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise ParamError(name, "must be %s %g, got %g" % (">" if lo_open else ">=", lo, v))
    if hi is not None and v > hi:
        raise ParamError(name, "must be <= %g, got %g" % (hi, v))
    return v


def as_bool(name, value):
    if not isinstance(value, bool):
        raise ParamError(name, "must be true or false, got %r" % (value,))
    return value


def load_tractor_config(path):
    """Read the steering-relevant values of orchard_bringup's tractor.yaml.

    :returns: dict with any of wheelbase (m), max_steering_angle_deg,
        max_steering_rate_deg_s, max_decel (m/s^2), front_overhang (m,
        footprint.front) found under the ``tractor`` key.
    :raises ParamError: unreadable file or missing ``tractor`` mapping.
    """
    import yaml
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as exc:
        raise ParamError("tractor_config", "cannot read %r: %s" % (path, str(exc).splitlines()[0]))
    tractor = doc.get("tractor") if isinstance(doc, dict) else None
    if not isinstance(tractor, dict):
        raise ParamError("tractor_config", "%r has no 'tractor' mapping" % path)
    out = {}
    for key in ("wheelbase", "max_steering_angle_deg", "max_steering_rate_deg_s", "max_decel"):
        if key in tractor:
            out[key] = tractor[key]
    fp = tractor.get("footprint")
    if isinstance(fp, dict) and "front" in fp:
        out["front_overhang"] = fp["front"]
    return out
