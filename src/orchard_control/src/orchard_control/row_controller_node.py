"""ROS wrapper of the row controller: row_estimate_filtered -> cmd_vel."""

import math
import sys
import threading

import rospy
import diagnostic_updater
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from orchard_perception.msg import RowEstimate
from std_msgs.msg import Bool, Float64
from std_srvs.srv import Trigger, TriggerResponse

from orchard_control.params import ParamError, as_float, load_tractor_config
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams, Estimate, Supervisor

# Tractor defaults (orchard_bringup/config/tractor.yaml); overridden by
# ~tractor_config, which is overridden by the individual parameters.
_TRACTOR_DEFAULTS = {
    "wheelbase": 2.10,
    "max_steering_angle_deg": 35.0,
    "max_steering_rate_deg_s": 30.0,
    "max_decel": 1.0,
    "front_overhang": 3.2,
}
_LEVEL = {
    "running": DiagnosticStatus.OK,
    "gap": DiagnosticStatus.WARN,
    "stopping": DiagnosticStatus.WARN,
}
_STOP_LEVEL = {
    "row_end": DiagnosticStatus.OK,
    "obstacle": DiagnosticStatus.WARN,
    "e_stop": DiagnosticStatus.WARN,
    "gap": DiagnosticStatus.ERROR,
    "stale": DiagnosticStatus.ERROR,
    "no_estimate": DiagnosticStatus.ERROR,
}


def _read_params():
    """All parameters, checked; raises ParamError naming the first bad one."""
    rate = as_float("rate", rospy.get_param("~rate", 10.0), 0.0, 100.0, lo_open=True)
    tractor = dict(_TRACTOR_DEFAULTS)
    path = rospy.get_param("~tractor_config", "")
    if not isinstance(path, str):
        raise ParamError("tractor_config", "must be a file path, got %r" % (path,))
    if path:
        tractor.update(load_tractor_config(path))
    for key in _TRACTOR_DEFAULTS:
        tractor[key] = rospy.get_param("~" + key, tractor[key])
    wheelbase = as_float("wheelbase", tractor["wheelbase"], 0.0, 20.0, lo_open=True)
    max_angle = as_float("max_steering_angle_deg", tractor["max_steering_angle_deg"], 0.0, 89.0,
                         lo_open=True)
    max_rate = as_float("max_steering_rate_deg_s", tractor["max_steering_rate_deg_s"], 0.0,
                        1000.0, lo_open=True)
    kwargs = {"max_decel": as_float("max_decel", tractor["max_decel"], 0.0, 20.0, lo_open=True),
              "front_overhang": as_float("front_overhang", tractor["front_overhang"], 0.0, 20.0)}
    defaults = ControllerParams()
    for name in ControllerParams.names():
        if name in kwargs:
            continue
        kwargs[name] = as_float(name, rospy.get_param("~" + name, getattr(defaults, name)))
    try:
        cparams = ControllerParams(**kwargs)
    except ValueError as exc:
        raise ParamError(str(exc).split()[0], str(exc))
    lmin = as_float("lookahead_min", rospy.get_param("~lookahead_min", 2.5), 0.0, 50.0,
                    lo_open=True)
    lgain = as_float("lookahead_gain", rospy.get_param("~lookahead_gain", 1.0), 0.0, 20.0)
    sparams = SteeringParams(wheelbase=wheelbase, max_steering_angle=math.radians(max_angle),
                             max_steering_rate=math.radians(max_rate), lookahead_min=lmin,
                             lookahead_gain=lgain)
    return rate, cparams, sparams


class RowControllerNode(object):
    """Moves messages, parameters and diagnostics; logic is in Supervisor."""

    def __init__(self):
        self.rate, cparams, sparams = _read_params()
        self.sup = Supervisor(cparams, sparams)
        self.lock = threading.Lock()
        self.last_cmd = None
        self.received = 0
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.steer_pub = rospy.Publisher("steering_angle", Float64, queue_size=1)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("none")
        self.updater.add("Row controller", self.diagnose)
        self.est_sub = rospy.Subscriber("row_estimate_filtered", RowEstimate, self.estimate_cb,
                                        queue_size=1)
        self.estop_sub = rospy.Subscriber("e_stop", Bool, self.e_stop_cb, queue_size=10)
        self.srv = rospy.Service("~resume", Trigger, self.resume_cb)
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate), self.step)
        self.watchdog_timer = rospy.Timer(rospy.Duration(0.01), self.watchdog)
        rospy.on_shutdown(self.stop)

    def estimate_cb(self, msg):
        est = Estimate(msg.header.stamp.to_sec(), msg.valid, msg.lateral_error,
                       msg.heading_error, msg.confidence, msg.end_of_row_distance,
                       msg.obstacle_distance)
        with self.lock:
            self.received += 1
            self.sup.set_estimate(est)

    def e_stop_cb(self, msg):
        with self.lock:
            self.sup.set_e_stop(msg.data)
        if msg.data:
            self.step(None)   # zero now, not at the next cycle

    def watchdog(self, _event):
        """Between cycles: publish the stop as soon as the estimate turns stale."""
        now = rospy.Time.now().to_sec()
        with self.lock:
            cmd = self.last_cmd
            est = self.sup.estimate
            due = (cmd is not None and cmd.speed > 0.0 and est is not None
                   and abs(now - est.stamp) > self.sup.p.max_age)
        if due:
            self.step(None)

    def resume_cb(self, _req):
        with self.lock:
            ok, text = self.sup.resume()
        rospy.loginfo("row_controller: resume: %s", text)
        return TriggerResponse(success=ok, message=text)

    def step(self, _event):
        """One control cycle (timer, or an immediate stop); publishes the command."""
        with self.lock:
            # under the lock: cycles from the timer, the watchdog and e_stop
            # are computed and published in order
            now = rospy.Time.now().to_sec()
            prev = self.last_cmd
            cmd = self.sup.step(now)
            self.last_cmd = cmd
            twist = Twist()
            twist.linear.x = cmd.speed
            twist.angular.z = cmd.angular_z
            self.cmd_pub.publish(twist)
            self.steer_pub.publish(Float64(cmd.steering_angle))
        if prev is None or (prev.state, prev.reason) != (cmd.state, cmd.reason):
            log = rospy.loginfo if cmd.state in ("running", "waiting") else rospy.logwarn
            log("row_controller: %s%s", cmd.state, (" (%s)" % cmd.reason) if cmd.reason else "")
        self.updater.update()

    def stop(self):
        try:
            self.cmd_pub.publish(Twist())
        except rospy.ROSException:
            pass

    def diagnose(self, stat):
        with self.lock:
            sup = self.sup
            cmd = self.last_cmd
            state = sup.state
            if state in _LEVEL:
                stat.summary(_LEVEL[state], state)
            else:
                stat.summary(_STOP_LEVEL.get(sup.reason, DiagnosticStatus.WARN),
                             "%s: %s" % (state, sup.reason))
            stat.add("state", state)
            stat.add("reason", sup.reason)
            stat.add("last stop reason", sup.last_stop_reason)
            stat.add("latched", sup.latched)
            stat.add("e_stop", str(sup.e_stop))
            stat.add("speed (m/s)", "%.3f" % sup.speed)
            stat.add("steering angle (rad)", "%.4f" % (cmd.steering_angle if cmd else 0.0))
            est = sup.estimate
            age = (rospy.Time.now().to_sec() - est.stamp) if est is not None else float("nan")
            stat.add("estimate age (s)", "%.3f" % age)
            stat.add("estimates received", str(self.received))
            stat.add("gap travel (m)", "%.2f" % sup.gap_travel)
            stat.add("obstacle clearance (m)", "%.2f" % sup.obstacle_clearance)
            stat.add("row end remaining (m)", "%.2f" % sup.row_end_remaining)
        return stat


def main():
    """Node ``row_controller``: pure-pursuit row following with fail-safe stops.

    Subscribed topics:
        ``row_estimate_filtered`` (orchard_perception/RowEstimate),
        ``e_stop`` (std_msgs/Bool): true stops at once, latched.
    Published topics (at ~rate; a stale-estimate or e-stop stop is also
    published at once, between cycles):
        ``cmd_vel`` (geometry_msgs/Twist): linear.x = v (m/s),
        angular.z = v tan(steer) / wheelbase (rad/s).
        ``steering_angle`` (std_msgs/Float64): front-wheel angle, rad, + left.
        ``/diagnostics``: state, reason and the last stop reason.
    Services:
        ``~resume`` (std_srvs/Trigger): re-arm after e_stop (once released),
        obstacle or row-end stops.
    Parameters (type, default, unit):
        ``~rate`` (double, 10, Hz), ``~speed`` (double, 0.36, m/s),
        ``~max_age`` (0.3, s), ``~gap_distance`` (3.0, m),
        ``~gap_steer_decay`` (1.0, m), ``~max_accel`` (0.5, m/s^2),
        ``~slowdown_decel`` (0.5, m/s^2), ``~stop_margin`` (1.0, m),
        ``~row_end_offset`` (0.5, m), ``~row_end_blind_extra`` (2.5, m),
        ``~distance_window`` (0.3, s),
        ``~confidence_full`` (0.5),
        ``~min_speed_ratio`` (0.5), ``~max_dt`` (0.5, s),
        ``~lookahead_min`` (2.5, m), ``~lookahead_gain`` (1.0, s),
        ``~tractor_config`` (string, "", path of tractor.yaml),
        ``~wheelbase`` (2.10, m), ``~max_steering_angle_deg`` (35, deg),
        ``~max_steering_rate_deg_s`` (30, deg/s), ``~max_decel`` (1.0, m/s^2),
        ``~front_overhang`` (3.2, m).
    Required tf: none.  Provided tf: none.
    """
    rospy.init_node("row_controller")
    try:
        RowControllerNode()
    except ParamError as exc:
        rospy.logfatal("row_controller: %s", exc)
        sys.exit(2)
    rospy.spin()
