# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""ROS wrapper of the orchard simulator (node ``orchard_sim``)."""

import json
import math
import sys
import threading
import time

import diagnostic_updater
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, LaserScan
from std_msgs.msg import Float64, String

from .odometry import OdometryErrors
from .sim import ImuNoise, Simulator
from orchard_control.params import ParamError, as_float
from orchard_tractor import (TractorConfigError, laser_on_base, load_laser_in_antenna,
                             load_tractor)
from .world import WorldError, load_world

#: Sim time (s) of the first step: keeps "now - duration" arithmetic of the
#: other nodes away from negative times.
CLOCK_START_S = 100.0
#: Rotation period of an LMS 2xx mirror (s).
LMS_ROTATION_S = 1.0 / 75.0
#: The odometry's numeric error parameters (``~odom_NAME``, OdometryErrors.NAME).
_ODOM_NUMBERS = ("scale_error_std", "slip", "steering_bias_std_deg", "steering_noise_deg",
                 "speed_noise_mps", "gyro_bias_std_dps", "gyro_noise_dps")
_IMU, _ODOM = ImuNoise(), OdometryErrors()
#: The node's defaults (the README's table is checked against them): the
#: IMU's noise and the odometry's errors are their models' own defaults.
DEFAULTS = {
    "time_scale": 1.0, "scan_rate": 75.0, "step": 0.005, "truth_rate": 50.0,
    "max_clock_rate": 200.0, "max_wall_scan_rate": 150.0,
    "frame_id": "laser", "map_frame": "map", "odom_frame": "odom", "base_frame": "base_link",
    "survey_topic": "",
    "imu_rate": 100.0, "imu_frame_id": "base_link",
    "imu_orientation_noise_deg": math.degrees(_IMU.orientation_std),
    "imu_yaw_noise_deg": math.degrees(_IMU.yaw_std),
    "imu_gyro_noise": _IMU.gyro_std, "imu_accel_noise": _IMU.accel_std,
    "odom_yaw_from": _ODOM.yaw_from,
}
DEFAULTS.update(("odom_" + name, getattr(_ODOM, name)) for name in _ODOM_NUMBERS)


def _required_path(name):
    """The file path in the private parameter name; ValueError when unset."""
    value = rospy.get_param("~" + name, "")
    if not isinstance(value, str) or not value:
        raise ValueError("~%s: required (a file path), got %r" % (name, value))
    return value


def _quat_z(yaw):
    return 0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)


class SimNode:
    """Owns the Simulator, its parameters, publishers and the clock loop.

    :raises ValueError: ``~name: problem`` for the first bad parameter.
    """

    def __init__(self) -> None:
        world_path = _required_path("world")
        tractor_path = _required_path("tractor_config")
        calib_path = _required_path("calibration")

        def number(name, lo, hi=None, lo_open=True):
            try:
                return as_float(name, rospy.get_param("~" + name, DEFAULTS[name]), lo, hi, lo_open)
            except ParamError as e:
                raise ValueError(str(e).split("parameter ", 1)[1])

        self.time_scale = number("time_scale", 0.0)
        self.scan_rate = number("scan_rate", 0.0)
        self.dt = number("step", 0.0, 0.05)
        self.truth_rate = number("truth_rate", 0.0)
        self.max_clock_rate = number("max_clock_rate", 0.0)
        self.max_wall_scan_rate = number("max_wall_scan_rate", 0.0)
        # the frames are parameters so that two tractors can share one tf tree
        # (each stack's frames carry its prefix)
        for name in ("frame_id", "map_frame", "odom_frame", "base_frame"):
            value = rospy.get_param("~" + name, DEFAULTS[name])
            if not isinstance(value, str) or not value:
                raise ValueError("~%s: must be a non-empty frame name, got %r" % (name, value))
            setattr(self, name, value)
        self.publish_clock = bool(rospy.get_param("~publish_clock",
                                                  rospy.get_param("/use_sim_time", False)))
        try:
            world = load_world(world_path)
        except WorldError as e:
            raise ValueError("~world: %s" % e)
        try:
            cfg = load_tractor(tractor_path)
        except TractorConfigError as e:
            raise ValueError("~tractor_config: %s" % e)
        try:
            mount = laser_on_base(cfg, load_laser_in_antenna(calib_path))
        except TractorConfigError as e:
            raise ValueError("~calibration: %s" % e)
        try:
            odometry = OdometryErrors(
                yaw_from=str(rospy.get_param("~odom_yaw_from", DEFAULTS["odom_yaw_from"])),
                **{name: number("odom_" + name, 0.0, lo_open=False) for name in _ODOM_NUMBERS})
        except ValueError as e:
            msg = str(e)
            raise ValueError("~odom_%s" % msg if not msg.startswith("~") else msg)
        self.sim = Simulator(world, cfg, mount, odometry)
        self.res = math.radians(world.scanner.resolution_deg)
        self.max_range = world.scanner.max_range
        self.lock = threading.Lock()
        self.pending_cmd = None
        self.cmd_count = 0
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10) \
            if self.publish_clock else None
        self.scan_pub = rospy.Publisher("sim/scan", LaserScan, queue_size=5)
        self.truth_pub = rospy.Publisher("sim/ground_truth", Odometry, queue_size=20)
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=20)
        # standing in for an RTK-GPS: the truth as a surveyed pose, for recordings
        survey = rospy.get_param("~survey_topic", DEFAULTS["survey_topic"])
        if not isinstance(survey, str):
            raise ValueError("~survey_topic: must be a topic name, got %r" % (survey,))
        self.survey_pub = rospy.Publisher(survey, Odometry, queue_size=20) if survey else None
        self.status_pub = rospy.Publisher("sim/status", String, queue_size=5, latch=True)
        self._init_imu(number)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.cmd_sub = rospy.Subscriber("cmd_vel", Twist, self._cmd_cb, queue_size=5)
        self.pending_steer = None
        self.steer_sub = rospy.Subscriber("steering_angle", Float64, self._steer_cb, queue_size=5)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("orchard_sim")
        self.updater.add("run", self._diag_run)
        self.wall_late_s = 0.0
        rospy.loginfo("orchard_sim: world %s, %d trunks, time_scale %.2f, scans %.1f Hz",
                      world_path, len(self.sim.scene.trunks), self.time_scale, self.scan_rate)

    def _init_imu(self, number):
        """imu/data: its rate, frame and noise model from the parameters."""
        self.imu_rate = number("imu_rate", 0.0)
        if self.imu_rate * self.dt > 1.0 + 1e-9:     # one reading per step at most
            raise ValueError("~imu_rate: must be <= 1 / ~step (%g Hz), got %g"
                             % (1.0 / self.dt, self.imu_rate))
        self.imu_frame_id = rospy.get_param("~imu_frame_id", DEFAULTS["imu_frame_id"])
        if not isinstance(self.imu_frame_id, str) or not self.imu_frame_id:
            raise ValueError("~imu_frame_id: must be a non-empty frame name, got %r"
                             % (self.imu_frame_id,))
        self.imu_noise = ImuNoise(
            orientation_std=math.radians(number("imu_orientation_noise_deg", 0.0, 10.0, False)),
            yaw_std=math.radians(number("imu_yaw_noise_deg", 0.0, 30.0, False)),
            gyro_std=number("imu_gyro_noise", 0.0, 1.0, False),
            accel_std=number("imu_accel_noise", 0.0, 10.0, False))
        self.imu_pub = rospy.Publisher("imu/data", Imu, queue_size=20)
        self.imu_msg = Imu()
        self.imu_msg.header.frame_id = self.imu_frame_id
        self.next_imu = 0.0

    def _publish_imu(self, stamp):
        m = self.sim.imu(self.imu_noise)
        msg = self.imu_msg
        msg.header.stamp = stamp
        o = msg.orientation
        o.x, o.y, o.z, o.w = m.orientation
        w = msg.angular_velocity
        w.x, w.y, w.z = m.angular_velocity
        a = msg.linear_acceleration
        a.x, a.y, a.z = m.linear_acceleration
        msg.orientation_covariance = m.orientation_covariance
        msg.angular_velocity_covariance = m.angular_velocity_covariance
        msg.linear_acceleration_covariance = m.linear_acceleration_covariance
        self.imu_pub.publish(msg)

    def _cmd_cb(self, msg):
        with self.lock:
            self.pending_cmd = (msg.linear.x, msg.angular.z)
            self.cmd_count += 1

    def _steer_cb(self, msg):
        with self.lock:
            self.pending_steer = msg.data

    def _diag_run(self, stat):
        s = self.sim.status()
        if s.collision:
            stat.summary(DiagnosticStatus.ERROR, "collision")
        elif s.left_lane:
            stat.summary(DiagnosticStatus.ERROR, "left the lane")
        elif self.wall_late_s > 0.5:
            stat.summary(DiagnosticStatus.WARN, "sim falls behind wall clock (%.2f s)"
                         % self.wall_late_s)
        elif s.goal_reached:
            stat.summary(DiagnosticStatus.OK, "goal reached")
        else:
            stat.summary(DiagnosticStatus.OK, "running")
        stat.add("along_lane_m", "%.3f" % s.along_lane_m)
        stat.add("cmd_vel received", str(self.cmd_count))
        stat.add("time_scale", "%.2f" % self.time_scale)
        return stat

    def _stamp(self):
        if self.publish_clock:
            return rospy.Time.from_sec(CLOCK_START_S + self.sim.t)
        return rospy.Time.now()

    def _publish_scan(self, stamp):
        msg = LaserScan()
        msg.header.stamp = stamp
        msg.header.frame_id = self.frame_id
        msg.angle_min = -0.5 * math.pi
        msg.angle_max = 0.5 * math.pi
        msg.angle_increment = self.res
        msg.time_increment = LMS_ROTATION_S * self.res / (2.0 * math.pi)
        msg.scan_time = 1.0 / self.scan_rate
        msg.range_min = 0.0
        msg.range_max = self.max_range
        msg.ranges = self.sim.scan().tolist()
        self.scan_pub.publish(msg)

    def _publish_truth(self, stamp):
        tr = self.sim.tractor
        qx, qy, qz, qw = _quat_z(tr.yaw)
        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = self.map_frame
        odom.child_frame_id = self.base_frame
        p = odom.pose.pose
        p.position.x, p.position.y = tr.x, tr.y
        p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = qx, qy, qz, qw
        odom.twist.twist.linear.x = tr.v
        odom.twist.twist.angular.z = tr.yaw_rate
        self.truth_pub.publish(odom)
        if self.survey_pub is not None:
            self.survey_pub.publish(odom)
        # REP 105: map -> odom (the truth against the drifting odometry) and
        # odom -> base_link (the wheel odometry)
        ox, oy, oyaw = self.sim.odom_pose()
        w = self.sim.odometry
        wheel = Odometry()
        wheel.header.stamp = stamp
        wheel.header.frame_id = self.odom_frame
        wheel.child_frame_id = self.base_frame
        q = wheel.pose.pose
        q.position.x, q.position.y = ox, oy
        o = q.orientation
        o.x, o.y, o.z, o.w = _quat_z(oyaw)
        cov = [0.0] * 36
        cov[0] = cov[7] = w.var_xy
        cov[35] = w.var_yaw
        cov[14] = cov[21] = cov[28] = 1e6       # z, roll, pitch: not measured
        wheel.pose.covariance = cov
        wheel.twist.twist.linear.x = w.v
        wheel.twist.twist.angular.z = w.yaw_rate
        tcov = [0.0] * 36
        tcov[0] = w.e.speed_noise_mps ** 2 + (w.e.scale_error_std * w.v) ** 2
        tcov[35] = (math.radians(w.e.steering_bias_std_deg) * abs(w.v) / w.wheelbase) ** 2
        wheel.twist.covariance = tcov
        self.odom_pub.publish(wheel)
        mx, my, myaw = self.sim.map_to_odom()
        for parent, child, (x, y, yaw) in ((self.map_frame, self.odom_frame, (mx, my, myaw)),
                                           (self.odom_frame, self.base_frame, (ox, oy, oyaw))):
            t = TransformStamped()
            t.header.stamp = stamp
            t.header.frame_id = parent
            t.child_frame_id = child
            t.transform.translation.x, t.transform.translation.y = x, y
            r = t.transform.rotation
            r.x, r.y, r.z, r.w = _quat_z(yaw)
            self.tf_pub.sendTransform(t)

    def _publish_status(self):
        d = self.sim.status().as_dict()
        d["stamp"] = self._stamp().to_sec()
        self.status_pub.publish(String(data=json.dumps(d)))

    def spin(self) -> None:
        """Run the clock loop until shutdown, time_scale sim seconds per wall second."""
        wall0 = time.monotonic()
        next_scan = next_truth = next_status = 0.0
        last_flags = None
        # Faster than real time, scans beyond what the emulator can sample
        # (one per 13.3 ms wall rotation) are not ray-cast at all.
        min_scan_wall = 1.0 / self.max_wall_scan_rate
        last_scan_wall = -1.0
        # Every node on sim time wakes up for each /clock message: faster
        # than real time, publish it every few steps (at most max_clock_rate
        # per wall second); at real time every step.
        clock_every = max(1, int(math.ceil(self.time_scale / (self.max_clock_rate * self.dt)
                                           - 1e-9)))
        steps = 0
        while not rospy.is_shutdown():
            with self.lock:
                cmd, self.pending_cmd = self.pending_cmd, None
                steer, self.pending_steer = self.pending_steer, None
            if steer is not None:
                self.sim.command_steering(steer)
            if cmd is not None:
                self.sim.command(*cmd)
            self.sim.step(self.dt)
            t = self.sim.t
            stamp = self._stamp()
            steps += 1
            if self.clock_pub is not None and steps % clock_every == 0:
                self.clock_pub.publish(Clock(clock=stamp))
            if t >= next_truth:
                self._publish_truth(stamp)
                next_truth += 1.0 / self.truth_rate
            if t >= self.next_imu:
                self._publish_imu(stamp)
                self.next_imu += 1.0 / self.imu_rate
            if t >= next_scan:
                now = time.monotonic()
                if now - last_scan_wall >= min_scan_wall:
                    self._publish_scan(stamp)
                    last_scan_wall = now
                next_scan += 1.0 / self.scan_rate
            s = self.sim
            flags = (s.collision, s.left_lane, s.goal_reached, s.left_headland)
            if t >= next_status or flags != last_flags:
                self._publish_status()
                next_status = t + 0.1
                last_flags = flags
                self.updater.update()
            # Pace the loop: sim time runs time_scale times faster than wall.
            lag = wall0 + t / self.time_scale - time.monotonic()
            if lag > 0.0:
                if steps % clock_every == 0:
                    time.sleep(lag)
                self.wall_late_s = 0.0
            else:
                self.wall_late_s = -lag


def main() -> None:
    """Node ``orchard_sim``: the orchard, the tractor and the LMS ray-cast.

    Subscribed Topics
        cmd_vel (geometry_msgs/Twist): speed (m/s) and yaw rate (rad/s); turned
            into a front-wheel angle atan(omega * L / v). The last command is
            held; a command older than 0.5 s (sim time) brakes the tractor.
            linear.x < 0 drives in reverse.
        steering_angle (std_msgs/Float64, rad, + left): while it comes in
            (younger than 0.5 s) it sets the front wheels and cmd_vel only
            the speed, so that a standing tractor can steer.

    Published Topics
        /clock (rosgraph_msgs/Clock): sim time, when ~publish_clock.
        sim/scan (sensor_msgs/LaserScan): ray-cast ranges in ``~frame_id``
            (angle_min -pi/2, 0 ahead, the world's resolution; +Inf = no return).
        sim/ground_truth (nav_msgs/Odometry): base_link in map (planar: x, y, yaw).
        odom (nav_msgs/Odometry): the wheel odometry (REP 105), base_link in
            odom from the wheel speed and the measured steering angle with the
            errors of orchard_sim.odometry (scale, slip, steering bias and
            noise, and what the kinematic model does not know); pose
            covariance growing with the distance driven.
        imu/data (sensor_msgs/Imu): in ``~imu_frame_id``, at ~imu_rate (sim
            time): orientation of base_link in map from the chassis' roll,
            pitch and yaw, body angular rates (rad/s) and the specific force
            (m/s^2, +g up at rest), white noise and diagonal covariances of
            the ~imu_*_noise parameters.
        ``~survey_topic`` (nav_msgs/Odometry, when set): the same, standing
            in for a surveyed pose source (an RTK-GPS) in recordings.
        sim/status (std_msgs/String): JSON {t, along_lane_m, lateral_error_m,
            heading_error_rad, collision, left_lane, goal_reached, cmd_stale,
            speed_mps, left_headland, stamp}; latched, 10 Hz and on every
            change. In a block world left_lane and goal_reached stay false and
            left_headland says the footprint left the rows' extent grown by
            the headland on every side.
        /diagnostics (diagnostic_msgs/DiagnosticArray): run state.

    Parameters
        ~world (string, required): world YAML file.
        ~time_scale (double, 1.0): sim seconds per wall second.
        ~scan_rate (double, 75.0 Hz, sim time): rate of sim/scan.
        ~max_wall_scan_rate (double, 150.0 Hz, wall time): scans due sooner
            than this after the last one are skipped (faster than real time).
        ~step (double, 0.005 s): integration step, also the /clock period
            at real time.
        ~max_clock_rate (double, 200 Hz, wall time): faster than real time,
            /clock is published every ceil(time_scale / (rate * step)) steps.
        ~truth_rate (double, 50.0 Hz): rate of sim/ground_truth and the tf.
        ~frame_id (string, laser): frame of sim/scan.
        ~map_frame (string, map), ~odom_frame (string, odom), ~base_frame
            (string, base_link): the frames of the odometries and the tf.
        ~survey_topic (string, ""): also publish the ground truth there.
        ~imu_rate (double, 100.0 Hz, sim time): rate of imu/data, at most
            1 / ~step.
        ~imu_frame_id (string, base_link): frame of imu/data.
        ~imu_orientation_noise_deg (double, 0.2 deg): roll and pitch noise.
        ~imu_yaw_noise_deg (double, 1.0 deg): heading noise.
        ~imu_gyro_noise (double, 0.002 rad/s): per axis.
        ~imu_accel_noise (double, 0.02 m/s^2): per axis.
        ~odom_scale_error_std (double, 0.01), ~odom_slip (double, 0.02),
        ~odom_steering_bias_std_deg (double, 0.1 deg),
        ~odom_steering_noise_deg (double, 0.1 deg), ~odom_speed_noise_mps
            (double, 0.01 m/s), ~odom_gyro_bias_std_dps (double, 0.01 deg/s),
            ~odom_gyro_noise_dps (double, 0.05 deg/s): the odometry's errors
            (all >= 0). ~odom_yaw_from (string, gyro): the heading from a
            yaw-rate gyro (an interface fusing wheels and IMU) or "wheels"
            (the steering angle through the kinematic bicycle).
        ~publish_clock (bool, /use_sim_time): publish /clock (be the clock master).
        ~tractor_config (string, required): tractor.yaml (sim.launch passes
            orchard_bringup's config/tractor.yaml).
        ~calibration (string, required): calibration.yaml, the laser in
            gps_antenna, placed on base_link by tractor.yaml's antenna.

    Provided tf
        ~map_frame -> ~odom_frame and ~odom_frame -> ~base_frame (truth_rate):
        their product is the truth, the second the wheel odometry.
    """
    rospy.init_node("orchard_sim")
    try:
        node = SimNode()
    except ValueError as e:
        rospy.logfatal("orchard_sim: parameter %s" % e)
        sys.exit(2)
    node.spin()
