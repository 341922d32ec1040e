"""The simulated tractor: configuration, laser mount and kinematic bicycle.

base_link is the rear-axle centre on the ground (REP 103 axes). The bicycle
model steers the front axle a wheelbase ahead; the steering actuator follows
its command with a first-order lag and a slew-rate limit, both from
``config/tractor.yaml``.
"""

import math
from dataclasses import dataclass

import numpy as np
import yaml


class ConfigError(ValueError):
    """A tractor or calibration file that cannot be used; names the key."""


@dataclass
class TractorConfig:
    """Geometry and actuator limits (SI units, angles in rad)."""
    wheelbase: float
    track_width: float
    max_steering_angle: float
    max_steering_rate: float
    steering_lag_s: float
    max_speed: float
    max_decel: float
    max_accel: float
    front: float
    rear: float
    half_width: float
    antenna: tuple  # (x, y, z) of gps_antenna on base_link, m


def _get(d, path):
    cur = d
    for part in path.split("."):
        if not isinstance(cur, dict) or part not in cur:
            raise ConfigError("%s: required key is missing" % path)
        cur = cur[part]
    if isinstance(cur, bool) or not isinstance(cur, (int, float)):
        raise ConfigError("%s: must be a number, got %r" % (path, cur))
    return float(cur)


def _positive(d, path):
    v = _get(d, path)
    if not v > 0.0:
        raise ConfigError("%s: must be > 0, got %g" % (path, v))
    return v


def _read_yaml(path):
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise ConfigError("%s: cannot read: %s" % (path, e.strerror))
    except yaml.YAMLError as e:
        raise ConfigError("%s: not valid YAML: %s" % (path, e))
    if not isinstance(data, dict):
        raise ConfigError("%s: must be a mapping" % path)
    return data


def parse_tractor(data):
    """Tractor configuration from the parsed tractor.yaml mapping."""
    t = "tractor."
    wheelbase = _positive(data, t + "wheelbase")
    lag = _get(data, t + "steering_lag_s")
    if lag < 0.0:
        raise ConfigError("tractor.steering_lag_s: must be >= 0, got %g" % lag)
    tr = data.get("tractor", {})
    max_accel = tr.get("max_accel", tr.get("max_decel", 1.0)) if isinstance(tr, dict) else 1.0
    if isinstance(max_accel, bool) or not isinstance(max_accel, (int, float)) or max_accel <= 0:
        raise ConfigError("tractor.max_accel: must be > 0, got %r" % (max_accel,))
    return TractorConfig(
        wheelbase=wheelbase,
        track_width=_positive(data, t + "track_width"),
        max_steering_angle=math.radians(_positive(data, t + "max_steering_angle_deg")),
        max_steering_rate=math.radians(_positive(data, t + "max_steering_rate_deg_s")),
        steering_lag_s=lag,
        max_speed=_positive(data, t + "max_speed"),
        max_decel=_positive(data, t + "max_decel"),
        max_accel=float(max_accel),
        front=_positive(data, t + "footprint.front"),
        rear=_get(data, t + "footprint.rear"),
        half_width=_positive(data, t + "footprint.half_width"),
        antenna=(_get(data, "gps_antenna.x"), _get(data, "gps_antenna.y"),
                 _get(data, "gps_antenna.z")))


def load_tractor(path):
    """Read config/tractor.yaml. @raise ConfigError naming the key."""
    return parse_tractor(_read_yaml(path))


@dataclass
class Mount:
    """Pose of the laser on base_link: x, y, z (m), yaw (rad)."""
    x: float
    y: float
    z: float
    yaw: float


def laser_mount(tractor, calibration):
    """Compose base_link->gps_antenna (tractor) with gps_antenna->laser.

    The antenna frame has base_link's orientation, so the composition is a
    translation plus the calibrated yaw.

    @param tractor: TractorConfig. @param calibration: parsed
        calibration.yaml mapping (``laser_in_antenna: {x, y, z, yaw_deg}``).
    @return: Mount of the laser in base_link.
    """
    p = "laser_in_antenna."
    ax, ay, az = tractor.antenna
    return Mount(x=ax + _get(calibration, p + "x"), y=ay + _get(calibration, p + "y"),
                 z=az + _get(calibration, p + "z"),
                 yaw=math.radians(_get(calibration, p + "yaw_deg")))


def load_mount(tractor, calibration_path):
    """laser_mount() from a calibration.yaml file."""
    return laser_mount(tractor, _read_yaml(calibration_path))


def _clamp(v, lo, hi):
    # Scalar clip: np.clip costs ~100x more on Python floats.
    return lo if v < lo else hi if v > hi else v


def steering_from_twist(v, omega, wheelbase, max_angle):
    """Front-wheel angle (rad) that turns at omega (rad/s) when driving at v (m/s).

    atan(omega * L / v), clamped to +-max_angle. At standstill the curvature
    is undefined; the wheels are then held straight.
    """
    if abs(v) < 1e-3:
        return 0.0
    return _clamp(math.atan(omega * wheelbase / v), -max_angle, max_angle)


class Bicycle:
    """Kinematic bicycle on base_link with a lagged, rate-limited steering.

    State: x, y (m, map), yaw (rad), v (m/s), steer (rad, front wheel).
    """

    def __init__(self, config, x=0.0, y=0.0, yaw=0.0):
        self.cfg = config
        self.x, self.y, self.yaw = float(x), float(y), float(yaw)
        self.v = 0.0
        self.steer = 0.0
        self.v_cmd = 0.0
        self.steer_cmd = 0.0

    def command(self, v, steer):
        """Set the commanded speed (m/s) and front-wheel angle (rad); both clamped."""
        self.v_cmd = _clamp(float(v), -self.cfg.max_speed, self.cfg.max_speed)
        self.steer_cmd = _clamp(float(steer), -self.cfg.max_steering_angle,
                                self.cfg.max_steering_angle)

    def command_twist(self, v, omega):
        """Set the command from a cmd_vel twist: v (m/s), omega (rad/s)."""
        self.command(v, steering_from_twist(v, omega, self.cfg.wheelbase,
                                            self.cfg.max_steering_angle))

    def step(self, dt):
        """Advance dt seconds."""
        c = self.cfg
        # Steering actuator: first-order lag towards the command, slew-limited.
        if c.steering_lag_s > 0.0:
            rate = (self.steer_cmd - self.steer) / max(c.steering_lag_s, dt)
        else:
            rate = (self.steer_cmd - self.steer) / dt
        rate = _clamp(rate, -c.max_steering_rate, c.max_steering_rate)
        self.steer = _clamp(self.steer + rate * dt, -c.max_steering_angle,
                            c.max_steering_angle)
        # Speed: accelerate / brake towards the command within the limits.
        dv = self.v_cmd - self.v
        braking = abs(self.v_cmd) < abs(self.v) or self.v_cmd * self.v < 0.0
        limit = (c.max_decel if braking else c.max_accel) * dt
        v0 = self.v
        self.v += _clamp(dv, -limit, limit)
        v = 0.5 * (v0 + self.v)
        # Exact integration along the arc of constant curvature over dt.
        kappa = math.tan(self.steer) / c.wheelbase
        ds = v * dt
        dyaw = ds * kappa
        if abs(dyaw) < 1e-9:
            self.x += ds * math.cos(self.yaw)
            self.y += ds * math.sin(self.yaw)
        else:
            r = 1.0 / kappa
            self.x += r * (math.sin(self.yaw + dyaw) - math.sin(self.yaw))
            self.y -= r * (math.cos(self.yaw + dyaw) - math.cos(self.yaw))
        self.yaw = math.atan2(math.sin(self.yaw + dyaw), math.cos(self.yaw + dyaw))

    @property
    def yaw_rate(self):
        """Current yaw rate (rad/s)."""
        return self.v * math.tan(self.steer) / self.cfg.wheelbase

    def footprint(self):
        """Corners [(x, y)] * 4 of the footprint rectangle in the map (m)."""
        c = self.cfg
        cy, sy = math.cos(self.yaw), math.sin(self.yaw)
        return [(self.x + cy * fx - sy * fy, self.y + sy * fx + cy * fy)
                for fx, fy in ((c.front, c.half_width), (c.front, -c.half_width),
                               (-c.rear, -c.half_width), (-c.rear, c.half_width))]


def footprint_hits(cfg, x, y, yaw, circles):
    """Which circles (N, 3: x, y, r in the map) touch the footprint rectangle.

    @return: boolean array (N,).
    """
    if len(circles) == 0:
        return np.zeros(0, dtype=bool)
    cy, sy = math.cos(yaw), math.sin(yaw)
    dx = circles[:, 0] - x
    dy = circles[:, 1] - y
    lx = cy * dx + sy * dy
    ly = -sy * dx + cy * dy
    # Closest point of the rectangle to each centre.
    qx = np.clip(lx, -cfg.rear, cfg.front)
    qy = np.clip(ly, -cfg.half_width, cfg.half_width)
    return (lx - qx) ** 2 + (ly - qy) ** 2 <= circles[:, 2] ** 2
