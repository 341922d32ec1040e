# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Supervisor stop logic, driven by a fake clock."""

import math

import pytest

from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams, Estimate, Supervisor

DT = 0.1


class Rig(object):
    """Supervisor + fake clock.

    An estimate fed before a cycle describes the tractor where it was at the
    previous cycle (its distances are computed from the odometer then), so
    it is stamped with that cycle's time and received now. The e-stop
    heartbeat (released) arrives before every cycle while ``beat`` is true.
    """

    def __init__(self, latched="", armed=True, **kw):
        self.sup = Supervisor(ControllerParams(**kw), SteeringParams(), latched=latched)
        self.t = 100.0
        self.beat = True
        if armed:
            # the operator arms once the e-stop heartbeat is heard
            self.sup.set_e_stop(False, self.t)
            assert self.sup.arm()[0]

    def est(self, valid=True, lat=0.0, head=0.0, conf=0.9, eor=float("inf"),
            obs=None, stamp=None, unknown=float("inf")):
        # the detector's defaults: a clear corridor, or, invalid, nothing seen (NaN)
        if obs is None:
            obs = float("inf") if valid else float("nan")
        self.sup.set_estimate(Estimate(self.t - DT if stamp is None else stamp, valid, lat,
                                       head, conf, eor, obs, unknown), self.t)

    def step(self, n=1, feed=None):
        cmd = None
        for _ in range(n):
            if self.beat:
                self.sup.set_e_stop(False, self.t)
            if feed is not None:
                feed()
            cmd = self.sup.step(self.t)
            self.t += DT
        return cmd

    def drive(self, seconds=3.0):
        return self.step(int(round(seconds / DT)), feed=self.est)


def test_waits_without_estimates():
    r = Rig()
    cmd = r.step(10)
    assert cmd.speed == 0.0 and cmd.state == "waiting" and cmd.reason == "no_estimate"


def test_ramps_to_set_point():
    r = Rig()
    cmd = r.drive(3.0)
    assert cmd.speed == pytest.approx(0.36)
    assert cmd.state == "running"


def test_stale_stops_at_next_cycle():
    r = Rig()
    r.drive(3.0)
    t_last = r.t - DT
    r.est(stamp=t_last)            # the last estimate, then none
    speeds = []
    while r.t < t_last + 1.0:
        speeds.append((r.t, r.step().speed))
    t_zero = min(t for t, v in speeds if v == 0.0)
    assert all(v > 0 for t, v in speeds if t - t_last <= 0.3 + 1e-9)
    # zero at the first cycle past max_age: within 100 ms of the age limit
    assert t_zero - (t_last + 0.3) <= 0.1 + 1e-9
    assert r.sup.last_stop_reason == "stale"
    # fresh estimates: the fault latched, the tractor stays at zero
    cmd = r.drive(2.0)
    assert cmd.speed == 0.0 and cmd.reason == "stale" and r.sup.latched == "stale"
    # the operator resumes: it drives on
    assert r.sup.resume() == (True, "resumed after stale")
    assert r.drive(2.0).speed > 0.0


def test_old_stamp_is_stale_even_if_just_received():
    r = Rig()
    r.drive(2.0)
    r.est(stamp=r.t - 0.5)
    cmd = r.step()
    assert cmd.speed == 0.0 and cmd.reason == "stale"


def test_gap_holds_course_then_stops_after_gap_distance():
    r = Rig(gap_distance=3.0)
    r.drive(3.0)
    r.drive(0.5)
    for _ in range(3):
        r.step(feed=lambda: r.est(lat=0.2))   # steer left before the gap
    steer0 = r.sup.steer.value
    assert steer0 > 0
    odo0 = r.sup.odometer
    states = []
    for _ in range(200):
        cmd = r.step(feed=lambda: r.est(valid=False))
        states.append(cmd)
        if cmd.speed == 0.0:
            break
    travelled = r.sup.odometer - odo0
    assert cmd.reason == "gap" and cmd.state == "stopped"
    assert travelled == pytest.approx(3.0, abs=0.36 * DT + 1e-6)
    assert all(c.state == "gap" and c.speed == pytest.approx(0.36) for c in states[1:-1])
    # the held steering decays towards straight but keeps its sign
    assert 0.0 < states[-2].steering_angle < steer0
    assert r.sup.last_stop_reason == "gap"
    # the rows back: latched until the operator resumes
    assert r.drive(2.0).speed == 0.0 and r.sup.latched == "gap"
    assert r.sup.resume()[0]
    assert r.drive(2.0).speed > 0.0


def test_gap_distance_zero_stops_at_once():
    r = Rig(gap_distance=0.0)
    r.drive(3.0)
    cmd = r.step(feed=lambda: r.est(valid=False))
    assert cmd.speed == 0.0 and cmd.reason == "gap"


def test_e_stop_latches_until_released_and_resumed():
    r = Rig()
    r.drive(3.0)
    r.sup.set_e_stop(True, r.t)
    r.beat = False
    cmd = r.step(feed=r.est)
    assert cmd.speed == 0.0 and cmd.reason == "e_stop"
    ok, msg = r.sup.resume()
    assert not ok and "e_stop" in msg
    assert r.drive(1.0).speed == 0.0
    r.beat = True
    assert r.drive(1.0).speed == 0.0        # released, not re-armed
    ok, _ = r.sup.resume()
    assert ok
    assert r.drive(2.0).speed > 0.0
    assert r.sup.last_stop_reason == "e_stop"


def test_obstacle_inside_stopping_distance_stops_within_max_decel():
    r = Rig(max_decel=1.0, stop_margin=1.0, front_overhang=3.2)
    r.drive(3.0)
    # clearance 4.25 - 4.2 = 0.05 m < v^2 / 2a = 0.065 m
    speeds = []
    for _ in range(10):
        cmd = r.step(feed=lambda: r.est(obs=4.25))
        speeds.append(cmd.speed)
    assert cmd.speed == 0.0 and cmd.state == "stopped" and cmd.reason == "obstacle"
    prev = 0.36
    for v in speeds:
        assert prev - v <= 1.0 * DT + 1e-9
        prev = v
    # cleared: stays stopped until resume
    assert r.drive(1.0).speed == 0.0
    r.sup.resume()
    assert r.drive(3.0).speed == pytest.approx(0.36)


def test_obstacle_ahead_slows_down_and_stops_before_it():
    r = Rig(max_decel=1.0, slowdown_decel=0.5, stop_margin=1.0, front_overhang=3.2)
    r.drive(3.0)
    odo0 = r.sup.odometer
    d0 = 6.0                       # obstacle 6 m ahead of base_link, static
    cmd = None
    speeds = []
    for _ in range(400):
        moved = r.sup.odometer - odo0
        cmd = r.step(feed=lambda: r.est(obs=d0 - moved))
        speeds.append(cmd.speed)
        if cmd.state == "stopped":
            break
    gap_left = d0 - (r.sup.odometer - odo0) - 3.2
    assert cmd.reason == "obstacle"
    assert gap_left >= 1.0 - 0.05      # stopped with the margin kept
    assert gap_left <= 1.2
    assert min(speeds[:5]) == pytest.approx(0.36)   # full speed while far


def test_row_end_stop_at_offset():
    r = Rig(row_end_offset=1.0, gap_distance=3.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(5):   # the row end seen for 0.5 s (the median needs most of 0.3 s)
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(eor=3.0 - moved))
    # 4 m from odo0 to the stop point, farther than gap_distance from the gap start
    # then the rows leave the scanner's view: invalid estimates
    cmd = None
    for _ in range(400):
        cmd = r.step(feed=lambda: r.est(valid=False))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "row_end"
    assert r.sup.odometer - odo0 == pytest.approx(4.0, abs=0.02)
    assert r.drive(1.0).speed == 0.0    # latched
    r.sup.resume()
    assert r.drive(2.0).speed > 0.0


def test_standing_at_a_row_end_without_rows_keeps_the_row_end_latch():
    """Past the row end no rows are in view: that is no lane_not_found."""
    r = Rig(row_end_offset=0.5, gap_distance=3.0, acquire_timeout=2.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(400):
        moved = r.sup.odometer - odo0
        cmd = r.step(feed=lambda: r.est(eor=2.0 - moved))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "row_end"
    cmd = r.step(50, feed=lambda: r.est(valid=False))     # 5 s, past acquire_timeout
    assert (cmd.reason, cmd.state, cmd.speed) == ("row_end", "stopped", 0.0)
    assert r.sup.latched == "row_end"
    r.sup.resume()
    assert r.drive(2.0).speed > 0.0


@pytest.mark.parametrize("eor, offset", [(4.1, 0.5), (4.9, 0.5)])
def test_rows_lost_before_their_end_still_stop_at_row_end(eor, offset):
    """The detector loses the rows with the last tree ~4 m ahead of base_link."""
    r = Rig(row_end_offset=offset, gap_distance=3.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(5):
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(eor=eor - moved))
    odo_last = r.sup.odometer
    for _ in range(400):
        cmd = r.step(feed=lambda: r.est(valid=False))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "row_end"
    assert r.sup.odometer - odo0 == pytest.approx(eor + offset, abs=0.02)
    assert r.sup.odometer - odo_last > 3.0   # farther than gap_distance, blind


@pytest.mark.parametrize("eor", [6.5, 8.0, 9.4])
def test_sparse_rows_lost_far_before_their_end_still_stop_at_row_end(eor):
    """Trees 2-3 m apart: too few left in view for a row line 5-9 m before the end."""
    r = Rig(row_end_offset=0.5, gap_distance=3.0, row_end_blind_extra=7.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(5):
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(eor=eor - moved))
    for _ in range(600):
        cmd = r.step(feed=lambda: r.est(valid=False))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "row_end"
    assert r.sup.odometer - odo0 == pytest.approx(eor + 0.5, abs=0.02)


def test_row_end_far_ahead_does_not_extend_a_gap():
    r = Rig(gap_distance=3.0, row_end_blind_extra=7.0)
    r.drive(3.0)
    for _ in range(5):
        r.step(feed=lambda: r.est(eor=10.5))
    odo0 = r.sup.odometer
    for _ in range(400):
        cmd = r.step(feed=lambda: r.est(valid=False))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "gap"
    assert r.sup.odometer - odo0 == pytest.approx(3.0, abs=0.05)


def test_row_end_seen_with_valid_estimates_slows_and_stops():
    r = Rig(row_end_offset=0.5, slowdown_decel=0.5)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(400):
        moved = r.sup.odometer - odo0
        cmd = r.step(feed=lambda: r.est(eor=3.0 - moved))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "row_end"
    assert r.sup.odometer - odo0 == pytest.approx(3.5, abs=0.02)


def test_single_scan_outliers_do_not_stop():
    """A mis-fitted row line putting a trunk into the corridor in one scan."""
    r = Rig()
    r.drive(3.0)
    for i in range(60):
        obs = 3.4 if i % 3 == 0 else float("inf")      # one estimate in three
        eor = 0.1 if i % 3 == 1 else float("inf")
        cmd = r.step(feed=lambda: r.est(obs=obs, eor=eor))
        assert cmd.state == "running" and cmd.speed == pytest.approx(0.36), (i, cmd)


def test_estimate_stamped_in_the_future_is_stale():
    r = Rig(max_age=0.3)
    r.drive(1.0)
    cmd = r.step(feed=lambda: r.est(stamp=r.t + 5.0))
    assert cmd.speed == 0.0 and cmd.reason == "stale"


def test_obstacle_kept_while_the_rows_are_lost():
    # An obstacle 6 m ahead hides the rows: the detector reports invalid
    # estimates with an unknown (NaN) obstacle distance. The tractor must not
    # forget the obstacle and drive blind into it for gap_distance.
    r = Rig(max_decel=1.0, stop_margin=1.0, front_overhang=3.2, gap_distance=5.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(4):
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(obs=6.0 - moved))
    cmd = None
    for _ in range(100):
        cmd = r.step(feed=lambda: r.est(valid=False, obs=float("nan")))
        if cmd.speed == 0.0:
            break
    assert cmd.speed == 0.0 and cmd.reason == "obstacle"
    assert 6.0 - (r.sup.odometer - odo0) - 3.2 >= 1.0 - 0.05   # margin kept


def test_obstacle_seen_in_most_scans_stops():
    r = Rig()
    r.drive(3.0)
    for i in range(20):
        obs = 4.0 if i % 4 else float("inf")            # missed in one scan in four
        cmd = r.step(feed=lambda: r.est(obs=obs))
    assert cmd.state == "stopped" and cmd.reason == "obstacle"


def test_distance_window_median():
    from orchard_control.supervisor import DistanceWindow
    w = DistanceWindow(0.3)
    assert math.isinf(w.median(0.0))
    w.add(0.0, 0.0, 5.0)
    w.add(0.1, 0.1, float("nan"))       # unknown: not stored
    w.add(0.1, 0.1, 4.9)
    w.add(0.2, 0.2, float("inf"))
    assert len(w) == 3
    assert w.median(0.5) == pytest.approx(4.5)   # 5.0 - 0.5, 4.9 - 0.4, inf
    w.add(0.45, 0.45, float("inf"))              # 0.0 and 0.1 leave the window
    assert len(w) == 2 and math.isinf(w.median(0.5))


def test_low_confidence_slows_down():
    r = Rig()
    cmd = r.step(40, feed=lambda: r.est(conf=0.1))
    assert cmd.speed == pytest.approx(0.36 * (0.5 + 0.5 * 0.2))


def test_steering_rate_limited_and_no_steering_at_standstill():
    r = Rig()
    r.drive(3.0)
    before = r.sup.steer.value
    cmd = r.step(feed=lambda: r.est(lat=1.0))
    assert cmd.steering_angle - before == pytest.approx(math.radians(3.0))
    assert cmd.angular_z == pytest.approx(cmd.speed * math.tan(cmd.steering_angle) / 2.10)
    r.sup.set_e_stop(True, r.t)
    r.beat = False
    held = r.step(feed=lambda: r.est(lat=-1.0)).steering_angle
    assert held == pytest.approx(cmd.steering_angle)


@pytest.mark.parametrize("kwargs, name", [
    ({"speed": -1.0}, "speed"),
    ({"max_age": 0.0}, "max_age"),
    ({"gap_distance": float("nan")}, "gap_distance"),
    ({"max_decel": 0.5, "slowdown_decel": 0.8}, "slowdown_decel"),
    ({"bogus": 1.0}, "bogus"),
    ({"speed": "fast"}, "speed"),
])
def test_bad_params(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ControllerParams(**kwargs)


def test_package_defaults_file_holds_the_core_defaults():
    """config/row_controller.yaml (loaded first by every launch file) states
    ControllerParams' own defaults, so the README (checked against the file)
    states both."""
    import os

    import yaml
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config",
                        "row_controller.yaml")
    with open(path) as f:
        loaded = yaml.safe_load(f)
    core = ControllerParams()
    steering = SteeringParams()
    for name, value in loaded.items():
        if name in ("lookahead_min", "lookahead_gain"):
            assert getattr(steering, name) == pytest.approx(value), name
        elif name == "guided":
            assert value is Supervisor(core).guided, name
        else:
            assert getattr(core, name) == pytest.approx(value), name


def test_distance_window_never_ties():
    """An even split between "unknown" and "clear" is decided by the newest
    odd number of entries, never silently as clear."""
    from orchard_control.supervisor import UNKNOWN, DistanceWindow
    w = DistanceWindow(1.0)
    w.add(0.0, 0.0, float("inf"))
    w.add(0.1, 0.0, UNKNOWN)
    assert w.median(0.0) == UNKNOWN
    w.add(0.2, 0.0, float("inf"))
    w.add(0.3, 0.0, UNKNOWN)
    assert w.median(0.0) == UNKNOWN          # newest three: unknown, clear, unknown
    w.add(0.4, 0.0, float("inf"))
    assert w.median(0.0) == float("inf")     # five: three clear, two unknown


def test_obstacle_on_its_own_way_stops_the_tractor_without_a_lane():
    # Rows lost (a gap, the last metres before a row end), a post straight
    # ahead: the invalid estimates still carry it, and the tractor stops.
    r = Rig(gap_distance=3.0, stop_margin=1.0, front_overhang=3.2, max_decel=1.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    post = 3.2 + 1.0 + 2.5           # m ahead of base_link when the rows are lost
    for _ in range(100):
        moved = r.sup.odometer - odo0
        cmd = r.step(feed=lambda: r.est(valid=False, obs=post - moved))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "obstacle"
    assert r.sup.odometer - odo0 < post - 3.2   # the bumper short of it


def test_a_lone_sighting_on_its_own_way_does_not_stop():
    # One scan out of many: the median over distance_window rejects it, as in the lane.
    r = Rig(gap_distance=3.0, distance_window=0.3)
    r.drive(3.0)
    cmds = []
    for k in range(15):
        cmds.append(r.step(feed=lambda: r.est(valid=False, obs=5.0 if k == 3 else float("nan"))))
    assert all(c.reason != "obstacle" for c in cmds)


def test_own_way_clear_never_clears_the_lane_corridor():
    # The lane showed an obstacle 9 m ahead; the rows are then lost and the
    # own way reads clear (NaN): the obstacle stays, counted down.
    r = Rig(gap_distance=20.0, stop_margin=1.0, front_overhang=3.2)
    r.drive(3.0)
    odo0 = r.sup.odometer
    for _ in range(3):
        moved = r.sup.odometer - odo0
        r.step(feed=lambda: r.est(obs=9.0 - moved))
    for _ in range(200):
        cmd = r.step(feed=lambda: r.est(valid=False, obs=float("nan")))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "obstacle"
    assert r.sup.odometer - odo0 < 9.0 - 3.2


def test_own_way_hidden_by_unreadable_beams_stops_before_where_it_is_hidden():
    r = Rig(gap_distance=20.0, stop_margin=1.0, front_overhang=3.2, max_decel=1.0)
    r.drive(3.0)
    odo0 = r.sup.odometer
    hidden = 3.2 + 1.0 + 3.0          # m ahead of base_link where the way is hidden
    for _ in range(100):
        moved = r.sup.odometer - odo0
        cmd = r.step(feed=lambda: r.est(valid=False, unknown=hidden - moved))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "obstacle"
    assert r.sup.odometer - odo0 < hidden - 3.2


def test_one_valid_scan_does_not_forget_the_own_way_sightings():
    # Rows lost with a post ahead on the own way; a lone valid estimate with
    # a clear corridor among them does not clear it (one vote in the median).
    r = Rig(gap_distance=20.0, stop_margin=1.0, front_overhang=3.2, max_decel=1.0,
            distance_window=0.5)
    r.drive(3.0)
    odo0 = r.sup.odometer
    post = 3.2 + 1.0 + 2.0
    for k in range(100):
        moved = r.sup.odometer - odo0
        valid = k == 4
        cmd = r.step(feed=lambda: r.est(valid=valid, obs=float("inf") if valid else post - moved))
        if cmd.state == "stopped":
            break
    assert cmd.reason == "obstacle"
    assert r.sup.odometer - odo0 < post - 3.2


def test_an_estimate_stamped_not_a_time_is_stale():
    r = Rig()
    r.drive(3.0)
    cmd = r.step(feed=lambda: r.est(stamp=float("nan")))
    assert cmd.speed == 0.0 and cmd.reason == "stale"
