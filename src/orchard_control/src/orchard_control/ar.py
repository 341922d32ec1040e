# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""AR(k) noise removal for the row error series (Barawid et al. 2007, sec. 3.3).

Sign convention (the paper's eq. 17)::

    e_t = x_t + a_1 x_{t-1} + ... + a_k x_{t-k}

with e_t white noise.  The coefficients solve the Yule-Walker equations
``R_k a = -A_k`` (eqs. 19-22; eq. 19 as printed is garbled, it is
``a = -R_k^{-1} A_k``) on the sample autocovariances, the residual variance is
``sigma2 = R(0) + a_1 R(1) + ... + a_k R(k)`` (eq. 24) and the order minimises
Akaike's final prediction error ``FPE(k) = (n + k) / (n - k) * sigma2``
(eq. 23).

Everything here is numpy only (no ROS).  All functions raise ``ValueError``
with a message naming the problem on bad input.
"""

import math
from typing import List, Optional, Tuple

import numpy as np
import numpy.typing as npt

__all__ = [
    "autocovariance", "levinson_durbin", "yule_walker", "fpe", "fpe_all",
    "select_order", "ArFilter", "TimedArFilter", "resample", "MODES",
]

#: Filter outputs, see :class:`ArFilter`.
MODES = ("predict", "forecast", "blend")

# Relative floor of the prediction error variance: below it the series is
# (numerically) perfectly predictable and higher orders carry no information.
_REL_EPS = 1e-12


def _as_series(x, name="x"):
    """Return x as a finite 1-D float64 array or raise ValueError."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError("%s must be a 1-D series, got shape %s" % (name, arr.shape))
    if not np.all(np.isfinite(arr)):
        raise ValueError("%s contains NaN or infinite values" % name)
    return arr


def _check_order(k, n, name="k"):
    if isinstance(k, bool) or int(k) != k:
        raise ValueError("%s must be an integer, got %r" % (name, k))
    k = int(k)
    if k < 0:
        raise ValueError("%s must be >= 0, got %d" % (name, k))
    if k >= n:
        raise ValueError("%s=%d must be smaller than the series length n=%d" % (name, k, n))
    return k


def autocovariance(x: npt.ArrayLike, k: int) -> np.ndarray:
    """Sample autocovariances R(0..k) of a series.

    ``R(j) = 1/n * sum_{t=1}^{n-j} (x_t - m)(x_{t+j} - m)`` with m the series
    mean and divisor n (the biased estimate, which keeps the Toeplitz matrix
    R_k positive definite).

    :param x: 1-D finite series, n >= 2 samples (any unit u).
    :param k: largest lag, 0 <= k < n.
    :returns: float64 array of length k + 1 (unit u^2).
    :raises ValueError: NaN/Inf in x, n < 2, or k out of range.
    """
    arr = _as_series(x)
    n = arr.size
    if n < 2:
        raise ValueError("series too short: n=%d, need at least 2 samples" % n)
    k = _check_order(k, n)
    y = arr - arr.mean()
    out = np.empty(k + 1)
    for j in range(k + 1):
        out[j] = np.dot(y[: n - j], y[j:])
    out /= n
    return out


def _levinson(r, k):
    """Levinson-Durbin on a list of floats R(0..k); plain-Python, for small k.

    :returns: (coeffs, sigma2) as lists of lists / floats, indexed by order.
    """
    r0 = r[0]
    coeffs = [[]]
    sigma2 = [r0]
    a = []
    err = r0
    for m in range(1, k + 1):
        # reflection coefficient of order m in the e_t = x_t + sum a_j x_{t-j} convention
        acc = r[m]
        for j in range(m - 1):
            acc += a[j] * r[m - 1 - j]
        kappa = -acc / err
        a = [a[j] + kappa * a[m - 2 - j] for j in range(m - 1)] + [kappa]
        err_new = err * (1.0 - kappa * kappa)
        if not err_new > _REL_EPS * r0:
            break
        err = err_new
        coeffs.append(a)
        # eq. 24 evaluated directly (equals err up to rounding)
        s2 = r0
        for j in range(m):
            s2 += a[j] * r[j + 1]
        sigma2.append(s2)
    return coeffs, sigma2


def levinson_durbin(r: npt.ArrayLike, k: int) -> Tuple[List[np.ndarray], List[float]]:
    """Solve the Yule-Walker equations for all orders 1..k in one recursion.

    Exact (in exact arithmetic identical to solving ``R_m a = -A_m`` for each
    m); O(k^2).

    :param r: autocovariances R(0..k), R(0) > 0 (unit of the series squared).
    :param k: highest order.
    :returns: (coeffs, sigma2) where coeffs[m] is the array a_1..a_m of the
        order-m model (coeffs[0] is empty) and sigma2[m] the order-m residual
        variance ``R(0) + sum_j a_j R(j)``.  If the series becomes perfectly
        predictable at order m0 < k (prediction error below 1e-12 R(0)),
        the lists stop at m0.
    :raises ValueError: R(0) <= 0 (a constant series) or too few lags.
    """
    r = np.asarray(r, dtype=np.float64)
    if r.ndim != 1 or r.size < k + 1:
        raise ValueError("need autocovariances R(0..%d), got %d values" % (k, r.size))
    if not np.all(np.isfinite(r[: k + 1])):
        raise ValueError("autocovariances contain NaN or infinite values")
    if not r[0] > 0.0:
        raise ValueError("series has zero variance (R(0)=%g): AR model undefined" % r[0])
    coeffs, sigma2 = _levinson(r[: k + 1].tolist(), k)
    return [np.array(c, dtype=np.float64) for c in coeffs], sigma2


def yule_walker(x: npt.ArrayLike, k: int) -> Tuple[np.ndarray, float]:
    """AR(k) coefficients of a series by Yule-Walker / Levinson-Durbin.

    :param x: 1-D finite series of n samples (any unit).
    :param k: model order, 1 <= k < n.
    :returns: (a, sigma2): a = [a_1 .. a_k] in the paper's sign convention,
        sigma2 = R(0) + sum a_j R(j) (eq. 24, unit of x squared).
    :raises ValueError: bad series, k out of range, constant series, or a
        series that is perfectly predictable below order k.
    """
    arr = _as_series(x)
    n = arr.size
    k = _check_order(k, n)
    if k < 1:
        raise ValueError("k must be >= 1, got %d" % k)
    coeffs, sigma2 = levinson_durbin(autocovariance(arr, k), k)
    if len(coeffs) <= k:
        raise ValueError("series is perfectly predictable at order %d < k=%d"
                         % (len(coeffs) - 1, k))
    return coeffs[k].copy(), sigma2[k]


def fpe(x: npt.ArrayLike, k: int) -> float:
    """Akaike's final prediction error of the AR(k) fit (eq. 23).

    :param x: 1-D finite series of n samples (any unit).
    :param k: model order, 1 <= k < n.
    :returns: (n + k) / (n - k) * sigma2(k) (unit of x squared).
    :raises ValueError: as :func:`yule_walker`.
    """
    arr = _as_series(x)
    _, s2 = yule_walker(arr, k)
    n = arr.size
    return (n + k) / (n - k) * s2


def fpe_all(x: npt.ArrayLike, max_order: int = 10
            ) -> Tuple[np.ndarray, np.ndarray, List[np.ndarray], List[float]]:
    """FPE(k) for k = 1..max_order from a single Levinson recursion.

    :param x: 1-D finite series of n samples (any unit).
    :param max_order: highest order, 1 <= max_order < n.
    :returns: (orders, fpe_values, coeffs, sigma2) with coeffs/sigma2 as from
        :func:`levinson_durbin` (indexed by order); FPE in the unit of x squared.
    :raises ValueError: bad series, max_order out of range, constant series.
    """
    arr = _as_series(x)
    n = arr.size
    max_order = _check_order(max_order, n, "max_order")
    if max_order < 1:
        raise ValueError("max_order must be >= 1, got %d" % max_order)
    coeffs, sigma2 = levinson_durbin(autocovariance(arr, max_order), max_order)
    orders = np.arange(1, len(coeffs))
    values = np.array([(n + m) / (n - m) * sigma2[m] for m in orders])
    return orders, values, coeffs, sigma2


def select_order(x: npt.ArrayLike, max_order: int = 10) -> int:
    """The order k in 1..max_order minimising FPE(k) (Akaike's method).

    One autocovariance pass and one Levinson recursion give every order.

    :param x: 1-D finite series of n samples (any unit).
    :param max_order: highest order tried, 1 <= max_order < n.
    :returns: the order k.
    :raises ValueError: as :func:`fpe_all`, or a series perfectly predictable
        at order 0.
    """
    orders, values, _, _ = fpe_all(x, max_order)
    if orders.size == 0:
        raise ValueError("series is perfectly predictable at order 0")
    return int(orders[int(np.argmin(values))])


class ArFilter(object):
    """Sliding-window AR(k) filter for one error series.

    Keeps the last ``window`` samples.  Every ``refit_every`` samples (once at
    least ``min_fit`` are there) it recomputes R(0..max_order) over the window
    (mean removed, O(window * max_order)), runs one Levinson recursion and
    keeps the order with the smallest FPE, its coefficients a_1..a_k and the
    window mean m.

    What :meth:`update` returns for a new sample x_t, with
    ``p(t) = m - sum_{j=1..k} a_j (x_{t-j} - m)`` the model's one-step
    prediction of x_t from the k samples before it:

    * ``"predict"`` (the paper): p(t).  x_t itself is not used in its own
      estimate (it enters the window for later steps), so the white-noise part
      of x_t is removed entirely; the estimate is built from samples 1..k
      periods old and trails the signal by about 1 + the centroid of the
      prediction weights, i.e. roughly 1-3 sample periods for a slow signal.
    * ``"forecast"``: p(t + 1) = m - sum a_j (x_{t+1-j} - m), the model's
      prediction of the next sample made from x_t..x_{t-k+1}.  The same
      predictor one step later, so exactly one sample period less lag than
      ``"predict"`` at the same noise reduction; it is what holds during the
      control period that follows.
    * ``"blend"``: p(t) + g (x_t - p(t)), g = ``blend_gain`` in [0, 1]: a
      fixed-gain correction of the prediction by the innovation (g = 0 is
      ``"predict"``, g = 1 the raw value); lag and noise both between.

    Until the first fit, and after :meth:`reset` until k new samples are in,
    the raw value is passed through (``fitted``/``ready`` tell which).
    """

    def __init__(self, window: int = 300, max_order: int = 10, refit_every: int = 10,
                 min_fit: Optional[int] = None, mode: str = "blend",
                 blend_gain: float = 0.5) -> None:
        """
        :param window: samples kept for the fit, >= 2 * max_order + 2.
        :param max_order: highest AR order tried by FPE, >= 1.
        :param refit_every: samples between refits, >= 1.
        :param min_fit: samples needed before the first fit (default
            max(20, 5 * max_order), at most window).
        :param mode: "predict", "forecast" or "blend" (see the class doc).
        :param blend_gain: g of the "blend" mode, 0..1.
        :raises ValueError: naming the first argument out of range.
        """
        def _int(name, v, lo):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
                raise ValueError("%s must be an integer, got %r" % (name, v))
            if v < lo:
                raise ValueError("%s must be >= %d, got %d" % (name, lo, v))
            return int(v)

        self.max_order = _int("max_order", max_order, 1)
        self.window = _int("window", window, 2 * self.max_order + 2)
        self.refit_every = _int("refit_every", refit_every, 1)
        if min_fit is None:
            min_fit = min(self.window, max(20, 5 * self.max_order))
        self.min_fit = _int("min_fit", min_fit, 2 * self.max_order + 2)
        if self.min_fit > self.window:
            raise ValueError("min_fit=%d must not exceed window=%d" % (self.min_fit, self.window))
        if mode not in MODES:
            raise ValueError("mode must be one of %s, got %r" % ("|".join(MODES), mode))
        self.mode = mode
        g = float(blend_gain)
        if not (0.0 <= g <= 1.0):
            raise ValueError("blend_gain must be in [0, 1], got %r" % blend_gain)
        self.blend_gain = g
        # Doubled ring: sample i is stored at i % W and i % W + W, so the last
        # W (or k) samples are always one contiguous slice (no copies).
        self._buf = np.zeros(2 * self.window)
        self._centred = np.empty(self.window)
        self._r = np.empty(self.max_order + 1)
        self._fpe = np.full(self.max_order, np.nan)   # FPE(1..max_order) of the last fit
        self.order = 0
        self.coefficients = np.empty(0)
        self.sigma2 = float("nan")
        self.mean = float("nan")
        self.refits = 0
        self.reset(keep_model=False)

    # --- state -------------------------------------------------------------
    def reset(self, keep_model: bool = True) -> None:
        """Forget the stored samples (e.g. after a long gap in the series).

        :param keep_model: keep the fitted coefficients so that predictions
            resume as soon as k new samples are in; False forgets them too.
        """
        self._count = 0          # samples in the buffer (<= window)
        self._head = -1          # ring index of the newest sample
        self._since_fit = 0
        if not keep_model:
            self.order = 0
            self.coefficients = np.empty(0)
            self._a_rev = np.empty(0)
            self._c = 0.0
            self.sigma2 = float("nan")
            self.mean = float("nan")

    @property
    def fill(self) -> int:
        """Samples currently in the window (0..window)."""
        return self._count

    @property
    def fpe_values(self) -> np.ndarray:
        """FPE(1..max_order) of the last fit (unit of the series squared; NaN where
        not computed), a copy."""
        return self._fpe.copy()

    @property
    def fitted(self) -> bool:
        """True once a model has been fitted."""
        return self.order > 0

    @property
    def ready(self) -> bool:
        """True when update() returns the filtered (not the raw) value."""
        return self.order > 0 and self._count >= self.order + (1 if self.mode != "forecast" else 0)

    # --- hot path ----------------------------------------------------------
    def _predict_from(self, end):
        """Prediction from the k samples ending (inclusive) at doubled index end."""
        k = self.order
        return self._c - float(np.dot(self._a_rev, self._buf[end - k + 1: end + 1]))

    def peek(self, value: float) -> float:
        """The estimate update(value) would return, without storing value.

        For a measurement taken between two samples of the series: the
        model's prediction of the next sample (from the stored ones) corrected
        as the mode says, the sample itself left to a later update().

        :param value: the measurement (the series' unit).
        :returns: the estimate (unit of value); the raw value until :attr:`ready`.
        :raises ValueError: value is NaN or infinite.
        """
        x = float(value)
        if not math.isfinite(x):
            raise ValueError("sample is not finite: %r" % value)
        k = self.order
        if k == 0 or self._count < k:
            return x
        pred = self._predict_from(self._head + self.window)
        if self.mode == "forecast":
            # the prediction one sample on, as if x were the next sample
            if k == 1:
                return self._c - float(self._a_rev[0]) * x
            tail = self._buf[self._head + self.window - k + 2: self._head + self.window + 1]
            return self._c - float(np.dot(self._a_rev[:-1], tail)) - float(self._a_rev[-1]) * x
        if self.mode == "predict":
            return pred
        return pred + self.blend_gain * (x - pred)

    def update(self, value: float) -> float:
        """Add one sample and return the filtered estimate.

        :param value: the new sample (the series' unit, e.g. m or rad).
        :returns: the estimate (unit of value); the raw value until :attr:`ready`.
        :raises ValueError: value is NaN or infinite (the filter is unchanged).
        """
        x = float(value)
        if not math.isfinite(x):
            raise ValueError("sample is not finite: %r" % value)
        w = self.window
        k = self.order
        pred = x
        if k > 0 and self.mode != "forecast" and self._count >= k:
            pred = self._predict_from(self._head + w)
        head = (self._head + 1) % w
        self._buf[head] = x
        self._buf[head + w] = x
        self._head = head
        if self._count < w:
            self._count += 1
        self._since_fit += 1
        if self._count >= self.min_fit and (self._since_fit >= self.refit_every or k == 0):
            self.refit()
            k = self.order
        if k == 0 or self._count < k + (0 if self.mode == "forecast" else 1):
            return x
        if self.mode == "forecast":
            return self._predict_from(head + w)
        if self.mode == "predict":
            return pred
        return pred + self.blend_gain * (x - pred)

    def refit(self) -> int:
        """Refit order (by FPE), coefficients and mean on the current window.

        O(window * max_order).  A window with zero variance keeps the previous
        model (or none).

        :returns: the order now in use (0: none yet).
        """
        n = self._count
        self._since_fit = 0
        if n < self.min_fit:
            return self.order
        w = self.window
        start = self._head + w - n + 1
        seg = self._buf[start: start + n]
        mean_ = float(seg.mean())
        y = self._centred[:n]
        np.subtract(seg, mean_, out=y)
        kmax = min(self.max_order, n - 1)
        r = self._r
        for j in range(kmax + 1):
            r[j] = np.dot(y[: n - j], y[j:])
        r[: kmax + 1] /= n
        # a (numerically) constant window: rounding residue only, no model
        if not r[0] > (1e-12 * max(1.0, abs(mean_))) ** 2:
            return self.order
        coeffs, sigma2 = _levinson(r[: kmax + 1].tolist(), kmax)
        if len(coeffs) < 2:
            return self.order
        # FPE(k) = (n + k) / (n - k) * sigma2(k), k = 1..; the smallest wins
        best, best_fpe = 1, float("inf")
        values = self._fpe
        values[:] = float("nan")
        for m in range(1, len(coeffs)):
            v = (n + m) / (n - m) * sigma2[m]
            values[m - 1] = v
            if v < best_fpe:
                best, best_fpe = m, v
        a = np.array(coeffs[best], dtype=np.float64)
        self.order = best
        self.coefficients = a
        self._a_rev = a[::-1].copy()
        self.sigma2 = float(sigma2[best])
        self.mean = mean_
        # p = m - sum a_j (x_{t-j} - m) = m (1 + sum a) - sum a_j x_{t-j}
        self._c = mean_ * (1.0 + float(a.sum()))
        self.refits += 1
        return best


def resample(t: npt.ArrayLike, x: npt.ArrayLike, period: float) -> np.ndarray:
    """Resample a series at a fixed period (zero-order hold).

    A series sampled at a fixed period: at each tick the newest value at or
    before it (zero-order hold), ticks from the first stamp.

    :param t: stamps (s), increasing.
    :param x: values, one per stamp.
    :param period: s, > 0.
    :returns: the resampled values (at ticks t[0], t[0] + period, ...).
    """
    t = np.asarray(t, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    if len(t) == 0:
        return np.zeros(0)
    if not period > 0:
        raise ValueError("period must be > 0, got %r" % period)
    ticks = t[0] + period * np.arange(int(math.floor((t[-1] - t[0]) / period + 1e-9)) + 1)
    idx = np.searchsorted(t, ticks + 1e-9, side="right") - 1
    return x[np.clip(idx, 0, len(x) - 1)]


class TimedArFilter(object):
    """An ArFilter on the series sampled at a fixed period, for estimates at any rate.

    The model is fitted on the error series sampled every ``sample_period``
    seconds (the paper's data output: 10 Hz), whatever the rate the estimates
    come at (75 Hz from an LMS at 500000 baud): the first estimate at or
    after each tick becomes a sample of the series (:meth:`ArFilter.update`);
    every estimate, sample or not, gets an output (:meth:`ArFilter.peek`
    between samples), so the output follows every estimate. Window and refit
    period are in seconds. Estimates slower than the period make each
    estimate a sample.
    """

    def __init__(self, sample_period: float = 0.1, window_s: float = 30.0,
                 refit_period: float = 1.0, max_order: int = 10, mode: str = "blend",
                 blend_gain: float = 0.5) -> None:
        """
        :param sample_period: s, period of the series the model is fitted on, > 0.
        :param window_s: s of samples kept for the fit.
        :param refit_period: s between refits.
        :param max_order: highest AR order tried by FPE.
        :param mode: "predict", "forecast" or "blend".
        :param blend_gain: g of the "blend" mode, 0..1.
        :raises ValueError: naming the first argument out of range.
        """
        p = float(sample_period)
        if not (math.isfinite(p) and p > 0.0):
            raise ValueError("sample_period must be > 0 s, got %r" % sample_period)
        self.sample_period = p
        window = int(round(float(window_s) / p))
        refit = max(1, int(round(float(refit_period) / p)))
        if window < 2 * int(max_order) + 2:
            raise ValueError("window_s=%g s holds %d samples at %g s; at least 2 max_order + 2 "
                             "= %d are needed" % (window_s, window, p, 2 * int(max_order) + 2))
        self.filter = ArFilter(window=window, max_order=max_order, refit_every=refit, mode=mode,
                               blend_gain=blend_gain)
        self._next_tick = None

    def reset(self, keep_model: bool = True) -> None:
        """Forget the stored samples (see :meth:`ArFilter.reset`)."""
        self.filter.reset(keep_model)
        self._next_tick = None

    def update(self, t: float, value: float) -> float:
        """One estimate at time t (s); returns the filtered value (unit of value).

        The first estimate at or after each tick of the grid (less a quarter
        period, so that estimates at the sample rate with some jitter are all
        samples) is the next sample; the others are outputs only.

        :raises ValueError: value is NaN or infinite.
        """
        t = float(t)
        p = self.sample_period
        tick = self._next_tick
        if tick is None or not math.isfinite(t) or t < tick - 2.0 * p:
            # the first estimate, or the clock went back: the grid starts here
            self._next_tick = t + p if math.isfinite(t) else None
            return self.filter.update(value)
        if t >= tick - 0.25 * p:
            out = self.filter.update(value)
            # the next tick after t (estimates may skip ticks)
            self._next_tick = tick + p * (math.floor((t - tick) / p + 0.25) + 1)
            return out
        return self.filter.peek(value)
