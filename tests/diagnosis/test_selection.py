"""The model-selection statistics on problems whose answers are known analytically.

Linear regressions with white Gaussian noise: under the null the tests' p-values are uniform,
so the rejection rate at level α is α within binomial error; an AR(1) series' integral time scale
is (1 + φ)/(1 - φ) (its autocorrelation is φ^k).
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat.diagnosis.score import orthogonal_to, score_test
from shockheat.diagnosis.selection import (
    agreement,
    blocked_split,
    effective_sample_size,
    heldout_improvement,
    information_criteria,
    likelihood_ratio_test,
)


def test_blocked_split_is_contiguous_alternating_and_covers_the_record() -> None:
    train, held = blocked_split(1003, blocks=8)
    assert np.all(train ^ held)
    changes = np.flatnonzero(np.diff(train.astype(int)))
    assert changes.size == 7  # 8 blocks: 7 boundaries
    assert train[0] and not train[-1]
    assert abs(int(train.sum()) - 1003 // 2) <= 8


def test_blocked_split_refuses_a_record_too_short() -> None:
    with pytest.raises(ValueError, match="at least 16 samples"):
        blocked_split(10, blocks=8)


def _ar1(phi: float, n: int, rng: np.random.Generator) -> np.ndarray:
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0]
    for i in range(1, n):
        x[i] = phi * x[i - 1] + e[i]
    return x


def test_effective_sample_size_of_white_and_ar1_series() -> None:
    rng = np.random.default_rng(1)
    n = 20000
    assert effective_sample_size([rng.standard_normal(n)]) == pytest.approx(n, rel=0.1)
    phi = 0.8  # integral time scale (1 + phi) / (1 - phi) = 9
    assert effective_sample_size([_ar1(phi, n, rng)]) == pytest.approx(n / 9.0, rel=0.25)


def test_information_criteria_formulas() -> None:
    # n_eff = n: the textbook Gaussian log-likelihood -n/2 (ln(2 pi RSS/n) + 1)
    c = information_criteria(rss=50.0, n=100, n_eff=100.0, parameters=3)
    ll = -50.0 * (np.log(2 * np.pi * 0.5) + 1.0)
    assert c.log_likelihood == pytest.approx(ll)
    assert c.bic == pytest.approx(-2 * ll + 3 * np.log(100.0))
    assert c.aicc == pytest.approx(-2 * ll + 6 + 24 / 96)


def _regression(rng: np.random.Generator, n: int, gamma: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.linspace(0, 1, n)
    x = np.column_stack([np.ones(n), np.sin(7 * t)])
    z = np.cos(13 * t) + 0.3 * np.sin(7 * t)
    y = x @ np.array([1.0, 2.0]) + gamma * z + rng.standard_normal(n)
    return x, z[:, None], y


def test_likelihood_ratio_and_score_tests_hold_their_size_and_find_an_effect() -> None:
    rng = np.random.default_rng(7)
    lr_rejections = score_rejections = 0
    runs, alpha = 300, 0.05
    for _ in range(runs):
        x, z, y = _regression(rng, 400, gamma=0.0)
        beta = np.linalg.lstsq(x, y, rcond=None)[0]
        r = y - x @ beta
        xz = np.column_stack([x, z])
        r1 = y - xz @ np.linalg.lstsq(xz, y, rcond=None)[0]
        lr = likelihood_ratio_test(float(r @ r), float(r1 @ r1), n_eff=400.0, extra=1)
        lr_rejections += lr.p_value < alpha
        # residual r = y - model, so dr/dgamma = -z
        sc = score_test([r], [orthogonal_to(-x, -z)], [0])
        score_rejections += sc.p_value < alpha
    # binomial(300, 0.05): mean 15, 99.9 % within [4, 30]
    assert 4 <= lr_rejections <= 30
    assert 4 <= score_rejections <= 30
    x, z, y = _regression(rng, 400, gamma=0.5)
    r = y - x @ np.linalg.lstsq(x, y, rcond=None)[0]
    sc = score_test([r], [orthogonal_to(-x, -z)], [0])
    assert sc.p_value < 1e-6
    assert sc.step[0] == pytest.approx(0.5, abs=4 * sc.step_se[0])


def test_a_one_sided_score_ignores_a_step_out_of_the_range() -> None:
    rng = np.random.default_rng(3)
    x, z, y = _regression(rng, 400, gamma=-0.5)
    r = y - x @ np.linalg.lstsq(x, y, rcond=None)[0]
    grows = score_test([r], [orthogonal_to(-x, -z)], [+1])  # gamma may only grow from 0
    both = score_test([r], [orthogonal_to(-x, -z)], [0])
    assert both.p_value < 1e-6
    assert grows.statistic == pytest.approx(0.0, abs=1e-9)
    assert grows.p_value == 1.0


def test_chernoff_mixture_halves_the_tail_for_one_parameter_on_a_bound() -> None:
    two_sided = likelihood_ratio_test(10.0, 9.0, n_eff=100.0, extra=1)
    on_bound = likelihood_ratio_test(10.0, 9.0, n_eff=100.0, extra=1, on_bound=True)
    assert on_bound.p_value == pytest.approx(0.5 * two_sided.p_value)
    assert two_sided.statistic == pytest.approx(100.0 * np.log(10.0 / 9.0))


def test_heldout_improvement_is_uniform_under_the_null_and_sees_a_real_fall() -> None:
    rng = np.random.default_rng(11)
    rejections = 0
    for _ in range(200):
        a, b = rng.standard_normal(2000), rng.standard_normal(2000)
        rejections += heldout_improvement([a], [b])[1] < 0.05
    assert 2 <= rejections <= 22  # binomial(200, 0.05): mean 10
    noise = rng.standard_normal(2000)
    error = 0.3 * np.sin(np.linspace(0, 40, 2000))
    z, p = heldout_improvement([noise + error], [noise])
    assert p < 1e-6 and z > 0


def test_heldout_improvement_holds_its_size_at_no_fall_and_sees_a_heavy_tailed_fall() -> None:
    """At the null's boundary (the larger model moves the prediction by δ, half of which
    predicts the smaller model's error: the squared error neither falls nor rises on average)
    the test rejects at its level; a fall in rare large bursts (a model error only at the peaks
    of the stroke) is seen although its squared-error difference is heavy-tailed."""
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 1.0, 2000)
    rejections = 0
    for _ in range(200):
        delta = 0.3 * np.sin(2 * np.pi * (rng.uniform(2.0, 20.0) * t + rng.uniform()))
        noise = rng.standard_normal(t.size)
        rejections += heldout_improvement([noise + 0.5 * delta], [noise - 0.5 * delta])[1] < 0.05
    assert 2 <= rejections <= 22  # binomial(200, 0.05): mean 10
    noise = rng.standard_normal(t.size)
    bursts = 4.0 * np.maximum(np.sin(2 * np.pi * 3 * t), 0.0) ** 40  # 6 % of the samples above 1
    z, p = heldout_improvement([noise + bursts], [noise])
    assert p < 1e-6 and z > 0


def test_agreement_ratio_and_its_test() -> None:
    n = 4000
    located = np.zeros(n, dtype=bool)
    located[800:1200] = True
    noise = np.random.default_rng(0).standard_normal(n)
    before = noise + np.where(located, 2.0, 0.0)
    ratio, p, p_inside = agreement([before], [noise], [located])
    assert ratio == float("inf") and p > 0.5 and p_inside < 1e-6  # all the fall where the failure is: agrees
    both = noise + np.where(located, 2.0, 0.5)  # falls of 4 per sample inside, 0.25 outside
    ratio, p, _ = agreement([both], [noise], [located])
    assert ratio is not None and ratio > 4.0 and p > 0.5
    # the fall mostly elsewhere: disagrees, yet removes part of the located failure (a mean fall
    # of 0.5² = 0.25 per sample inside, 1 outside; the standard error inside 2 * 0.5 / sqrt(400)
    # = 0.05 for independent samples: z = 5)
    mostly = noise + np.where(located, 0.5, 1.0)
    ratio, p, p_inside = agreement([mostly], [noise], [located])
    assert ratio is not None and ratio < 1.0 and p < 0.01 and p_inside < 0.01
    assert agreement([noise + np.where(~located, 0.5, 0.0)], [noise], [located]) == (None, 1.0, 1.0)  # none inside
    assert agreement([before], [noise], [np.zeros(n, dtype=bool)]) == (None, 1.0, 1.0)  # nothing located


def test_an_even_fall_is_no_disagreement() -> None:
    """A fall spread evenly over the record (an offset removed everywhere) has a ratio near 1 and
    must not be called a disagreement more often than the test's level: 1 % of 200 draws."""
    rng = np.random.default_rng(4)
    n = 2000
    located = np.zeros(n, dtype=bool)
    located[500:900] = True
    calls = 0
    for _ in range(200):
        noise = rng.standard_normal(n)
        calls += agreement([noise + 0.5], [noise], [located])[1] < 0.01
    assert calls <= 6  # binomial(200, 0.01): P(> 6) < 0.5 %
