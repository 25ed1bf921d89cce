"""Cross-correlation coefficient of two records (B&P 2010 ch. 5, §11.4)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal

from ..errors import InputError
from .segments import FloatArray, _check_fs, _check_pair

__all__ = ["Correlation", "cross_correlation_coefficient"]


class Correlation(NamedTuple):
    """Cross-correlation coefficient ρxy(τ) [-] at lags τ [s] (unpacks as ``lags, rho``)."""

    lags: FloatArray
    rho: FloatArray


def cross_correlation_coefficient(
    x: ArrayLike, y: ArrayLike, fs: float, max_lag: float, unbiased: bool = False
) -> Correlation:
    """Cross-correlation coefficient ρxy(τ) = Cxy(τ) / sqrt(Cxx(0) Cyy(0)) [-], |τ| <= max_lag.

    Means are removed (C is the covariance function, B&P 2010 ch. 5), and
    Ĉxy(r Δt) = (1/N) sum_{n} x(n) y(n + r), the biased (B&P 2010 §11.4, without the N/(N-r)
    factor) estimator, which guarantees |ρ| <= 1 (Cauchy-Schwarz; the result is clipped
    to [-1, 1] only against round-off). ``unbiased=True`` multiplies by N/(N-|r|); that estimator
    may leave [-1, 1] at large lags. Convention R_xy(τ) = E[x(t) y(t+τ)]: if y is x delayed by d,
    ρ peaks at τ = +d.

    Parameters
    ----------
    x, y : records of equal length [any units]; fs : sampling frequency [Hz];
    max_lag : largest |τ| [s], 0 <= max_lag < N/fs.

    Returns
    -------
    Correlation(lags [s], rho [-]).
    """
    fs = _check_fs(fs)
    xa, ya = _check_pair(x, y)
    n = xa.size
    if n < 2:
        raise InputError(f"records need at least 2 points, got {n}")
    if not (math.isfinite(max_lag) and max_lag >= 0.0):
        raise InputError(f"max_lag must be finite and >= 0 s, got {max_lag!r}")
    m = int(math.floor(max_lag * fs + 1e-9))
    if m >= n:
        raise InputError(
            f"max_lag = {max_lag} s is {m} samples at fs = {fs} Hz; the records have only {n} "
            f"points (max_lag must be < {n / fs} s)"
        )
    x0 = xa - xa.mean()
    y0 = ya - ya.mean()
    norm = math.sqrt(float(np.dot(x0, x0)) * float(np.dot(y0, y0)))
    if norm == 0.0:
        raise InputError("cross_correlation_coefficient: a record is constant (zero variance)")
    full = signal.correlate(y0, x0, mode="full", method="auto")
    lags_idx = signal.correlation_lags(n, n, mode="full")
    keep = np.abs(lags_idx) <= m
    c = full[keep]
    lags_idx = lags_idx[keep]
    if unbiased:
        c = c * (n / (n - np.abs(lags_idx)))
        rho = c / norm
    else:
        rho = np.clip(c / norm, -1.0, 1.0)
    return Correlation(lags_idx / fs, rho)
