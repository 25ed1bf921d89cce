"""Spectral and correlation analysis of stationary random records, after Bendat & Piersol.

References (cited as B&P 2010; equation numbers only where checked, otherwise
sections): J. S. Bendat, A. G. Piersol, *Random Data: Analysis and
Measurement Procedures*, 4th ed., Wiley 2010 — ch. 5 (correlation and spectral functions),
ch. 6 (single-input/single-output relationships), ch. 8 (statistical errors in basic estimates),
ch. 9 (statistical errors in advanced estimates; Table 9.1 summarises the dual-channel
random errors), ch. 11 (digital procedures: segment averaging, tapering, overlap). The paper
(M. Demić, Đ. Diligenski, M. Milovanović, Journal of Applied Engineering Science, Vol. 11, No. 1,
article 246) cites the 1980 and 2000 editions of the same authors for its error figures.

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

Modules: :mod:`~shockheat.analysis.segments` (record checks, Welch segmentation),
:mod:`~shockheat.analysis.spectra` (auto/cross spectra, coherence, H1),
:mod:`~shockheat.analysis.correlation`, :mod:`~shockheat.analysis.statistical_errors`
(B&P random and bias errors, the paper's error figures), :mod:`~shockheat.analysis.pair`
(everything for one input/output pair), :mod:`~shockheat.analysis.thermal` (the damper's mean
heat flux, eq. 9; steady temperature rise, eq. 10; Churchill-Bernstein convection),
:mod:`~shockheat.analysis.comfort` (ISO 2631-1 Wk weighting as a state-space filter, ride
comfort, road holding and suspension travel of a simulation).
Every public name is importable from :mod:`shockheat.analysis`.
"""

from . import comfort, thermal
from .comfort import RideMetrics, ride_metrics, tyre_load_ratio, weighted_rms, wk_gain, wk_state_space
from .correlation import Correlation, cross_correlation_coefficient
from .pair import PairAnalysis, analyse_pair
from .segments import effective_averages, number_of_segments
from .spectra import (
    Coherence,
    Spectrum,
    TransferFunction,
    auto_spectrum,
    coherence,
    cross_spectrum,
    transfer_function_h1,
)
from .statistical_errors import (
    ErrorReading,
    SpectralErrors,
    bias_error_peak,
    half_power_bandwidth,
    paper_error_readings,
    phase_std,
    random_error_auto,
    random_error_coherence,
    random_error_cross,
    random_error_gain,
    spectral_errors,
)
from .thermal import (
    AIR_CONDUCTIVITY,
    AIR_KINEMATIC_VISCOSITY,
    AIR_PRANDTL,
    churchill_bernstein_nusselt,
    convection_coefficient,
    mean_heat_flux,
    steady_temperature_rise,
)

__all__ = [
    "RideMetrics",
    "comfort",
    "ride_metrics",
    "tyre_load_ratio",
    "weighted_rms",
    "wk_gain",
    "wk_state_space",
    "AIR_CONDUCTIVITY",
    "AIR_KINEMATIC_VISCOSITY",
    "AIR_PRANDTL",
    "Coherence",
    "Correlation",
    "ErrorReading",
    "PairAnalysis",
    "SpectralErrors",
    "Spectrum",
    "TransferFunction",
    "analyse_pair",
    "auto_spectrum",
    "bias_error_peak",
    "churchill_bernstein_nusselt",
    "coherence",
    "convection_coefficient",
    "cross_correlation_coefficient",
    "cross_spectrum",
    "effective_averages",
    "half_power_bandwidth",
    "mean_heat_flux",
    "number_of_segments",
    "paper_error_readings",
    "phase_std",
    "random_error_auto",
    "random_error_coherence",
    "random_error_cross",
    "random_error_gain",
    "spectral_errors",
    "steady_temperature_rise",
    "thermal",
    "transfer_function_h1",
]
