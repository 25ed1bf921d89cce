"""Where in time and frequency a residual exceeds the noise: windows, bands, whiteness.

Every bound is a quantile of the residual's distribution under the hypothesis "the residual is
measurement noise of standard deviation σ" (σ from :func:`~shockheat.compare.metrics.noise_level`),
at the family-wise false-alarm probability :data:`~shockheat.compare.metrics.FALSE_ALARM` per view
and channel (Bonferroni over the windows or bands):

- **windows** (non-overlapping, four body-mode periods long, at least 64 samples): the window's
  mean square e² is flagged when ``e² > σ² χ²_{1-α/W}(ν) / ν``, with ν the window's samples
  divided by the samples per independent sample of a mean square (Bartlett, from the residual's
  autocorrelation), so an autocorrelated residual gets a wider bound;
- **bands** (body mode 0..2 f_body; mid band 2 f_body..f_hop/√2; wheel hop f_hop/√2..2 f_hop;
  above 2 f_hop to Nyquist; f from the model's linearisation): the residual's power in the band
  (Parseval over its periodogram) against white noise's share of σ², ``σ² m / (N/2) χ²(2m)/(2m)``
  with m the periodogram lines in the band; the measured channel's power in the band beside it;
- **whiteness and independence**: the residual's autocorrelation at lags 1..M and its
  cross-correlation with the model's input at lags -M..M against the classic 99 % bounds
  ±2.576/√N; the test fails when more lags lie outside than a binomial count of 1 % would
  give at probability 1 - α. The input is prewhitened first (the residual of its least-squares
  autoregression of order :data:`PREWHITENING_ORDER`, Yule–Walker): the cross-correlations of a
  white residual with an autocorrelated input are correlated from lag to lag (their covariance
  is the input's autocorrelation over N), which would make the binomial count meaningless;
  with a white input they are independent (Box & Jenkins' prewhitening).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy import linalg, stats

from .experiment import FloatArray
from .metrics import FALSE_ALARM, autocorrelation, effective_sizes, norm
from .prediction import Modes

__all__ = ["PREWHITENING_ORDER", "band_edges", "prewhitened", "residual_bands", "whiteness", "window_errors"]

#: Order of the autoregression that prewhitens the input of the independence test.
PREWHITENING_ORDER = 20


def window_length(modes: Modes, sample_rate: float, n: int) -> int:
    """Samples per window: four body-mode periods, at least 64, at most a quarter of the record."""
    return int(max(64, min(n // 4, round(4.0 * sample_rate / modes.body_frequency))))


def window_errors(
    t: FloatArray, residual: FloatArray, sigma: float, modes: Modes, sample_rate: float
) -> list[dict[str, Any]]:
    """Per window: start and end [s], RMS error [unit], bound [unit], ratio, ``flagged``."""
    length = window_length(modes, sample_rate, residual.size)
    count = residual.size // length
    per_sample = max(1.0, effective_sizes(residual).of_mean_square)
    out = []
    for w in range(count):
        chunk = residual[w * length : (w + 1) * length]
        nu = max(1.0, length / per_sample)
        bound_ms = sigma**2 * stats.chi2.ppf(1.0 - FALSE_ALARM / count, nu) / nu
        rms = float(np.sqrt(np.mean(chunk**2)))
        out.append({
            "start": float(t[w * length]), "end": float(t[min((w + 1) * length, t.size - 1)]),
            "rms": rms, "bound": float(np.sqrt(bound_ms)), "ratio": rms / float(np.sqrt(bound_ms)),
            "flagged": bool(rms**2 > bound_ms),
        })  # fmt: skip
    return out


def band_edges(modes: Modes, sample_rate: float) -> dict[str, tuple[float, float]]:
    """The frequency bands [Hz] of the spectral view, from the model's modal frequencies."""
    nyquist = 0.5 * sample_rate
    fb, fw = modes.body_frequency, modes.wheel_hop_frequency
    edges = {
        "body_mode": (0.0, 2.0 * fb),
        "mid_band": (2.0 * fb, fw / np.sqrt(2.0)),
        "wheel_hop": (fw / np.sqrt(2.0), 2.0 * fw),
        "above_wheel_hop": (2.0 * fw, nyquist),
    }
    return {k: (float(lo), float(min(hi, nyquist))) for k, (lo, hi) in edges.items() if lo < min(hi, nyquist)}


def residual_bands(
    residual: FloatArray, measured: FloatArray, sigma: float, modes: Modes, sample_rate: float
) -> dict[str, dict[str, Any]]:
    """Per band: edges [Hz], residual and measured power [unit²], their ratio, noise bound, flag."""
    n = residual.size
    f = np.fft.rfftfreq(n, 1.0 / sample_rate)
    res_power = _one_sided_power(residual, n)
    meas_power = _one_sided_power(measured, n)
    bands = band_edges(modes, sample_rate)
    out = {}
    for name, (lo, hi) in bands.items():
        lines = (f > lo) & (f <= hi) if lo > 0 else (f > 0) & (f <= hi)
        m = int(lines.sum())
        if m == 0:
            continue
        p_res, p_meas = float(res_power[lines].sum()), float(meas_power[lines].sum())
        share = sigma**2 * m / (n / 2.0)
        bound = share * stats.chi2.ppf(1.0 - FALSE_ALARM / len(bands), 2 * m) / (2 * m)
        out[name] = {
            "f_low": lo, "f_high": hi, "residual_power": p_res, "measured_power": p_meas,
            "residual_to_measured": p_res / p_meas if p_meas > 0 else float("inf"),
            "noise_power": share, "bound": float(bound), "flagged": bool(p_res > bound),
        }  # fmt: skip
    return out


def _one_sided_power(x: FloatArray, n: int) -> FloatArray:
    """Mean-square contribution [unit²] of each rfft line (Parseval: they sum to the variance)."""
    spectrum = np.abs(np.fft.rfft(x - x.mean())) ** 2 / n**2
    spectrum[1:] *= 2.0
    if n % 2 == 0:
        spectrum[-1] /= 2.0
    return np.asarray(spectrum, dtype=float)


def prewhitened(x: FloatArray, order: int = PREWHITENING_ORDER) -> FloatArray:
    """The innovations of ``x``'s autoregression of ``order`` (Yule–Walker), same length (the
    first ``order`` samples are zero)."""
    order = int(min(order, max(1, x.size // 10)))
    rho = autocorrelation(x, order)
    coefficients = linalg.solve_toeplitz(rho[:order], rho[1 : order + 1])
    x0 = x - x.mean()
    out = np.zeros_like(x0)
    out[order:] = x0[order:] - sum(coefficients[k] * x0[order - 1 - k : x0.size - 1 - k] for k in range(order))
    return np.asarray(out, dtype=float)


def whiteness(residual: FloatArray, model_input: FloatArray, max_lag: int) -> dict[str, Any]:
    """Autocorrelation (lags 1..M) and residual-input cross-correlation (lags -M..M) with the
    99 % bounds; counts outside and whether each test passes."""
    n = residual.size
    bound = float(stats.norm.ppf(0.995) / np.sqrt(n))
    acf = autocorrelation(residual, max_lag)[1:]
    r0, u0 = residual - residual.mean(), prewhitened(model_input)
    scale = norm(r0) * norm(u0)
    size = 1 << int(np.ceil(np.log2(2 * n)))
    full = np.fft.irfft(np.fft.rfft(r0, size) * np.conj(np.fft.rfft(u0, size)), size)
    lags = np.arange(-max_lag, max_lag + 1)
    ccf = full[lags % size] / scale if scale > 0 else np.zeros(lags.size)
    out: dict[str, Any] = {"bound": bound, "max_lag": max_lag, "input_prewhitening_order": PREWHITENING_ORDER}
    for name, values in (("autocorrelation", acf), ("cross_correlation", ccf)):
        outside = int(np.sum(np.abs(values) > bound))
        allowed = int(stats.binom.ppf(1.0 - FALSE_ALARM, values.size, 0.01))
        out[name] = {"values": values.tolist(), "outside": outside, "allowed": allowed, "passes": outside <= allowed}
    out["cross_correlation"]["lags"] = lags.tolist()
    return out
