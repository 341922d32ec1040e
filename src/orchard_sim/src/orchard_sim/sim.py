# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The orchard simulator, free of ROS: world + tractor + scanner + IMU + referee."""

import collections
import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from orchard_tractor import PlanarPose, TractorModel

from . import raycast
from .odometry import OdometryErrors, WheelOdometry
from .terrain import Terrain, ground_attitude
from .vehicle import Bicycle, ChassisAttitude, footprint_hits
from .world import Lane, WorldSpec, build_scene

#: A cmd_vel older than this (s, sim time) no longer drives the tractor.
CMD_TIMEOUT_S = 0.5
#: Standard gravity (m/s^2), what the IMU's accelerometer reads at rest.
GRAVITY = 9.80665
#: Steps of chassis pose kept for the beams taken during the sweep.
HISTORY_STEPS = 16


@dataclass
class ImuNoise:
    """White Gaussian noise of the simulated IMU, per sample (1-sigma).

    The defaults are a MEMS AHRS of the class fitted to tractors: roll and
    pitch to 0.2 deg, heading to 1 deg, gyro 0.002 rad/s (about 0.01 deg/s
    per sqrt(Hz) at 100 Hz), accelerometer 0.02 m/s^2.
    """
    orientation_std: float = math.radians(0.2)   #: rad, roll and pitch
    yaw_std: float = math.radians(1.0)           #: rad
    gyro_std: float = 0.002                      #: rad/s, each axis
    accel_std: float = 0.02                      #: m/s^2, each axis


@dataclass
class ImuSample:
    """One IMU reading on base_link (REP 103, REP 145).

    orientation: (x, y, z, w) of base_link in map from the measured roll,
    pitch, yaw; angular_velocity (rad/s) and linear_acceleration (m/s^2,
    the specific force: +g up at rest) in base_link; each covariance a
    row-major 3x3 diagonal of the noise's variances; truth_rpy the
    simulator's own attitude (rad) the reading was taken from.
    """
    orientation: Tuple[float, float, float, float]
    angular_velocity: Tuple[float, float, float]
    linear_acceleration: Tuple[float, float, float]
    orientation_covariance: List[float]
    angular_velocity_covariance: List[float]
    linear_acceleration_covariance: List[float]
    truth_rpy: Tuple[float, float, float]


Quaternion = Tuple[float, float, float, float]


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> Quaternion:
    """(x, y, z, w) of Rz(yaw) Ry(pitch) Rx(roll).

    :param roll: rad.
    :param pitch: rad.
    :param yaw: rad.
    :returns: the unit quaternion (x, y, z, w).
    """
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def _diag(v):
    return [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]


@dataclass
class Status:
    """Outcome flags and progress of a run: sim time (s), along-lane distance
    (m), true lateral (m) and heading (rad) errors, speed (m/s)."""
    t: float
    along_lane_m: float
    lateral_error_m: float
    heading_error_rad: float
    collision: bool
    left_lane: bool
    goal_reached: bool
    cmd_stale: bool
    speed_mps: float
    left_headland: bool = False   #: a block world's footprint left the block and its headland

    def as_dict(self) -> Dict[str, Any]:
        """JSON-ready dict of the fields (t rounded to 0.1 ms).

        :returns: {t s, along_lane_m, lateral_error_m, heading_error_rad,
            collision, left_lane, goal_reached, cmd_stale, speed_mps,
            left_headland}.
        """
        return {"t": round(self.t, 4), "along_lane_m": self.along_lane_m,
                "lateral_error_m": self.lateral_error_m,
                "heading_error_rad": self.heading_error_rad,
                "collision": self.collision, "left_lane": self.left_lane,
                "goal_reached": self.goal_reached, "cmd_stale": self.cmd_stale,
                "speed_mps": self.speed_mps, "left_headland": self.left_headland}


class Simulator:
    """Steps the tractor through the world and ray-casts scans.

    The tractor keeps the last cmd_vel for CMD_TIMEOUT_S and then brakes to a
    stop. Collision, leaving the lane and reaching the goal latch; after a
    collision the tractor is frozen where it hit.
    """

    def __init__(self, world: WorldSpec, tractor_cfg: TractorModel,
                 mount: PlanarPose, odometry: Optional[OdometryErrors] = None) -> None:
        """
        :param world: the world to drive in.
        :param tractor_cfg: the tractor's geometry and limits.
        :param mount: base_link -> laser (from orchard_tractor.laser_on_base):
            the stack's calibration; the scans are cast from it unless the
            world has a true_mount.
        :param odometry: the wheel odometry's errors (default OdometryErrors()).
        """
        self.world = world
        self.cfg = tractor_cfg
        self.mount = mount
        self.cast_mount, self.mount_tilt = cast_mount(world, tractor_cfg, mount)
        self.scene = build_scene(world)
        self.lane = Lane(world)
        self.lane_bounds = tuple(sorted(self.lane.row_n))
        c = tractor_cfg
        fp = c.footprint
        self.reach = math.hypot(max(fp.front, fp.rear), fp.half_width) + 1.0
        x, y, yaw_deg = world.start_pose
        self.tractor = Bicycle(tractor_cfg, x, y, math.radians(yaw_deg))
        self.angles = raycast.beam_angles(world.scanner.resolution_deg)
        self.rng = np.random.default_rng(world.seed + 1)
        self.imu_rng = np.random.default_rng([world.seed, 2])
        self.t = 0.0
        self.last_cmd_t = None
        self.collision = False
        self.left_lane = False
        self.goal_reached = False
        self.left_headland = False
        self.steer_cmd_t = None     # sim time of the last steering_angle command
        # wheel odometry in the odom frame, which starts where the tractor does
        self.odometry = WheelOdometry(tractor_cfg.wheelbase, odometry or OdometryErrors(),
                                      np.random.default_rng([world.seed, 3]))
        self.odom_origin = (float(x), float(y), math.radians(yaw_deg))
        self.headland_box = _headland_box(world) if world.block is not None else None
        # the 3D body: ground, chassis attitude, velocity, and a short history
        self.terrain = Terrain(world.terrain, self.lane, world.seed) \
            if world.terrain is not None else None
        self.ground = self.terrain or Terrain(None, self.lane, world.seed)
        self.chassis = ChassisAttitude(tractor_cfg.suspension)
        self.z = 0.0
        self.ground_roll = self.ground_pitch = 0.0
        if self.terrain is not None:
            self.z, self.ground_roll, self.ground_pitch = self._ground_under()
        self.chassis.settle(self.ground_roll, self.ground_pitch)
        self.velocity = (0.0, 0.0, 0.0)        # m/s, map, base_link
        self.acceleration = (0.0, 0.0, 0.0)    # m/s^2, map, base_link
        self.history = collections.deque(maxlen=HISTORY_STEPS)
        self._remember()
        self._cylinders = {}
        # weeds the footprint has reached: pressed down under the bumper and
        # the body (the scanner sits behind the bumper), no longer cast
        self.weeds_down = np.zeros(len(self.scene.clutter), dtype=bool)
        self._weeds_version = 0
        self._keep = {}
        self._press_weeds()
        self.offsets = raycast.footprint_offsets(world.scanner.beam_width_deg)
        # the sub-rays' directions in the laser frame (B, K, 3), the beam of each ray
        a = self.angles[:, None] + self.offsets[None, :]
        self._local_dirs = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=-1)
        self._beam_of_ray = np.repeat(np.arange(len(self.angles)), len(self.offsets))
        #: s between two beams of a scan (the mirror turns 360 deg in LMS_ROTATION_S)
        self.beam_dt = raycast.LMS_ROTATION_S * world.scanner.resolution_deg / 360.0

    def place(self, x: float, y: float, yaw: float) -> None:
        """Stand the tractor still at a pose, settled on the ground there.

        :param x: base_link x (m, map).
        :param y: base_link y (m, map).
        :param yaw: heading (rad, map).
        """
        tr = self.tractor
        tr.x, tr.y, tr.yaw, tr.v = float(x), float(y), float(yaw), 0.0
        if self.terrain is not None:
            self.z, self.ground_roll, self.ground_pitch = self._ground_under()
        self.chassis.settle(self.ground_roll, self.ground_pitch)
        self.velocity = self.acceleration = (0.0, 0.0, 0.0)
        self.history.clear()
        self._remember()
        self._press_weeds()

    def _ground_under(self):
        tr = self.tractor
        return ground_attitude(self.terrain, tr.x, tr.y, tr.yaw, self.cfg.wheelbase,
                               self.cfg.track_width)

    def _remember(self):
        tr = self.tractor
        self.history.append((self.t, tr.x, tr.y, self.z, self.chassis.roll, self.chassis.pitch,
                             tr.yaw))

    def _move_body(self, dt, x0, y0, z0):
        tr = self.tractor
        if self.terrain is not None:
            self.z, self.ground_roll, self.ground_pitch = self._ground_under()
            self.chassis.step(self.ground_roll, self.ground_pitch, dt)
        vel = ((tr.x - x0) / dt, (tr.y - y0) / dt, (self.z - z0) / dt)
        self.acceleration = tuple((a - b) / dt for a, b in zip(vel, self.velocity))
        self.velocity = vel
        self._remember()

    def command(self, v: float, omega: float) -> None:
        """Take a cmd_vel, received at the current sim time.

        While steering_angle commands come in (command_steering), they set
        the wheels and the twist only the speed: a twist cannot steer a standing tractor.

        :param v: speed (m/s, negative: reverse).
        :param omega: yaw rate (rad/s).
        """
        if self.steer_cmd_t is not None and self.t - self.steer_cmd_t <= CMD_TIMEOUT_S:
            self.tractor.command(v, self.tractor.steer_cmd)
        else:
            self.tractor.command_twist(v, omega)
        self.last_cmd_t = self.t

    def command_steering(self, angle: float) -> None:
        """A steering_angle command (rad, front wheels, + left) at the current sim time."""
        self.tractor.command(self.tractor.v_cmd, angle)
        self.steer_cmd_t = self.t

    def cmd_stale(self) -> bool:
        """:returns: True when no cmd_vel younger than CMD_TIMEOUT_S (s) drives the tractor."""
        return self.last_cmd_t is None or self.t - self.last_cmd_t > CMD_TIMEOUT_S

    def step(self, dt: float) -> None:
        """Advance the tractor and the referee.

        :param dt: time step (s, sim time).
        """
        if self.cmd_stale():
            self.tractor.command(0.0, self.tractor.steer_cmd)
        tr = self.tractor
        x0, y0, z0 = tr.x, tr.y, self.z
        if not self.collision:
            tr.step(dt, self.ground_roll)
            self.odometry.step(tr.v, tr.steer, dt, tr.yaw_rate)
        self.t += dt
        self._move_body(dt, x0, y0, z0)
        self._press_weeds()
        self._referee()

    def _press_weeds(self):
        # The weeds the footprint touches now stay down.
        clutter = self.scene.clutter
        if not len(clutter):
            return
        tr = self.tractor
        near = np.flatnonzero((np.abs(clutter[:, 0] - tr.x) < self.reach)
                              & (np.abs(clutter[:, 1] - tr.y) < self.reach)
                              & ~self.weeds_down)
        if not len(near):
            return
        hit = near[footprint_hits(self.cfg, tr.x, tr.y, tr.yaw, clutter[near])]
        if len(hit):
            self.weeds_down[hit] = True
            self._weeds_version += 1
            self._keep.clear()
            self._cylinders.clear()

    def _standing(self, n: int) -> Optional[np.ndarray]:
        """Which of the n circles of scene.visible_circles() still stand (None: all)."""
        if not self._weeds_version:
            return None
        if n not in self._keep:
            keep = np.ones(n, dtype=bool)
            first = len(self.scene.trunks) + len(self.scene.canopies)
            keep[first:first + len(self.weeds_down)] = ~self.weeds_down
            self._keep[n] = keep
        return self._keep[n]

    def visible_circles(self) -> np.ndarray:
        """The circles the scanner can see now: the scene's, less the pressed weeds.

        :returns: (N, 3) x, y, r (m, map).
        """
        c = self.scene.visible_circles(self.t)
        keep = self._standing(len(c))
        return c if keep is None else c[keep]

    def _referee(self):
        tr = self.tractor
        solid = self.scene.solid_circles(self.t)
        # Only circles within reach of the footprint need the exact test.
        near = solid[(np.abs(solid[:, 0] - tr.x) < self.reach)
                     & (np.abs(solid[:, 1] - tr.y) < self.reach)]
        if len(near) and footprint_hits(self.cfg, tr.x, tr.y, tr.yaw, near).any():
            self.collision = True
        lane = self.lane
        if self.headland_box is not None:
            # a block: the footprint stays within the rows' extent and the headland
            (ux, uy), (a_lo, a_hi), (c_lo, c_hi) = self.headland_box
            for cx, cy in tr.footprint():
                a, c = ux * cx + uy * cy, -uy * cx + ux * cy
                if not (a_lo <= a <= a_hi and c_lo <= c <= c_hi):
                    self.left_headland = True
            return
        if len(self.world.rows) >= 2:
            ox, oy = lane.origin
            nx, ny = lane.nrm
            lo, hi = self.lane_bounds
            for cx, cy in tr.footprint():
                n = (cx - ox) * nx + (cy - oy) * ny
                if n <= lo or n >= hi:
                    self.left_lane = True
        s = (tr.x - lane.origin[0]) * lane.u[0] + (tr.y - lane.origin[1]) * lane.u[1]
        if s >= self.world.goal_along_lane:
            self.goal_reached = True

    def scan(self) -> np.ndarray:
        """One scan from the current pose.

        One scan from the current pose (the planar ray-cast when the world
        needs no 3D one, see WorldSpec.needs_3d).

        :returns: (B,) ranges (m), +inf = no return, NaN = unreadable obstacle
            or a dropout.
        """
        if self.world.needs_3d:
            r = self._scan3d()
        else:
            r = self._scan2d()
        return raycast.dropouts(r, self.world.scanner.dropout_prob, self.rng)

    def _scan2d(self):
        tr = self.tractor
        ox, oy, oyaw = raycast.scan_origin(tr.x, tr.y, tr.yaw, self.cast_mount)
        max_range = self.world.scanner.max_range
        clean = raycast.cast(ox, oy, oyaw, self.angles, self.visible_circles(), max_range)
        r = raycast.add_noise(clean, self.world.scanner.noise_std, self.rng)
        unreadable = self.scene.unreadable_circles(self.t)
        if len(unreadable):
            # a beam whose first hit is an unreadable obstacle has no range
            ru = raycast.cast(ox, oy, oyaw, self.angles, unreadable, max_range)
            r[np.isfinite(ru) & (ru <= clean + 1e-9)] = np.nan
        return r

    def beam_poses(self) -> Tuple[np.ndarray, np.ndarray]:
        """The laser's 3D pose for each beam of a scan taken now.

        With ``beam_timing: instant`` every beam is taken now; with
        ``sweep`` beam i is taken at t - (B - 1 - i) * beam_dt, the sweep
        ending now (right to left, as the LMS turns), from the chassis pose
        then (linear between steps).

        :returns: (origins (n, 3) m map, rotations (n, 3, 3) laser -> map),
            n = 1 (instant) or B (sweep).
        """
        hist = np.array(self.history)
        if self.world.scanner.beam_timing == "sweep":
            n = len(self.angles)
            times = self.t - (n - 1 - np.arange(n)) * self.beam_dt
            yaw = np.unwrap(hist[:, 6])
            st = [np.interp(times, hist[:, 0], hist[:, i]) for i in range(1, 6)]
            st.append(np.interp(times, hist[:, 0], yaw))
        else:
            st = [hist[-1:, i] for i in range(1, 7)]
        x, y, z, roll, pitch, yaw = st
        rot = raycast.rpy_matrices(roll, pitch, yaw)
        m = self.cast_mount
        mount_xyz = np.array([m.x, m.y, m.z])
        origins = np.column_stack([x, y, z]) + rot @ mount_xyz
        mr, mp = self.mount_tilt
        rot_mount = raycast.rpy_matrices(np.array([mr]), np.array([mp]), np.array([m.yaw]))[0]
        return origins, rot @ rot_mount

    def _absolute_cylinders(self):
        cyl, porous, unreadable = self.scene.visible_cylinders(self.t)
        key = len(cyl)
        if key not in self._cylinders:
            keep = self._standing(len(cyl))
            if keep is not None:
                cyl, porous, unreadable = cyl[keep], porous[keep], unreadable[keep]
            out = cyl.copy()
            base = self.ground.height(cyl[:, 0], cyl[:, 1])
            out[:, 3] += base
            out[:, 4] += base
            self._cylinders[key] = (out, porous, unreadable)
        return self._cylinders[key]

    def _scan3d(self):
        sc = self.world.scanner
        origins, rot = self.beam_poses()
        n_beams, k = len(self.angles), len(self.offsets)
        local = self._local_dirs
        if len(rot) == 1:
            dirs = local @ rot[0].T
            org = np.broadcast_to(origins[0], dirs.shape)
        else:
            dirs = np.einsum("bij,bkj->bki", rot, local)
            org = np.broadcast_to(origins[:, None, :], dirs.shape)
        dirs = dirs.reshape(-1, 3)
        org = np.ascontiguousarray(org.reshape(-1, 3))
        cyl, porous, unread = self._absolute_cylinders()
        t, which = raycast.cast_rays(org, dirs, cyl, sc.max_range, porous, sc.foliage_porosity,
                                     self._beam_of_ray, self.rng)
        if k == 1:
            tg = self.ground.first_hit(org, dirs, np.minimum(t, sc.max_range))
        else:
            # The ground is met by the beam's axis for its whole footprint (a
            # few tenths of a degree wide, the ground smooth across it),
            # searched as far as any of its sub-rays reaches.
            axis = (np.arange(n_beams) * k + k // 2)
            reach = np.minimum(t, sc.max_range).reshape(n_beams, k).max(axis=1)
            tg = np.repeat(self.ground.first_hit(org[axis], dirs[axis], reach), k)
        on_ground = tg < t
        t = np.where(on_ground, tg, t)
        dazzled = (which >= 0) & ~on_ground & unread[np.maximum(which, 0)]
        clean = raycast.footprint_ranges(t.reshape(n_beams, k), dazzled.reshape(n_beams, k))
        clean[clean > sc.max_range] = np.inf
        return raycast.add_noise(clean, sc.noise_std, self.rng)

    def attitude(self) -> Tuple[float, float, float]:
        """:returns: (roll, pitch, yaw) of the chassis (rad, REP 103: pitch positive nose down)."""
        return self.chassis.roll, self.chassis.pitch, self.tractor.yaw

    def imu(self, noise: Optional[ImuNoise] = None) -> ImuSample:
        """An IMU reading on base_link now.

        An IMU reading on base_link now, with white noise drawn from the
        IMU's own generator (the scans' draws are not disturbed).

        Angular velocity: the body rates of the chassis' Euler rates (roll
        and pitch rates of the suspension, the bicycle's yaw rate);
        acceleration: base_link's acceleration in map (finite differences
        over the step) less gravity, turned into base_link.

        :param noise: the noise model; None: ImuNoise() defaults.
        :returns: the ImuSample.
        """
        nz = noise or ImuNoise()
        roll, pitch, yaw = self.attitude()
        dr, dp, dy = self.chassis.roll_rate, self.chassis.pitch_rate, self.tractor.yaw_rate
        sr, cr = math.sin(roll), math.cos(roll)
        sp, cp = math.sin(pitch), math.cos(pitch)
        w = np.array([dr - sp * dy, cr * dp + sr * cp * dy, -sr * dp + cr * cp * dy])
        rot = raycast.rpy_matrices(np.array([roll]), np.array([pitch]), np.array([yaw]))[0]
        ax, ay, az = self.acceleration
        f = rot.T @ np.array([ax, ay, az + GRAVITY])
        rng = self.imu_rng
        e = rng.normal(0.0, 1.0, 9)
        q = quaternion_from_rpy(roll + nz.orientation_std * e[0], pitch + nz.orientation_std * e[1],
                                yaw + nz.yaw_std * e[2])
        w = w + nz.gyro_std * e[3:6]
        f = f + nz.accel_std * e[6:9]
        ocov = _diag(nz.orientation_std ** 2)
        ocov[8] = nz.yaw_std ** 2
        return ImuSample(orientation=q, angular_velocity=tuple(float(v) for v in w),
                         linear_acceleration=tuple(float(v) for v in f),
                         orientation_covariance=ocov,
                         angular_velocity_covariance=_diag(nz.gyro_std ** 2),
                         linear_acceleration_covariance=_diag(nz.accel_std ** 2),
                         truth_rpy=(roll, pitch, yaw))

    def truth(self) -> Tuple[float, float, float]:
        """:returns: (lateral_error m, heading_error rad, along_lane m) of base_link now."""
        tr = self.tractor
        return self.lane.truth(tr.x, tr.y, tr.yaw)

    def status(self) -> Status:
        """:returns: the current Status."""
        lat, head, s = self.truth()
        return Status(t=self.t, along_lane_m=float(s), lateral_error_m=float(lat),
                      heading_error_rad=float(head), collision=self.collision,
                      left_lane=self.left_lane, goal_reached=self.goal_reached,
                      cmd_stale=self.cmd_stale(), speed_mps=self.tractor.v,
                      left_headland=self.left_headland)

    def odom_pose(self) -> Tuple[float, float, float]:
        """(x m, y m, yaw rad) of base_link in the odom frame, as the wheels tell it."""
        return self.odometry.pose

    def map_to_odom(self) -> Tuple[float, float, float]:
        """The odom frame in the map (x m, y m, yaw rad).

        The odom frame in the map (x m, y m, yaw rad): the truth composed with
        the inverse of the odometry, so that map -> odom -> base_link is the truth."""
        tr = self.tractor
        ox, oy, oyaw = self.odometry.pose
        yaw = tr.yaw - oyaw
        c, s = math.cos(yaw), math.sin(yaw)
        return tr.x - (c * ox - s * oy), tr.y - (s * ox + c * oy), yaw


def _headland_box(world: WorldSpec):
    """A block world's area: (the block's +x unit vector, (along lo, hi),
    (across lo, hi)) in m: the rows' extent grown by the headland on every side."""
    b = world.block
    ux, uy = b.direction
    h = b.headland_m
    along = [ux * p[0] + uy * p[1] for r in world.rows for p in (r.start, r.end)]
    across = [-uy * p[0] + ux * p[1] for r in world.rows for p in (r.start, r.end)]
    return (ux, uy), (min(along) - h, max(along) + h), (min(across) - h, max(across) + h)


def cast_mount(world: WorldSpec, tractor: TractorModel,
               mount: PlanarPose) -> Tuple[PlanarPose, Tuple[float, float]]:
    """Where the scans are cast from.

    Where the scans are cast from: the world's true_mount on the antenna,
    else the stack's mount.

    :param world: the world (true_mount: the laser in gps_antenna).
    :param tractor: the tractor (its antenna on base_link).
    :param mount: base_link -> laser from calibration.yaml.
    :returns: (base_link -> laser as cast (m, rad), (roll, pitch) of the laser
        on its mount (rad)).
    """
    tm = world.true_mount
    if tm is None:
        return mount, (0.0, 0.0)
    # the calibration's z (in the antenna) unless the world gives its own
    z = tm.z if tm.z is not None else mount.z - tractor.antenna.z
    laser = tractor.antenna.compose(PlanarPose(tm.x, tm.y, z, math.radians(tm.yaw_deg)))
    return laser, (math.radians(tm.roll_deg), math.radians(tm.pitch_deg))
