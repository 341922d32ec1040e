# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""ROS wrapper of the block mission: the DriveBlock action, guidance to the row controller."""

import math
import threading

import actionlib
import diagnostic_updater
from diagnostic_updater import DiagnosticStatusWrapper
import numpy as np
import rospy
import tf2_ros
import yaml
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Odometry, Path
from orchard_msgs.msg import (ControllerState, DriveBlockAction, DriveBlockFeedback,
                              DriveBlockGoal, DriveBlockResult, Guidance as GuidanceMsg,
                              RowEstimate, TurnReport)
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Trigger, TriggerRequest, TriggerResponse
from visualization_msgs.msg import Marker, MarkerArray

from orchard_tractor import TractorConfigError, load_tractor

from orchard_control.block import BlockError, parse_block
from orchard_control.mission import Mission, MissionParams, Phase, compose
from orchard_control.node_util import run_node
from orchard_control.params import ParamError, as_float, as_int
from orchard_control.turn_planner import KINDS, REVERSING, TurnGeometry


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _read_params():
    """All parameters, checked; raises ParamError naming the first bad one."""
    def required_path(name):
        v = rospy.get_param("~" + name, "")
        if not isinstance(v, str) or not v:
            raise ParamError(name, "required (a file path), got %r" % (v,))
        return v

    tractor_path = required_path("tractor_config")
    try:
        tractor = load_tractor(tractor_path)
    except TractorConfigError as exc:
        raise ParamError("tractor_config", str(exc))
    mission_path = required_path("mission_file")
    try:
        with open(mission_path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ParamError("mission_file", "cannot read %s: %s" % (mission_path, exc))
    if not isinstance(data, dict) or "block" not in data:
        raise ParamError("mission_file", "%s has no block key" % mission_path)
    try:
        block = parse_block(data.get("rows"), data["block"])
    except BlockError as exc:
        raise ParamError("mission_file", "%s: %s" % (mission_path, exc))
    defaults = MissionParams()
    kw = {}
    for name in MissionParams.__dataclass_fields__:
        value = rospy.get_param("~" + name, getattr(defaults, name))
        if isinstance(getattr(defaults, name), int):
            kw[name] = as_int(name, value)
        else:
            kw[name] = as_float(name, value)
    try:
        params = MissionParams(**kw)
    except ValueError as exc:
        raise ParamError(str(exc).split()[0], str(exc))
    rate = as_float("rate", rospy.get_param("~rate", 10.0), 5.0, 100.0)
    odom_frame = rospy.get_param("~odom_frame", "odom")
    base_frame = rospy.get_param("~base_frame", "base_link")
    for name, v in (("odom_frame", odom_frame), ("base_frame", base_frame)):
        if not isinstance(v, str) or not v:
            raise ParamError(name, "must be a frame name, got %r" % (v,))
    return tractor, block, params, rate, odom_frame, base_frame


class BlockMissionNode(object):
    """Moves messages, parameters, tf and diagnostics; logic is in Mission.

    :raises ParamError: naming the first bad parameter.
    """

    def __init__(self) -> None:
        tractor, self.block, self.params, self.rate, self.odom_frame, self.base_frame = \
            _read_params()
        self.tractor = tractor
        self.lane_width = min(lane.width for lane in self.block.lane_table)
        self.lock = threading.Lock()
        self.mission = self._mission(self.params)
        self.laser_mount = {}        # scan frame -> (x, y, yaw) on base_link
        self.last_scan_t = -1.0
        self.obstacle_reported = None
        self.driven = Path()
        self.driven.header.frame_id = self.odom_frame
        self.last_driven = None
        self.guidance_pub = rospy.Publisher("guidance", GuidanceMsg, queue_size=1)
        self.marker_pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        self.path_pub = rospy.Publisher("~driven_path", Path, queue_size=1, latch=True)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("none")
        self.updater.add("Block mission", self.diagnose)
        rospy.Subscriber("odom", Odometry, self.odom_cb, queue_size=5)
        rospy.Subscriber("row_estimate_filtered", RowEstimate, self.estimate_cb, queue_size=5)
        rospy.Subscriber("row_controller/state", ControllerState, self.state_cb, queue_size=5)
        rospy.Subscriber("scan", LaserScan, self.scan_cb, queue_size=1)
        rospy.Service("~pause", Trigger, self.pause_cb)
        rospy.Service("~resume", Trigger, self.resume_cb)
        self.server = actionlib.SimpleActionServer("drive_block", DriveBlockAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate), self.step, reset=True)
        self.marker_timer = rospy.Timer(rospy.Duration(0.5), self.publish_markers, reset=True)

    def _mission(self, params):
        g = TurnGeometry.from_tractor(self.tractor, self.lane_width)
        return Mission(self.block, g, params)

    # --- inputs -------------------------------------------------------------
    def odom_cb(self, msg: Odometry) -> None:
        """odom (nav_msgs/Odometry): base_link in the odom frame, speed (m/s)."""
        p = msg.pose.pose
        pose = (p.position.x, p.position.y, _yaw(p.orientation))
        with self.lock:
            self.mission.set_odometry(msg.header.stamp.to_sec(), pose, msg.twist.twist.linear.x)
        if self.last_driven is None or math.hypot(pose[0] - self.last_driven[0],
                                                  pose[1] - self.last_driven[1]) >= 0.2:
            self.last_driven = pose
            ps = PoseStamped()
            ps.header = msg.header
            ps.pose = p
            self.driven.poses.append(ps)
            self.driven.header.stamp = msg.header.stamp
            self.path_pub.publish(self.driven)

    def estimate_cb(self, msg: RowEstimate) -> None:
        """row_estimate_filtered (orchard_msgs/RowEstimate, base_link)."""
        with self.lock:
            self.mission.set_estimate(msg.header.stamp.to_sec(), msg.valid, msg.lateral_error,
                                      msg.heading_error, msg.confidence,
                                      msg.end_of_row_distance)

    def state_cb(self, msg: ControllerState) -> None:
        """row_controller/state (orchard_msgs/ControllerState)."""
        with self.lock:
            self.mission.set_controller(msg.state, msg.reason, msg.latched)
            self.controller = (msg.state, msg.reason)

    def _mount(self, frame):
        if frame not in self.laser_mount:
            try:
                t = self.tf_buffer.lookup_transform(self.base_frame, frame, rospy.Time(0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException) as exc:
                rospy.logwarn_throttle(5.0, "block_mission: no tf %s -> %s yet: %s",
                                       self.base_frame, frame, exc)
                return None
            tr = t.transform
            self.laser_mount[frame] = (tr.translation.x, tr.translation.y, _yaw(tr.rotation))
        return self.laser_mount[frame]

    def scan_cb(self, msg: LaserScan) -> None:
        """scan (sensor_msgs/LaserScan): returns for the path obstacle check, at most 10 Hz."""
        t = msg.header.stamp.to_sec()
        if 0.0 <= t - self.last_scan_t < 0.1:
            return
        with self.lock:
            turning = self.mission.phase in (Phase.TURN, Phase.ACQUIRE, Phase.PAUSED)
        if not turning:
            return
        mount = self._mount(msg.header.frame_id)
        if mount is None:
            return
        self.last_scan_t = t
        r = np.asarray(msg.ranges, dtype=float)
        a = msg.angle_min + msg.angle_increment * np.arange(len(r))
        ok = np.isfinite(r) & (r >= msg.range_min) & (r <= msg.range_max)
        x = r[ok] * np.cos(a[ok])
        y = r[ok] * np.sin(a[ok])
        c, s = math.cos(mount[2]), math.sin(mount[2])
        pts = np.column_stack([mount[0] + c * x - s * y, mount[1] + s * x + c * y])
        with self.lock:
            self.mission.set_points(t, pts)

    def pause_cb(self, _req: TriggerRequest) -> TriggerResponse:
        """Service ~pause: hold the tractor; ~resume goes on."""
        with self.lock:
            ok, text = self.mission.pause()
        rospy.loginfo("block_mission: pause: %s", text)
        return TriggerResponse(success=ok, message=text)

    def resume_cb(self, _req: TriggerRequest) -> TriggerResponse:
        """Service ~resume: go on after ~pause."""
        with self.lock:
            ok, text = self.mission.resume()
        rospy.loginfo("block_mission: resume: %s", text)
        return TriggerResponse(success=ok, message=text)

    # --- the action -------------------------------------------------------------
    def execute(self, goal: DriveBlockGoal) -> None:
        """DriveBlock goal: plan every turn, drive until done, failed or preempted."""
        result = DriveBlockResult()
        lanes = list(goal.lanes) or None
        kinds = [k for k in KINDS if not (goal.forbid_reversing and k in REVERSING)]
        prefer = goal.prefer_turn or None
        try:
            if prefer is not None and prefer not in kinds:
                raise ValueError("prefer_turn must be one of %s, got %r"
                                 % ("|".join(kinds), prefer))
            speed = goal.speed if goal.speed > 0.0 else self.params.speed
            params = MissionParams(**{**self.params.__dict__, "speed": speed})
            checked = list(self.block.with_lanes(lanes).lanes) if lanes else None
            with self.lock:
                if self.mission.active:
                    self.mission.cancel()
                mission = self._mission(params)
                mission.odom = self.mission.odom
                mission.controller = self.mission.controller
                plans = mission.start(rospy.get_time(), lanes=checked, kinds=kinds,
                                      prefer=prefer)
                self.mission = mission
        except (ValueError, BlockError) as exc:
            result.reason, result.detail = "infeasible", str(exc)
            rospy.logerr("block_mission: goal refused: %s", exc)
            self.server.set_aborted(result, str(exc))
            return
        # the goal is the operator's go-ahead: arm the controller
        armed, why = self._arm()
        if not armed:
            with self.lock:
                mission.cancel()
            result.reason, result.detail = "not_armed", why
            rospy.logerr("block_mission: goal aborted: row_controller/arm: %s", why)
            self.server.set_aborted(result, why)
            return
        for spec, plan in zip(mission.specs, plans):
            rospy.loginfo("block_mission: lane %d -> %d: %s", spec.from_lane, spec.to_lane,
                          plan.why)
        rate = rospy.Rate(self.rate)
        while not rospy.is_shutdown():
            with self.lock:
                if self.server.is_preempt_requested():
                    mission.cancel()
                fb = mission._feedback()
                state = getattr(self, "controller", ("", ""))
                active = mission.active
            msg = DriveBlockFeedback(phase=str(fb.phase), lane_k=fb.lane_k, lane=fb.lane,
                                     turn_kind=fb.turn_kind, distance=fb.distance_m,
                                     remaining=fb.remaining_m, controller_state=state[0],
                                     controller_reason=state[1])
            self.server.publish_feedback(msg)
            if not active:
                break
            rate.sleep()
        with self.lock:
            s = mission.summary()
            phase = mission.phase
        result.lanes_planned, result.lanes_completed = s["lanes_planned"], s["lanes_completed"]
        result.reason, result.detail = s["reason"], mission.detail
        for t in s["turns"]:
            result.turns.append(TurnReport(from_lane=t["from_lane"], to_lane=t["to_lane"],
                                           kind=t["kind"], planned_s=t["planned_s"],
                                           duration_s=t["duration_s"],
                                           handover_s=t["handover_s"],
                                           planned_excursion_m=t["planned_excursion_m"]))
        rospy.loginfo("block_mission: %s: %d of %d lanes%s", phase, result.lanes_completed,
                      result.lanes_planned, (" (%s)" % result.reason) if result.reason else "")
        if phase == Phase.DONE:
            self.server.set_succeeded(result)
        elif phase == Phase.CANCELLED:
            self.server.set_preempted(result)
        else:
            self.server.set_aborted(result, mission.detail)

    def _arm(self):
        """row_controller/arm; (True, message) when armed (or already)."""
        try:
            rospy.wait_for_service("row_controller/arm", 5.0)
            res = rospy.ServiceProxy("row_controller/arm", Trigger)()
        except (rospy.ROSException, rospy.ServiceException) as exc:
            return False, str(exc)
        return res.success or res.message == "already armed", res.message

    # --- cycle ----------------------------------------------------------------
    def step(self, _event: rospy.timer.TimerEvent) -> None:
        """Timer: one mission cycle; publishes the guidance."""
        now = rospy.get_time()
        with self.lock:
            g, _ = self.mission.step(now)
            seen = self.mission.obstacle_at
        if seen is not None and self.obstacle_reported is None:
            rospy.logwarn("block_mission: return on the path %.2f m ahead, at (%.2f, %.2f) m "
                          "in the turn frame", g.obstacle_distance, seen[0], seen[1])
        self.obstacle_reported = seen
        msg = GuidanceMsg()
        msg.header.stamp = rospy.Time.from_sec(g.stamp)
        msg.mode, msg.speed, msg.steering_angle = g.mode, g.speed, g.steering_angle
        msg.obstacle_distance = g.obstacle_distance
        msg.reason, msg.detail = g.reason, g.detail
        self.guidance_pub.publish(msg)
        self.updater.update()

    def publish_markers(self, _event: rospy.timer.TimerEvent) -> None:
        """~markers: the planned turn in odom (when anchored) and the mission's state."""
        with self.lock:
            m = self.mission
            frame = m.frame
            plan = m.plans[m.k] if 0 <= m.k < len(m.plans) else None
            fb = m._feedback()
            pose = m.odom.newest
        arr = MarkerArray()
        stamp = rospy.Time.now()
        line = Marker()
        line.header.frame_id, line.header.stamp = self.odom_frame, stamp
        line.ns, line.id, line.type = "turn", 0, Marker.LINE_STRIP
        line.scale.x = 0.08
        line.color.r, line.color.g, line.color.b, line.color.a = 1.0, 0.6, 0.0, 1.0
        line.pose.orientation.w = 1.0
        if frame is not None and plan is not None:
            for x, y, _, _ in plan.poses[::4]:
                px, py, _ = compose(frame, (x, y, 0.0))
                line.points.append(Point(px, py, 0.05))
            line.action = Marker.ADD
        else:
            line.action = Marker.DELETE
        arr.markers.append(line)
        text = Marker()
        text.header.frame_id, text.header.stamp = self.odom_frame, stamp
        text.ns, text.id, text.type = "state", 0, Marker.TEXT_VIEW_FACING
        text.scale.z = 0.6
        text.color.r = text.color.g = text.color.b = text.color.a = 1.0
        text.pose.orientation.w = 1.0
        if pose is not None:
            text.pose.position.x, text.pose.position.y = pose[0], pose[1]
        text.pose.position.z = 3.0
        text.text = "%s lane %d%s" % (fb.phase, fb.lane, (" " + fb.turn_kind) if fb.turn_kind
                                      else "")
        text.action = Marker.ADD
        arr.markers.append(text)
        self.marker_pub.publish(arr)

    def diagnose(self, stat: DiagnosticStatusWrapper) -> DiagnosticStatusWrapper:
        """The "Block mission" diagnostics: phase, lane, turns."""
        with self.lock:
            m = self.mission
            fb = m._feedback()
            level = DiagnosticStatus.ERROR if m.phase == Phase.FAILED else DiagnosticStatus.OK
            stat.summary(level, "%s%s" % (m.phase, (": " + m.detail) if m.detail else ""))
            stat.add("phase", str(m.phase))
            stat.add("lane", str(fb.lane))
            stat.add("lanes completed", "%d of %d" % (m.lanes_completed, len(m.lanes)))
            stat.add("turn kind", fb.turn_kind)
            stat.add("turn remaining (m)", "%.2f" % fb.remaining_m)
            stat.add("path obstacle (m)", "%.2f" % m.obstacle_distance)
            if m.obstacle_at is not None:
                stat.add("path obstacle at (turn frame, m)", "%.2f, %.2f" % m.obstacle_at)
            stat.add("confirmations", str(m.confirmed))
        return stat


def main() -> None:
    """Node ``block_mission``: drives a block of lanes with headland turns.

    Action server ``drive_block`` (orchard_msgs/DriveBlock): goal lanes,
    turn preference, speed; feedback phase, lane, distance, the row
    controller's state; result lanes completed, reason, the turns.
    Subscribed topics:
        ``odom`` (nav_msgs/Odometry): base_link in the odom frame and its
        speed; the turns are driven on it.
        ``row_estimate_filtered`` (orchard_msgs/RowEstimate): row ends that
        anchor each turn, the next lane that ends it.
        ``row_controller/state`` (orchard_msgs/ControllerState): the row-end
        stop that ends a lane.
        ``scan`` (sensor_msgs/LaserScan): returns for the path obstacle check.
    Published topics:
        ``guidance`` (orchard_msgs/Guidance): at ``~rate``, to the row
        controller (``~guided`` true).
        ``~markers`` (visualization_msgs/MarkerArray): the planned turn, the
        mission's state.  ``~driven_path`` (nav_msgs/Path): the path driven,
        in the odom frame.  ``/diagnostics``.
    Services: ``~pause``, ``~resume`` (std_srvs/Trigger).
    Parameters: ``~tractor_config`` and ``~mission_file`` (string, required:
    tractor.yaml, and a YAML with ``rows`` and ``block``), ``~rate``
    (double, 10 Hz), ``~odom_frame`` ("odom"), ``~base_frame``
    ("base_link") and every MissionParams field (the package README).
    Required tf: base_link -> the scan's frame.  Provided tf: none.
    """
    run_node("block_mission", BlockMissionNode)
