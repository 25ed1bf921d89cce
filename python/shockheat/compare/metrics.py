"""Fit metrics of a channel and the noise statistics every bound of the locator rests on.

- :func:`channel_metrics`: the NRMSE and fit percentage of system identification's ``compare``
  (``fit = 100 (1 - ||y - ŷ|| / ||y - mean(y)||)``), RMS and peak error, bias.
- :func:`noise_level`: the standard deviation [channel unit] of the measurement noise a residual
  is judged against: the larger of the sensor noise of the observable
  (:mod:`shockheat.model.observables`) and the high-frequency floor of the residual (its median
  power spectral density between 60 % and 95 % of the Nyquist frequency, taken as white). The
  floor covers a sensor noisier than the typical one; the sensor value covers a file whose
  residual has no floor.
- :func:`autocorrelation`, :func:`effective_sizes`: the effective number of independent samples of
  a mean (``n / (1 + 2 Σ ρ(k))``) and of a mean square (``n / (1 + 2 Σ ρ(k)²)``, Bartlett),
  the sums running to the first lag where ρ falls below zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..model.observables import OBSERVABLES
from .experiment import FloatArray

__all__ = ["ChannelMetrics", "autocorrelation", "channel_metrics", "effective_sizes", "noise_level"]

#: Family-wise false-alarm probability of every test of the locator (per view and channel).
FALSE_ALARM = 0.01
_SENSOR_NOISE = {o.name: o.sigma for o in OBSERVABLES}


def inner(a: FloatArray, b: FloatArray) -> float:
    """Sum of the products of two records (without BLAS, whose threads only cost time here)."""
    return float(np.einsum("i,i->", a, b))


def norm(a: FloatArray) -> float:
    """Euclidean norm of a record."""
    return float(np.sqrt(inner(a, a)))


@dataclass(frozen=True)
class ChannelMetrics:
    """Fit of one channel: ``nrmse`` [-], ``fit_percent`` [%], ``rms``, ``peak``, ``bias``
    [channel unit] of the residual ``y - ŷ`` (measured minus modelled)."""

    nrmse: float
    fit_percent: float
    rms: float
    peak: float
    bias: float

    def as_dict(self) -> dict[str, float]:
        return {"nrmse": self.nrmse, "fit_percent": self.fit_percent, "rms": self.rms, "peak": self.peak,
                "bias": self.bias}  # fmt: skip


def channel_metrics(measured: FloatArray, modelled: FloatArray) -> ChannelMetrics:
    """The metrics of ``measured`` against ``modelled`` (same length, same unit)."""
    residual = measured - modelled
    spread = float(norm(measured - measured.mean()))
    nrmse = float(norm(residual)) / spread if spread > 0 else float("inf")
    return ChannelMetrics(
        nrmse=nrmse, fit_percent=100.0 * (1.0 - nrmse), rms=float(np.sqrt(np.mean(residual**2))),
        peak=float(np.max(np.abs(residual))), bias=float(np.mean(residual)),
    )  # fmt: skip


def high_frequency_floor(residual: FloatArray, sample_rate: float) -> float:
    """Standard deviation [unit] of white noise with the residual's median PSD in 0.6-0.95 Nyquist."""
    nperseg = int(min(256, max(16, residual.size // 8)))
    f, pxx = signal.welch(residual - residual.mean(), fs=sample_rate, nperseg=nperseg)
    nyquist = 0.5 * sample_rate
    band = (f >= 0.6 * nyquist) & (f <= 0.95 * nyquist)
    if not np.any(band):
        return 0.0
    return float(np.sqrt(np.median(pxx[band]) * nyquist))


def noise_level(name: str, residual: FloatArray, sample_rate: float) -> float:
    """Noise standard deviation [unit] the residual of channel ``name`` is judged against."""
    floor = high_frequency_floor(residual, sample_rate)
    level = max(_SENSOR_NOISE.get(name, 0.0), floor)
    if level <= 0.0:
        level = float(np.std(residual)) or 1.0
    return level


def autocorrelation(x: FloatArray, max_lag: int) -> FloatArray:
    """Biased autocorrelation coefficient ρ(k), k = 0..max_lag, of ``x`` (mean removed), by FFT."""
    x0 = x - x.mean()
    n = x0.size
    size = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.rfft(x0, size)
    acov = np.fft.irfft(spectrum * np.conj(spectrum), size)[: max_lag + 1]
    return np.asarray(acov / acov[0], dtype=float) if acov[0] > 0 else np.zeros(max_lag + 1)


@dataclass(frozen=True)
class EffectiveSizes:
    """Samples per independent sample [-]: ``of_mean`` (integral scale), ``of_mean_square``."""

    of_mean: float
    of_mean_square: float


def effective_sizes(residual: FloatArray, max_lag: int | None = None) -> EffectiveSizes:
    """How many samples count as one independent sample for a mean and a mean square."""
    lag = int(min(residual.size // 4, max_lag if max_lag is not None else 2000))
    rho = autocorrelation(residual, max(lag, 1))[1:]
    negative = np.flatnonzero(rho <= 0.0)
    rho = rho[: negative[0]] if negative.size else rho
    return EffectiveSizes(of_mean=float(1.0 + 2.0 * rho.sum()), of_mean_square=float(1.0 + 2.0 * np.sum(rho**2)))
