"""The held-out test of a candidate: a significant fall of the weighted residual is not enough
when the error the verdict reports (the channels' combined NRMSE, each over its own spread) rises."""

import numpy as np
from shockheat.diagnosis.candidates import Switch
from shockheat.diagnosis.fitting import ModelFit, Series
from shockheat.diagnosis.steps import acceptance_tests

N = 4000


def _series(channel: str, spread: float, rng: np.random.Generator) -> Series:
    train = np.zeros(N, dtype=bool)
    train[: N // 2] = True
    return Series("record", channel, np.arange(N) * 0.005, spread * rng.standard_normal(N), 1.0, train, ~train,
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


def test_a_fall_in_the_weighted_residual_with_the_reported_error_falling_passes():
    # NRMSE per channel = residual rms / spread: wide 0.03 -> 0.01, narrow 1 -> 1 (combined falls)
    assert _heldout_passes(after=(1.0, 1.0))


def test_a_fall_in_the_weighted_residual_with_the_reported_error_rising_fails():
    # wide 0.03 -> 0.01, narrow 1 -> 1.3: the combined NRMSE sqrt(mean of squares) rises 0.707 -> 0.919
    assert not _heldout_passes(after=(1.0, 1.3))
