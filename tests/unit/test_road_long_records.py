"""Roads for long records: an hour's drive never re-drives one stretch, and keeps the ISO PSD.

An hour at 10 m/s is 36 km of road. The evenly spaced harmonic sum recurs every 1/Δn (142 m for
400 harmonics over the ISO band, correlation 0.93 there); the default good-asphalt road spaces
its harmonics irregularly (log-spaced cells, each harmonic at a random point of its cell), and
the ISO roads of the name grammar are periodic with a period longer than the drive.
"""

import math

import numpy as np
import pytest
from shockheat import analysis
from shockheat.road import HarmonicRoad, TimeDefinedRoad, iso8608_gd0, polyharmonic_good_asphalt, road_from_name

SPEED, DURATION, DT = 10.0, 3600.0, 0.01  # an hour at 10 m/s, sampled every 0.1 m
N_MIN, N_MAX = 0.011, 2.83  # the ISO 8608 classification band [cycles/m]


def _sample_autocorrelation(z):
    """Biased sample autocorrelation coefficient of z at lags 0..N-1 (zero-padded FFT)."""
    z = z - z.mean()
    power = np.abs(np.fft.rfft(z, 2 * z.size)) ** 2
    r = np.fft.irfft(power)[: z.size]
    return r / r[0]


def _target_autocorrelation(lags):
    """rho(lag) of the class-A PSD Gd ~ n^-2 over the band, by quadrature on 20 000 log-spaced
    points (independent of the road code): int Gd cos(2 pi n lag) dn / int Gd dn."""
    n = np.geomspace(N_MIN, N_MAX, 20_001)
    weight = n**-2.0 * np.gradient(n)
    return np.array([np.sum(weight * np.cos(2 * np.pi * n * lag)) for lag in lags]) / weight.sum()


def _correlation_length():
    """The lag [m] beyond which the target autocorrelation stays below 0.1 in magnitude."""
    lags = np.arange(0.0, 1000.0, 0.5)
    rho = np.abs(_target_autocorrelation(lags))
    return float(lags[np.nonzero(rho >= 0.1)[0][-1] + 1])


CORRELATION_LENGTH = _correlation_length()  # about 124 m for this band


@pytest.fixture(scope="module")
def hour_of_good_asphalt():
    """The default road (seed 0) and its elevation over an hour at 10 m/s [m], every 0.1 m."""
    road = polyharmonic_good_asphalt(seed=0)
    return road, road.time_table(SPEED, DURATION, dt=DT).zr


def test_the_default_road_does_not_recur_within_an_hour(hour_of_good_asphalt):
    road, z = hour_of_good_asphalt
    assert road.repeat_length() is None and "does not recur" in road.describe()
    rho = _sample_autocorrelation(z)
    lag = np.arange(rho.size) * SPEED * DT
    beyond = (lag > CORRELATION_LENGTH) & (lag <= lag[-1] / 2)
    # Bound: at lags where the harmonics' phases are unrelated, rho is a sum of cosines with the
    # variance weights w_k = a_k^2/2 / sum(a^2/2), of spread sigma = sqrt(sum w^2 / 2) (0.059 here:
    # about 140 effective harmonics); the hour holds some thousand independent lags, whose largest
    # stays within 4.5 sigma; the sample estimate adds its own error of about 0.02 (Bartlett).
    w = road.amplitudes**2 / np.sum(road.amplitudes**2)
    bound = 4.5 * math.sqrt(np.sum(w**2) / 2) + 0.02
    assert bound < 0.3
    assert np.max(np.abs(rho[beyond])) < bound


def test_an_evenly_spaced_road_states_its_repeat_length_and_recurs_there():
    # The old reading: 400 harmonics evenly spaced 0.00705 cycles/m apart over the ISO band.
    road = HarmonicRoad.iso8608("A", n_harmonics=400, seed=0, spacing="linear")
    length = road.repeat_length()
    assert length == pytest.approx(400 / (N_MAX - N_MIN), rel=1e-9)  # 1/Δn = 141.9 m
    assert f"recurs every {length:.6g} m" in road.describe()
    z = road.time_table(SPEED, 600.0, dt=DT).zr  # 6 km
    lag_index = int(round(length / (SPEED * DT)))
    rho = _sample_autocorrelation(z)
    # The stated correlation (long-distance average) is the sample one (error ~ sqrt(142/6000)).
    assert rho[lag_index] == pytest.approx(float(road.autocorrelation(length)), abs=0.05)
    assert rho[lag_index] > 0.85


def test_the_iso_road_of_an_hour_does_not_recur_within_it():
    road = road_from_name("iso-A", speed=SPEED, duration=DURATION, road_step=DT, seed=0)
    assert road.length > SPEED * DURATION and f"repeats every {road.length:.6g} m" in road.describe()
    z = road.time_table(SPEED, DURATION, dt=DT).zr
    rho = _sample_autocorrelation(z)
    lag = np.arange(rho.size) * SPEED * DT
    beyond = (lag > CORRELATION_LENGTH) & (lag <= lag[-1] / 2)
    # A dense line spectrum (harmonics 1/L apart) behaves like Gaussian noise: Bartlett's standard
    # error of a sample autocorrelation, sqrt(int rho^2 dlag / L), at 6 sigma over every lag.
    lags = np.arange(-2000.0, 2000.0, 1.0)
    bartlett = math.sqrt(np.sum(_target_autocorrelation(lags) ** 2) * 1.0 / (SPEED * DURATION))
    assert np.max(np.abs(rho[beyond])) < 6 * bartlett < 0.15


def test_the_default_road_keeps_the_iso_psd_over_an_hour(hour_of_good_asphalt):
    _, z = hour_of_good_asphalt
    dx = SPEED * DT
    spec = analysis.auto_spectrum(z, 1.0 / dx, nperseg=16_384)  # 1638 m segments, bins 6.1e-4 cycles/m
    df = spec.f[1] - spec.f[0]
    gd0_n0sq = iso8608_gd0("A") * 0.1**2  # Gd(n) = Gd(n0) (n/n0)^-2, so int Gd dn = Gd0 n0^2 (1/lo - 1/hi)
    # Bands of 16 whole synthesis cells from 0.1 cycles/m up, where a cell spans >= 2.3 bins: each
    # harmonic stays inside its cell, so a band's power is exactly its cells' integral of Gd, up to
    # the Hann window's leakage at the band's two edges: at most half the power of one line
    # (1/16 of the band) on each, 6.25 %.
    edges = np.geomspace(N_MIN, N_MAX, 401)[::16]
    checked = 0
    for lo, hi in zip(edges[:-1], edges[1:]):
        if lo < 0.1:
            continue
        inside = (spec.f >= lo) & (spec.f < hi)
        power = np.sum(spec.density[inside]) * df
        assert power == pytest.approx(gd0_n0sq * (1 / lo - 1 / hi), rel=0.0625), (lo, hi)
        checked += 1
    assert checked >= 10
    # The whole variance is the class integral (the slowest pairs of lines beat over 36 km by
    # a few per cent at most: 1/(2 pi L Δn) with Δn = 1.5e-4 cycles/m).
    assert np.var(z) == pytest.approx(gd0_n0sq * (1 / N_MIN - 1 / N_MAX), rel=0.05)


def test_log_jittered_harmonics_stay_in_their_cells_and_carry_their_cells_integral():
    road = HarmonicRoad.iso8608("C", n_harmonics=50, seed=4, spacing="log-jittered")
    edges = np.geomspace(N_MIN, N_MAX, 51)
    n = road.spatial_frequencies
    assert np.all((n >= edges[:-1]) & (n <= edges[1:]))
    exact = iso8608_gd0("C") * 0.01 * (1 / edges[:-1] - 1 / edges[1:])  # int Gd dn over each cell
    np.testing.assert_allclose(road.amplitudes**2 / 2, exact, rtol=1e-12)
    again = HarmonicRoad.iso8608("C", n_harmonics=50, seed=4, spacing="log-jittered")
    assert np.array_equal(again.spatial_frequencies, n) and np.array_equal(again.phases, road.phases)


def test_a_time_defined_road_states_its_repeat_time():
    inner = HarmonicRoad.iso8608("A", n_harmonics=400, seed=0, spacing="linear")
    period = 400 / (N_MAX - N_MIN) / 10.0  # 1/Δn [m] at the reference speed 10 m/s: 14.19 s
    assert f"repeats every {period:.6g} s" in TimeDefinedRoad(inner, 10.0).describe()
    assert "repeats" not in TimeDefinedRoad(polyharmonic_good_asphalt(seed=0), 10.0).describe()
