"""A road driven by a measured signal: a model run's own zr(t), sampled at 200 Hz with sensor noise,
drives the model again and reproduces the run's body acceleration a2 and damper force F_sh.

How the bound is derived. Driving the model with the noisy samples zr_i + n_i instead of the true
road gives a response y = y_orig + e_m + δ, where

- e_m is the error of the method alone (sampling at 200 Hz, the Savitzky-Golay slope, the Hermite
  resampling): deterministic, measured by driving the model with the noise-free samples;
- δ is the response to the noise. For noise 200 times smaller than the road's rms elevation the
  response is linear in the noise to first order (checked below: doubling σ doubles δ), so δ has
  zero mean and an rms s fixed by σ; s is estimated by Monte Carlo over independent noise draws.

By the triangle inequality rms(y - y_orig) <= rms(e_m) + rms(δ), and the rms over 2048 samples of
a linear response to white noise varies little from draw to draw (a few per cent, see the draws),
so rms(δ) <= 3 s for any further independent draw. The test draw is not one of the Monte Carlo
draws.
"""

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.errors import RoadProfileError
from shockheat.road import MeasuredExcitation, polyharmonic_good_asphalt

SPEED, DURATION, STEP = 20.0, 10.24, 0.005  # m/s, s, s (200 Hz)
SIGMA = 2e-5  # m, the sensor noise
CUTOFF = 30.0  # Hz, the Savitzky-Golay cut-off of the slope (above the wheel hop near 10-15 Hz)
CHANNELS = ("a2", "F_sh")


def _run(road):
    return simulate(
        Scenario(vehicle="zastava1100-consistent", speed=SPEED, duration=DURATION, output_step=STEP, road=road)
    )


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.fixture(scope="module")
def original():
    return _run(polyharmonic_good_asphalt(seed=3))


def _driven(original, noise_seed=None, sigma=SIGMA):
    zr = original["zr"].copy()
    if noise_seed is not None:
        zr += np.random.default_rng(noise_seed).normal(0.0, sigma, zr.size)
    return _run(MeasuredExcitation(original.t, zr, cutoff_frequency=CUTOFF))


def test_a_sampled_noisy_excitation_reproduces_a2_and_F_sh_within_the_noise_bound(original):
    clean = _driven(original)
    draws = [_driven(original, seed) for seed in (1, 2, 3, 4)]
    test = _driven(original, 0)
    doubled = _driven(original, 5, 2 * SIGMA)
    for name in CHANNELS:
        y0 = original[name]
        method_error = _rms(clean[name] - y0)
        # The method alone: the slope's attenuation above the 30 Hz cut-off (the road reaches
        # 2.83 cycles/m x 20 m/s = 57 Hz) is all it loses; stated tolerance 2 % of the signal.
        assert method_error < 0.02 * _rms(y0), name
        spread = [_rms(d[name] - clean[name]) for d in draws]
        s = float(np.sqrt(np.mean(np.square(spread))))
        assert s > 0.0
        # First-order propagation holds: twice the noise, twice the response (within 15 %).
        assert _rms(doubled[name] - clean[name]) == pytest.approx(2 * s, rel=0.15), name
        assert _rms(test[name] - y0) <= method_error + 3 * s, name


def test_the_slope_is_not_a_difference_quotient_of_the_noise(original):
    # Noise of deviation σ gives a difference-quotient slope noise of about sqrt(2) σ fs = 5.7 mm/s at 200 Hz
    # (independent samples); the Savitzky-Golay slope must stay well below it.
    zr = original["zr"]
    noise = np.random.default_rng(7).normal(0.0, SIGMA, zr.size)
    slope_noise = (
        MeasuredExcitation(original.t, zr + noise, cutoff_frequency=CUTOFF).zr_dot
        - MeasuredExcitation(original.t, zr, cutoff_frequency=CUTOFF).zr_dot
    )
    assert _rms(slope_noise) < 0.5 * np.sqrt(2.0) * SIGMA / STEP


def test_the_table_passes_through_the_samples_and_ignores_speed(original):
    road = MeasuredExcitation(original.t, original["zr"], cutoff_frequency=CUTOFF)
    at_samples = road.time_table(10.0, 1.0, dt=STEP)
    # Sample times differ from i * 5 ms by round-off only, so the interpolant returns the samples.
    np.testing.assert_allclose(at_samples.zr, original["zr"][: at_samples.zr.size], rtol=0, atol=1e-12)
    fine_a, fine_b = road.time_table(10.0, 1.0, dt=1e-3), road.time_table(35.0, 1.0, dt=1e-3)
    np.testing.assert_array_equal(fine_a.zr, fine_b.zr)
    with pytest.raises(RoadProfileError, match="the record covers"):
        road.time_table(10.0, DURATION + 1.0)


def test_non_uniform_sampling_is_refused_naming_the_sample_or_resampled_on_request():
    t = np.arange(200) * 0.005
    t[57] += 0.001
    zr = 1e-3 * np.sin(2 * np.pi * 2.0 * t)
    with pytest.raises(RoadProfileError, match=r"sample 57 \(t = 0.286 s\) is 0.006 s after") as err:
        MeasuredExcitation(t, zr, cutoff_frequency=CUTOFF)
    assert "np.float64" not in str(err.value)
    road = MeasuredExcitation(t, zr, cutoff_frequency=CUTOFF, nonuniform="resample")
    assert road.resampled and np.allclose(np.diff(road.t), 0.005)
    # The spline through the raw samples recovers the 2 Hz sine on the uniform grid.
    np.testing.assert_allclose(road.zr, 1e-3 * np.sin(2 * np.pi * 2.0 * road.t), atol=1e-7)
