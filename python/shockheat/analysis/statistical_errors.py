"""Normalised random and bias errors of spectral estimates (B&P 2010 ch. 8-9), and the paper's figures."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from .segments import effective_averages

__all__ = [
    "ErrorReading",
    "SpectralErrors",
    "bias_error_peak",
    "half_power_bandwidth",
    "paper_error_readings",
    "phase_std",
    "random_error_auto",
    "random_error_coherence",
    "random_error_cross",
    "random_error_gain",
    "spectral_errors",
]


def _check_nd(n_d: float) -> float:
    if not (math.isfinite(n_d) and n_d > 0):
        raise InputError(f"number of averages must be finite and > 0, got {n_d!r}")
    return float(n_d)


def _gamma(gamma2: ArrayLike) -> NDArray[np.float64]:
    g2 = np.asarray(gamma2, dtype=float)
    if np.any(~np.isfinite(g2)) or np.any(g2 < 0.0) or np.any(g2 > 1.0):
        raise InputError("coherence γ² must lie in [0, 1]")
    return g2


def random_error_auto(n_d: float) -> float:
    """ε_r[Ĝxx] = 1/sqrt(n_d) [-] (B&P 2010 §8.5: 1/sqrt(B_e T_r) = 1/sqrt(n_d))."""
    return 1.0 / math.sqrt(_check_nd(n_d))


def random_error_cross(gamma2: ArrayLike, n_d: float) -> NDArray[np.float64]:
    """ε_r[|Ĝxy|] = 1/(|γxy| sqrt(n_d)) [-] (B&P 2010 §9.1, Table 9.1); inf where γ = 0."""
    g2 = _gamma(gamma2)
    with np.errstate(divide="ignore"):
        return 1.0 / (np.sqrt(g2) * math.sqrt(_check_nd(n_d)))


def random_error_coherence(gamma2: ArrayLike, n_d: float) -> NDArray[np.float64]:
    """ε_r[γ̂²] = sqrt(2)(1-γ²)/(|γ| sqrt(n_d)) [-] (B&P 2010 §9.2, Table 9.1)."""
    g2 = _gamma(gamma2)
    with np.errstate(divide="ignore"):
        return math.sqrt(2.0) * (1.0 - g2) / (np.sqrt(g2) * math.sqrt(_check_nd(n_d)))


def random_error_gain(gamma2: ArrayLike, n_d: float) -> NDArray[np.float64]:
    """ε_r[|Ĥ|] = sqrt(1-γ²)/(|γ| sqrt(2 n_d)) [-] (B&P 2010 §9.2, Table 9.1)."""
    g2 = _gamma(gamma2)
    with np.errstate(divide="ignore"):
        return np.sqrt(1.0 - g2) / (np.sqrt(g2) * math.sqrt(2.0 * _check_nd(n_d)))


def phase_std(gamma2: ArrayLike, n_d: float) -> NDArray[np.float64]:
    """σ[φ̂] ≈ sqrt(1-γ²)/(|γ| sqrt(2 n_d)) [rad] (B&P 2010 §9.2, Table 9.1)."""
    return random_error_gain(gamma2, n_d)


def half_power_bandwidth(natural_frequency: float, damping_ratio: float) -> float:
    """Half-power bandwidth of a lightly damped resonance, B_r ≈ 2 ζ f_n [Hz] (B&P 2010 ch. 2).

    natural_frequency f_n [Hz], damping_ratio ζ [-].
    """
    return 2.0 * damping_ratio * natural_frequency


def bias_error_peak(resolution_bandwidth: float, resonance_bandwidth: float) -> float:
    """Normalised bias of an auto-spectrum at a resonance peak: ε_b ≈ -(1/3)(B_e/B_r)^2 [-].

    B_e resolution bandwidth [Hz], B_r half-power bandwidth of the peak [Hz]
    (B&P 2010 §8.5, from the second-order Taylor bias b ≈ (B_e^2/24) G''(f)). Negative:
    peaks are under-estimated.
    """
    if not (resolution_bandwidth > 0.0 and resonance_bandwidth > 0.0):
        raise InputError("bandwidths must be > 0 Hz")
    return -((resolution_bandwidth / resonance_bandwidth) ** 2) / 3.0


@dataclass(frozen=True)
class SpectralErrors:
    """Error budget of an averaged spectral analysis (B&P 2010 ch. 8-9, Table 9.1).

    Attributes
    ----------
    n_points : segment length N [samples]; dt : sample interval Δt [s];
    n_averages : n_d [-]; resolution_bandwidth : B_e = 1/(N Δt) x window factor [Hz];
    record_length : T_r = n_d N Δt [s] (non-overlapped);
    auto : ε_r of Ĝxx = 1/sqrt(n_d) [-];
    coherence_value : γ² used for the dual-channel errors (None if not given);
    cross : ε_r of |Ĝxy| [-]; coherence : ε_r of γ̂² [-]; gain : ε_r of |Ĥ| [-];
    phase : σ of φ̂ [rad]; resonance_bandwidth : B_r [Hz] or None; bias : ε_b [-] or None.
    """

    n_points: int
    dt: float
    n_averages: int
    resolution_bandwidth: float
    record_length: float
    auto: float
    coherence_value: float | None = None
    cross: float | None = None
    coherence: float | None = None
    gain: float | None = None
    phase: float | None = None
    resonance_bandwidth: float | None = None
    bias: float | None = None


def spectral_errors(
    n_points: int = 1024,
    dt: float = 0.01,
    n_averages: int = 256,
    coherence: float | None = None,
    resonance_bandwidth: float | None = None,
    window_bandwidth_factor: float = 1.0,
) -> SpectralErrors:
    """Bias and random errors of a spectral analysis with n_d averages of N-point segments.

    B_e = window_bandwidth_factor / (N Δt) [Hz] (1 for the B&P rectangular resolution 1/T;
    1.5 for a Hann window's noise bandwidth), ε_r = 1/sqrt(n_d), the dual-channel errors of
    Table 9.1 at the given γ², ε_b = -(1/3)(B_e/B_r)^2 at the given B_r [Hz].

    The paper's figures (Demić, Diligenski, Milovanović, J. Appl. Eng. Sci. 11(1), article 246:
    "1024 points, time increment 0.01, number of averagings 256:
    bias error 0.003, random error of one signal 0.10 and 0.118 for two crossed signals"), with
    these formulas:

    - B_e = 1/(1024 x 0.01 s) = 0.0977 Hz. ε_b = 0.003 needs B_r = B_e/sqrt(0.009) = 1.03 Hz,
      i.e. ζ ≈ 0.23 at f_n = 2.25 Hz (sqrt(c1/m2)/2π) or ζ ≈ 0.21 at the reported 2.5 Hz
      resonance: a plausible car body mode, so the bias figure is *consistent* with
      B_e = 1/T and ζ ≈ 0.2, but the paper gives no B_r to check it against.
    - ε_r = 1/sqrt(256) = 0.0625, NOT 0.10. 0.10 = 1/sqrt(100) would need n_d = 100. Overlap
      does not explain it (Hann 50 %: 1/sqrt(n_eff) ≈ 0.064 with 256 segments), nor a Hann
      noise bandwidth (1/sqrt(1.5 x 256) = 0.051). The closest simple reading is a two-sided
      90 % normal confidence half-width, 1.645/sqrt(256) = 0.103 ≈ 0.10, which is a guess.
    - 0.118 for "two signals" depends on an unstated coherence; the γ² each formula implies is
      listed by :func:`paper_error_readings` (e.g. |Ĝxy| at n_d = 256: γ² = 0.28).

    We therefore do not reproduce the paper's 0.10 / 0.118 with the B&P formulas at the stated
    parameters; see :func:`paper_error_readings` for every reading tried.
    """
    if int(n_points) != n_points or n_points < 2:
        raise InputError(f"n_points must be an integer >= 2, got {n_points!r}")
    if not (math.isfinite(dt) and dt > 0.0):
        raise InputError(f"dt must be finite and > 0 s, got {dt!r}")
    if int(n_averages) != n_averages or n_averages < 1:
        raise InputError(f"n_averages must be an integer >= 1, got {n_averages!r}")
    if not (math.isfinite(window_bandwidth_factor) and window_bandwidth_factor > 0.0):
        raise InputError("window_bandwidth_factor must be > 0")
    b_e = window_bandwidth_factor / (n_points * dt)
    result = dict(
        n_points=int(n_points),
        dt=float(dt),
        n_averages=int(n_averages),
        resolution_bandwidth=b_e,
        record_length=n_averages * n_points * dt,
        auto=random_error_auto(n_averages),
    )
    if coherence is not None:
        g2 = float(coherence)
        result.update(
            coherence_value=g2,
            cross=float(random_error_cross(g2, n_averages)),
            coherence=float(random_error_coherence(g2, n_averages)),
            gain=float(random_error_gain(g2, n_averages)),
            phase=float(phase_std(g2, n_averages)),
        )
    if resonance_bandwidth is not None:
        result.update(
            resonance_bandwidth=float(resonance_bandwidth),
            bias=bias_error_peak(b_e, float(resonance_bandwidth)),
        )
    return SpectralErrors(**result)  # type: ignore[arg-type]


class ErrorReading(NamedTuple):
    """One reading of the paper's error figures: what it computes and whether it matches."""

    quantity: str  # "bias", "random (one signal)", "random (two signals)"
    reading: str  # the definition and parameters used
    value: float  # the value it gives [-] (or the implied parameter, see ``reading``)
    paper: float  # the paper's figure [-]
    reproduces: bool  # |value| rounds to the paper's figure at the decimals it prints


#: The paper's figures with the number of decimals it prints ("0.003", "0.10", "0.118").
_PAPER_FIGURES = {"bias": (0.003, 3), "random (one signal)": (0.10, 2), "random (two signals)": (0.118, 3)}


def _rounds_to(value: float, quantity: str) -> bool:
    paper, decimals = _PAPER_FIGURES[quantity]
    return bool(abs(round(abs(value), decimals) - paper) < 0.5 * 10.0**-decimals * 1e-6 + 1e-12)


def paper_error_readings(n_points: int = 1024, dt: float = 0.01, n_averages: int = 256) -> list[ErrorReading]:
    """Evaluate candidate readings of the paper's 0.003 / 0.10 / 0.118 error figures.

    Every reading uses the B&P 2010 formulas of this module; ``reproduces`` says whether it gives
    the paper's number at the paper's precision. Readings that *solve* for an unstated parameter
    (B_r, γ², n_d) give that parameter as ``value`` and are marked reproduces=False (they are
    consistent by construction, not a reproduction).
    """
    from scipy import stats

    b_e = 1.0 / (n_points * dt)
    eps1 = random_error_auto(n_averages)
    n_eff_hann50 = effective_averages(n_averages, n_points, n_points // 2, "hann")
    out: list[ErrorReading] = []
    # -- bias
    b_r_needed = b_e / math.sqrt(3.0 * 0.003)
    out.append(
        ErrorReading(
            "bias",
            f"B_r [Hz] needed for eps_b = -(1/3)(B_e/B_r)^2 = 0.003 with B_e = 1/(N dt) = "
            f"{b_e:.4g} Hz (zeta = B_r/(2 f_n): {b_r_needed / (2 * 2.25):.3f} at 2.25 Hz)",
            b_r_needed,
            0.003,
            False,
        )
    )
    for f_n, zeta in ((2.25, 0.2), (2.25, 0.25), (2.5, 0.2)):
        b_r = half_power_bandwidth(f_n, zeta)
        value = bias_error_peak(b_e, b_r)
        out.append(
            ErrorReading(
                "bias",
                f"-(1/3)(B_e/B_r)^2, B_e = {b_e:.4g} Hz, B_r = 2 zeta f_n, zeta = {zeta}, f_n = {f_n} Hz",
                value,
                0.003,
                _rounds_to(value, "bias"),
            )
        )
    # -- random error, one signal
    z90 = float(stats.norm.ppf(0.95))
    chi_lo = 1.0 - 2 * n_averages / float(stats.chi2.ppf(0.95, 2 * n_averages))
    chi_hi = 2 * n_averages / float(stats.chi2.ppf(0.05, 2 * n_averages)) - 1.0
    candidates = [
        (f"1/sqrt(n_d), n_d = {n_averages}", eps1),
        (f"1/sqrt(n_eff), Hann, 50 % overlap, n_eff = {n_eff_hann50:.1f}", 1 / math.sqrt(n_eff_hann50)),
        ("1/sqrt(B_e T_r) with Hann noise bandwidth B_e = 1.5/T", 1 / math.sqrt(1.5 * n_averages)),
        ("sqrt(2)/sqrt(n_d) (two-sided-spectrum dof miscount)", math.sqrt(2.0 / n_averages)),
        ("90 % normal half-width 1.645/sqrt(n_d)", z90 * eps1),
        ("95 % normal half-width 1.960/sqrt(n_d)", float(stats.norm.ppf(0.975)) * eps1),
        ("90 % chi-square (2 n_d dof) lower side", chi_lo),
        ("90 % chi-square (2 n_d dof) upper side", chi_hi),
        ("1/sqrt(100) (n_d = 100 instead of 256)", 0.1),
    ]
    for reading, value in candidates:
        out.append(ErrorReading("random (one signal)", reading, value, 0.10, _rounds_to(value, "random (one signal)")))
    # -- random error, two signals: implied coherence for each dual-channel formula
    for base_name, base in ((f"n_d = {n_averages}", float(n_averages)), ("n_d = 100", 100.0)):
        g_cross = (1.0 / math.sqrt(base) / 0.118) ** 2
        # sqrt(2)(1-g^2)/(g sqrt(n)) = e  ->  g^2 + c g - 1 = 0, c = e sqrt(n)/sqrt(2)
        c = 0.118 * math.sqrt(base) / math.sqrt(2.0)
        g = (-c + math.sqrt(c * c + 4.0)) / 2.0
        # sqrt(1-g^2)/(g sqrt(2n)) = e  ->  (1-g^2)/g^2 = 2 n e^2
        g_gain = 1.0 / (1.0 + 2.0 * base * 0.118**2)
        for name, g2 in (
            ("|Gxy|: 1/(|gamma| sqrt(n_d))", g_cross),
            ("coherence: sqrt(2)(1-g2)/(|g| sqrt(n_d))", g * g),
            ("gain: sqrt(1-g2)/(|g| sqrt(2 n_d))", g_gain),
        ):
            out.append(
                ErrorReading(
                    "random (two signals)",
                    f"gamma^2 implied by {name} = 0.118, {base_name}",
                    g2,
                    0.118,
                    False,
                )
            )
    return out
