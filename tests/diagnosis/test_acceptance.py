"""The held-out test of a candidate: a significant fall of the weighted residual is not enough
when the error the verdict reports (the channels' combined NRMSE, each over its own spread) rises."""

import numpy as np
from shockheat.diagnosis.acceptance import acceptance_tests
from shockheat.diagnosis.candidates import Switch
from shockheat.diagnosis.fitting import ModelFit, Series

N = 4000


def _series(channel: str, spread: float, rng: np.random.Generator) -> Series:
    train = np.zeros(N, dtype=bool)
    train[: N // 2] = True
    return Series("record", channel, np.arange(N, dtype=np.float64) * 0.005, spread * rng.standard_normal(N), 1.0, train, ~train,
                  slice(0, N))  # fmt: skip


def _fit(
    series: list[Series], scales: tuple[float, float], free: tuple[str, ...], shapes: list[np.ndarray]
) -> ModelFit:
    residuals = [scale * shape for scale, shape in zip(scales, shapes)]  # in noise units (sigma = 1)
    ci = {"x": (0.5, 1.5)} if "x" in free else {}
    return ModelFit((), free, dict.fromkeys(free, 1.0), ci, series, residuals, {})


def _heldout_passes(after: tuple[float, float]) -> bool:
    rng = np.random.default_rng(0)
    # channel "wide": spread 100 noise levels; channel "narrow": spread 1 noise level
    series = [_series("wide", 100.0, rng), _series("narrow", 1.0, rng)]
    # the same unit-variance shapes for both models: only the scales differ
    shapes = [rng.standard_normal(N), rng.standard_normal(N)]
    smaller = _fit(series, (3.0, 1.0), ("k",), shapes)
    larger = _fit(series, after, ("k", "x"), shapes)
    switch = Switch("candidate", "x", "-", 0.0, 1.0, 0.0, 10.0)
    tests = acceptance_tests(smaller, larger, [switch], refits=1, located=[])
    # the weighted held-out squared error falls by far in both cases: 9 + 1 -> 1 + (1 or 1.69)
    assert tests["heldout"]["p_value"] < 1e-6
    return bool(tests["passed"]["heldout_falls"])


def test_a_fall_in_the_weighted_residual_with_the_reported_error_falling_passes() -> None:
    # NRMSE per channel = residual rms / spread: wide 0.03 -> 0.01, narrow 1 -> 1 (combined falls)
    assert _heldout_passes(after=(1.0, 1.0))


def test_a_fall_in_the_weighted_residual_with_the_reported_error_rising_fails() -> None:
    # wide 0.03 -> 0.01, narrow 1 -> 1.3: the combined NRMSE sqrt(mean of squares) rises 0.707 -> 0.919
    assert not _heldout_passes(after=(1.0, 1.3))


def _agreement_passes(after_slow: float) -> bool:
    """The located failure marks the first half of the record, but the smaller model's error (a
    slow 0.5 Hz wave of 3 noise deviations, below the wheel hop, so not noise to the excess test)
    lies in the second half, with a little of it (0.5 deviations, 0.3 after) in the first: the
    candidate's fall is nearly all outside the located samples."""
    rng = np.random.default_rng(1)
    series = [_series("a1", 10.0, rng)]
    t = series[0].t
    located = [t < t[N // 2]]
    white = rng.standard_normal(N)
    wave = np.sin(2 * np.pi * 0.5 * t)
    slow, inside = wave * ~located[0], wave * located[0]
    smaller = ModelFit((), ("k",), {"k": 1.0}, {}, series, [white + 3.0 * slow + 0.5 * inside], {})
    larger = ModelFit(
        (), ("k", "x"), {"k": 1.0, "x": 1.0}, {"x": (0.5, 1.5)}, series, [white + after_slow * slow + 0.3 * inside], {}
    )
    switch = Switch("candidate", "x", "-", 0.0, 1.0, 0.0, 10.0)
    tests = acceptance_tests(smaller, larger, [switch], refits=1, located=located)
    assert tests["agreement_p_value"] < 1e-6  # the fall is significantly smaller where the failure was located
    return bool(tests["passed"]["agreement"])


def test_a_candidate_that_leaves_no_failure_anywhere_agrees_with_any_location() -> None:
    # after: the noise alone (the one-sided excess test at the noise level passes)
    assert _agreement_passes(after_slow=0.0)


def test_a_candidate_that_leaves_a_failure_must_remove_it_where_it_was_located() -> None:
    # after: half the slow wave is left, still far above the noise
    assert not _agreement_passes(after_slow=1.5)
