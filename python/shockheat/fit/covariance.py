"""Confidence of a least-squares fit: Fisher information, its widening for autocorrelated
residuals, correlations and identifiability.

With ``J`` the Jacobian of the weighted residual ``r`` (n samples, p parameters) at the optimum:

- **Fisher**: ``C_F = s² (JᵀJ)⁻¹`` with the residual variance ``s² = rᵀr / (n - p)``.
- **Autocorrelation (HAC)**: the residual of a model fitted to a record is seldom white (model
  error follows the excitation), and then ``C_F`` is too narrow. The Newey–West sandwich
  ``C_HAC = (JᵀJ)⁻¹ Ω (JᵀJ)⁻¹`` estimates the score's long-run covariance
  ``Ω = Σ_f [Γ_f(0) + Σ_{l=1}^{L_f} (1 - l/(L_f+1)) (Γ_f(l) + Γ_f(l)ᵀ)]`` from each file's score
  series ``g_t = Σ_c J_{c,t}ᵀ r_{c,t}`` (every channel of file f at sample t), ``Γ_f(l) = Σ_t g_t
  g_{t-l}ᵀ``, files independent of each other. The bandwidth ``L_f`` is Andrews' (1991) plug-in for
  the Bartlett kernel, ``1.1447 (α n)^{1/3}``, α from an AR(1) fitted to each score component (W. K.
  Newey, K. D. West, Econometrica 55 (1987) 703–708; D. W. K. Andrews, Econometrica 59 (1991)
  817–858).
- **Intervals**: ``value ± 1.96 sqrt(max(C_F, C_HAC)_ii)``: the Fisher interval, widened where the
  sandwich is wider (never narrowed by it).
- **Identifiability**: the Jacobian with columns scaled by the parameters' magnitudes (relative
  changes) has singular values ``s_1 ≥ … ≥ s_p``; a direction with ``s_k / s_1 <``
  :data:`RELATIVE_SINGULAR_VALUE` (Fisher information 1e-8 of the best-determined direction) is
  near-singular, and the parameters taking part in it (``|v_k,i| >`` :data:`NULL_SHARE`) are
  unidentifiable, as is every pair with ``|correlation| >`` :data:`CORRELATION_LIMIT`. Their
  intervals are not stated (``None``): the data determine them poorly at best.
- **Rank**: the inverse of ``JᵀJ`` keeps every direction down to ``s_k / s_1 >=``
  :data:`NUMERICAL_SINGULAR_VALUE`, near-singular ones too, so that a poorly determined direction
  widens the marginal variances of the parameters in it as much as the data say. Only the
  directions below, which carry no information beyond the Jacobian's own error, are left out
  (a pseudo-inverse); the parameters taking part in them are ``undetermined``, and no variance
  is an uncertainty for them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..compare.experiment import FloatArray

__all__ = [
    "CORRELATION_LIMIT", "NULL_SHARE", "NUMERICAL_SINGULAR_VALUE", "RELATIVE_SINGULAR_VALUE", "Confidence", "andrews_bandwidth", "confidence",
    "long_run_covariance",
]  # fmt: skip

#: Relative singular value of the scaled Jacobian below which a direction is near-singular.
RELATIVE_SINGULAR_VALUE = 1e-4
#: Relative singular value below which a direction holds no information beyond the Jacobian's
#: own error (sensitivities to some 1e-8 of the largest): the inverse leaves it out.
NUMERICAL_SINGULAR_VALUE = 1e-7
#: Share of a near-singular direction's unit vector that names a parameter as taking part.
NULL_SHARE = 0.3
#: |correlation| above which both parameters of a pair are called unidentifiable.
CORRELATION_LIMIT = 0.95
#: Two-sided 95 % quantile of the normal distribution.
Z95 = 1.959963984540054


@dataclass(frozen=True)
class Confidence:
    """Covariances [parameter units²] and what they say.

    ``fisher`` and ``hac`` (p × p), ``covariance`` the one the intervals use (elementwise the
    wider variance: ``hac`` rescaled to ``fisher``'s diagonal where that is wider),
    ``correlation`` (p × p), ``half_width`` (p) of the 95 % intervals (NaN where unidentifiable),
    ``singular_values`` of the scaled Jacobian (relative to the largest), ``unidentifiable``
    names, ``bandwidths`` the HAC lag window of each file [samples], ``residual_variance``
    ``s²`` [-]; ``undetermined`` the names that take part in a direction below
    :data:`NUMERICAL_SINGULAR_VALUE`, whose variance the pseudo-inverse leaves out (their
    marginal variances in ``covariance`` are not an uncertainty: the data do not fix them at all).
    """

    names: tuple[str, ...]
    fisher: FloatArray
    hac: FloatArray
    covariance: FloatArray
    correlation: FloatArray
    half_width: FloatArray
    singular_values: FloatArray
    unidentifiable: tuple[str, ...]
    bandwidths: tuple[int, ...]
    residual_variance: float
    undetermined: tuple[str, ...] = ()


def andrews_bandwidth(scores: FloatArray) -> int:
    """Andrews' (1991) AR(1) plug-in bandwidth [samples] of the Bartlett kernel for the score
    series ``scores`` (n × p): ``1.1447 (α n)^{1/3}``, at most n/4."""
    n = scores.shape[0]
    num = den = 0.0
    for g in scores.T:
        g = g - g.mean()
        denominator = float(g[:-1] @ g[:-1])
        if denominator <= 0.0:
            continue
        rho = float(np.clip((g[1:] @ g[:-1]) / denominator, -0.97, 0.97))
        var = float(np.mean((g[1:] - rho * g[:-1]) ** 2))
        num += 4.0 * rho**2 * var**2 / ((1.0 - rho) ** 6 * (1.0 + rho) ** 2)
        den += var**2 / (1.0 - rho) ** 4
    alpha = num / den if den > 0 else 0.0
    return int(min(n // 4, np.ceil(1.1447 * (alpha * n) ** (1.0 / 3.0))))


def long_run_covariance(scores: FloatArray, bandwidth: int) -> FloatArray:
    """``Γ(0) + Σ_{l=1}^{L} (1 - l/(L+1)) (Γ(l) + Γ(l)ᵀ)`` of ``scores`` (n × p), Bartlett weights."""
    omega = scores.T @ scores
    for lag in range(1, bandwidth + 1):
        gamma = scores[lag:].T @ scores[:-lag]
        omega += (1.0 - lag / (bandwidth + 1.0)) * (gamma + gamma.T)
    return np.asarray(omega, dtype=float)


def confidence(
    names: Sequence[str],
    jacobian: FloatArray,
    residual: FloatArray,
    files: Sequence[Sequence[slice]],
    scale: FloatArray,
) -> Confidence:
    """The :class:`Confidence` of a fit at its optimum.

    ``jacobian`` (n × p) of the weighted ``residual`` (n); ``files``: for each file the slices
    of its channels in the stacked vector (all of one length, the file's compared samples);
    ``scale`` (p) the parameters' magnitudes [parameter unit] for the identifiability test.
    """
    names = tuple(names)
    n, p = jacobian.shape
    scaled = jacobian * scale[None, :]
    u, s, vt = np.linalg.svd(scaled, full_matrices=False)
    relative = s / s[0] if s.size and s[0] > 0 else np.zeros_like(s)
    keep = relative >= RELATIVE_SINGULAR_VALUE
    informative = relative >= NUMERICAL_SINGULAR_VALUE
    # The inverse of JᵀJ on the informative directions (a pseudo-inverse where some are not), in
    # parameter units: a near-singular direction stays in it and widens its parameters' variances.
    inverse_scaled = (vt[informative].T / s[informative] ** 2) @ vt[informative]
    information_inverse = inverse_scaled * scale[:, None] * scale[None, :]
    variance = float(residual @ residual) / max(n - p, 1)
    fisher = variance * information_inverse
    omega = np.zeros((p, p))
    bandwidths = []
    for slices in files:
        g = sum(jacobian[sl] * residual[sl][:, None] for sl in slices)
        g = np.asarray(g, dtype=float)
        bandwidth = andrews_bandwidth(g)
        bandwidths.append(bandwidth)
        omega += long_run_covariance(g, bandwidth)
    hac = information_inverse @ omega @ information_inverse
    sd_fisher, sd_hac = np.sqrt(np.clip(np.diag(fisher), 0, None)), np.sqrt(np.clip(np.diag(hac), 0, None))
    sd = np.maximum(sd_fisher, sd_hac)
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = hac / np.outer(sd_hac, sd_hac)
    correlation = np.where(np.isfinite(correlation), correlation, 0.0)
    np.fill_diagonal(correlation, 1.0)
    covariance = correlation * np.outer(sd, sd)
    flagged: set[str] = set()
    for k in np.flatnonzero(~keep):
        flagged.update(names[i] for i in np.flatnonzero(np.abs(vt[k]) > NULL_SHARE))
    lost = {names[i] for k in np.flatnonzero(~informative) for i in np.flatnonzero(np.abs(vt[k]) > NULL_SHARE)}
    undetermined = tuple(name for name in names if name in lost)
    for i in range(p):
        for j in range(i + 1, p):
            if abs(correlation[i, j]) > CORRELATION_LIMIT:
                flagged.update((names[i], names[j]))
    unidentifiable = tuple(name for name in names if name in flagged)
    half_width = Z95 * sd
    half_width[[names.index(name) for name in unidentifiable]] = np.nan
    return Confidence(names, fisher, hac, covariance, correlation, half_width, relative, unidentifiable,
                      tuple(bandwidths), variance, undetermined)  # fmt: skip
