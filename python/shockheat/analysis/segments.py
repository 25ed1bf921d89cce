"""Checks of sampled records and their division into Welch segments (B&P 2010 §11.5)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from ..errors import InputError

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

__all__ = ["effective_averages", "number_of_segments"]


def _check_fs(fs: float) -> float:
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise InputError(f"fs must be a number in Hz, got {fs!r}") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"sampling frequency fs must be finite and > 0 Hz, got {fs!r}")
    return value


def _check_record(x: ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(x)
    if arr.ndim != 1:
        raise InputError(f"{name} must be a 1-D record, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number) or np.iscomplexobj(arr):
        raise InputError(f"{name} must be a real numeric record, got dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise InputError(f"{name} has {bad.size} non-finite value(s) (NaN or inf), first at index {bad[0]}")
    return arr


def _check_pair(x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    xa, ya = _check_record(x, "x"), _check_record(y, "y")
    if xa.size != ya.size:
        raise InputError(f"x and y must have the same length, got {xa.size} and {ya.size}")
    return xa, ya


def _noverlap(nperseg: int, overlap: float) -> int:
    if not (math.isfinite(overlap) and 0.0 <= overlap < 1.0):
        raise InputError(f"overlap must be a fraction in [0, 1), got {overlap!r}")
    return int(round(overlap * nperseg))


def number_of_segments(n_points: int, nperseg: int, overlap: float = 0.5) -> int:
    """Number n_d of Welch segments of ``nperseg`` points in a record of ``n_points``.

    n_d = 1 + floor((N - nperseg) / (nperseg - noverlap)), noverlap = round(overlap*nperseg),
    the segmentation of ``scipy.signal.welch`` (B&P 2010 §11.5). Returns 0 if N < nperseg.
    """
    step = nperseg - _noverlap(nperseg, overlap)
    if n_points < nperseg:
        return 0
    return 1 + (n_points - nperseg) // step


def _segmentation(n_points: int, nperseg: int, overlap: float, n_averages: int | None) -> tuple[int, int]:
    if int(nperseg) != nperseg or nperseg < 2:
        raise InputError(f"nperseg must be an integer >= 2, got {nperseg!r}")
    nperseg = int(nperseg)
    noverlap = _noverlap(nperseg, overlap)
    step = nperseg - noverlap
    if n_points < nperseg:
        raise InputError(f"record too short: {n_points} points, but one segment needs nperseg = {nperseg}")
    n_d = 1 + (n_points - nperseg) // step
    if n_averages is not None:
        if int(n_averages) != n_averages or n_averages < 1:
            raise InputError(f"n_averages must be an integer >= 1, got {n_averages!r}")
        if n_d < n_averages:
            needed = nperseg + (int(n_averages) - 1) * step
            raise InputError(
                f"record too short for the requested averaging: {n_points} points give "
                f"{n_d} segment(s) of nperseg = {nperseg} with overlap {overlap:g}, "
                f"n_averages = {n_averages} needs at least {needed} points"
            )
    return n_d, noverlap


def effective_averages(n_d: int, nperseg: int, noverlap: int, window: str = "hann") -> float:
    """Equivalent number of independent averages of an overlapped Welch estimate [-].

    Var[Ĝ]/G^2 = (1/n_d) [1 + 2 sum_{j=1}^{n_d-1} (1 - j/n_d) ρ(j)^2],
    ρ(j) = sum_i w_i w_{i+jS} / sum_i w_i^2, S = nperseg - noverlap
    (Welch 1967, IEEE Trans. Audio Electroacoust. AU-15, 70-73; B&P 2010 §11.5). Returns the
    inverse of the bracketed variance ratio, so ε_r = 1/sqrt(n_eff). Equals n_d without overlap.
    """
    if n_d < 1:
        raise InputError(f"n_d must be >= 1, got {n_d}")
    w = signal.get_window(window, nperseg)
    step = nperseg - noverlap
    denom = float(np.dot(w, w))
    total = 1.0
    j = 1
    while j < n_d and j * step < nperseg:
        lag = j * step
        rho = float(np.dot(w[:-lag], w[lag:])) / denom
        total += 2.0 * (1.0 - j / n_d) * rho**2
        j += 1
    return n_d / total
