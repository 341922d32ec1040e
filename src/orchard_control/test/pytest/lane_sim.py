# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""A closed-loop kinematic lane-following simulation for the tests.

Bicycle model on base_link (rear axle), a straight lane along x with its
centreline at y = 0, a first-order steering actuator (lag, slew and angle
limits from tractor.yaml), row errors measured at 10 Hz with white noise,
passed through an optional AR filter into the Supervisor.
"""

import math

import numpy as np

from orchard_control.ar import ArFilter
from orchard_control.steering import SteeringParams
from orchard_control.supervisor import ControllerParams, Estimate, Supervisor


def run(mode=None, speed=0.36, duration=120.0, lat_noise=0.05, head_noise=math.radians(0.5),
        y0=0.3, yaw0=math.radians(4.0), seed=7, lag=0.2, blend_gain=0.5, window=300,
        slip=0.0, params=None):
    """Simulate; returns (true lateral error series m, true heading series rad).

    :param mode: None (raw errors to the controller) or an ArFilter mode.
    :param slip: rad, side slip: the tractor moves this far left of its heading
        (a cross slope: negative when the ground falls to the right).
    :param params: ControllerParams overrides (dict).
    """
    rng = np.random.default_rng(seed)
    sp = SteeringParams()
    sup = Supervisor(ControllerParams(speed=speed, **(params or {})), sp)
    sup.set_e_stop(False, 0.0)
    sup.arm()
    filters = None
    if mode is not None:
        filters = [ArFilter(window=window, max_order=10, refit_every=10, mode=mode,
                            blend_gain=blend_gain) for _ in range(2)]
    dt_sim = 0.01
    x, y, yaw, delta = 0.0, y0, yaw0, 0.0
    lat_true, head_true = [], []
    steps = int(round(duration / dt_sim))
    cmd_delta = 0.0
    v = 0.0
    for i in range(steps):
        t = i * dt_sim
        if i % 10 == 0:
            # errors at base_link in the lane convention (+: centreline left)
            e = -y * math.cos(yaw)
            psi = -yaw
            lat_true.append(e)
            head_true.append(psi)
            me = e + rng.normal(0.0, lat_noise)
            mp = psi + rng.normal(0.0, head_noise)
            if filters is not None:
                me = filters[0].update(me)
                mp = filters[1].update(mp)
            sup.set_e_stop(False, t)
            sup.set_estimate(Estimate(t, True, me, mp, 0.9), t)
            cmd = sup.step(t)
            cmd_delta, v = cmd.steering_angle, cmd.speed
        # actuator: first-order lag with slew and angle limits
        rate = (cmd_delta - delta) / lag
        rate = max(min(rate, sp.max_steering_rate), -sp.max_steering_rate)
        delta = max(min(delta + rate * dt_sim, sp.max_steering_angle), -sp.max_steering_angle)
        x += v * math.cos(yaw + slip) * dt_sim
        y += v * math.sin(yaw + slip) * dt_sim
        yaw += v * math.tan(delta) / sp.wheelbase * dt_sim
    return np.array(lat_true), np.array(head_true)


def rms_after(series, start):
    s = series[start:]
    return float(np.sqrt(np.mean(s * s)))
