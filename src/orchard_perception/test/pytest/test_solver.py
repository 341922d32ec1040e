# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""The solver: recovery of a known mount, sign conventions, outliers, degenerate input."""
import math

import numpy as np
import pytest

from calib_synth import PAPER_MOUNT, WALL, noisy_observations, poses_facing_wall
from orchard_perception.calibration.solver import (MIN_DISTANCE_SCALE_M, CalibrationError,
                                                   observation_terms, simulate_observation,
                                                   solve, wrap_half_turn, wrap_pi)


def exact(count=12, wall=WALL, mount=PAPER_MOUNT, seed=1, **kwargs):
    rng = np.random.default_rng(seed)
    return [simulate_observation(e, n, yaw, wall, mount)
            for e, n, yaw in poses_facing_wall(count, rng, wall=wall, mount=mount, **kwargs)]


def test_exact_observations_give_the_mount_exactly():
    r = solve(exact())
    assert r.x == pytest.approx(2.57, abs=1e-9)
    assert r.y == pytest.approx(-0.056, abs=1e-9)
    assert r.yaw_deg == pytest.approx(2.8, abs=1e-9)
    assert r.residual_rms_m < 1e-9
    assert r.rejected == []
    assert r.used == list(range(12))


def test_paper_mapping_a_is_lateral_b_is_forward():
    a, b, delta = solve(exact()).paper
    assert (a, b, delta) == pytest.approx((-0.056, 2.57, 2.8), abs=1e-9)


@pytest.mark.parametrize("side", [1.0, -1.0])
@pytest.mark.parametrize("reverse", [False, True])
def test_either_side_and_either_wall_point_order(side, reverse):
    wall = WALL if not reverse else (WALL[2], WALL[3], WALL[0], WALL[1])
    mount = (1.9, 0.35, -4.5)
    r = solve(exact(wall=wall, mount=mount, side=side))
    assert (r.x, r.y, r.yaw_deg) == pytest.approx(mount, abs=1e-9)


def test_signed_distances_follow_the_side():
    obs = exact(count=5, side=-1.0)
    psi, d, e, _ = observation_terms(obs)
    assert np.all(d < 0) and np.all(e < 0)
    # Facing the wall from its right: psi near +90 deg, scanner nearer than the antenna.
    assert np.all(np.abs(np.degrees(psi) - 90.0) <= 40.0 + 1e-9)
    assert np.all(np.abs(e) < np.abs(d))


def test_wall_along_the_vehicle_kappa_wraps():
    # Driving beside the wall (psi near 0 / 180): kappa crosses the 0/180 boundary.
    rng = np.random.default_rng(3)
    nu = math.degrees(math.atan2(WALL[3] - WALL[1], WALL[2] - WALL[0]))
    obs = []
    for k in range(20):
        yaw = nu + 180.0 * (k % 2) + rng.uniform(-35.0, 35.0)
        e, n = WALL[0] + 6.0 + k * 0.4, WALL[1] + 5.0 + rng.uniform(0.0, 2.0)
        obs.append(simulate_observation(e, n, yaw, WALL, (2.57, -0.056, 1.2)))
    kappas = [o.laser_wall_angle_deg for o in obs]
    assert min(kappas) < 10.0 and max(kappas) > 150.0
    r = solve(obs)
    assert (r.x, r.y, r.yaw_deg) == pytest.approx((2.57, -0.056, 1.2), abs=1e-9)


def test_paper_mount_from_30_noisy_headings():
    obs = noisy_observations(count=30, seed=5, sigma_e=0.01, sigma_kappa_deg=0.1)
    r = solve(obs)
    x, y, yaw = PAPER_MOUNT
    assert abs(r.x - x) < 0.01
    assert abs(r.y - y) < 0.01
    assert abs(r.yaw_deg - yaw) < 0.1
    assert r.residual_rms_m == pytest.approx(0.01, rel=0.4)
    assert len(r.used) == 30
    # The reported standard errors are consistent with the 1 cm noise.
    assert 0.0005 < r.y_std < 0.01 and 0.0005 < r.x_std < 0.01


def test_recovery_holds_over_many_seeds():
    # The 1 cm / 0.1 deg tolerance is met with margin, not by one lucky seed.
    errors = []
    for seed in range(20):
        r = solve(noisy_observations(count=30, seed=100 + seed))
        errors.append((abs(r.x - 2.57), abs(r.y + 0.056), abs(r.yaw_deg - 2.8)))
    errors = np.array(errors)
    assert np.all(errors[:, 2] < 0.1)
    assert np.mean(errors[:, 0] < 0.01) >= 0.95
    assert np.mean(errors[:, 1] < 0.01) >= 0.9


def test_outliers_are_rejected_and_reported():
    obs = noisy_observations(count=30, seed=11)
    obs[4].laser_wall_distance += 0.40      # the scan fitted a wrong line
    obs[17].laser_wall_distance -= 0.25
    obs[23].laser_wall_angle_deg = (obs[23].laser_wall_angle_deg + 3.0) % 180.0
    r = solve(obs)
    rejected = {rej.index: rej.reason for rej in r.rejected}
    assert set(rejected) == {4, 17, 23}
    assert "distance residual" in rejected[4] and "distance residual" in rejected[17]
    assert "yaw residual" in rejected[23]
    assert sorted(r.used) == sorted(set(range(30)) - {4, 17, 23})
    assert abs(r.x - 2.57) < 0.01 and abs(r.y + 0.056) < 0.01 and abs(r.yaw_deg - 2.8) < 0.1
    assert r.residuals_m[4] == pytest.approx(0.40, abs=0.05)


def test_no_rejection_when_disabled():
    obs = noisy_observations(count=30, seed=11)
    obs[4].laser_wall_distance += 0.40
    r = solve(obs, reject_sigma=0.0)
    assert r.rejected == [] and len(r.used) == 30
    assert abs(r.x - 2.57) > 0.005 or abs(r.y + 0.056) > 0.005


def test_same_heading_everywhere_is_degenerate():
    obs = exact(count=10, spread_deg=0.0)
    with pytest.raises(CalibrationError, match="condition number"):
        solve(obs)


def test_nearly_the_same_heading_is_degenerate():
    obs = noisy_observations(count=30, seed=2, spread_deg=0.5)
    with pytest.raises(CalibrationError, match="span only"):
        solve(obs)


def test_fewer_than_three_observations():
    with pytest.raises(CalibrationError, match="at least 3"):
        solve(exact(count=2))


def test_one_outlier_in_four_is_found():
    obs = exact(count=4)
    obs[0].laser_wall_distance += 1.0
    r = solve(obs)
    assert [rej.index for rej in r.rejected] == [0]
    assert (r.x, r.y) == pytest.approx((2.57, -0.056), abs=1e-6)


def test_an_outlier_in_three_leaves_too_few():
    obs = exact(count=3)
    obs[1].laser_wall_distance += 0.5
    with pytest.raises(CalibrationError, match="only 2 of 3 observations agree"):
        solve(obs)


def test_invalid_observations_are_named():
    obs = exact(count=5)
    obs[2].wall_e1, obs[2].wall_n1 = obs[2].wall_e0, obs[2].wall_n0
    with pytest.raises(CalibrationError, match="observation 2: the two surveyed wall points"):
        solve(obs)
    obs = exact(count=5)
    obs[3].laser_wall_distance = 0.0
    with pytest.raises(CalibrationError, match="observation 3: laser_wall_distance"):
        solve(obs)


def test_forward_model_satisfies_eq10_and_eq9():
    # simulate_observation and observation_terms are each other's inverse:
    # E - D = x sin(psi) + y cos(psi) (eq. 10 with a = y, b = x) and delta_i = yaw.
    mount = (1.3, 0.42, -7.5)
    obs = exact(count=9, mount=mount, side=-1.0, seed=4)
    psi, d, e, delta_i = observation_terms(obs)
    x, y, yaw_deg = mount
    assert e - d == pytest.approx(x * np.sin(psi) + y * np.cos(psi), abs=1e-9)
    assert np.degrees(delta_i) == pytest.approx(np.full(9, yaw_deg), abs=1e-9)


def test_wraps():
    assert float(wrap_pi(math.pi)) == pytest.approx(-math.pi)
    assert wrap_pi(np.array([3.0 * math.pi / 2.0, -0.5])) == pytest.approx([-math.pi / 2.0, -0.5])
    assert float(wrap_half_turn(math.pi / 2.0)) == pytest.approx(-math.pi / 2.0)
    assert float(wrap_half_turn(math.radians(170.0))) == pytest.approx(math.radians(-10.0))


def test_non_finite_value_and_antenna_on_the_wall_are_named():
    obs = exact(count=5)
    obs[1].antenna_n = float("nan")
    with pytest.raises(CalibrationError, match="observation 1: a value is not finite"):
        solve(obs)
    obs = exact(count=5)
    obs[4].antenna_e, obs[4].antenna_n = WALL[0], WALL[1]
    with pytest.raises(CalibrationError, match="observation 4: the antenna is 0.000 m from the "
                                               "wall line"):
        solve(obs)


def test_max_condition_is_the_limit():
    # Headings over +-12 deg: well determined for a loose limit, refused just below it.
    obs = exact(count=12, spread_deg=12.0)
    cond = solve(obs, max_condition=1e6).condition
    assert 10.0 < cond < 1e3
    assert solve(obs, max_condition=cond * 1.001).x == pytest.approx(2.57, abs=1e-9)
    with pytest.raises(CalibrationError, match="limit %.3g" % (cond * 0.999)):
        solve(obs, max_condition=cond * 0.999)


def test_rejection_limit_is_robust_sigma_of_all_residuals():
    obs = noisy_observations(count=30, seed=11)
    obs[4].laser_wall_distance += 0.40
    r = solve(obs, reject_sigma=3.0)
    limit = 3.0 * max(1.4826 * float(np.median(np.abs(r.residuals_m))), MIN_DISTANCE_SCALE_M)
    (rej,) = r.rejected
    assert rej.index == 4
    assert rej.reason == "distance residual %+.3f m exceeds %.3f m (3.0 sigma)" % (
        r.residuals_m[4], limit)
    assert np.all(np.abs(r.residuals_m[r.used]) <= limit)


def test_statistics_are_over_the_used_observations():
    obs = noisy_observations(count=30, seed=11)
    obs[9].laser_wall_distance -= 0.3
    r = solve(obs)
    assert r.used == [i for i in range(30) if i != 9]
    assert r.residual_rms_m == pytest.approx(math.sqrt(np.mean(r.residuals_m[r.used] ** 2)))
    assert r.angle_rms_deg == pytest.approx(
        math.sqrt(np.mean(r.angle_residuals_deg[r.used] ** 2)))
    assert r.yaw_std_deg == pytest.approx(
        np.std(r.angle_residuals_deg[r.used], ddof=1) / math.sqrt(29))
    assert r.psi == pytest.approx(observation_terms(obs)[0])
