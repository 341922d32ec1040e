# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The tractor model (no ROS; PyYAML only).

Two files describe the tractor (REP 103: x forward, y left, z up; metres,
degrees in the files, radians in the model):

* ``tractor.yaml``: the geometry, the steering actuator, the drive limits and
  the footprint under ``tractor:`` (and, optional, the chassis' suspension,
  the steering's dead band and backlash and the side slip on a cross slope,
  which only the simulator uses), and the RTK-GPS antenna on base_link
  (the rear-axle centre on the ground) under ``gps_antenna: {x, y, z,
  yaw_deg}`` (``yaw_deg`` optional, 0: the antenna frame has base_link's
  axes, which is how the wall calibration defines it).
* ``calibration.yaml``: the laser in the antenna frame, ``laser_in_antenna:
  {x, y, z, yaw_deg}``, as the wall calibration writes it.

This module is their one reader, and :func:`laser_on_base` the one place
where base_link -> gps_antenna -> laser is composed: the simulator casts its
scans from that pose, the mount tf publisher publishes it, the controller
takes its steering geometry and footprint from the same model.
"""

import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional, Sequence, Tuple

__all__ = ["TractorConfigError", "PlanarPose", "Footprint", "Suspension", "TractorModel",
           "finite", "load_yaml", "parse_tractor", "load_tractor", "parse_laser_in_antenna",
           "load_laser_in_antenna", "laser_on_base", "load_mount", "corners"]


class TractorConfigError(ValueError):
    """A tractor or calibration file that cannot be used; the message names
    the file (when read from one) and the key, on one line."""


@dataclass(frozen=True)
class PlanarPose:
    """A child frame in its parent: translation (m) and rotation about z (rad)."""

    x: float
    y: float
    z: float
    yaw: float = 0.0

    def quaternion(self) -> Tuple[float, float, float, float]:
        """:returns: (x, y, z, w) of the rotation about z."""
        return (0.0, 0.0, math.sin(0.5 * self.yaw), math.cos(0.5 * self.yaw))

    def compose(self, child: "PlanarPose") -> "PlanarPose":
        """Pose of child's frame in this pose's parent (self * child).

        :param child: a pose expressed in this pose's frame.
        :returns: the child in this pose's parent frame, yaw wrapped to (-pi, pi].
        """
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        yaw = math.atan2(math.sin(self.yaw + child.yaw), math.cos(self.yaw + child.yaw))
        return PlanarPose(self.x + c * child.x - s * child.y, self.y + s * child.x + c * child.y,
                          self.z + child.z, yaw)

    def apply(self, x: float, y: float) -> Tuple[float, float]:
        """A point of this pose's frame in its parent's frame.

        :param x: m, in this pose's frame.
        :param y: m, in this pose's frame.
        :returns: (x, y) in the parent frame (m).
        """
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return self.x + c * x - s * y, self.y + s * x + c * y


@dataclass(frozen=True)
class Footprint:
    """The rectangle used for collision checks, from base_link (m)."""

    front: float        #: to the front bumper, > 0
    rear: float         #: to the rear hitch (behind base_link), >= 0
    half_width: float   #: > 0


@dataclass(frozen=True)
class Suspension:
    """The chassis on its tyres, in pitch and in roll: a base-excited
    mass-spring-damper of this natural frequency and damping ratio."""

    natural_frequency_hz: float   #: Hz, > 0
    damping_ratio: float          #: > 0 (1: critically damped)


@dataclass(frozen=True)
class TractorModel:
    """Geometry and actuator limits of the tractor (SI units, angles in rad)."""

    wheelbase: float            #: m, rear axle to front axle
    track_width: float          #: m, between the wheel centres
    max_steering_angle: float   #: rad, front-wheel angle limit
    max_steering_rate: float    #: rad/s, steering actuator slew limit
    steering_lag_s: float       #: s, first-order lag of the steering actuator
    max_speed: float            #: m/s
    max_decel: float            #: m/s^2, braking the controller may command
    max_accel: float            #: m/s^2, drive-train acceleration
    footprint: Footprint
    antenna: PlanarPose         #: base_link -> gps_antenna
    #: the chassis' pitch and roll on the ground; None: rigid (they are the ground's)
    suspension: Optional[Suspension] = None
    steering_deadband: float = 0.0    #: rad, full width of the steering servo's dead zone
    steering_backlash: float = 0.0    #: rad, play between the steering actuator and the wheels
    #: drift angle (rad) per unit sin(cross slope): the downhill side slip on a slope
    side_slip_coefficient: float = 0.0

    @property
    def min_turning_radius(self) -> float:
        """m, of base_link at full steering lock: wheelbase / tan(max angle)."""
        return self.wheelbase / math.tan(self.max_steering_angle)


def load_yaml(path: str) -> dict:
    """A YAML mapping read from path.

    :param path: the file.
    :returns: its top-level mapping.
    :raises TractorConfigError: naming the file when it cannot be read, is not
        YAML or is not a mapping.
    """
    import yaml
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except OSError as err:
        raise TractorConfigError("cannot read %s: %s" % (path, err.strerror or err)) from err
    except UnicodeDecodeError as err:
        raise TractorConfigError("%s: not UTF-8 text (%s)" % (path, err.reason)) from err
    except yaml.YAMLError as err:
        first = str(err).splitlines()[0] if str(err) else "syntax error"
        raise TractorConfigError("%s: not valid YAML (%s)" % (path, first)) from err
    if not isinstance(data, dict):
        raise TractorConfigError("%s: expected a YAML mapping at the top level" % path)
    return data


def _fail(source: Optional[str], key: str, problem: str):
    raise TractorConfigError(("%s: " % source if source else "") + "%s: %s" % (key, problem))


def _number(data: Mapping[str, Any], path: str, source: Optional[str],
            default: Optional[float] = None) -> float:
    """data[a][b]... for the dotted path, as a finite float."""
    cur: Any = data
    for part in path.split("."):
        if not isinstance(cur, dict) or part not in cur:
            if default is not None:
                return default
            _fail(source, path, "required key is missing")
        cur = cur[part]
    if isinstance(cur, bool) or not isinstance(cur, (int, float)) or not finite(cur):
        _fail(source, path, "must be a finite number, got %r" % (cur,))
    return float(cur)


def finite(value: Any) -> bool:
    """math.isfinite() that does not raise on a too large integer.

    math.isfinite() that is False for an integer beyond the float range
    (a YAML or parameter integer too large for a float), instead of raising.

    :param value: an int or a float (any unit).
    :returns: True when value is a finite number.
    """
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def _checked(data, path, source, test, what, default=None):
    v = _number(data, path, source, default)
    if not test(v):
        _fail(source, path, "must be %s, got %g" % (what, v))
    return v


def parse_tractor(data: Mapping[str, Any], source: Optional[str] = None) -> TractorModel:
    """The TractorModel of a parsed tractor.yaml mapping.

    :param data: the file's top-level mapping (m, deg, s as the keys' names say).
    :param source: the file name, for the messages.
    :returns: the model in SI units, angles in rad.
    :raises TractorConfigError: naming the first missing or bad key.
    """
    t = "tractor."

    def positive(key, default=None):
        return _checked(data, t + key, source, lambda v: v > 0.0, "> 0", default)

    max_angle = _checked(data, t + "max_steering_angle_deg", source,
                         lambda v: 0.0 < v < 90.0, "in (0, 90)")
    max_decel = positive("max_decel")

    def steering_play(key):
        return math.radians(_checked(data, t + key, source,
                                     lambda v: 0.0 <= v < max_angle,
                                     ">= 0 and < max_steering_angle_deg (%g)" % max_angle, 0.0))

    return TractorModel(
        wheelbase=positive("wheelbase"),
        track_width=positive("track_width"),
        max_steering_angle=math.radians(max_angle),
        max_steering_rate=math.radians(positive("max_steering_rate_deg_s")),
        steering_lag_s=_checked(data, t + "steering_lag_s", source, lambda v: v >= 0.0, ">= 0"),
        max_speed=positive("max_speed"),
        max_decel=max_decel,
        max_accel=positive("max_accel", max_decel),
        footprint=Footprint(
            front=positive("footprint.front"),
            rear=_checked(data, t + "footprint.rear", source, lambda v: v >= 0.0, ">= 0"),
            half_width=positive("footprint.half_width")),
        antenna=PlanarPose(_number(data, "gps_antenna.x", source),
                           _number(data, "gps_antenna.y", source),
                           _number(data, "gps_antenna.z", source),
                           math.radians(_number(data, "gps_antenna.yaw_deg", source, 0.0))),
        suspension=_suspension(data, source),
        steering_deadband=steering_play("steering_deadband_deg"),
        steering_backlash=steering_play("steering_backlash_deg"),
        side_slip_coefficient=_checked(data, t + "side_slip_coefficient", source,
                                       lambda v: 0.0 <= v <= 5.0, "in [0, 5]", 0.0))


def _suspension(data: Mapping[str, Any], source: Optional[str]) -> Optional[Suspension]:
    """tractor.suspension, or None (rigid) when the key is absent."""
    tractor = data.get("tractor")
    if not isinstance(tractor, dict) or "suspension" not in tractor:
        return None
    if not isinstance(tractor["suspension"], dict):
        _fail(source, "tractor.suspension", "must be a mapping {natural_frequency_hz, "
              "damping_ratio}, got %r" % (tractor["suspension"],))
    p = "tractor.suspension."
    unknown = sorted(str(k) for k in set(tractor["suspension"])
                     - {"natural_frequency_hz", "damping_ratio"})
    if unknown:
        _fail(source, p + str(unknown[0]),
              "unknown key (allowed: natural_frequency_hz, damping_ratio)")
    return Suspension(
        natural_frequency_hz=_checked(data, p + "natural_frequency_hz", source,
                                      lambda v: 0.0 < v <= 50.0, "in (0, 50]"),
        damping_ratio=_checked(data, p + "damping_ratio", source,
                               lambda v: 0.0 < v <= 5.0, "in (0, 5]"))


def load_tractor(path: str) -> TractorModel:
    """parse_tractor() of the file at path (messages name the file).

    :param path: tractor.yaml.
    :returns: the model in SI units, angles in rad.
    :raises TractorConfigError: unreadable file, missing or bad key.
    """
    return parse_tractor(load_yaml(path), path)


def parse_laser_in_antenna(data: Mapping[str, Any], source: Optional[str] = None) -> PlanarPose:
    """gps_antenna -> laser from a parsed calibration.yaml mapping.

    :param data: the file's top-level mapping (x, y, z in m, yaw_deg in deg).
    :param source: the file name, for the messages.
    :returns: the laser in the antenna frame (m, rad).
    :raises TractorConfigError: naming the first missing or bad key.
    """
    p = "laser_in_antenna."
    return PlanarPose(_number(data, p + "x", source), _number(data, p + "y", source),
                      _number(data, p + "z", source),
                      math.radians(_number(data, p + "yaw_deg", source)))


def load_laser_in_antenna(path: str) -> PlanarPose:
    """parse_laser_in_antenna() of the file at path (messages name the file).

    :param path: calibration.yaml.
    :returns: the laser in the antenna frame (m, rad).
    :raises TractorConfigError: unreadable file, missing or bad key.
    """
    return parse_laser_in_antenna(load_yaml(path), path)


def laser_on_base(tractor: TractorModel, laser_in_antenna: PlanarPose) -> PlanarPose:
    """base_link -> laser: the antenna on base_link composed with the laser on the antenna.

    :param tractor: the model, whose antenna is base_link -> gps_antenna.
    :param laser_in_antenna: gps_antenna -> laser.
    :returns: the laser on base_link (m, rad).
    """
    return tractor.antenna.compose(laser_in_antenna)


def load_mount(tractor_path: str, calibration_path: str) -> Tuple[TractorModel, PlanarPose]:
    """The tractor and its laser on base_link, from the two files.

    :param tractor_path: tractor.yaml.
    :param calibration_path: calibration.yaml.
    :returns: (TractorModel, base_link -> laser).
    :raises TractorConfigError: on a missing file or key.
    """
    tractor = load_tractor(tractor_path)
    return tractor, laser_on_base(tractor, load_laser_in_antenna(calibration_path))


def corners(footprint: Footprint) -> Sequence[Tuple[float, float]]:
    """The footprint's corners: front left, front right, rear right, rear left.

    :param footprint: the rectangle.
    :returns: four (x, y) points (m, base_link).
    """
    f = footprint
    return ((f.front, f.half_width), (f.front, -f.half_width),
            (-f.rear, -f.half_width), (-f.rear, f.half_width))
