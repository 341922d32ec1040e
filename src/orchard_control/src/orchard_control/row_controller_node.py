# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""ROS wrapper of the row controller: row_estimate_filtered -> cmd_vel."""

import functools
import threading
from typing import Callable

import rospy
import diagnostic_updater
from diagnostic_updater import DiagnosticStatusWrapper
import dynamic_reconfigure.encoding
from dynamic_reconfigure.server import Server as ReconfigureServer
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from orchard_msgs.msg import ControllerState, Guidance as GuidanceMsg, RowEstimate
from std_msgs.msg import Bool, Float64
from std_srvs.srv import Trigger, TriggerResponse

from orchard_tractor import TractorConfigError, load_tractor

from orchard_control.node_util import run_node
from orchard_control.params import ParamError, as_float
from orchard_control.reconfigure import Setting, config_type
from orchard_control.scan_rate import speed_limit_for_scan_rate
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import (LATCHING, ControllerParams, Estimate, Guidance, Reason,
                                        State, Supervisor)

_LEVEL = {
    "running": DiagnosticStatus.OK,
    "gap": DiagnosticStatus.WARN,
    "stopping": DiagnosticStatus.WARN,
}
_STOP_LEVEL = {
    "row_end": DiagnosticStatus.OK,
    "lane_not_found": DiagnosticStatus.WARN,
    "obstacle": DiagnosticStatus.WARN,
    "e_stop": DiagnosticStatus.WARN,
    "hold": DiagnosticStatus.OK,
    "not_armed": DiagnosticStatus.OK,
    "gap": DiagnosticStatus.ERROR,
    "stale": DiagnosticStatus.ERROR,
    "no_estimate": DiagnosticStatus.ERROR,
}


def _read_params():
    """All parameters, checked; raises ParamError naming the first bad one."""
    path = rospy.get_param("~tractor_config", "")
    if not isinstance(path, str) or not path:
        raise ParamError("tractor_config", "required (the path of tractor.yaml), got %r"
                         % (path,))
    try:
        tractor = load_tractor(path)
    except TractorConfigError as exc:
        raise ParamError("tractor_config", str(exc))
    # the tractor's own limits: braking and the bumper come from tractor.yaml only
    kwargs = {"max_decel": tractor.max_decel, "front_overhang": tractor.footprint.front}
    for name in kwargs:
        if rospy.has_param("~" + name):
            raise ParamError(name, "comes from tractor.yaml (~tractor_config); do not set it")
    defaults = ControllerParams()
    for name in ControllerParams.names():
        if name in kwargs:
            continue
        kwargs[name] = as_float(name, rospy.get_param("~" + name, getattr(defaults, name)))
    try:
        cparams = ControllerParams(**kwargs)
    except ValueError as exc:
        raise ParamError(str(exc).split()[0], str(exc))
    steering_defaults = SteeringParams()
    lmin = as_float("lookahead_min", rospy.get_param("~lookahead_min",
                                                     steering_defaults.lookahead_min),
                    0.0, 50.0, lo_open=True)
    lgain = as_float("lookahead_gain", rospy.get_param("~lookahead_gain",
                                                       steering_defaults.lookahead_gain),
                     0.0, 20.0)
    sparams = SteeringParams(wheelbase=tractor.wheelbase,
                             max_steering_angle=tractor.max_steering_angle,
                             max_steering_rate=tractor.max_steering_rate, lookahead_min=lmin,
                             lookahead_gain=lgain)
    latched = rospy.get_param("~latched", "")
    if latched not in ("",) + tuple(r.value for r in LATCHING):
        raise ParamError("latched", "must be empty or one of %s, got %r"
                         % ("|".join(r.value for r in LATCHING), latched))
    if cparams.speed > tractor.max_speed:
        raise ParamError("speed", "%g m/s is above tractor.yaml's max_speed (%g m/s)"
                         % (cparams.speed, tractor.max_speed))
    guided = rospy.get_param("~guided", False)
    if not isinstance(guided, bool):
        raise ParamError("guided", "must be true or false, got %r" % (guided,))
    return cparams, sparams, Reason(latched), guided, tractor.max_speed


def _guarded(fn: Callable) -> Callable:
    """A timer callback that never dies: an exception is logged and a zero
    command published, and the timer goes on."""
    @functools.wraps(fn)  # keeps the callback's name, docstring and hints
    def run(self, event):
        try:
            fn(self, event)
        except Exception as exc:   # noqa: BLE001 - the control loop must not stop
            rospy.logerr_throttle(1.0, "row_controller: %s in %s: %s; zero command",
                                  type(exc).__name__, fn.__name__, exc)
            self.stop()
    return run


class RowControllerNode(object):
    """Moves messages, parameters and diagnostics; logic is in Supervisor.

    :raises ParamError: naming the first bad parameter.
    """

    def __init__(self) -> None:
        cparams, sparams, latched, guided, max_speed = _read_params()
        self.rate = cparams.rate
        self.sup = Supervisor(cparams, sparams, latched=latched, guided=guided)
        if latched:
            rospy.logwarn("row_controller: starting latched (%s) as left by the previous run; "
                          "call ~resume to re-arm", latched)
        self.lock = threading.Lock()
        self.last_cmd = None
        self.received = 0
        self.persisted_latch = latched
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.steer_pub = rospy.Publisher("steering_angle", Float64, queue_size=1)
        self.state_pub = rospy.Publisher("~state", ControllerState, queue_size=10, latch=True)
        self.state_sent = None     # (state, reason, latched) last published
        self.state_sent_t = -1.0   # ROS time (s) of it
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("none")
        self.updater.add("Row controller", self.diagnose)
        self.est_sub = rospy.Subscriber("row_estimate_filtered", RowEstimate, self.estimate_cb,
                                        queue_size=1)
        self.estop_sub = rospy.Subscriber("e_stop", Bool, self.e_stop_cb, queue_size=10)
        self.odom_sub = rospy.Subscriber("odom", Odometry, self.odom_cb, queue_size=1)
        self.scan_rate = float("nan")   # Hz, as the scanner driver reports it
        self.scan_rate_sub = rospy.Subscriber("scan_rate", Float64, self.scan_rate_cb,
                                              queue_size=1)
        self.guidance_sub = (rospy.Subscriber("guidance", GuidanceMsg, self.guidance_cb,
                                              queue_size=1) if guided else None)
        self.services = [rospy.Service("~" + name, Trigger, self._operator(name))
                         for name in ("arm", "stop", "pause", "resume")]
        # reset=True: a backward jump of ROS time (a bag looped with --clock, a
        # simulator restart) restarts the timers instead of killing them
        # runtime settings (dynamic_reconfigure): the speed within tractor.yaml's max_speed
        settings = [
            Setting("speed", cparams.speed, 0.0, max_speed, "m/s, speed set-point"),
            Setting("lookahead_min", sparams.lookahead_min, 0.5, 20.0,
                    "m, pure-pursuit look-ahead at standstill"),
            Setting("lookahead_gain", sparams.lookahead_gain, 0.0, 5.0,
                    "s, look-ahead added per m/s"),
            Setting("stop_margin", cparams.stop_margin, 0.0, 10.0,
                    "m, clearance kept before an obstacle"),
            Setting("row_end_offset", cparams.row_end_offset, -5.0, 5.0,
                    "m, base_link stops this far past the row end"),
        ]
        self.reconfigure = ReconfigureServer(config_type(settings), self.reconfigure_cb)
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate), self.step, reset=True)
        self.watchdog_timer = rospy.Timer(rospy.Duration(0.01), self.watchdog, reset=True)
        rospy.on_shutdown(self.stop)

    def estimate_cb(self, msg: RowEstimate) -> None:
        """A row_estimate_filtered message (m, rad, stamp s) into the supervisor."""
        est = Estimate(msg.header.stamp.to_sec(), msg.valid, msg.lateral_error,
                       msg.heading_error, msg.confidence, msg.end_of_row_distance,
                       msg.obstacle_distance, msg.unknown_distance)
        with self.lock:
            self.received += 1
            self.sup.set_estimate(est, rospy.get_time())

    def scan_rate_cb(self, msg: Float64) -> None:
        """Set the speed limit from the scanner's scan rate.

        The scanner's scan rate (Hz, latched by the driver) -> the speed limit
        (m/s): at most ~max_travel_per_scan between two scans."""
        with self.lock:
            limit = speed_limit_for_scan_rate(msg.data, self.sup.p.max_travel_per_scan)
            changed = limit != self.sup.speed_limit
            self.scan_rate = msg.data
            self.sup.set_speed_limit(limit)
            setpoint = self.sup.p.speed
        if changed:
            rospy.loginfo("row_controller: scan rate %.2f Hz: speed limit %.2f m/s "
                          "(%.2f m per scan)%s", msg.data, limit, self.sup.p.max_travel_per_scan,
                          "; below the set-point %.2f m/s" % setpoint if limit < setpoint else "")

    def e_stop_cb(self, msg: Bool) -> None:
        """An e-stop heartbeat; true also runs a cycle at once (zero speed)."""
        with self.lock:
            self.sup.set_e_stop(msg.data, rospy.get_time())
        if msg.data:
            self._step()   # zero now, not at the next cycle

    def reconfigure_cb(self, config: dynamic_reconfigure.encoding.Config,
                       _level: int) -> dynamic_reconfigure.encoding.Config:
        """dynamic_reconfigure: apply the settings from the next cycle (m/s, m, s)."""
        names = ("speed", "lookahead_min", "lookahead_gain", "stop_margin", "row_end_offset")
        with self.lock:
            try:
                self.sup.reconfigure(**{n: config[n] for n in names})
            except ValueError as exc:
                rospy.logerr("row_controller: settings refused: %s", exc)
                for n in names:
                    config[n] = (getattr(self.sup.sp, n) if n.startswith("lookahead")
                                 else getattr(self.sup.p, n))
                return config
        rospy.loginfo("row_controller: settings: %s",
                      ", ".join("%s %g" % (n, config[n]) for n in names))
        return config

    def guidance_cb(self, msg: GuidanceMsg) -> None:
        """A mission's Guidance (mode, m/s, rad, m) into the supervisor."""
        try:
            g = Guidance(msg.header.stamp.to_sec(), msg.mode, msg.speed, msg.steering_angle,
                         msg.obstacle_distance, msg.reason, msg.detail)
        except ValueError as exc:
            rospy.logerr_throttle(1.0, "row_controller: guidance ignored: %s", exc)
            return
        with self.lock:
            self.sup.set_guidance(g, rospy.get_time())

    def odom_cb(self, msg: Odometry) -> None:
        """Measured speed (twist.linear.x, m/s) into the supervisor's odometer."""
        with self.lock:
            self.sup.set_odometry(msg.twist.twist.linear.x, rospy.get_time())

    @_guarded
    def watchdog(self, _event: rospy.timer.TimerEvent) -> None:
        """Between cycles: publish a stop as soon as one is due.

        A stop is due on a stale estimate or a silent e-stop heartbeat."""
        with self.lock:
            cmd = self.last_cmd
            due = cmd is not None and cmd.speed != 0.0 and self.sup.urgent(rospy.get_time())
        if due:
            self._step()

    def _operator(self, name):
        """Services ~arm, ~stop (disarm), ~pause and ~resume (std_srvs/Trigger)."""
        act = {"arm": self.sup.arm, "stop": self.sup.disarm, "pause": self.sup.pause,
               "resume": self.sup.resume}[name]

        def call(_req):
            with self.lock:
                ok, text = act()
            self._persist_latch()
            (rospy.loginfo if ok else rospy.logwarn)("row_controller: %s: %s", name, text)
            if name == "stop":
                self._step()     # zero now, not at the next cycle
            return TriggerResponse(success=ok, message=text)
        return call

    @_guarded
    def step(self, _event: rospy.timer.TimerEvent) -> None:
        """One control cycle of the timer."""
        self._step()

    def _step(self):
        """One control cycle (timer, or an immediate stop); publishes the command."""
        with self.lock:
            # under the lock: cycles from the timer, the watchdog and e_stop
            # are computed and published in order
            prev = self.last_cmd
            cmd = self.sup.step(rospy.get_time())
            self.last_cmd = cmd
            twist = Twist()
            twist.linear.x = cmd.speed
            twist.angular.z = cmd.angular_z
            self.cmd_pub.publish(twist)
            self.steer_pub.publish(Float64(cmd.steering_angle))
        if prev is None or (prev.state, prev.reason) != (cmd.state, cmd.reason):
            log = rospy.loginfo if cmd.state in (State.RUNNING, State.WAITING) else rospy.logwarn
            log("row_controller: %s%s%s", cmd.state, (" (%s)" % cmd.reason) if cmd.reason else "",
                (": " + cmd.detail) if cmd.detail else "")
        self._persist_latch()
        self._publish_state(cmd)
        self.updater.update()

    def _publish_state(self, cmd):
        """ControllerState on every change and at 1 Hz."""
        now = rospy.get_time()
        key = (str(cmd.state), str(cmd.reason), str(self.sup.latched), self.sup.mode,
               self.sup.armed)
        if key == self.state_sent and 0.0 <= now - self.state_sent_t < 1.0:
            return
        msg = ControllerState()
        msg.header.stamp = rospy.Time.from_sec(now) if now > 0.0 else rospy.Time(0)
        msg.state, msg.reason, msg.latched, msg.mode, msg.armed = key
        msg.detail = cmd.detail
        msg.speed = cmd.speed
        msg.speed_setpoint = self.sup.p.speed
        msg.steering_angle = cmd.steering_angle
        msg.odometer = self.sup.odometer
        est = self.sup.estimate
        msg.estimate_age = (now - est.stamp) if est is not None else float("nan")
        self.state_pub.publish(msg)
        self.state_sent, self.state_sent_t = key, now

    def _persist_latch(self):
        """Keep the latched stop on the parameter server, so that a restarted
        controller starts latched."""
        latched = self.sup.latched
        if latched != self.persisted_latch:
            rospy.set_param("~latched", latched.value)
            self.persisted_latch = latched

    def stop(self) -> None:
        """Publish a zero command (shutdown, or a failed cycle)."""
        try:
            self.cmd_pub.publish(Twist())
        except rospy.ROSException:
            pass

    def diagnose(self, stat: DiagnosticStatusWrapper) -> DiagnosticStatusWrapper:
        """The "Row controller" diagnostics: state, reason, speeds (m/s), distances (m)."""
        with self.lock:
            sup = self.sup
            cmd = self.last_cmd
            state = sup.state
            if state in _LEVEL:
                stat.summary(_LEVEL[state], str(state))
            else:
                stat.summary(_STOP_LEVEL.get(sup.reason, DiagnosticStatus.WARN),
                             "%s: %s%s" % (state, sup.reason,
                                           (" (%s)" % sup.detail) if sup.detail else ""))
            now = rospy.get_time()
            stat.add("state", str(state))
            stat.add("armed", str(sup.armed))
            stat.add("mode", sup.mode)
            g = sup.guidance
            stat.add("guidance age (s)", "%.3f" % (now - g.stamp) if g is not None else "none")
            stat.add("reason", str(sup.reason))
            stat.add("detail", sup.detail)
            stat.add("last stop reason", str(sup.last_stop_reason))
            stat.add("latched", str(sup.latched))
            stat.add("e_stop", str(sup.e_stop))
            stat.add("e_stop heartbeat", sup.heartbeat_state(now))
            stat.add("speed (m/s)", "%.3f" % sup.speed)
            stat.add("scan rate (Hz)", "%.2f" % self.scan_rate)
            stat.add("scan-rate speed limit (m/s)", "%.3f" % sup.speed_limit)
            stat.add("speed set-point in force (m/s)", "%.3f" % sup.speed_setpoint)
            stat.add("modelled speed (m/s)", "%.3f" % sup.v_model)
            stat.add("odometry", "fresh" if sup.odometry_fresh(now) else "none")
            stat.add("odometer (m)", "%.2f" % sup.odometer)
            stat.add("steering angle (rad)", "%.4f" % (cmd.steering_angle if cmd else 0.0))
            est = sup.estimate
            age = (now - est.stamp) if est is not None else float("nan")
            stat.add("estimate age (s)", "%.3f" % age)
            stat.add("estimates received", str(self.received))
            stat.add("gap travel (m)", "%.2f" % sup.gap_travel)
            stat.add("obstacle clearance (m)", "unknown" if sup.obstacle_unknown
                     else "%.2f" % sup.obstacle_clearance)
            stat.add("row end remaining (m)", "%.2f" % sup.row_end_remaining)
            stat.add("clock steps back", str(sup.clock_steps))
        return stat


def main() -> None:
    """Node ``row_controller``: pure-pursuit row following with fail-safe stops.

    Subscribed topics:
        ``row_estimate_filtered`` (orchard_msgs/RowEstimate),
        ``e_stop`` (std_msgs/Bool): the e-stop heartbeat, published by the
        operator's e-stop source at 10 Hz or more; true stops at once and
        latches, silence for longer than ``~e_stop_timeout`` too.
        ``odom`` (nav_msgs/Odometry, optional): measured speed
        (twist.linear.x) for the odometer; required on a mission's path.
        ``scan_rate`` (std_msgs/Float64, latched by the scanner driver):
        scans/s; every speed is capped at ``~max_travel_per_scan`` times it
        (no cap before it arrives).
        ``guidance`` (orchard_msgs/Guidance, with ``~guided`` only): the
        mission's mode (row / path / hold) every cycle.
    Published topics (at ~rate; a stale-estimate, heartbeat or e-stop stop
    is also published at once, between cycles):
        ``cmd_vel`` (geometry_msgs/Twist): linear.x = v (m/s, negative in
        reverse on a mission's path), angular.z = v tan(steer) / wheelbase
        (rad/s).
        ``steering_angle`` (std_msgs/Float64): front-wheel angle, rad, + left.
        ``~state`` (orchard_msgs/ControllerState, latched): state, reason,
        detail and latch, at once on every change and at 1 Hz.
        ``/diagnostics``: state, reason, detail and the last stop reason.
    dynamic_reconfigure (``~set_parameters``): ``speed`` (m/s, 0..tractor.yaml
    max_speed), ``lookahead_min`` (m), ``lookahead_gain`` (s), ``stop_margin``
    (m), ``row_end_offset`` (m); applied from the next cycle, the speed within
    the acceleration limits.
    Services (std_srvs/Trigger):
        ``~arm``: the operator's go-ahead; nothing moves before it, and a
        restarted controller starts disarmed.
        ``~stop``: zero at once and disarm (``~arm`` again to move).
        ``~pause``: brake within max_decel and stand; ``~resume`` goes on.
        ``~resume``: go on after a latching stop (e_stop once released with
        the heartbeat back, obstacle, row end, and the faults stale, gap,
        lane_not_found) or a pause.
    Parameters (type, default, unit): see the package README; every
    ControllerParams field (``~rate`` 10 Hz, ``~speed`` 0.36 m/s,
    ``~max_age`` 0.3 s, ``~future_tolerance`` 0.05 s, ``~e_stop_timeout``
    0.5 s, ``~odom_timeout`` 0.2 s, ...), ``~lookahead_min`` (2.5 m),
    ``~lookahead_gain`` (1.0 s), ``~tractor_config`` (string, "", path of
    tractor.yaml, required): the wheelbase, steering limits, braking and
    front overhang come from it only. ``~latched`` (string, ""): the
    latched stop, written by the node itself so that a restarted controller
    starts latched. ``~guided`` (bool, false): a mission (block_mission)
    guides the tractor; nothing moves before its guidance or once it is
    older than ``~guidance_timeout`` (0.5 s).
    Required tf: none.  Provided tf: none.
    """
    run_node("row_controller", RowControllerNode)
