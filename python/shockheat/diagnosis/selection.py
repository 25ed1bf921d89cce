"""Model-selection statistics for residuals that are time series.

Every residual here is *weighted* (measured minus modelled, divided by the channel's noise level),
one series per (file, channel), in time order. Neighbouring samples of a residual are not
independent (a model error lasts as long as the motion that shows it; a sensor's noise may be
coloured), so every statistic counts **effective** samples: a series of ``n`` samples whose
autocorrelation is ρ(k) counts ``n / τ`` with ``τ = 1 + 2 Σ ρ(k)`` (the samples per independent
sample of a mean, summed to the first lag where ρ falls below zero,
:func:`~shockheat.compare.metrics.effective_sizes`).

- :func:`blocked_split`: contiguous blocks of each record, alternately for training and for
  held-out evaluation (never random samples: a random split leaves every held-out sample
  between two training neighbours it is correlated with);
- :func:`information_criteria`: AICc and BIC of a Gaussian residual with ``n_eff`` samples;
- :func:`likelihood_ratio_test`: the LR test of nested models, ``n_eff ln(RSS_0 / RSS_1)``
  against χ² (the Chernoff mixture ½χ²₀ + ½χ²₁ for one parameter on a bound; χ²_k, which bounds
  the chi-bar-squared mixture from above, for more);
- :func:`heldout_improvement`: whether the larger model predicts the held-out samples better
  beyond noise, a one-sided forecast encompassing test with a Newey–West variance;
- :func:`agreement`: whether a candidate removes the error where the failure was located.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import stats

from ..compare.metrics import effective_sizes
from .score import newey_west

__all__ = [
    "Criteria", "LikelihoodRatio", "agreement", "blocked_split", "effective_sample_size", "heldout_improvement",
    "information_criteria", "likelihood_ratio_test",
]  # fmt: skip

FloatArray = NDArray[np.float64]
#: Blocks per record of the held-out split (alternately training and held-out).
SPLIT_BLOCKS = 8
#: Least share of the record inside (and outside) the located failure for the agreement to say
#: anything: a region of nearly the whole record (or of almost nothing) cannot tell where a fall is.
AGREEMENT_MIN_SHARE = 0.05


def blocked_split(n_samples: int, blocks: int = SPLIT_BLOCKS) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Training and held-out masks of a record of ``n_samples``: ``blocks`` contiguous blocks of
    (nearly) equal length, the even-numbered ones for training, the odd ones held out."""
    if blocks < 2 or n_samples < 2 * blocks:
        raise ValueError(f"a split into {blocks} blocks needs at least {2 * blocks} samples, got {n_samples}")
    block = np.minimum((np.arange(n_samples) * blocks) // n_samples, blocks - 1)
    train = block % 2 == 0
    return train, ~train


def effective_sample_size(series: Sequence[FloatArray]) -> float:
    """Effective number of independent samples of residual ``series``: Σ n_i / τ_i."""
    total = 0.0
    for x in series:
        x = np.asarray(x, dtype=float)
        if x.size < 8:
            total += x.size
            continue
        total += x.size / max(1.0, effective_sizes(x).of_mean)
    return total


@dataclass(frozen=True)
class Criteria:
    """Log-likelihood ``log_likelihood``, ``aicc`` and ``bic`` of a fit [-] with ``parameters``
    free parameters over ``n_eff`` effective samples."""

    log_likelihood: float
    aicc: float
    bic: float
    parameters: int
    n_eff: float


def information_criteria(rss: float, n: int, n_eff: float, parameters: int) -> Criteria:
    """AICc and BIC of a Gaussian residual of sum of squares ``rss`` over ``n`` samples that count
    as ``n_eff`` independent ones, with ``parameters`` free parameters. The log-likelihood is
    ``-n_eff/2 (ln(2π RSS/n) + 1)`` (the variance estimated as RSS/n); AICc adds Hurvich and
    Tsai's small-sample term ``2k(k+1)/(n_eff - k - 1)``."""
    if not (rss > 0 and n > 0 and n_eff > parameters + 1):
        raise ValueError(f"criteria need rss > 0 and n_eff > k + 1 (rss {rss}, n {n}, n_eff {n_eff}, k {parameters})")
    k = parameters
    log_likelihood = -0.5 * n_eff * (np.log(2.0 * np.pi * rss / n) + 1.0)
    aicc = -2.0 * log_likelihood + 2.0 * k + 2.0 * k * (k + 1) / (n_eff - k - 1)
    bic = -2.0 * log_likelihood + k * np.log(n_eff)
    return Criteria(float(log_likelihood), float(aicc), float(bic), k, float(n_eff))


@dataclass(frozen=True)
class LikelihoodRatio:
    """The LR ``statistic`` [-], its ``degrees`` of freedom, ``p_value`` and the null distribution."""

    statistic: float
    degrees: int
    p_value: float
    null: str


def likelihood_ratio_test(
    rss_small: float, rss_large: float, n_eff: float, extra: int, *, on_bound: bool = False
) -> LikelihoodRatio:
    """LR test of a model with ``extra`` more parameters (sum of squares ``rss_large``) against the
    one it nests (``rss_small``), over ``n_eff`` effective samples.

    ``on_bound``: the null value of the extra parameters lies on the bound of their range (an
    effect's ``off`` at 0, say). For one such parameter the null distribution is the Chernoff
    mixture ½χ²₀ + ½χ²₁ (Self & Liang 1987); for several it is a chi-bar-squared mixture whose
    tail is bounded by that of χ²_k, which is used (conservative).
    """
    if extra < 1:
        raise ValueError(f"a nested model has at least one more parameter, got {extra}")
    statistic = float(max(0.0, n_eff * np.log(rss_small / rss_large)))
    tail = float(stats.chi2.sf(statistic, extra))
    if on_bound and extra == 1:
        return LikelihoodRatio(statistic, 1, 0.5 * tail if statistic > 0 else 1.0, "0.5 chi2(0) + 0.5 chi2(1)")
    return LikelihoodRatio(statistic, extra, tail, f"chi2({extra})")


def heldout_improvement(before: Sequence[FloatArray], after: Sequence[FloatArray]) -> tuple[float, float]:
    """One-sided test that the held-out squared error falls from ``before`` to ``after`` (the
    weighted held-out residual series of the smaller and the larger model, in the same order),
    in the regression form of the forecast encompassing test (Harvey, Leybourne & Newbold,
    J. Business & Economic Statistics 16, 1998). With ``δ = before - after`` (how the larger
    model moves the prediction) the smaller model's error is regressed on it,
    ``before = λ δ + e``; the squared error falls by ``Σ δ² (2λ - 1)``, so the null "no fall" is
    ``λ <= 1/2``: ``z = (λ̂ - 1/2) Σ δ² / sqrt(S)``, ``S`` the long-run variance of the score
    ``δ·e`` (Newey–West, per series, summed). Under the null this is the Diebold–Mariano
    statistic of the squared-error difference; under the alternative its variance is that of
    the noise the fall is measured against, without the fall's own structure (heavy-tailed and
    as correlated as the model error: a Diebold–Mariano test on it missed falls of the held-out
    NRMSE by a factor of five). Returns ``(z, p)``; ``(0, 1)`` when the predictions agree."""
    deltas = [np.asarray(b, dtype=float) - np.asarray(a, dtype=float) for b, a in zip(before, after, strict=True)]
    olds = [np.asarray(b, dtype=float) for b in before]
    moved = float(sum(float(d @ d) for d in deltas))
    if not moved > 0.0:
        return 0.0, 1.0
    slope = float(sum(float(d @ b) for d, b in zip(deltas, olds))) / moved
    variance = sum(float(newey_west((d * (b - slope * d))[:, None])[0, 0]) for d, b in zip(deltas, olds))
    if not variance > 0.0:
        return 0.0, 1.0
    z = (slope - 0.5) * moved / float(np.sqrt(variance))
    return float(z), float(stats.norm.sf(z))


def agreement(
    before: Sequence[FloatArray], after: Sequence[FloatArray], located: Sequence[NDArray[np.bool_]]
) -> tuple[float | None, float, float]:
    """Whether a candidate's fall of the squared error lies where the failure was located.

    ``located`` marks, per series, the samples of the located failure (flagged windows and marked
    state bins). Returns ``(ratio, p, p_inside)``: the fall per sample inside the located samples
    over the fall per sample outside them (about 1 for a fall spread evenly, above 1 when the
    candidate removes error where the failure is, ``inf`` when nothing falls outside); the
    one-sided p-value of "the fall inside is smaller than outside" (a Welch z of the two mean
    falls with their effective sample sizes): the candidate disagrees with the location only when
    that is significant; and the one-sided p-value of "nothing falls inside" (the mean fall inside
    over its standard error), small when the candidate removes part of the located failure.
    ``(None, 1, 1)`` (no evidence either way) when the located samples are under
    :data:`AGREEMENT_MIN_SHARE` or over ``1 -`` that of the record, or nothing fell inside.
    """
    inside: list[FloatArray] = []
    outside: list[FloatArray] = []
    for b, a, mask in zip(before, after, located, strict=True):
        fall = np.asarray(b, dtype=float) ** 2 - np.asarray(a, dtype=float) ** 2
        inside += _runs(fall, mask)
        outside += _runs(fall, ~mask)
    n_in, n_out = sum(x.size for x in inside), sum(x.size for x in outside)
    share = n_in / (n_in + n_out) if n_in + n_out else 0.0
    fall_in = float(sum(x.sum() for x in inside))
    fall_out = float(sum(x.sum() for x in outside))
    if not (AGREEMENT_MIN_SHARE <= share <= 1.0 - AGREEMENT_MIN_SHARE) or fall_in <= 0.0:
        return None, 1.0, 1.0
    mean_in, mean_out = fall_in / n_in, fall_out / n_out
    ratio = float("inf") if fall_out <= 0.0 else mean_in / mean_out
    var_in = float(np.var(np.concatenate(inside))) / max(effective_sample_size(inside), 1.0)
    var_out = float(np.var(np.concatenate(outside))) / max(effective_sample_size(outside), 1.0)
    spread = np.sqrt(var_in + var_out)
    z = (mean_in - mean_out) / spread if spread > 0 else 0.0
    z_inside = mean_in / np.sqrt(var_in) if var_in > 0 else 0.0
    return ratio, float(stats.norm.cdf(z)), float(stats.norm.sf(z_inside))


def _runs(x: FloatArray, mask: NDArray[np.bool_]) -> list[FloatArray]:
    """The contiguous runs of ``x`` where ``mask`` holds (each a series of its own)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return [x[i:j] for i, j in zip(edges[::2], edges[1::2])]
