# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The tractor's field models: the suspension's response (resonance,
damping), vibration growing with speed on rough ground, the steering's dead
band and backlash, the side slip on a cross slope, and the IMU reading
against the simulator's attitude."""
import copy
import dataclasses
import math

import numpy as np
import pytest

from orchard_sim.sim import GRAVITY, ImuNoise, Simulator
from orchard_sim.vehicle import Bicycle, ChassisAttitude, SuspensionAxis
from orchard_sim.world import parse_world
from orchard_tractor import Suspension, laser_on_base, parse_laser_in_antenna

DT = 0.005


def transmissibility(r, zeta):
    return math.sqrt(1 + (2 * zeta * r) ** 2) / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)


@pytest.mark.parametrize("ratio", [0.25, 0.7, 1.0, 1.5, 3.0])
def test_suspension_follows_the_ground_with_the_transmissibility(ratio):
    fn, zeta = 2.0, 0.3
    axis = SuspensionAxis(Suspension(fn, zeta))
    f = ratio * fn
    amp = math.radians(1.0)
    axis.reset(0.0)
    out = []
    n = int(round(12.0 / DT))
    for i in range(1, n + 1):
        axis.step(amp * math.sin(2 * math.pi * f * i * DT), DT)
        out.append(axis.angle)
    steady = np.array(out[n // 2:])
    gain = (steady.max() - steady.min()) / (2 * amp)
    assert gain == pytest.approx(transmissibility(ratio, zeta), rel=0.02)


def test_resonance_peaks_near_the_natural_frequency():
    fn, zeta = 2.0, 0.3
    gains = []
    freqs = np.linspace(0.5, 4.0, 15)
    for f in freqs:
        axis = SuspensionAxis(Suspension(fn, zeta))
        axis.reset(0.0)
        out = []
        for i in range(1, 2001):
            axis.step(math.sin(2 * math.pi * f * i * DT), DT)
            out.append(axis.angle)
        gains.append(np.ptp(out[1000:]) / 2)
    peak = freqs[int(np.argmax(gains))]
    assert 1.5 <= peak <= 2.0          # sqrt(1 - 2 zeta^2)... the base-excited peak below fn
    assert max(gains) == pytest.approx(1.0 / (2 * zeta) * math.sqrt(1 + 4 * zeta ** 2),
                                       rel=0.1)


def test_damping_ratio_from_the_free_decay():
    fn, zeta = 2.0, 0.15
    axis = SuspensionAxis(Suspension(fn, zeta))
    axis.reset(0.0)
    axis.angle = 0.02          # released from a tilt on level ground
    out = []
    for i in range(int(round(3.0 / DT))):
        axis.step(0.0, DT)
        out.append(axis.angle)
    out = np.array(out)
    peaks = [i for i in range(1, len(out) - 1) if out[i - 1] < out[i] >= out[i + 1] and out[i] > 0]
    delta = math.log(out[peaks[0]] / out[peaks[1]])
    assert delta / math.sqrt(4 * math.pi ** 2 + delta ** 2) == pytest.approx(zeta, rel=0.05)
    period = (peaks[1] - peaks[0]) * DT
    assert period == pytest.approx(1.0 / (fn * math.sqrt(1 - zeta ** 2)), rel=0.03)


def test_rigid_chassis_takes_the_ground():
    c = ChassisAttitude(None)
    c.settle(0.0, 0.0)
    c.step(0.01, -0.02, DT)
    assert (c.roll, c.pitch) == (0.01, -0.02)
    assert c.roll_rate == pytest.approx(0.01 / DT) and c.pitch_rate == pytest.approx(-0.02 / DT)


def make(raw, cfg, calibration):
    return Simulator(parse_world(raw), cfg, laser_on_base(cfg, parse_laser_in_antenna(calibration)))


def rough_lane(raw_world, amplitude=0.02, wavelength=1.2):
    raw_world["rows"] = [{"start": [0.0, 2.5], "end": [80.0, 2.5], "tree_spacing": 4.0,
                          "trunk_radius": 0.05},
                         {"start": [0.0, -2.5], "end": [80.0, -2.5], "tree_spacing": 4.0,
                          "trunk_radius": 0.05}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["goal_along_lane"] = 70.0
    raw_world["terrain"] = {"roughness": {"amplitude_m": amplitude, "wavelength_m": wavelength}}
    raw_world["seed"] = 11
    return raw_world


def attitude_over_the_same_ground(sim, speed, s0=5.0, s1=35.0):
    """(roll, pitch, roll rate, pitch rate) sampled while base_link is in [s0, s1]."""
    tr = sim.tractor
    tr.v = speed
    out = []
    while tr.x < s1:
        sim.command(speed, 0.0)
        sim.step(DT)
        if tr.x >= s0:
            out.append((sim.chassis.roll, sim.chassis.pitch, sim.chassis.roll_rate,
                        sim.chassis.pitch_rate))
    return np.array(out)


def test_vibration_grows_with_speed(raw_world, tractor_cfg, calibration):
    # wavelengths 0.6-2.4 m: at the paper's 0.36-1.43 m/s the bumps come at
    # 0.15-2.4 Hz, below sqrt(2) f_n = 2.8 Hz where the gain exceeds 1
    cfg = dataclasses.replace(tractor_cfg, suspension=Suspension(2.0, 0.3))
    raw = rough_lane(raw_world)
    rms = []
    for v in (0.36, 0.62, 0.86, 1.23, 1.43):
        a = attitude_over_the_same_ground(make(copy.deepcopy(raw), cfg, calibration), v)
        a = a - a.mean(axis=0)
        rms.append(np.sqrt(np.mean(a ** 2, axis=0)))
        print("v %.2f m/s: roll %.3f pitch %.3f deg, rates %.2f %.2f deg/s"
              % ((v,) + tuple(np.degrees(rms[-1]))))
    rms = np.array(rms)
    # the bumps come faster towards the resonance: the chassis rolls and
    # pitches more at every speed step, and its rates grow faster still
    assert np.all(np.diff(rms[:, 0]) > 0) and np.all(np.diff(rms[:, 1]) > 0)
    assert rms[-1, 0] > 1.2 * rms[0, 0] and rms[-1, 1] > 1.2 * rms[0, 1]
    assert np.all(np.diff(rms[:, 2]) > 0) and rms[-1, 2] > 4.0 * rms[0, 2]
    # rigid: what the ground imposes, the same at every speed
    rigid = []
    for v in (0.36, 1.43):
        a = attitude_over_the_same_ground(make(copy.deepcopy(raw), tractor_cfg, calibration), v)
        rigid.append(np.std(a[:, :2], axis=0))
    assert rigid[1] == pytest.approx(rigid[0], rel=0.05)


# --- steering dead band and backlash -----------------------------------------------------


def quick(cfg, **kw):
    return dataclasses.replace(cfg, steering_lag_s=0.05, max_steering_rate=math.radians(200),
                               **kw)


def settle(bike, steer, seconds=2.0):
    bike.command(0.0, steer)
    for _ in range(int(round(seconds / DT))):
        bike.step(DT)
    return bike.steer


def test_dead_band_holds_small_commands_and_settles_short(tractor_cfg):
    db = math.radians(2.0)
    b = Bicycle(quick(tractor_cfg, steering_deadband=db))
    assert settle(b, math.radians(0.8)) == 0.0                   # within +-1 deg: still
    assert settle(b, math.radians(10.0)) == pytest.approx(math.radians(9.0), abs=1e-4)
    assert settle(b, math.radians(9.5)) == pytest.approx(math.radians(9.0), abs=1e-4)
    assert settle(b, math.radians(-5.0)) == pytest.approx(math.radians(-4.0), abs=1e-4)
    ideal = Bicycle(quick(tractor_cfg))
    assert settle(ideal, math.radians(0.8)) == pytest.approx(math.radians(0.8), abs=1e-5)


def test_backlash_is_a_play_between_servo_and_wheels(tractor_cfg):
    bl = math.radians(3.0)
    b = Bicycle(quick(tractor_cfg, steering_backlash=bl))
    # from the middle of the play, the first 1.5 deg of servo travel moves nothing
    assert settle(b, math.radians(1.4)) == 0.0
    assert b.actuator == pytest.approx(math.radians(1.4), abs=1e-5)
    # beyond it the wheels are dragged 1.5 deg behind
    assert settle(b, math.radians(8.0)) == pytest.approx(math.radians(6.5), abs=1e-5)
    # reversing: the servo crosses the whole 3 deg play before the wheels move
    assert settle(b, math.radians(5.5)) == pytest.approx(math.radians(6.5), abs=1e-5)
    assert settle(b, math.radians(2.0)) == pytest.approx(math.radians(3.5), abs=1e-5)
    # a hysteresis loop 3 deg wide: going up the wheels lag by +1.5, going down by -1.5
    up = settle(b, math.radians(10.0))
    settle(b, math.radians(14.0))
    down = settle(b, math.radians(10.0))
    assert up - down == pytest.approx(-bl, abs=1e-5)


# --- side slip ---------------------------------------------------------------------------


def cross_slope(raw_world, deg):
    raw_world["rows"] = [{"start": [0.0, 2.5], "end": [80.0, 2.5], "tree_spacing": 4.0,
                          "trunk_radius": 0.05},
                         {"start": [0.0, -2.5], "end": [80.0, -2.5], "tree_spacing": 4.0,
                          "trunk_radius": 0.05}]
    raw_world["start_pose"] = [0.0, 0.0, 0.0]
    raw_world["terrain"] = {"slope_deg": {"across": deg}}
    return raw_world


@pytest.mark.parametrize("slope_deg", [4.0, -6.0])
def test_side_slip_on_a_cross_slope(raw_world, tractor_cfg, calibration, slope_deg):
    k = 0.3
    cfg = dataclasses.replace(tractor_cfg, side_slip_coefficient=k)
    sim = make(cross_slope(raw_world, slope_deg), cfg, calibration)
    sim.tractor.v = 1.2
    for _ in range(int(round(10.0 / DT))):
        sim.command(1.2, 0.0)
        sim.step(DT)
    tr = sim.tractor
    # straight ahead in heading, drifting downhill: the left side up (a slope
    # rising to the left) pushes the tractor to the right
    assert tr.yaw == pytest.approx(0.0, abs=1e-12)
    assert tr.y == pytest.approx(-k * 1.2 * 10.0 * math.sin(math.radians(slope_deg)), rel=1e-3)
    assert sim.ground_roll == pytest.approx(math.radians(slope_deg), abs=1e-9)
    # no slip without the coefficient, or standing still
    flat = make(cross_slope(raw_world, slope_deg), tractor_cfg, calibration)
    for _ in range(200):
        flat.command(1.2, 0.0)
        flat.step(DT)
    assert flat.tractor.y == 0.0
    still = make(cross_slope(raw_world, slope_deg), cfg, calibration)
    for _ in range(200):
        still.step(DT)
    assert still.tractor.y == 0.0


# --- IMU --------------------------------------------------------------------------------


def rpy_of(q):
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


NO_NOISE = ImuNoise(0.0, 0.0, 0.0, 0.0)


def test_imu_attitude_is_the_simulators(raw_world, tractor_cfg, calibration):
    cfg = dataclasses.replace(tractor_cfg, suspension=Suspension(2.0, 0.3))
    raw = rough_lane(raw_world, amplitude=0.03)
    raw["terrain"]["slope_deg"] = {"along": 2.0, "across": -3.0}
    sim = make(raw, cfg, calibration)
    worst = 0.0
    for i in range(3000):
        sim.command(1.2, 0.02 * math.sin(0.01 * i))
        sim.step(DT)
        if i % 25 == 0:
            m = sim.imu(NO_NOISE)
            got = rpy_of(m.orientation)
            assert m.truth_rpy == sim.attitude()
            worst = max(worst, max(abs(a - b) for a, b in zip(got, sim.attitude())))
    assert worst < 1e-9
    assert abs(sim.chassis.roll) > 0.01       # the attitude was far from level


def test_imu_at_rest_on_a_slope_reads_gravity(raw_world, tractor_cfg, calibration):
    raw = cross_slope(raw_world, 4.0)
    raw["terrain"]["slope_deg"]["along"] = -3.0     # downhill along the rows: nose down
    sim = make(raw, tractor_cfg, calibration)
    for _ in range(20):
        sim.step(DT)
    m = sim.imu(NO_NOISE)
    roll, pitch, _ = sim.attitude()
    assert pitch == pytest.approx(math.radians(3.0), abs=1e-9)
    assert roll == pytest.approx(math.radians(4.0), abs=1e-9)
    ax, ay, az = m.linear_acceleration
    # the specific force is gravity's reaction, up in map, seen from base_link
    assert ax == pytest.approx(-GRAVITY * math.sin(pitch), abs=1e-9)
    assert ay == pytest.approx(GRAVITY * math.cos(pitch) * math.sin(roll), abs=1e-9)
    assert az == pytest.approx(GRAVITY * math.cos(pitch) * math.cos(roll), abs=1e-9)
    assert m.angular_velocity == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


def test_imu_rates_and_acceleration_in_a_turn(raw_world, tractor_cfg, calibration):
    raw = cross_slope(raw_world, 0.0)
    raw["rows"] = [{"start": [100.0, 100.0], "end": [110.0, 100.0], "tree_spacing": 1.0,
                    "trunk_radius": 0.1}]
    sim = make(raw, tractor_cfg, calibration)
    for _ in range(2000):
        sim.command(1.0, 0.2)
        sim.step(DT)
    m = sim.imu(NO_NOISE)
    tr = sim.tractor
    assert m.angular_velocity[2] == pytest.approx(tr.yaw_rate, abs=1e-12)
    # centripetal: v * yaw rate to the left
    assert m.linear_acceleration[1] == pytest.approx(tr.v * tr.yaw_rate, rel=0.01)
    assert m.linear_acceleration[0] == pytest.approx(0.0, abs=1e-3)


def test_imu_noise_and_covariances(raw_world, tractor_cfg, calibration):
    nz = ImuNoise(orientation_std=math.radians(0.2), yaw_std=math.radians(1.0), gyro_std=0.002,
                  accel_std=0.02)
    sim = make(raw_world, tractor_cfg, calibration)
    sim.step(DT)
    samples = [sim.imu(nz) for _ in range(4000)]
    rpy = np.array([rpy_of(s.orientation) for s in samples])
    w = np.array([s.angular_velocity for s in samples])
    f = np.array([s.linear_acceleration for s in samples])
    assert np.std(rpy[:, 0]) == pytest.approx(nz.orientation_std, rel=0.05)
    assert np.std(rpy[:, 2]) == pytest.approx(nz.yaw_std, rel=0.05)
    assert np.std(w, axis=0) == pytest.approx([0.002] * 3, rel=0.05)
    assert np.std(f, axis=0) == pytest.approx([0.02] * 3, rel=0.05)
    assert np.mean(f[:, 2]) == pytest.approx(GRAVITY, abs=0.002)
    c = samples[0]
    assert c.orientation_covariance[0] == pytest.approx(nz.orientation_std ** 2)
    assert c.orientation_covariance[8] == pytest.approx(nz.yaw_std ** 2)
    assert c.angular_velocity_covariance[4] == pytest.approx(0.002 ** 2)
    assert c.linear_acceleration_covariance[8] == pytest.approx(0.02 ** 2)
    assert c.orientation_covariance[1] == 0.0
