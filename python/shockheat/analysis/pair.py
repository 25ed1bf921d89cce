"""Single-input/single-output analysis of a pair of records x -> y (B&P 2010 ch. 6, 9)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .correlation import cross_correlation_coefficient
from .segments import ComplexArray, FloatArray, _check_fs, _check_pair
from .spectra import _coherence_from, auto_spectrum, cross_spectrum
from .statistical_errors import phase_std, random_error_coherence, random_error_cross, random_error_gain

__all__ = ["PairAnalysis", "analyse_pair"]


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
    gxx, gyy, gxy = sxx.real_density, syy.real_density, sxy.complex_density
    with np.errstate(invalid="ignore", divide="ignore"):
        h = np.where(gxx > 0.0, gxy / np.where(gxx > 0.0, gxx, 1.0), 0.0)
    g2 = _coherence_from(gxx, gyy, gxy)
    corr = cross_correlation_coefficient(xa, ya, fs, max_lag)
    return PairAnalysis(
        f=sxx.f,
        Gxx=gxx,
        Gyy=gyy,
        Gxy=gxy,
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
