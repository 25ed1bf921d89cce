"""The score (Lagrange-multiplier) test of an effect at its ``off`` values, from one Jacobian.

At the baseline fit θ̂ (the base model's free parameters), with the weighted residual ``r`` and its
Jacobians ``J_b = ∂r/∂θ`` and ``J_e = ∂r/∂φ`` (φ the effect's switch parameters, at ``off``), the
effect's columns are first made orthogonal to the baseline's, ``J⊥ = (I - P_b) J_e`` (the refit of
θ absorbs what the base parameters can explain). The Gauss–Newton step the effect asks for is
``δ = -A⁻¹ J⊥ᵀ r`` with ``A = J⊥ᵀ J⊥``; its covariance under "no effect" is the sandwich
``V = A⁻¹ S A⁻¹``, ``S`` the long-run covariance of the score terms ``g_t = J⊥_tᵀ r_t`` (Newey–West,
Bartlett weights, lag ``floor(4 (n/100)^(2/9))``, per series, summed over series: files and
channels have independent noise). The statistic is the Wald form of the score, ``δᵀ V⁻¹ δ``,
χ²(k) under the null.

One-sided switches (``off`` on a bound): only steps into the range are possible, so the statistic
is ``δᵀV⁻¹δ - min_{d feasible} (δ - d)ᵀ V⁻¹ (δ - d)`` (the part of the step that points into
the range; 0 when it all points out). Its null law is a chi-bar-squared mixture, whose tail the
χ²(k) tail bounds from above: the p-value is taken from χ²(k) (conservative), and for one
parameter from the Chernoff mixture ½χ²₀ + ½χ²₁ (exact).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, optimize, stats

__all__ = ["ScoreTest", "collinearity", "newey_west", "newey_west_lag", "orthogonal_to", "score_test"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ScoreTest:
    """Outcome of :func:`score_test`: ``statistic`` [-], ``p_value``, the Gauss–Newton ``step`` of
    the switch parameters [their units] and its standard errors ``step_se``."""

    statistic: float
    p_value: float
    step: FloatArray
    step_se: FloatArray
    degrees: int


def newey_west_lag(n: int) -> int:
    """The Newey–West (1994) rule-of-thumb lag ``floor(4 (n/100)^(2/9))``."""
    return int(np.floor(4.0 * (n / 100.0) ** (2.0 / 9.0)))


def newey_west(g: FloatArray, lag: int | None = None) -> FloatArray:
    """Long-run covariance ``Σ_l w_l Γ_l`` (Bartlett weights ``1 - l/(L+1)``) of the rows of ``g``
    (n × k score terms, one row per sample)."""
    n = g.shape[0]
    lag = newey_west_lag(n) if lag is None else lag
    s = g.T @ g
    for ell in range(1, min(lag, n - 1) + 1):
        gamma = g[ell:].T @ g[:-ell]
        s += (1.0 - ell / (lag + 1.0)) * (gamma + gamma.T)
    return np.asarray(s, dtype=float)


def orthogonal_to(base: FloatArray, columns: FloatArray) -> FloatArray:
    """``columns`` with their projection on the column space of ``base`` removed (QR of base)."""
    if base.shape[1] == 0:
        return np.array(columns, dtype=float)
    q, _ = np.linalg.qr(base, mode="reduced")
    return np.asarray(columns - q @ (q.T @ columns), dtype=float)


def collinearity(
    base: np.ndarray, columns: np.ndarray, perpendicular: np.ndarray, names: Sequence[str]
) -> tuple[float, str]:
    """How far the effect's ``columns`` stand out of the ``base`` columns (named ``names``): the
    smallest share [-] of a column's norm in ``perpendicular`` (:func:`orthogonal_to`), and the
    base parameter whose column is most parallel to that one (``(1, "")`` without base columns
    or where the columns are not finite)."""
    full = np.linalg.norm(columns, axis=0)
    if not (base.shape[1] and np.all(np.isfinite(columns)) and np.all(np.isfinite(base)) and np.all(full > 0)):
        return 1.0, ""
    share = np.linalg.norm(perpendicular, axis=0) / full
    worst = int(np.argmin(share))
    norms = np.maximum(np.linalg.norm(base, axis=0), 1e-300)
    cosines = np.abs(base.T @ columns[:, worst]) / (norms * full[worst])
    return float(share[worst]), str(names[int(np.argmax(cosines))])


def score_test(
    residuals: Sequence[FloatArray], perpendicular: Sequence[FloatArray], directions: Sequence[int]
) -> ScoreTest:
    """The score test of switch parameters from the weighted residual series ``residuals`` and the
    matching rows of ``J⊥`` (:func:`orthogonal_to`), one array (n_i × k) per series;
    ``directions`` per parameter: +1 (may only grow from off), -1 (may only fall), 0 (both).
    A Jacobian or residual that is not finite, or overflows (a run at the edge of stability),
    gives the untestable outcome: statistic 0, p-value 1."""
    k = len(directions)
    untestable = ScoreTest(0.0, 1.0, np.zeros(k), np.full(k, np.inf), k)
    if not all(np.all(np.isfinite(j)) and np.all(np.isfinite(r)) for j, r in zip(perpendicular, residuals)):
        return untestable  # a run at the edge of stability: no first-order information
    try:
        return _score_test(residuals, perpendicular, directions) or untestable
    except (np.linalg.LinAlgError, linalg.LinAlgError):
        return untestable


def _score_test(
    residuals: Sequence[FloatArray], perpendicular: Sequence[FloatArray], directions: Sequence[int]
) -> ScoreTest | None:
    """:func:`score_test`'s statistic; None where the sums overflow."""
    k = len(directions)
    with np.errstate(over="ignore", invalid="ignore"):
        a = sum((j.T @ j for j in perpendicular), np.zeros((k, k)))
        score = sum((j.T @ r for j, r in zip(perpendicular, residuals, strict=True)), np.zeros(k))
        s = sum((newey_west(j * r[:, None]) for j, r in zip(perpendicular, residuals, strict=True)), np.zeros((k, k)))
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(score)) and np.all(np.isfinite(s))):
        return None
    scale = np.sqrt(np.maximum(np.diag(a), 1e-300))
    a_n = a / np.outer(scale, scale)
    if np.linalg.cond(a_n) > 1e12 or not np.all(np.diag(a) > 0):
        return ScoreTest(0.0, 1.0, np.zeros(k), np.full(k, np.inf), k)
    a_inv = np.linalg.inv(a)
    step = -a_inv @ score
    covariance = a_inv @ s @ a_inv
    covariance = 0.5 * (covariance + covariance.T)
    step_se = np.sqrt(np.maximum(np.diag(covariance), 0.0))
    try:
        chol = linalg.cholesky(np.linalg.inv(covariance), lower=True)
    except (np.linalg.LinAlgError, linalg.LinAlgError):
        return ScoreTest(0.0, 1.0, step, step_se, k)
    full = float(step @ np.linalg.solve(covariance, step))
    sides = np.asarray(directions)
    if np.any(sides != 0):
        lower = np.where(sides > 0, 0.0, -np.inf)
        upper = np.where(sides < 0, 0.0, np.inf)
        # min over feasible d of ||Lᵀ(δ - d)||²: a bounded linear least-squares problem
        fit = optimize.lsq_linear(chol.T, chol.T @ step, bounds=(lower, upper))
        statistic = full - 2.0 * float(fit.cost)
        statistic = statistic if statistic > 1e-9 * max(full, 1.0) else 0.0  # rounding of an all-outward step
    else:
        statistic = full
    tail = float(stats.chi2.sf(statistic, k))
    p = (0.5 * tail if statistic > 0 else 1.0) if (k == 1 and sides[0] != 0) else tail
    return ScoreTest(statistic, p, step, step_se, k)
