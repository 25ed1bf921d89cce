"""Whether a larger model is accepted over a smaller one: the statistics of one decision.

Every test runs at :data:`ALPHA`: the likelihood-ratio test with effective samples (Bonferroni over
the round's refits), ΔBIC with ``n_eff``, the held-out fall, a 95 % interval excluding ``off``,
and the agreement of the fall with the located failure; :func:`excess_over_noise` tests a held-out
residual against the sensors' noise.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import stats

from ..compare.metrics import FALSE_ALARM
from .candidates import Switch
from .fitting import ModelFit, residual_floor
from .selection import (
    agreement,
    effective_sample_size,
    heldout_improvement,
    information_criteria,
    likelihood_ratio_test,
)

__all__ = ["ALPHA", "acceptance_tests", "excess_over_noise"]

#: False-alarm probability of every acceptance test (that of the comparison's views).
ALPHA = FALSE_ALARM


def acceptance_tests(
    smaller: ModelFit, larger: ModelFit, table: Sequence[Switch], refits: int, located: Sequence[np.ndarray]
) -> dict[str, Any]:
    """The statistics that decide whether ``larger`` (with the switches ``table``) is accepted."""
    n = larger.train_size
    n_eff = larger.train_n_eff()
    k_small, k_large = len(smaller.free), len(larger.free)
    small = information_criteria(smaller.train_rss, n, n_eff, k_small)
    large = information_criteria(larger.train_rss, n, n_eff, k_large)
    on_bound = all(s.direction != 0 for s in table)
    lr = likelihood_ratio_test(smaller.train_rss, larger.train_rss, n_eff, k_large - k_small, on_bound=on_bound)
    z, p_held = heldout_improvement(smaller.held_residuals(), larger.held_residuals())
    excludes = {s.name: not (larger.ci95[s.name][0] <= s.off <= larger.ci95[s.name][1]) for s in table
                if s.name in larger.ci95}  # fmt: skip
    aligned = _aligned(larger, located)
    ratio, p_disagree, p_inside = (
        agreement(smaller.residuals, larger.residuals, located) if aligned else (None, 1.0, 1.0)
    )
    # a fall smaller where the failure is than elsewhere is a disagreement only while the located
    # failure remains (its held-out samples there exceed the noise): a candidate that leaves noise
    # alone there has explained it, wherever else it also helped (a blow-off knee lowers the
    # error in every window, more outside the flagged ones than inside)
    p_left = 0.0
    if aligned and p_disagree < ALPHA:
        where = [m & s.held for m, s in zip(located, larger.series)]
        p_left = excess_over_noise(larger, where)[1] if any(w.any() for w in where) else 0.0
    whole = excess_over_noise(smaller)[1] < ALPHA <= excess_over_noise(larger)[1]
    passed = {
        "likelihood_ratio": lr.p_value < ALPHA / max(1, refits),
        "delta_bic": large.bic - small.bic < 0.0,
        # significant on the weighted residual, and a fall of the error the verdict reports
        # (the channels' combined held-out NRMSE, each channel over its own spread): the two
        # weigh the channels differently and can disagree (a fall in the low-noise channel only).
        # Significant: by the held-out test, or from a held-out residual that exceeds the
        # noise to one that does not (a fall concentrated in a few large events, as at an end
        # stop's contacts, is heavy-tailed: the held-out test has little power there, the excess test
        # of the whole held-out residual against the noise level keeps it)
        "heldout_falls": (p_held < ALPHA or whole) and larger.combined_nrmse("held") < smaller.combined_nrmse("held"),
        "ci_excludes_off": any(excludes.values()),
        # the fall is not significantly smaller where the failure was located; or the located
        # failure is left at the noise; or the larger model leaves no failure anywhere (a location
        # found at a baseline that bent its parameters to stand in for a localized effect need
        # not mark where that effect acts)
        "agreement": p_disagree >= ALPHA or p_left >= ALPHA or whole,
    }
    return {
        "n": n, "n_eff": n_eff, "delta_bic": large.bic - small.bic, "delta_aicc": large.aicc - small.aicc,
        "likelihood_ratio": {"statistic": lr.statistic, "degrees": lr.degrees, "p_value": lr.p_value,
                             "null": lr.null, "level": ALPHA / max(1, refits)},
        "heldout": {"z": z, "p_value": p_held, "nrmse_before": smaller.combined_nrmse("held"),
                    "nrmse_after": larger.combined_nrmse("held")},
        "ci_excludes_off": excludes, "agreement_ratio": ratio, "agreement_p_value": p_disagree,
        "located_fall_p_value": p_inside,
        "located_excess_p_value": p_left, "explains_the_whole_failure": whole, "passed": passed,
    }  # fmt: skip


def _aligned(fit: ModelFit, located: Sequence[np.ndarray]) -> bool:
    return len(located) == len(fit.series) and all(m.size == s.measured.size for m, s in zip(located, fit.series))


def excess_over_noise(fit: ModelFit, where: Sequence[np.ndarray] | None = None) -> tuple[float, float]:
    """One-sided test that the held-out residual exceeds the noise: each series divided by its
    residual floor (:func:`~shockheat.diagnosis.fitting.residual_floor`, the noise above the
    wheel hop), whose square has mean 1 and variance 2 under the noise alone;
    ``z = (mean r² - 1) / sqrt(2 / n_eff)``. Returns ``(z, p)``. ``where``: per series, a mask of
    the held-out samples tested (those of the located failure), at least one in all."""
    masks = [s.held for s in fit.series] if where is None else list(where)
    floors = residual_floor(fit)
    held = [r[m] * s.sigma / floor for r, s, floor, m in zip(fit.residuals, fit.series, floors, masks) if m.any()]
    flat = np.concatenate(held)
    n_eff = effective_sample_size(held)
    z = float((np.mean(flat**2) - 1.0) / np.sqrt(2.0 / max(n_eff, 1.0)))
    return z, float(stats.norm.sf(z))
