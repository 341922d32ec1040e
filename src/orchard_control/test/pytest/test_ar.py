# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""AR core: autocovariance, Yule-Walker/Levinson, FPE order, ArFilter."""

import math

import numpy as np
import pytest

from orchard_control import ar

# AR(4) in the paper's convention e_t = x_t + a1 x_{t-1} + ... + a4 x_{t-4},
# poles 0.8 e^{+-0.6i}, 0.6 e^{+-2.0i} (stable, well conditioned).
_ROOTS = [0.8 * np.exp(1j * 0.6), 0.8 * np.exp(-1j * 0.6),
          0.6 * np.exp(1j * 2.0), 0.6 * np.exp(-1j * 2.0)]
A_TRUE = np.real(np.poly(_ROOTS))[1:]
TOL = 0.05  # per coefficient; the asymptotic standard error at n = 2000 is ~0.02


def simulate_ar(a, n, seed, sigma=1.0, burn=500):
    rng = np.random.default_rng(seed)
    e = rng.normal(0.0, sigma, n + burn)
    x = np.zeros(n + burn)
    k = len(a)
    for t in range(k, n + burn):
        x[t] = e[t] - np.dot(a, x[t - 1::-1][:k])
    return x[burn:]


@pytest.fixture(scope="module")
def ar4():
    return simulate_ar(A_TRUE, 2000, seed=2007)


def test_autocovariance_definition():
    x = np.array([1.0, 2.0, 4.0, 3.0, 0.0])
    y = x - x.mean()
    r = ar.autocovariance(x, 3)
    want = [np.sum(y[: 5 - j] * y[j:]) / 5 for j in range(4)]
    assert r == pytest.approx(want, rel=1e-12)
    assert r.shape == (4,)


def test_ar4_coefficients_recovered(ar4):
    a, s2 = ar.yule_walker(ar4, 4)
    assert np.max(np.abs(a - A_TRUE)) < TOL, (a, A_TRUE)
    assert s2 == pytest.approx(1.0, abs=0.08)   # driving noise variance is 1
    # and within 3 asymptotic standard errors: cov(a) = sigma2 R_k^-1 / n
    r = ar.autocovariance(ar4, 4)
    rk = np.array([[r[abs(i - j)] for j in range(4)] for i in range(4)])
    se = np.sqrt(np.diag(s2 * np.linalg.inv(rk)) / ar4.size)
    assert np.all(np.abs(a - A_TRUE) < 3 * se)


def test_sigma2_is_eq24(ar4):
    a, s2 = ar.yule_walker(ar4, 4)
    r = ar.autocovariance(ar4, 4)
    assert s2 == pytest.approx(r[0] + np.dot(a, r[1:]), rel=1e-12)


def test_levinson_matches_direct_solve(ar4):
    r = ar.autocovariance(ar4, 10)
    coeffs, sigma2 = ar.levinson_durbin(r, 10)
    for k in range(1, 11):
        rk = np.array([[r[abs(i - j)] for j in range(k)] for i in range(k)])
        direct = np.linalg.solve(rk, -r[1: k + 1])
        assert coeffs[k] == pytest.approx(direct, abs=1e-10)
        assert sigma2[k] == pytest.approx(r[0] + np.dot(direct, r[1: k + 1]), rel=1e-10)


def test_fpe_picks_4(ar4):
    assert ar.select_order(ar4, max_order=10) == 4
    n = ar4.size
    orders, values, _, sigma2 = ar.fpe_all(ar4, 10)
    for k in (1, 4, 7):
        assert ar.fpe(ar4, k) == pytest.approx((n + k) / (n - k) * sigma2[k], rel=1e-12)
        assert values[k - 1] == pytest.approx(ar.fpe(ar4, k), rel=1e-12)


def test_fpe_picks_4_on_most_seeds():
    picks = [ar.select_order(simulate_ar(A_TRUE, 2000, seed=s), 10) for s in range(20)]
    assert picks.count(4) >= 14, picks
    assert min(picks) >= 4, picks   # never under-fits: the 4th lag is strong


@pytest.mark.parametrize("bad, msg", [
    ([1.0, float("nan"), 2.0, 3.0], "NaN"),
    ([1.0, float("inf"), 2.0, 3.0], "infinite"),
    ([[1.0, 2.0], [3.0, 4.0]], "1-D"),
])
def test_bad_series(bad, msg):
    with pytest.raises(ValueError, match=msg):
        ar.yule_walker(bad, 1)
    with pytest.raises(ValueError, match=msg):
        ar.autocovariance(bad, 1)


def test_bad_orders():
    x = np.random.default_rng(1).normal(size=10)
    with pytest.raises(ValueError, match="smaller than the series length"):
        ar.yule_walker(x, 10)
    with pytest.raises(ValueError, match="smaller than the series length"):
        ar.fpe(x, 12)
    with pytest.raises(ValueError, match="k must be >= 1"):
        ar.yule_walker(x, 0)
    with pytest.raises(ValueError, match=">= 0"):
        ar.autocovariance(x, -1)
    with pytest.raises(ValueError, match="integer"):
        ar.yule_walker(x, 2.5)
    with pytest.raises(ValueError, match="too short"):
        ar.autocovariance([1.0], 0)
    with pytest.raises(ValueError, match="zero variance"):
        ar.yule_walker(np.full(50, 3.0), 2)
    with pytest.raises(ValueError, match="max_order"):
        ar.select_order(x, max_order=10)


@pytest.mark.parametrize("kwargs, msg", [
    ({"window": 10, "max_order": 10}, "window"),
    ({"max_order": 0}, "max_order"),
    ({"refit_every": 0}, "refit_every"),
    ({"mode": "smooth"}, "mode"),
    ({"blend_gain": 1.5}, "blend_gain"),
    ({"window": 3.5}, "window"),
    ({"window": 100, "min_fit": 200}, "min_fit"),
])
def test_filter_bad_construction(kwargs, msg):
    with pytest.raises(ValueError, match=msg):
        ar.ArFilter(**kwargs)


def test_filter_rejects_nan_without_poisoning():
    f = ar.ArFilter(window=60, max_order=4, refit_every=5, mode="predict")
    rng = np.random.default_rng(3)
    xs = np.sin(np.arange(100) * 0.05) + rng.normal(0, 0.1, 100)
    g = ar.ArFilter(window=60, max_order=4, refit_every=5, mode="predict")
    for i, v in enumerate(xs):
        out_f = f.update(v)
        out_g = g.update(v)
        if i % 10 == 3:
            for bad in (float("nan"), float("inf")):
                with pytest.raises(ValueError, match="not finite"):
                    f.update(bad)
        assert out_f == out_g


def _slow_plus_noise(n, seed, noise=0.05):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.1   # 10 Hz
    signal = 0.2 * np.sin(2 * math.pi * t / 30.0) + 0.1 * np.sin(2 * math.pi * t / 11.0)
    return signal, signal + rng.normal(0.0, noise, n)


@pytest.mark.parametrize("mode, max_ratio", [("predict", 0.5), ("forecast", 0.5),
                                             ("blend", 0.55)])
def test_filter_lowers_noise_variance(mode, max_ratio):
    signal, x = _slow_plus_noise(3000, seed=11)
    f = ar.ArFilter(window=300, max_order=10, refit_every=10, mode=mode)
    est = np.array([f.update(v) for v in x])
    s = slice(400, None)
    ratio = np.var(est[s] - signal[s]) / np.var(x[s] - signal[s])
    print("%s: error variance ratio filtered/raw = %.3f, order %d" % (mode, ratio, f.order))
    assert ratio < max_ratio
    assert f.fitted and 1 <= f.order <= 10


def test_filter_predict_is_the_one_step_prediction():
    signal, x = _slow_plus_noise(400, seed=5)
    f = ar.ArFilter(window=200, max_order=6, refit_every=1000, min_fit=200, mode="predict")
    for v in x[:200]:
        f.update(v)
    assert f.fitted
    a, m, k = f.coefficients.copy(), f.mean, f.order
    hist = list(x[:200])
    for v in x[200:230]:
        want = m - sum(a[j] * (hist[-1 - j] - m) for j in range(k))
        assert f.update(v) == pytest.approx(want, rel=1e-12, abs=1e-12)
        hist.append(v)
    # forecast mode returns the same predictor one sample later
    g = ar.ArFilter(window=200, max_order=6, refit_every=1000, min_fit=200, mode="forecast")
    h = ar.ArFilter(window=200, max_order=6, refit_every=1000, min_fit=200, mode="predict")
    outs_g = [g.update(v) for v in x[:260]]
    outs_h = [h.update(v) for v in x[:261]]
    assert outs_g[200:259] == pytest.approx(outs_h[201:260], rel=1e-12)


def test_filter_passes_raw_until_fitted_and_after_reset():
    f = ar.ArFilter(window=50, max_order=4, refit_every=5)
    rng = np.random.default_rng(2)
    xs = rng.normal(size=80)
    for v in xs[:19]:
        assert f.update(v) == v
        assert not f.fitted
    for v in xs[19:]:
        f.update(v)
    assert f.fitted and f.fill == 50
    k = f.order
    f.reset(keep_model=True)
    assert f.fill == 0 and f.order == k
    assert f.update(1.25) == 1.25


def test_constant_series_does_not_crash():
    f = ar.ArFilter(window=40, max_order=4, refit_every=5)
    for _ in range(100):
        assert f.update(0.7) == 0.7
    assert not f.fitted


def test_filter_refit_matches_batch_functions():
    signal, x = _slow_plus_noise(500, seed=8)
    f = ar.ArFilter(window=300, max_order=10, refit_every=10 ** 6, min_fit=300)
    for v in x:
        f.update(v)
    f.refit()
    win = x[-300:]
    assert f.order == ar.select_order(win, 10)
    a, s2 = ar.yule_walker(win, f.order)
    assert f.coefficients == pytest.approx(a, rel=1e-9, abs=1e-12)
    assert f.sigma2 == pytest.approx(s2, rel=1e-9)
    assert f.mean == pytest.approx(win.mean(), rel=1e-12)
    _, values, _, _ = ar.fpe_all(win, 10)
    assert f.fpe_values == pytest.approx(values, rel=1e-9)


def test_lag_of_each_mode():
    """Delay (samples) of the estimate behind a slow sine, by least squares."""
    n = 3000
    t = np.arange(n) * 0.1
    signal = 0.2 * np.sin(2 * math.pi * t / 20.0)
    x = signal + np.random.default_rng(4).normal(0.0, 0.05, n)
    lags = {}
    for mode in ("predict", "forecast", "blend"):
        f = ar.ArFilter(window=300, max_order=10, refit_every=10, mode=mode)
        est = np.array([f.update(v) for v in x])[500:]
        errs = [np.mean((est - np.roll(signal, d)[500:]) ** 2) for d in range(-3, 8)]
        lags[mode] = int(np.argmin(errs)) - 3
    print("lag in samples behind a 20 s sine:", lags)
    assert lags["forecast"] <= lags["predict"]
    assert 0 <= lags["forecast"] <= 3 and 0 <= lags["predict"] <= 4


def test_node_defaults_are_the_package_defaults_file():
    import os

    import yaml
    from orchard_control.ar_filter_node import DEFAULTS
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config",
                        "ar_filter.yaml")
    with open(path) as f:
        assert yaml.safe_load(f) == DEFAULTS


# --- the paper's time base ---------------------------------------------------------

def _held(series, period, rate, jitter_seed=None):
    """A 10 Hz series as estimates at `rate` Hz: each estimate carries the
    value of the sample whose tick it is nearest after (a tick takes the
    first estimate from a quarter period before it; stamps s, values)."""
    n = int(len(series) * period * rate)
    t = np.arange(n) / rate
    if jitter_seed is not None:
        t = t + np.random.default_rng(jitter_seed).uniform(0.0, 0.2 / rate, n)
    idx = np.minimum(((t + 0.25 * period) / period + 1e-9).astype(int), len(series) - 1)
    return t, series[idx]


@pytest.mark.parametrize("rate", [75.0, 25.0, 10.0])
def test_model_is_fitted_on_the_time_base_whatever_the_estimate_rate(ar4, rate):
    """An AR(4) series at 10 Hz, delivered at 75, 25 or 10 estimates per
    second: the same samples, so the same order and coefficients."""
    x = ar4[:800]
    f = ar.TimedArFilter(sample_period=0.1, window_s=30.0, refit_period=1.0, max_order=10)
    t, v = _held(x, 0.1, rate, jitter_seed=1)
    outs = [f.update(ti, vi) for ti, vi in zip(t, v)]
    assert len(outs) == len(t)                       # every estimate gets an output
    assert f.filter.fill == 300                      # 30 s of samples, not 300 estimates
    ref = ar.ArFilter(window=300, max_order=10, refit_every=10)
    for xi in x[: f.filter.fill + (len(x) - 300)]:
        ref.update(xi)
    assert f.filter.order == ref.order and 1 <= ref.order <= 10
    np.testing.assert_allclose(f.filter.coefficients, ref.coefficients, atol=1e-12)


def test_output_follows_every_estimate():
    """Between samples the blend output moves with each estimate; the
    prediction part stays the model's prediction of the next sample."""
    rng = np.random.default_rng(3)
    f = ar.TimedArFilter(sample_period=0.1, window_s=20.0, refit_period=1.0, max_order=6,
                         mode="blend", blend_gain=0.5)
    t = np.arange(0, 60, 1 / 75.0)
    x = 0.2 * np.sin(2 * np.pi * t / 20.0) + rng.normal(0, 0.03, len(t))
    out, head = [], []
    for ti, xi in zip(t, x):
        out.append(f.update(ti, xi))
        head.append(f.filter._head)        # moves when an estimate becomes a sample
    out, head = np.array(out), np.array(head)
    assert f.filter.ready
    late = t > 30.0
    samples = np.count_nonzero(np.diff(head[late]))
    assert samples == pytest.approx(10 * (t[-1] - 30.0), abs=2)      # 10 Hz, not 75
    # between samples the output moves with the estimate: half of each
    # estimate's innovation is kept (blend 0.5), the prediction unchanged
    d_out, d_in = np.diff(out[late]), np.diff(x[late])
    sample = np.concatenate(([True], np.diff(head) != 0))[late]
    within = ~sample[:-1] & ~sample[1:]          # two estimates, neither a sample
    assert within.sum() > 0.6 * len(within)      # 7.5 estimates per sample
    np.testing.assert_allclose(d_out[within], 0.5 * d_in[within], atol=1e-12)
    truth = 0.2 * np.sin(2 * np.pi * t / 20.0)
    assert np.var(out[late] - truth[late]) < 0.5 * np.var(x[late] - truth[late])


@pytest.mark.parametrize("mode", ["predict", "forecast", "blend"])
def test_peek_matches_update_at_a_sample(ar4, mode):
    f1 = ar.ArFilter(window=200, max_order=8, refit_every=10, mode=mode)
    f2 = ar.ArFilter(window=200, max_order=8, refit_every=10, mode=mode)
    for xi in ar4[:400]:
        f1.update(xi)
        f2.update(xi)
    # peek(x) is what update(x) returns, when no refit happens at that sample
    f1._since_fit = f2._since_fit = 0
    assert f1.peek(ar4[400]) == pytest.approx(f2.update(ar4[400]), abs=1e-12)


def test_timed_filter_bad_arguments():
    with pytest.raises(ValueError, match="sample_period"):
        ar.TimedArFilter(sample_period=0.0)
    with pytest.raises(ValueError, match="window_s"):
        ar.TimedArFilter(sample_period=0.1, window_s=1.0, max_order=10)


def test_resample_holds_the_newest_value():
    t = [0.0, 0.03, 0.09, 0.1, 0.31]
    x = [1.0, 2.0, 3.0, 4.0, 5.0]
    np.testing.assert_array_equal(ar.resample(t, x, 0.1), [1.0, 4.0, 4.0, 4.0])


def test_skipped_ticks_and_a_clock_jump():
    f = ar.TimedArFilter(sample_period=0.1, window_s=5.0, max_order=3)
    for t in (0.0, 0.1, 0.2, 0.55, 0.6, 0.62):
        f.update(t, 1.0 + t)
    assert f.filter.fill == 5                   # 0.0, 0.1, 0.2, 0.55 (late), 0.6 (0.62 is not)
    f.update(-10.0, 1.0)                        # the clock stepped back: a new grid
    assert f.filter.fill == 6
    f.update(-9.95, 1.0)
    assert f.filter.fill == 6
