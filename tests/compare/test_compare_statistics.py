"""The statistics of the comparison on signals whose answers are known analytically."""

from __future__ import annotations

import numpy as np
import pytest
from shockheat.compare.locate_dependence import auxiliary_dependence
from shockheat.compare.locate_time import prewhitened, whiteness
from shockheat.compare.metrics import autocorrelation, channel_metrics, effective_sizes, noise_level


def test_fit_percent_of_a_scaled_copy():
    """ŷ = 0.9 y for a zero-mean y: ||y - ŷ|| / ||y - mean y|| = 0.1, so fit = 90 %."""
    t = np.linspace(0, 10, 10_001)
    y = np.sin(2 * np.pi * t)
    m = channel_metrics(y, 0.9 * y)
    assert m.nrmse == pytest.approx(0.1, rel=1e-3)
    assert m.fit_percent == pytest.approx(90.0, rel=1e-4)
    assert m.rms == pytest.approx(0.1 / np.sqrt(2), rel=1e-3)
    assert m.peak == pytest.approx(0.1, rel=1e-3)
    assert m.bias == pytest.approx(0.0, abs=1e-4)


def test_noise_floor_of_white_noise_is_its_deviation():
    rng = np.random.default_rng(0)
    x = 0.7 * rng.standard_normal(100_000)
    assert noise_level("unknown_channel", x, 1000.0) == pytest.approx(0.7, rel=0.03)
    assert noise_level("F_sh", 0.001 * x, 1000.0) == 4.0  # the sensor's noise when the residual is quieter


def test_effective_size_of_an_ar1_process():
    """AR(1) with coefficient a: samples per independent sample of a mean (1 + a) / (1 - a)."""
    rng = np.random.default_rng(1)
    a, n = 0.8, 200_000
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0]
    for i in range(1, n):
        x[i] = a * x[i - 1] + e[i]
    assert effective_sizes(x).of_mean == pytest.approx((1 + a) / (1 - a), rel=0.1)
    assert effective_sizes(x).of_mean_square == pytest.approx((1 + a**2) / (1 - a**2), rel=0.1)


def test_prewhitening_makes_an_autoregressive_input_white():
    rng = np.random.default_rng(2)
    n = 50_000
    x = np.convolve(rng.standard_normal(n), np.exp(-np.arange(50) / 10.0), mode="same")
    rho = autocorrelation(prewhitened(x), 30)[1:]
    assert np.max(np.abs(rho)) < 4 / np.sqrt(n)


def test_whiteness_of_white_noise_and_of_a_lagged_copy_of_the_input():
    rng = np.random.default_rng(3)
    n = 20_000
    u = np.convolve(rng.standard_normal(n), np.ones(20) / 20, mode="same")
    e = rng.standard_normal(n)
    assert whiteness(e, u, 50)["cross_correlation"]["passes"]
    assert not whiteness(e + 3 * np.roll(u, 5) / u.std(), u, 50)["cross_correlation"]["passes"]


def test_dependence_catches_a_channel_times_sign_dv_that_plain_correlation_misses():
    rng = np.random.default_rng(4)
    n = 20_000
    dv = np.sin(2 * np.pi * np.arange(n) / 173.0)
    c = np.convolve(rng.standard_normal(n), np.ones(30) / 30, mode="same")
    r = c * np.sign(dv) + 0.5 * c.std() * rng.standard_normal(n)
    out = auxiliary_dependence({"F_sh": r}, {"I_valve": c, "decoy": rng.standard_normal(n)}, dv)
    # corr(c, c sign(dv)) is zero in expectation; its sampling spread here is ~ sqrt(30 / n) = 0.04
    assert abs(out["I_valve"]["correlation"]) < 0.15 < 0.5 < out["I_valve"]["dependence"]
    assert out["I_valve"]["significant"] and out["I_valve"]["feature"] == "times_sign_dv"
    assert not out["decoy"]["significant"]
