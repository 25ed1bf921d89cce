"""Auto- and cross-spectra, coherence and the H1 frequency response by Welch averaging (B&P 2010)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from .segments import ComplexArray, FloatArray, _check_fs, _check_pair, _check_record, _segmentation, effective_averages
from .statistical_errors import phase_std, random_error_coherence, random_error_gain

__all__ = [
    "Coherence",
    "Spectrum",
    "TransferFunction",
    "auto_spectrum",
    "coherence",
    "cross_spectrum",
    "transfer_function_h1",
]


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
    def real_density(self) -> FloatArray:
        """The density of an auto-spectrum, as real numbers [u^2/Hz]."""
        return np.asarray(np.real(self.density), dtype=np.float64)

    @property
    def complex_density(self) -> ComplexArray:
        """The density of a cross-spectrum, as complex numbers [u v/Hz]."""
        return np.asarray(self.density, dtype=np.complex128)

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
    g2 = _coherence_from(sxx.real_density, syy.real_density, sxy.complex_density)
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
    gxx = sxx.real_density
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(gxx > 0.0, sxy.complex_density / np.where(gxx > 0.0, gxx, 1.0), 0.0)
    phase = np.angle(h)
    if unwrap:
        phase = np.unwrap(phase)
    g2 = _coherence_from(gxx, syy.real_density, sxy.complex_density)
    return TransferFunction(sxx.f, h, np.abs(h), phase, g2, sxx.n_d, sxx.n_eff)
