"""The screen of an effect that begins at a threshold: a score test profiled over the threshold.

An end stop acts only beyond its free travel. Held at one level (the declared default), its
score at ``off`` is degenerate wherever the fitted model's motion does not reach that level: the
Jacobian column of its stiffness vanishes, and no step of the stiffness changes that. The level
is a nuisance parameter that is not identified under the null (no stop, no level), the problem
of Davies (1977, 1987): the test is the score test at each level of a grid
(:func:`~shockheat.diagnosis.candidates.Threshold.levels` of :data:`THRESHOLD_FRACTIONS`), and
the statistic is the most significant of them, its p-value multiplied by the number of levels
(Bonferroni: conservative, the levels' statistics being positively correlated). The refit starts
at that level and fits it with the switch, inside its declared bounds.

Every effect with thresholds is evaluated at the same level fraction in one run (at ``off`` none
of them moves the motion, so they do not interact), one run per level.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from .candidates import Switch, Threshold, switches, thresholds
from .fitting import ModelFit, Records, jacobian_series
from .score import ScoreTest, orthogonal_to, score_test

__all__ = ["THRESHOLD_FRACTIONS", "ProfiledScore", "profiled_scores"]

#: The levels a threshold is screened at, as fractions of its declared default: from a quarter
#: of the default free travel (a stop reached by small strokes) to one and a half times it.
THRESHOLD_FRACTIONS = (0.25, 0.375, 0.5, 0.75, 1.0, 1.5)


@dataclass(frozen=True)
class ProfiledScore:
    """The score test of one effect at its most significant level: ``test`` (its p-value already
    multiplied by the number of levels tried), the ``levels`` [their units] of its thresholds
    there, and how many levels were tried (``tried``)."""

    test: ScoreTest
    levels: dict[str, float]
    tried: int


def profiled_scores(
    records: Records,
    current: ModelFit,
    effects: Sequence[str],
    effect_order: Sequence[str],
    failures: tuple[type[Exception], ...],
) -> dict[str, ProfiledScore]:
    """The profiled score test of each effect of ``effects`` (all with thresholds) at ``current``'s
    fit, its switches at off. ``effect_order`` is the model's effect list (``current``'s effects
    and ``effects`` in the order a model holds them); a level at which the model does not run
    (one of ``failures``) is skipped, and an effect no level could test is left out."""
    if not effects:
        return {}
    table: dict[str, tuple[Switch, ...]] = {e: switches(e) for e in effects}
    levels: dict[str, tuple[Threshold, ...]] = {e: thresholds(e) for e in effects}
    names = [s.name for e in effects for s in table[e]]
    wrt = list(current.free) + names
    nb = len(current.free)
    best: dict[str, tuple[ScoreTest, dict[str, float]]] = {}
    tried = 0
    for fraction in THRESHOLD_FRACTIONS:
        values = dict(current.values)
        at: dict[str, dict[str, float]] = {}
        for e in effects:
            values.update({s.name: s.off for s in table[e]})
            at[e] = {t.name: _level(t, fraction) for t in levels[e]}
            values.update(at[e])
        try:
            problem = records.problem(effect_order, current.free, values)
            residuals, jacobians = jacobian_series(problem, values, wrt, records.channels)
        except failures:
            continue
        tried += 1
        stacked = np.concatenate(jacobians, axis=0)
        edges = np.cumsum([j.shape[0] for j in jacobians])[:-1]
        for e in effects:
            cols = [wrt.index(s.name) for s in table[e]]
            perpendicular = orthogonal_to(stacked[:, :nb], stacked[:, cols])
            test = score_test(residuals, np.split(perpendicular, edges, axis=0), [s.direction for s in table[e]])
            if e not in best or test.p_value < best[e][0].p_value:
                best[e] = (test, at[e])
    out = {}
    for e, (test, where) in best.items():
        adjusted = replace(test, p_value=min(1.0, test.p_value * tried))
        out[e] = ProfiledScore(adjusted, where, tried)
    return out


def _level(threshold: Threshold, fraction: float) -> float:
    return threshold.levels((fraction,))[0]
