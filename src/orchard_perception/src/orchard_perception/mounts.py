"""Sensor mounts on the tractor: the static transforms base_link -> gps_antenna -> laser.

ROS-free (PyYAML only). The antenna has no orientation of its own: the
gps_antenna frame is base_link's axes moved to the antenna's phase centre, which
is also how the wall calibration defines it (its heading is the vehicle's). The
laser's pose in gps_antenna comes from the calibration file; composing the two
gives base_link -> laser.

Files (REP 103, metres, degrees):

* tractor config: ``gps_antenna: {x, y, z}`` (on base_link)
* calibration: ``laser_in_antenna: {x, y, z, yaw_deg}`` (in gps_antenna)
"""

import math
from dataclasses import dataclass
from typing import Tuple


class MountConfigError(ValueError):
    """A mount file is missing, unreadable, or lacks a key."""


@dataclass
class PlanarPose:
    """A translation (m) and a rotation about z (rad) of a child frame in its parent."""

    x: float
    y: float
    z: float
    yaw: float = 0.0

    def quaternion(self) -> Tuple[float, float, float, float]:
        """(x, y, z, w) of the rotation about z."""
        return (0.0, 0.0, math.sin(self.yaw / 2.0), math.cos(self.yaw / 2.0))

    def compose(self, child: "PlanarPose") -> "PlanarPose":
        """Pose of child's frame in this pose's parent (self * child)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        yaw = math.atan2(math.sin(self.yaw + child.yaw), math.cos(self.yaw + child.yaw))
        return PlanarPose(self.x + c * child.x - s * child.y,
                          self.y + s * child.x + c * child.y,
                          self.z + child.z, yaw)


def load_yaml(path: str) -> dict:
    """Read a YAML mapping from path; MountConfigError naming the file on any failure."""
    import yaml
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except OSError as err:
        raise MountConfigError("cannot read %s: %s" % (path, err.strerror or err)) from err
    except yaml.YAMLError as err:
        first = str(err).splitlines()[0] if str(err) else "syntax error"
        raise MountConfigError("%s: not valid YAML (%s)" % (path, first)) from err
    if not isinstance(data, dict):
        raise MountConfigError("%s: expected a YAML mapping at the top level" % path)
    return data


def _numbers(data: dict, key: str, fields, source: str):
    """data[key][f] for each field, as finite floats."""
    entry = data.get(key)
    if not isinstance(entry, dict):
        raise MountConfigError("%s: missing key '%s' (a mapping with %s)"
                               % (source, key, ", ".join(fields)))
    values = []
    for name in fields:
        if name not in entry:
            raise MountConfigError("%s: missing key '%s.%s'" % (source, key, name))
        value = entry[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise MountConfigError("%s: '%s.%s' is %r, expected a finite number"
                                   % (source, key, name, value))
        values.append(float(value))
    return values


def antenna_on_base(tractor: dict, source: str = "tractor config") -> PlanarPose:
    """base_link -> gps_antenna from the tractor config's ``gps_antenna: {x, y, z}``."""
    x, y, z = _numbers(tractor, "gps_antenna", ("x", "y", "z"), source)
    return PlanarPose(x, y, z, 0.0)


def laser_in_antenna(calibration: dict, source: str = "calibration") -> PlanarPose:
    """gps_antenna -> laser from the calibration's ``laser_in_antenna: {x, y, z, yaw_deg}``."""
    x, y, z, yaw_deg = _numbers(calibration, "laser_in_antenna",
                                ("x", "y", "z", "yaw_deg"), source)
    return PlanarPose(x, y, z, math.radians(yaw_deg))


def mount_transforms(tractor_path: str, calibration_path: str):
    """Both static transforms from the two files.

    @param tractor_path tractor config (gps_antenna on base_link)
    @param calibration_path calibration result (laser_in_antenna)
    @return (base_link -> gps_antenna, base_link -> laser) as PlanarPose
    @raise MountConfigError on a missing file or key
    """
    antenna = antenna_on_base(load_yaml(tractor_path), tractor_path)
    laser = laser_in_antenna(load_yaml(calibration_path), calibration_path)
    return antenna, antenna.compose(laser)
