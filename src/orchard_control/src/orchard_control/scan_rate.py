# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The speed a scan rate allows (no ROS).

Rule: between two scans the tractor must not travel more than
``max_travel_per_scan`` metres, so ``v <= max_travel_per_scan * rate``.

Why: every scan is one sample of the lane and of the distance to an obstacle;
between two samples the tractor drives on what the last one saw. That blind
travel adds one to one to the obstacle stop's reaction distance, which the
supervisor's ``stop_margin`` (1.0 m by default) has to absorb, and it is the
spacing of the steering's samples of the lateral error. The default 0.1 m keeps
it at a tenth of the stop margin and well under the 2.5 m pure-pursuit
look-ahead: at the LMS's native 75 Hz (500000 Bd) that is 7.5 m/s, above any
tractor speed, so it never limits a healthy RS-422 link; at 38400 Bd (10.3
scans/s at 180 deg / 1 deg) it gives 1.03 m/s, at 5.2 scans/s (0.5 deg, or
19200 Bd) 0.52 m/s.
"""

import math

__all__ = ["speed_limit_for_scan_rate"]


def speed_limit_for_scan_rate(rate_hz: float, max_travel_per_scan: float = 0.1) -> float:
    """Highest speed (m/s) that a scan rate allows.

    Highest speed (m/s) at which the tractor travels at most
    ``max_travel_per_scan`` (m) between two scans at ``rate_hz`` (scans/s).

    :param rate_hz: the scanner's scan rate, Hz; 0, negative or not finite
        means unknown: no limit (inf) from this rule (a scanner that sends
        nothing is the stale stop's case).
    :param max_travel_per_scan: m, > 0.
    :returns: m/s, or inf when the rate is unknown.
    :raises ValueError: max_travel_per_scan is not a positive finite number.
    """
    if not (math.isfinite(max_travel_per_scan) and max_travel_per_scan > 0.0):
        raise ValueError("max_travel_per_scan must be > 0 m, got %r" % (max_travel_per_scan,))
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        return float("inf")
    return max_travel_per_scan * rate_hz
