"""Spectral and correlation analysis of stationary random records, after Bendat & Piersol.

References (cited as B&P 2010; equation numbers only where checked, otherwise
sections): J. S. Bendat, A. G. Piersol, *Random Data: Analysis and
Measurement Procedures*, 4th ed., Wiley 2010 — ch. 5 (correlation and spectral functions),
ch. 6 (single-input/single-output relationships), ch. 8 (statistical errors in basic estimates),
ch. 9 (statistical errors in advanced estimates; Table 9.1 summarises the dual-channel
random errors), ch. 11 (digital procedures: segment averaging, tapering, overlap). The paper
(seed 000) cites the 1980 and 2000 editions of the same authors for its error figures.

Conventions
-----------
- Records are sampled uniformly at fs [Hz]; a record of physical unit [u] has an auto-spectral
  density in [u^2/Hz]; a cross-spectrum of x [u] and y [v] is in [u v / Hz].
- One-sided spectra G (defined for f >= 0, twice the two-sided S for 0 < f < fs/2),
  Gxy(f) = 2 lim (1/T) E[X*(f) Y(f)]  (B&P 2010 eq. 9.1), so H1 = Gxy/Gxx for y = h * x.
- Welch segment averaging (B&P 2010 §11.5): n_d segments of nperseg points, Hann window by
  default, overlap fraction r in [0, 1), mean removed per segment; implemented by
  ``scipy.signal.welch`` / ``scipy.signal.csd``. Resolution bandwidth B_e = fs/nperseg = 1/T
  [Hz] (B&P 2010 §11.5; a Hann window's noise-equivalent bandwidth is 1.5/T).
- Correlation: R_xy(τ) = E[x(t) y(t+τ)] (B&P 2010 ch. 5), so if y is x delayed by d,
  R_xy peaks at τ = +d.

Statistical errors (normalised, i.e. standard deviation / true value; B&P 2010 ch. 8-9, valid
for Gaussian data and n_d large; n_d is the number of *independent* averages):

=========================================  =============================================
estimate                                   normalised random error ε_r
=========================================  =============================================
auto-spectrum Ĝxx                          1/sqrt(n_d)                        (§8.5)
cross-spectrum magnitude |Ĝxy|             1/(|γxy| sqrt(n_d))                 (§9.1)
coherence γ̂²xy                             sqrt(2) (1-γ²)/(|γ| sqrt(n_d))      (§9.2)
gain |Ĥ|                                   sqrt(1-γ²)/(|γ| sqrt(2 n_d))        (§9.2)
phase φ̂ (standard deviation, rad)          sqrt(1-γ²)/(|γ| sqrt(2 n_d))        (§9.2)
=========================================  =============================================

Bias of an auto-spectrum at a resonance peak with half-power bandwidth B_r = 2 ζ f_n:
ε_b ≈ -(1/3)(B_e/B_r)^2 (B&P 2010 §8.5). With overlapped segments the effective number of
independent averages n_eff (Welch 1967, IEEE Trans. AU-15, variance of the overlapped
estimate) replaces n_d in the formulas; :class:`Spectrum` reports both.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

__all__ = [
    "Spectrum",
    "Coherence",
    "TransferFunction",
    "Correlation",
    "PairAnalysis",
    "SpectralErrors",
    "ErrorReading",
    "auto_spectrum",
    "cross_spectrum",
    "coherence",
    "transfer_function_h1",
    "cross_correlation_coefficient",
    "analyse_pair",
    "number_of_segments",
    "effective_averages",
    "random_error_auto",
    "random_error_cross",
    "random_error_coherence",
    "random_error_gain",
    "phase_std",
    "bias_error_peak",
    "half_power_bandwidth",
    "spectral_errors",
    "paper_error_readings",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


# --------------------------------------------------------------------------------------------
# Validation and segmentation
# --------------------------------------------------------------------------------------------
def _check_fs(fs: float) -> float:
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise ValueError(f"fs must be a number in Hz, got {fs!r}") from None
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"sampling frequency fs must be finite and > 0 Hz, got {fs!r}")
    return value


def _check_record(x: ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(x)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D record, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number) or np.iscomplexobj(arr):
        raise ValueError(f"{name} must be a real numeric record, got dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{name} has {bad.size} non-finite value(s) (NaN or inf), first at index {bad[0]}")
    return arr


def _check_pair(x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    xa, ya = _check_record(x, "x"), _check_record(y, "y")
    if xa.size != ya.size:
        raise ValueError(f"x and y must have the same length, got {xa.size} and {ya.size}")
    return xa, ya


def _noverlap(nperseg: int, overlap: float) -> int:
    if not (math.isfinite(overlap) and 0.0 <= overlap < 1.0):
        raise ValueError(f"overlap must be a fraction in [0, 1), got {overlap!r}")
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
        raise ValueError(f"nperseg must be an integer >= 2, got {nperseg!r}")
    nperseg = int(nperseg)
    noverlap = _noverlap(nperseg, overlap)
    step = nperseg - noverlap
    if n_points < nperseg:
        raise ValueError(f"record too short: {n_points} points, but one segment needs nperseg = {nperseg}")
    n_d = 1 + (n_points - nperseg) // step
    if n_averages is not None:
        if int(n_averages) != n_averages or n_averages < 1:
            raise ValueError(f"n_averages must be an integer >= 1, got {n_averages!r}")
        if n_d < n_averages:
            needed = nperseg + (int(n_averages) - 1) * step
            raise ValueError(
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
        raise ValueError(f"n_d must be >= 1, got {n_d}")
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


# --------------------------------------------------------------------------------------------
# Result containers
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Spectrum:
    """A one-sided Welch spectral density estimate.

    Attributes
    ----------
    f : frequencies [Hz] (or cycles/m if the "sampling frequency" was 1/dx [1/m]).
    density : Gxx [u^2/Hz] (real) or Gxy [u v/Hz] (complex).
    n_d : number of segments averaged [-].
    n_eff : equivalent number of independent averages with overlap [-] (Welch 1967).
    nperseg, noverlap : segment length and overlap [samples].
    fs : sampling frequency [Hz].
    window : window name.
    """

    f: FloatArray = field(repr=False)
    density: NDArray[np.float64] | ComplexArray = field(repr=False)
    n_d: int
    n_eff: float
    nperseg: int
    noverlap: int
    fs: float
    window: str

    @property
    def resolution(self) -> float:
        """Resolution bandwidth B_e = fs/nperseg = 1/(N Δt) [Hz] (B&P 2010 §11.5)."""
        return self.fs / self.nperseg

    @property
    def random_error(self) -> float:
        """Normalised random error of an auto-spectrum, 1/sqrt(n_eff) [-] (B&P 2010 §8.5)."""
        return 1.0 / math.sqrt(self.n_eff)


@dataclass(frozen=True)
class Coherence:
    """Ordinary coherence estimate γ̂²xy(f) = |Ĝxy|^2 / (Ĝxx Ĝyy) [-] (B&P 2010 §5.2, §6.1).

    Attributes: f [Hz], gamma2 [-] in [0, 1], n_d, n_eff [-].
    """

    f: FloatArray = field(repr=False)
    gamma2: FloatArray = field(repr=False)
    n_d: int
    n_eff: float

    @property
    def random_error(self) -> FloatArray:
        """sqrt(2)(1-γ²)/(|γ| sqrt(n_eff)) [-] at each f (B&P 2010 §9.2), γ² the estimate."""
        return random_error_coherence(self.gamma2, self.n_eff)


@dataclass(frozen=True)
class TransferFunction:
    """H1 frequency-response estimate Ĥ1 = Ĝxy / Ĝxx (B&P 2010 §6.1).

    Attributes
    ----------
    f : [Hz]; H : complex H1 [v/u]; magnitude : |H1| [v/u]; phase : arg H1 [rad]
    (unwrapped along f if requested); coherence : γ̂² [-]; n_d, n_eff [-].
    """

    f: FloatArray = field(repr=False)
    H: ComplexArray = field(repr=False)
    magnitude: FloatArray = field(repr=False)
    phase: FloatArray = field(repr=False)
    coherence: FloatArray = field(repr=False)
    n_d: int
    n_eff: float

    @property
    def magnitude_error(self) -> FloatArray:
        """Normalised random error of |H1|: sqrt(1-γ²)/(|γ| sqrt(2 n_eff)) [-] (§9.2)."""
        return random_error_gain(self.coherence, self.n_eff)

    @property
    def phase_std(self) -> FloatArray:
        """Standard deviation of the phase: sqrt(1-γ²)/(|γ| sqrt(2 n_eff)) [rad] (§9.2)."""
        return phase_std(self.coherence, self.n_eff)


class Correlation(NamedTuple):
    """Cross-correlation coefficient ρxy(τ) [-] at lags τ [s] (unpacks as ``lags, rho``)."""

    lags: FloatArray
    rho: FloatArray


# --------------------------------------------------------------------------------------------
# Spectra
# --------------------------------------------------------------------------------------------
def auto_spectrum(
    x: ArrayLike,
    fs: float,
    nperseg: int = 1024,
    overlap: float = 0.5,
    window: str = "hann",
    detrend: str | bool = "constant",
    n_averages: int | None = None,
) -> Spectrum:
    """One-sided auto-spectral density Ĝxx(f) [u^2/Hz] by Welch segment averaging.

    Ĝxx(f) = (2 / (n_d fs sum w^2)) sum_i |X_i(f)|^2, X_i the DFT of the windowed segment i
    (B&P 2010 §11.5, with the window power sum w^2 for tapering), computed by ``scipy.signal.welch``.

    Parameters
    ----------
    x : record [u]; fs : sampling frequency [Hz]; nperseg : segment length [samples];
    overlap : overlap fraction in [0, 1); window : scipy window name ("hann", "boxcar", ...);
    detrend : per-segment detrending ("constant" removes the mean);
    n_averages : if given, raise ValueError unless the record yields at least this many segments.

    Raises ValueError for non-finite data, fs <= 0, or a record shorter than one segment or than
    the requested number of averages (the message names the numbers).
    """
    xa = _check_record(x, "x")
    cross = cross_spectrum(xa, xa, fs, nperseg, overlap, window, detrend, n_averages)
    return dataclasses.replace(cross, density=cross.density.real)


def cross_spectrum(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    nperseg: int = 1024,
    overlap: float = 0.5,
    window: str = "hann",
    detrend: str | bool = "constant",
    n_averages: int | None = None,
) -> Spectrum:
    """One-sided cross-spectral density Ĝxy(f) [u v/Hz] (complex) by Welch averaging.

    Ĝxy(f) = (2 / (n_d fs sum w^2)) sum_i X_i*(f) Y_i(f)  (B&P 2010 eq. 9.1, §11.6),
    via ``scipy.signal.csd`` (whose Pxy uses conj(X)·Y, the same convention). Parameters and
    errors as :func:`auto_spectrum`; x and y must have equal lengths.
    """
    fs = _check_fs(fs)
    xa, ya = _check_pair(x, y)
    n_d, noverlap = _segmentation(xa.size, nperseg, overlap, n_averages)
    f, gxy = signal.csd(
        xa,
        ya,
        fs=fs,
        window=window,
        nperseg=int(nperseg),
        noverlap=noverlap,
        detrend=detrend,
        return_onesided=True,
        scaling="density",
    )
    n_eff = effective_averages(n_d, int(nperseg), noverlap, window)
    return Spectrum(f, gxy, n_d, n_eff, int(nperseg), noverlap, fs, window)


def _coherence_from(gxx: FloatArray, gyy: FloatArray, gxy: ComplexArray) -> FloatArray:
    denom = gxx * gyy
    with np.errstate(invalid="ignore", divide="ignore"):
        g2 = np.where(denom > 0.0, np.abs(gxy) ** 2 / np.where(denom > 0.0, denom, 1.0), 0.0)
    return np.clip(g2, 0.0, 1.0)


def coherence(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    nperseg: int = 1024,
    overlap: float = 0.5,
    window: str = "hann",
    n_averages: int | None = None,
) -> Coherence:
    """Ordinary coherence γ̂²xy(f) = |Ĝxy|^2 / (Ĝxx Ĝyy) [-] (B&P 2010 §6.1, errors §9.2).

    Estimated from the same Welch segments as :func:`auto_spectrum`. Its bias for independent
    records is E[γ̂²] ≈ 1/n_d (B&P 2010 §9.2); with one segment it is identically 1. Bins where
    Ĝxx Ĝyy = 0 get γ̂² = 0.
    """
    fs = _check_fs(fs)
    xa, ya = _check_pair(x, y)
    sxx = auto_spectrum(xa, fs, nperseg, overlap, window, n_averages=n_averages)
    syy = auto_spectrum(ya, fs, nperseg, overlap, window)
    sxy = cross_spectrum(xa, ya, fs, nperseg, overlap, window)
    g2 = _coherence_from(sxx.density, syy.density, sxy.density)
    return Coherence(sxx.f, g2, sxx.n_d, sxx.n_eff)


def transfer_function_h1(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    nperseg: int = 1024,
    overlap: float = 0.5,
    window: str = "hann",
    unwrap: bool = True,
    n_averages: int | None = None,
) -> TransferFunction:
    """H1 estimate of the frequency response from input x [u] to output y [v].

    Ĥ1(f) = Ĝxy(f) / Ĝxx(f)  [v/u],  |Ĥ1| its gain, φ = arg Ĥ1 [rad] (B&P 2010 §6.1;
    H1 is unbiased by output noise, biased low by input noise, §9.2). ``unwrap`` removes
    2π jumps along f (``numpy.unwrap``). Bins with Ĝxx = 0 get H = 0.
    """
    fs = _check_fs(fs)
    xa, ya = _check_pair(x, y)
    sxx = auto_spectrum(xa, fs, nperseg, overlap, window, n_averages=n_averages)
    syy = auto_spectrum(ya, fs, nperseg, overlap, window)
    sxy = cross_spectrum(xa, ya, fs, nperseg, overlap, window)
    gxx = sxx.density
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(gxx > 0.0, sxy.density / np.where(gxx > 0.0, gxx, 1.0), 0.0)
    phase = np.angle(h)
    if unwrap:
        phase = np.unwrap(phase)
    g2 = _coherence_from(gxx, syy.density, sxy.density)
    return TransferFunction(sxx.f, h, np.abs(h), phase, g2, sxx.n_d, sxx.n_eff)


# --------------------------------------------------------------------------------------------
# Correlation
# --------------------------------------------------------------------------------------------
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
        raise ValueError(f"records need at least 2 points, got {n}")
    if not (math.isfinite(max_lag) and max_lag >= 0.0):
        raise ValueError(f"max_lag must be finite and >= 0 s, got {max_lag!r}")
    m = int(math.floor(max_lag * fs + 1e-9))
    if m >= n:
        raise ValueError(
            f"max_lag = {max_lag} s is {m} samples at fs = {fs} Hz; the records have only {n} "
            f"points (max_lag must be < {n / fs} s)"
        )
    x0 = xa - xa.mean()
    y0 = ya - ya.mean()
    norm = math.sqrt(float(np.dot(x0, x0)) * float(np.dot(y0, y0)))
    if norm == 0.0:
        raise ValueError("cross_correlation_coefficient: a record is constant (zero variance)")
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


# --------------------------------------------------------------------------------------------
# Statistical errors (B&P 2010 ch. 8-9)
# --------------------------------------------------------------------------------------------
def _check_nd(n_d: float) -> float:
    if not (math.isfinite(n_d) and n_d > 0):
        raise ValueError(f"number of averages must be finite and > 0, got {n_d!r}")
    return float(n_d)


def _gamma(gamma2: ArrayLike) -> NDArray[np.float64]:
    g2 = np.asarray(gamma2, dtype=float)
    if np.any(~np.isfinite(g2)) or np.any(g2 < 0.0) or np.any(g2 > 1.0):
        raise ValueError("coherence γ² must lie in [0, 1]")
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
        raise ValueError("bandwidths must be > 0 Hz")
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

    The paper's figures (seed 000: "1024 points, time increment 0.01, number of averagings 256:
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
        raise ValueError(f"n_points must be an integer >= 2, got {n_points!r}")
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be finite and > 0 s, got {dt!r}")
    if int(n_averages) != n_averages or n_averages < 1:
        raise ValueError(f"n_averages must be an integer >= 1, got {n_averages!r}")
    if not (math.isfinite(window_bandwidth_factor) and window_bandwidth_factor > 0.0):
        raise ValueError("window_bandwidth_factor must be > 0")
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


# --------------------------------------------------------------------------------------------
# Pair analysis
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PairAnalysis:
    """Everything B&P's single-input/single-output analysis gives for a pair (x -> y).

    Attributes
    ----------
    f : [Hz]; Gxx [u^2/Hz]; Gyy [v^2/Hz]; Gxy [u v/Hz] (complex); coherence γ̂² [-];
    H1 [v/u] (complex), magnitude |H1| [v/u], phase [rad] (unwrapped);
    lags [s], rho ρxy(τ) [-]; n_d, n_eff [-]; resolution B_e [Hz];
    eps_auto = 1/sqrt(n_eff) [-]; eps_cross, eps_coherence, eps_gain [-] and phase_std [rad]
    evaluated at the *estimated* γ̂² per frequency (B&P 2010 Table 9.1).
    """

    f: FloatArray = field(repr=False)
    Gxx: FloatArray = field(repr=False)
    Gyy: FloatArray = field(repr=False)
    Gxy: ComplexArray = field(repr=False)
    coherence: FloatArray = field(repr=False)
    H1: ComplexArray = field(repr=False)
    magnitude: FloatArray = field(repr=False)
    phase: FloatArray = field(repr=False)
    lags: FloatArray = field(repr=False)
    rho: FloatArray = field(repr=False)
    n_d: int
    n_eff: float
    resolution: float
    eps_auto: float
    eps_cross: FloatArray = field(repr=False)
    eps_coherence: FloatArray = field(repr=False)
    eps_gain: FloatArray = field(repr=False)
    phase_std: FloatArray = field(repr=False)


def analyse_pair(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    nperseg: int = 1024,
    max_lag: float = 1.0,
    overlap: float = 0.5,
    window: str = "hann",
    n_averages: int | None = None,
) -> PairAnalysis:
    """Spectra, coherence, H1, correlation coefficient and error estimates of x -> y.

    x input record [u] (e.g. road excitation zr [m]), y output record [v] (e.g. heat flux P [W]),
    fs [Hz], nperseg [samples], max_lag [s], overlap fraction, window name; ``n_averages``
    enforces a minimum number of segments. See :func:`auto_spectrum`,
    :func:`transfer_function_h1`, :func:`cross_correlation_coefficient`.
    """
    fs = _check_fs(fs)
    xa, ya = _check_pair(x, y)
    sxx = auto_spectrum(xa, fs, nperseg, overlap, window, n_averages=n_averages)
    syy = auto_spectrum(ya, fs, nperseg, overlap, window)
    sxy = cross_spectrum(xa, ya, fs, nperseg, overlap, window)
    gxx = sxx.density
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(gxx > 0.0, sxy.density / np.where(gxx > 0.0, gxx, 1.0), 0.0)
    g2 = _coherence_from(gxx, syy.density, sxy.density)
    corr = cross_correlation_coefficient(xa, ya, fs, max_lag)
    return PairAnalysis(
        f=sxx.f,
        Gxx=gxx,
        Gyy=syy.density,
        Gxy=sxy.density,
        coherence=g2,
        H1=h,
        magnitude=np.abs(h),
        phase=np.unwrap(np.angle(h)),
        lags=corr.lags,
        rho=corr.rho,
        n_d=sxx.n_d,
        n_eff=sxx.n_eff,
        resolution=sxx.resolution,
        eps_auto=sxx.random_error,
        eps_cross=random_error_cross(g2, sxx.n_eff),
        eps_coherence=random_error_coherence(g2, sxx.n_eff),
        eps_gain=random_error_gain(g2, sxx.n_eff),
        phase_std=phase_std(g2, sxx.n_eff),
    )
