"""Bendat-Piersol spectral analysis: spectra, coherence, H1,
correlation coefficient, statistical errors, and the paper's error figures."""

import math

import numpy as np
import pytest
from scipy import signal, stats
from shockheat import analysis as an

FS = 100.0  # [Hz], Δt = 0.01 s as in the paper


def _resonator(fn=2.5, zeta=0.2, fs=FS):
    """Discrete (bilinear, pre-warped at fn) 2nd-order low-pass resonator wn^2/(s^2+2 zeta wn s+wn^2)."""
    wn = 2 * np.pi * fn
    b, a = signal.bilinear([wn**2], [1.0, 2 * zeta * wn, wn**2], fs=fs)
    return b, a


def _true_response(b, a, f, fs=FS):
    _, h = signal.freqz(b, a, worN=f, fs=fs)
    return h


# ---------------------------------------------------------------------------------------------
# Auto / cross spectra
# ---------------------------------------------------------------------------------------------
def test_white_noise_auto_spectrum_level_and_averages():
    # One-sided PSD of white noise of variance s^2 sampled at fs: G = 2 s^2/fs (B&P 2010 §5.2);
    # the mean over the 511 interior bins has a random error ≈ 1/sqrt(n_eff * 511 / 2) (Hann
    # bins correlated pairwise) ≈ 0.6 %, so 3 % is > 4 sigma.
    rng = np.random.default_rng(1)
    x = 2.0 * rng.standard_normal(1024 * 64)
    spec = an.auto_spectrum(x, FS, nperseg=1024, overlap=0.5)
    assert spec.n_d == 127  # 1 + (65536 - 1024) // 512 segments (scipy.signal.welch)
    assert spec.resolution == pytest.approx(FS / 1024)
    assert np.mean(spec.density[1:-1]) == pytest.approx(2 * 4.0 / FS, rel=0.03)
    # Welch 1967 for Hann at 50 % overlap: ρ(S) = 1/6, n_eff/n_d -> 1/(1 + 2/36) for large n_d.
    assert spec.n_eff / spec.n_d == pytest.approx(1 / (1 + 2 / 36), rel=0.01)
    spec0 = an.auto_spectrum(x, FS, nperseg=1024, overlap=0.0)
    assert spec0.n_d == 64 and spec0.n_eff == 64  # no overlap: independent segments
    assert spec0.random_error == pytest.approx(1 / 8)  # 1/sqrt(64) (B&P 2010 §8.5)


def test_auto_spectrum_random_error_matches_1_over_sqrt_nd():
    # Spread of Ĝ/G across bins of white noise equals ε_r = 1/sqrt(n_d) (B&P 2010 §8.5), the
    # sample std of 511 values having a relative uncertainty ≈ 1/sqrt(2*511) ≈ 3 %; allow 15 %.
    rng = np.random.default_rng(2)
    x = rng.standard_normal(1024 * 100)
    spec = an.auto_spectrum(x, FS, nperseg=1024, overlap=0.0)
    ratio = spec.density[1:-1] / (2.0 / FS)
    assert np.std(ratio) == pytest.approx(1 / math.sqrt(spec.n_d), rel=0.15)


def test_cross_spectrum_convention_conj_x_times_y():
    # Gxy = 2/T E[X* Y] (B&P 2010 eq. 9.1): y = x delayed by d gives phase -2 pi f d.
    rng = np.random.default_rng(3)
    x = rng.standard_normal(1024 * 32)
    d = 5
    y = np.concatenate([rng.standard_normal(d), x[:-d]])
    spec = an.cross_spectrum(x, y, FS, nperseg=1024)
    f = spec.f[1:200]
    phase = np.angle(spec.density[1:200] * np.exp(2j * np.pi * f * d / FS))
    assert np.max(np.abs(phase)) < 0.1
    assert np.iscomplexobj(spec.density)


# ---------------------------------------------------------------------------------------------
# H1 and coherence against a known filter
# ---------------------------------------------------------------------------------------------
def test_h1_and_coherence_noise_free_match_freqz():
    # y = h * x exactly: H1 = H (B&P 2010 §6.1) up to the leakage of the filter memory across
    # segment edges (impulse response ~ 1/(zeta wn) = 0.3 s of a 10.24 s Hann segment), and
    # γ² = 1 (B&P 2010 §6.1: a noise-free linear system is fully coherent).
    b, a = _resonator()
    rng = np.random.default_rng(4)
    x = rng.standard_normal(1024 * 64)
    y = signal.lfilter(b, a, x)
    tf = an.transfer_function_h1(x, y, FS, nperseg=1024)
    band = (tf.f > 0.2) & (tf.f < 20.0)
    h = _true_response(b, a, tf.f[band])
    np.testing.assert_allclose(tf.magnitude[band], np.abs(h), rtol=2e-2)
    np.testing.assert_allclose(tf.phase[band], np.unwrap(np.angle(h)), atol=2e-2)
    # At the resonance the coherence is biased low by the resolution (B&P 2010 §9.2: bias grows
    # like (B_e/B_r)^2; measured 1 - γ̂² = 0.013, 0.0035, 0.0009 for nperseg 1024, 2048, 4096).
    assert np.min(tf.coherence[band]) > 0.98
    assert np.median(tf.coherence[band]) > 0.999
    coh = an.coherence(x, y, FS, nperseg=1024)
    np.testing.assert_allclose(coh.gamma2, tf.coherence, rtol=1e-12)


def test_h1_and_coherence_with_output_noise_within_random_errors():
    # Output noise n (white, variance sn^2) on y = h*x + n: γ² = Gvv/(Gvv + Gnn)
    # = |H|^2 sx^2 / (|H|^2 sx^2 + sn^2) (B&P 2010 §6.1.4), H1 stays unbiased (§9.2).
    # Estimates must lie within 3 normalised random errors (B&P 2010 Table 9.1, evaluated at the
    # true γ² with n_eff) in at least 95 % of bins (3 sigma is 99.7 % for a normal variable;
    # bins are correlated, and the coherence estimate has a bias ~(1-γ²)²/n_d, so 95 % is a
    # conservative count).
    b, a = _resonator()
    rng = np.random.default_rng(5)
    x = rng.standard_normal(1024 * 128)
    sn = 1.0
    y = signal.lfilter(b, a, x) + sn * rng.standard_normal(x.size)
    res = an.analyse_pair(x, y, FS, nperseg=1024, max_lag=2.0)
    h = _true_response(b, a, res.f)
    g2_true = np.abs(h) ** 2 / (np.abs(h) ** 2 + sn**2)
    band = (res.f > 0.2) & (g2_true > 0.2)
    n_eff = res.n_eff
    eps_g2 = an.random_error_coherence(g2_true[band], n_eff)
    eps_h = an.random_error_gain(g2_true[band], n_eff)
    sig_phi = an.phase_std(g2_true[band], n_eff)
    ok_g2 = np.abs(res.coherence[band] - g2_true[band]) <= 3 * eps_g2 * g2_true[band]
    ok_h = np.abs(res.magnitude[band] / np.abs(h[band]) - 1) <= 3 * eps_h
    ok_phi = np.abs(np.angle(res.H1[band] / h[band])) <= 3 * sig_phi
    assert ok_g2.mean() >= 0.95 and ok_h.mean() >= 0.95 and ok_phi.mean() >= 0.95
    # The container's own error arrays use the estimated γ̂²: same formulas.
    np.testing.assert_allclose(res.eps_gain, an.random_error_gain(res.coherence, n_eff))
    assert res.eps_auto == pytest.approx(1 / math.sqrt(n_eff))


def test_coherence_of_independent_noises_is_its_bias():
    # Two independent Gaussian records: E[γ̂²] = 1/n_d for n_d non-overlapped segments, and
    # P(γ̂² > q) = (1-q)^(n_d-1) (B&P 2010 §9.2.3; Carter, Knapp & Nuttall 1973). Mean over the
    # 511 interior bins: relative std ≈ 1/sqrt(511) = 4.4 %, allow 20 %. Bins above the 99 %
    # quantile: expected 1 %, allow 3 %.
    rng = np.random.default_rng(6)
    n_d = 64
    x = rng.standard_normal(1024 * n_d)
    y = rng.standard_normal(1024 * n_d)
    coh = an.coherence(x, y, FS, nperseg=1024, overlap=0.0)
    assert coh.n_d == n_d
    g2 = coh.gamma2[1:-1]
    assert np.mean(g2) * n_d == pytest.approx(1.0, rel=0.2)
    q99 = 1 - 0.01 ** (1 / (n_d - 1))
    assert np.mean(g2 > q99) <= 0.03


# ---------------------------------------------------------------------------------------------
# Correlation
# ---------------------------------------------------------------------------------------------
def test_cross_correlation_coefficient_peaks_at_delay():
    # y(t) = x(t - d): R_xy(τ) = E[x(t) y(t+τ)] = R_xx(τ - d) peaks at τ = +d (B&P 2010 ch. 5)
    # with ρ = (N - d)/N ≈ 1 for the biased estimator on white noise (overlap of N - d samples).
    rng = np.random.default_rng(7)
    n, d = 5000, 37
    x = rng.standard_normal(n)
    y = np.concatenate([rng.standard_normal(d), x[:-d]])
    lags, rho = an.cross_correlation_coefficient(x, y, FS, max_lag=1.0)
    assert lags[np.argmax(rho)] == pytest.approx(d / FS, abs=1e-12)
    assert rho.max() == pytest.approx((n - d) / n, abs=0.03)
    assert np.all(np.abs(rho) <= 1.0)
    assert lags[0] == pytest.approx(-1.0) and lags[-1] == pytest.approx(1.0)
    # ρ of a record with itself at τ = 0 is exactly 1, with its negative -1 (definition).
    _, r0 = an.cross_correlation_coefficient(x, x, FS, max_lag=0.0)
    _, r1 = an.cross_correlation_coefficient(x, -3 * x + 5, FS, max_lag=0.0)
    assert r0[0] == pytest.approx(1.0, abs=1e-12) and r1[0] == pytest.approx(-1.0, abs=1e-12)


def test_unbiased_correlation_option_is_the_n_over_n_minus_r_rescaling():
    rng = np.random.default_rng(8)
    x = rng.standard_normal(200)
    y = rng.standard_normal(200)
    lags, rb = an.cross_correlation_coefficient(x, y, FS, max_lag=0.5)
    _, ru = an.cross_correlation_coefficient(x, y, FS, max_lag=0.5, unbiased=True)
    r = np.rint(lags * FS)
    np.testing.assert_allclose(ru, rb * 200 / (200 - np.abs(r)), rtol=1e-12)


# ---------------------------------------------------------------------------------------------
# Statistical errors and the paper's figures
# ---------------------------------------------------------------------------------------------
def test_error_formulas_table_9_1():
    # B&P 2010 Table 9.1 at γ² = 0.5, n_d = 100: |Gxy| 1/(0.7071*10) = 0.1414; coherence
    # sqrt(2)*0.5/(0.7071*10) = 0.1; gain and phase sqrt(0.5)/(0.7071*sqrt(200)) = 0.0707.
    assert an.random_error_auto(100) == pytest.approx(0.1)
    assert an.random_error_cross(0.5, 100) == pytest.approx(0.141421356, rel=1e-8)
    assert an.random_error_coherence(0.5, 100) == pytest.approx(0.1, rel=1e-12)
    assert an.random_error_gain(0.5, 100) == pytest.approx(0.0707106781, rel=1e-8)
    assert an.phase_std(0.5, 100) == pytest.approx(0.0707106781, rel=1e-8)
    # Bias at a peak: -(1/3)(B_e/B_r)^2 (B&P 2010 §8.5); B_r = 2 zeta fn.
    assert an.bias_error_peak(0.1, 1.0) == pytest.approx(-1 / 300)
    assert an.half_power_bandwidth(2.5, 0.2) == pytest.approx(1.0)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        an.random_error_gain(1.5, 10)


def test_spectral_errors_with_paper_parameters():
    # 1024 points, Δt = 0.01 s, 256 averages (paper): B_e = 1/(N Δt) = 0.09765625 Hz,
    # ε_r = 1/sqrt(256) = 0.0625 (B&P 2010 §8.5), T_r = 256 * 10.24 s = 2621.44 s.
    e = an.spectral_errors(1024, 0.01, 256)
    assert e.resolution_bandwidth == 0.09765625
    assert e.auto == 0.0625
    assert e.record_length == pytest.approx(2621.44)
    assert e.bias is None and e.cross is None
    # With B_r = 1.03 Hz the bias is -(1/3)(0.09766/1.03)^2 = -0.0030: the paper's 0.003.
    e = an.spectral_errors(1024, 0.01, 256, coherence=0.28, resonance_bandwidth=1.03)
    assert e.bias == pytest.approx(-0.003, abs=5e-5)
    # At γ² = 0.28 the cross-spectrum error 1/(|γ| 16) = 0.118: the paper's "two signals"
    # figure needs this unstated coherence.
    assert e.cross == pytest.approx(0.118, abs=1e-3)


def test_paper_random_error_is_not_one_over_sqrt_256():
    # The finding documented in spectral_errors: 1/sqrt(256) = 0.0625 does not round to the
    # paper's 0.10; 1/sqrt(100) and the 90 % normal half-width 1.645/16 = 0.103 do.
    readings = {r.reading: r for r in an.paper_error_readings()}
    plain = readings["1/sqrt(n_d), n_d = 256"]
    assert plain.value == 0.0625 and not plain.reproduces
    assert readings["90 % normal half-width 1.645/sqrt(n_d)"].value == pytest.approx(stats.norm.ppf(0.95) / 16)
    assert readings["90 % normal half-width 1.645/sqrt(n_d)"].reproduces
    overlap = [r for r in readings.values() if "50 % overlap" in r.reading][0]
    assert not overlap.reproduces  # overlap makes it 0.064, not 0.10
    needed = [r for r in readings.values() if r.reading.startswith("B_r [Hz] needed")][0]
    assert needed.value == pytest.approx(0.09765625 / math.sqrt(0.009))


# ---------------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------------
def test_record_too_short_names_the_numbers():
    x = np.zeros(500)
    with pytest.raises(ValueError, match=r"500 points.*nperseg = 1024"):
        an.auto_spectrum(x, FS, nperseg=1024)
    x = np.random.default_rng(0).standard_normal(1024 * 100)
    # Paper averaging: 256 non-overlapped 1024-point segments need 262144 points.
    with pytest.raises(ValueError, match=r"102400 points give 100 segment.*n_averages = 256 needs at least 262144"):
        an.auto_spectrum(x, FS, nperseg=1024, overlap=0.0, n_averages=256)
    with pytest.raises(ValueError, match="n_averages = 256"):
        an.analyse_pair(x, x, FS, nperseg=1024, overlap=0.0, n_averages=256)
    assert an.number_of_segments(262144, 1024, overlap=0.0) == 256


def test_bad_inputs_are_clear_errors():
    x = np.random.default_rng(0).standard_normal(4096)
    with pytest.raises(ValueError, match="fs must be finite and > 0"):
        an.auto_spectrum(x, 0.0, nperseg=256)
    with pytest.raises(ValueError, match="fs must be finite and > 0"):
        an.coherence(x, x, -1.0, nperseg=256)
    bad = x.copy()
    bad[10] = np.nan
    with pytest.raises(ValueError, match="non-finite.*index 10"):
        an.auto_spectrum(bad, FS, nperseg=256)
    with pytest.raises(ValueError, match="same length, got 4096 and 4095"):
        an.transfer_function_h1(x, x[:-1], FS, nperseg=256)
    with pytest.raises(ValueError, match="max_lag"):
        an.cross_correlation_coefficient(x, x, FS, max_lag=50.0)
    with pytest.raises(ValueError, match="overlap"):
        an.cross_spectrum(x, x, FS, nperseg=256, overlap=1.0)
    with pytest.raises(ValueError, match="zero variance"):
        an.cross_correlation_coefficient(np.ones(100), x[:100], FS, max_lag=0.1)
