# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""ROS wrapper of the AR(k) filter: row_estimate -> row_estimate_filtered."""

import math
import threading

import rospy
import diagnostic_updater
from diagnostic_updater import DiagnosticStatusWrapper
from diagnostic_msgs.msg import DiagnosticStatus
from orchard_msgs.msg import RowEstimate

from orchard_control.ar import MODES, TimedArFilter
from orchard_control.node_util import run_node
from orchard_control.params import ParamError, as_bool, as_float, as_int


#: The node's defaults (config/ar_filter.yaml states the same; a test checks it).
DEFAULTS = {"sample_period": 0.1, "window_s": 30.0, "refit_period": 1.0, "max_order": 10,
            "enabled": True, "mode": "blend", "blend_gain": 0.5, "reset_after": 1.0}
#: Parameters that were counted in samples of whatever rate the estimates
#: came at; the model now runs on a fixed time base.
_RENAMED = {"window": "window_s (s)", "refit_every": "refit_period (s)"}


class ArFilterNode(object):
    """Moves messages and parameters; the filtering is orchard_control.ar.

    :raises ParamError: naming the first bad parameter.
    """

    def __init__(self) -> None:
        def param(name):
            return rospy.get_param("~" + name, DEFAULTS[name])

        for old, new in _RENAMED.items():
            if rospy.has_param("~" + old):
                raise ParamError(old, "is now ~%s: the model runs on a fixed time base" % new)
        self.enabled = as_bool("enabled", param("enabled"))
        max_order = as_int("max_order", param("max_order"), 1, 50)
        period = as_float("sample_period", param("sample_period"), 0.0, 10.0, lo_open=True)
        window_s = as_float("window_s", param("window_s"), (2 * max_order + 2) * period,
                            3600.0)
        refit_period = as_float("refit_period", param("refit_period"), period, window_s)
        mode = param("mode")
        if mode not in MODES:
            raise ParamError("mode", "must be one of %s, got %r" % ("|".join(MODES), mode))
        gain = as_float("blend_gain", param("blend_gain"), 0.0, 1.0)
        self.reset_after = as_float("reset_after", param("reset_after"), 0.0, lo_open=True)
        self.filters = {
            name: TimedArFilter(sample_period=period, window_s=window_s,
                                refit_period=refit_period, max_order=max_order, mode=mode,
                                blend_gain=gain)
            for name in ("lateral_error", "heading_error")
        }
        self.lock = threading.Lock()
        self.received = 0
        self.invalid = 0
        self.corrupt = 0
        self.resets = 0
        self.last_valid_stamp = None
        self.pub = rospy.Publisher("row_estimate_filtered", RowEstimate, queue_size=50)
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID("none")
        self.updater.add("AR filter", self.diagnose)
        self.sub = rospy.Subscriber("row_estimate", RowEstimate, self.callback, queue_size=50)
        self.timer = rospy.Timer(rospy.Duration(0.25), lambda _: self.updater.update())

    def callback(self, msg: RowEstimate) -> None:
        """Filter lateral (m) and heading (rad) error of a valid row_estimate; publish it."""
        with self.lock:
            self.received += 1
            if not msg.valid:
                self.invalid += 1
            elif not (math.isfinite(msg.lateral_error) and math.isfinite(msg.heading_error)):
                # a valid flag with NaN errors: corrupt, passed on as invalid
                self.corrupt += 1
                msg.valid = False
            elif self.enabled:
                stamp = msg.header.stamp.to_sec()
                if (self.last_valid_stamp is not None
                        and abs(stamp - self.last_valid_stamp) > self.reset_after):
                    # samples before a long gap are not the k previous samples
                    for f in self.filters.values():
                        f.reset(keep_model=True)
                    self.resets += 1
                self.last_valid_stamp = stamp
                msg.lateral_error = self.filters["lateral_error"].update(stamp, msg.lateral_error)
                msg.heading_error = self.filters["heading_error"].update(stamp, msg.heading_error)
        self.pub.publish(msg)

    def diagnose(self, stat: DiagnosticStatusWrapper) -> DiagnosticStatusWrapper:
        """The "AR filter" diagnostics: order, coefficients, sigma2, window fill, counters."""
        with self.lock:
            if not self.enabled:
                stat.summary(DiagnosticStatus.OK, "disabled: passing estimates through")
            elif all(f.filter.ready for f in self.filters.values()):
                stat.summary(DiagnosticStatus.OK, "filtering")
            else:
                stat.summary(DiagnosticStatus.WARN, "filling window: passing raw values")
            stat.add("enabled", str(self.enabled))
            stat.add("mode", self.filters["lateral_error"].filter.mode)
            stat.add("sample period (s)", "%g" % self.filters["lateral_error"].sample_period)
            for name, timed in self.filters.items():
                f = timed.filter
                stat.add("%s order" % name, str(f.order))
                stat.add("%s coefficients" % name,
                         " ".join("%.5g" % c for c in f.coefficients))
                stat.add("%s sigma2" % name, "%.6g" % f.sigma2)
                stat.add("%s window fill" % name, "%d/%d" % (f.fill, f.window))
                stat.add("%s FPE(1..%d)" % (name, f.max_order),
                         " ".join("%.5g" % v for v in f.fpe_values))
            stat.add("received", str(self.received))
            stat.add("invalid passed through", str(self.invalid))
            stat.add("corrupt", str(self.corrupt))
            stat.add("history resets", str(self.resets))
        return stat


def main() -> None:
    """Node ``ar_filter``: AR(k) noise removal on the row errors.

    Subscribed topics:
        ``row_estimate`` (orchard_msgs/RowEstimate)
    Published topics:
        ``row_estimate_filtered`` (orchard_msgs/RowEstimate): the same
        message with lateral_error and heading_error replaced by the AR
        estimate; every other field, and invalid estimates, passed through.
        ``/diagnostics`` (diagnostic_msgs/DiagnosticArray): order,
        coefficients, sigma2 and window fill of each series.
    Services: none.
    Parameters:
        ``~sample_period`` (double, 0.1, s: the model's time base),
        ``~window_s`` (double, 30, s), ``~refit_period`` (double, 1.0, s),
        ``~max_order`` (int, 10), ``~enabled`` (bool, true),
        ``~mode`` (string, "blend": predict|forecast|blend),
        ``~blend_gain`` (double, 0.5), ``~reset_after`` (double, 1.0, s:
        a longer gap between valid estimates restarts the sample history).
    Required tf: none.  Provided tf: none.
    """
    run_node("ar_filter", ArFilterNode)
