"""The failure locator points at the planted fault, and at nothing on the model's own data.

Data: the model's own vehicle drive (iso-C road, 15 m/s, 200 Hz) with the observables' sensor
noise, made by the path the comparison takes, so that the unfaulted residual is that noise.
Faults are planted in the "measured" F_sh or a2 (sizes a few sensor deviations, so a working
locator must find them, far enough from the noise that the test is not marginal).
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat.compare import compare
from shockheat.compare.locate_time import band_edges
from synthetic import SIGMA, vehicle_measurement, with_channels

DURATION = 40.0


@pytest.fixture(scope="module")
def drive():
    return vehicle_measurement(duration=DURATION, seed=3)


def _smooth_process(rng: np.random.Generator, n: int, rate: float, corner: float) -> np.ndarray:
    """Zero-mean, unit-variance Gaussian noise low-passed at ``corner`` [Hz] (an auxiliary channel)."""
    f = np.fft.rfftfreq(n, 1 / rate)
    spectrum = np.fft.rfft(rng.standard_normal(n)) / np.sqrt(1 + (f / corner) ** 4)
    x = np.fft.irfft(spectrum, n)
    return (x - x.mean()) / x.std()


def _flags(c):
    windows = sum(w["flagged"] for ws in c.windows.values() for w in ws)
    bands = [(n, b) for n, bs in c.bands.items() for b, v in bs.items() if v["flagged"]]
    bins = sum(m["n_significant"] for maps in c.state_bins.values() for m in maps.values())
    return windows, bands, bins


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_model_on_its_own_data_flags_nothing(seed):
    """No window, band, bin or auxiliary channel is flagged on unfaulted data (each view's
    family-wise false-alarm probability is 1 %, so three seeds with no alarm are expected)."""
    m, _ = vehicle_measurement(duration=DURATION, seed=10 + seed)
    rng = np.random.default_rng(seed)
    n = m.t.size
    m = with_channels(m, decoy_slow=_smooth_process(rng, n, 200.0, 0.5), decoy_fast=_smooth_process(rng, n, 200.0, 5.0),
                      decoy_white=rng.standard_normal(n))  # fmt: skip
    c = compare(m)
    assert _flags(c) == (0, [], 0)
    assert not any(a["significant"] for a in c.auxiliary.values())
    for name, w in c.whiteness.items():
        assert w["autocorrelation"]["passes"], name
        assert w["cross_correlation"]["passes"], name
    for name, metrics in c.metrics.items():  # residual = sensor noise: RMS within 5 % of sigma
        assert metrics.rms == pytest.approx(SIGMA[name], rel=0.05)


def test_force_error_near_zero_velocity_is_in_the_dv_bins_near_zero(drive):
    m, clean = drive
    dv = clean["dv"]
    v0 = 0.1 * dv.std()
    fault = 6 * SIGMA["F_sh"] * np.exp(-((dv / v0) ** 2))
    c = compare(with_channels(m, F_sh=m["F_sh"] + fault))
    dv_map = c.state_bins["F_sh"]["dv"]
    edges = np.asarray(dv_map["edges"][0])
    significant = np.asarray(dv_map["significant"])
    assert significant.any()
    lo, hi = edges[:-1][significant], edges[1:][significant]
    assert np.all((lo < 3 * v0) & (hi > -3 * v0)), (lo, hi, v0)  # every flagged bin touches |dv| < 3 v0


def test_error_above_8_hz_is_in_the_wheel_hop_band(drive):
    m, _ = drive
    rng = np.random.default_rng(7)
    n, rate = m.t.size, 200.0
    f = np.fft.rfftfreq(n, 1 / rate)
    spectrum = np.fft.rfft(rng.standard_normal(n))
    spectrum[(f < 9.0) | (f > 16.0)] = 0.0
    fault = np.fft.irfft(spectrum, n)
    fault *= 3 * SIGMA["a2"] / fault.std()
    c = compare(with_channels(m, a2=m["a2"] + fault))
    edges = band_edges(c.prediction.modes, rate)
    assert edges["wheel_hop"][0] < 9.0 and edges["wheel_hop"][1] > 16.0  # the fault lies in that band
    flagged = {b for b, v in c.bands["a2"].items() if v["flagged"]}
    assert flagged == {"wheel_hop"}


def test_error_in_a_time_window_is_flagged_in_that_window(drive):
    m, _ = drive
    t = m.t
    inside = (t >= 20.0) & (t < 24.0)
    fault = np.where(inside, 3 * SIGMA["F_sh"] * np.sin(2 * np.pi * 3.0 * t), 0.0)
    c = compare(with_channels(m, F_sh=m["F_sh"] + fault))
    flagged = [w for w in c.windows["F_sh"] if w["flagged"]]
    assert flagged
    assert all(w["end"] > 20.0 and w["start"] < 24.0 for w in flagged)
    assert not any(w["flagged"] for name in ("a1", "a2", "dz") for w in c.windows[name])


@pytest.mark.parametrize("form", ["linear", "times_sign_dv"])
def test_residual_following_an_auxiliary_channel_is_flagged_on_that_channel_only(drive, form):
    m, clean = drive
    rng = np.random.default_rng(11)
    n = m.t.size
    valve = _smooth_process(rng, n, 200.0, 2.0)
    decoys = {f"decoy_{k}": _smooth_process(rng, n, 200.0, corner) for k, corner in enumerate((0.3, 2.0, 8.0))}
    shape = valve if form == "linear" else valve * np.sign(clean["dv"])
    fault = 1.5 * SIGMA["F_sh"] * shape
    c = compare(with_channels(m, F_sh=m["F_sh"] + fault, I_valve=valve, **decoys))
    significant = {name for name, a in c.auxiliary.items() if a["significant"]}
    assert significant == {"I_valve"}
    if form == "times_sign_dv":  # plain correlation is near zero, the dependence measure is not
        assert abs(c.auxiliary["I_valve"]["correlation"]) < 0.1 < c.auxiliary["I_valve"]["dependence"]


def test_residual_that_follows_the_input_fails_the_independence_test(drive):
    """A part of the input zr leaking into a2 (delayed by 20 ms) correlates residual and input."""
    m, _ = drive
    zr = m["zr"]
    leak = np.roll(zr - zr.mean(), 4)
    fault = 2 * SIGMA["a2"] * leak / leak.std()
    c = compare(with_channels(m, a2=m["a2"] + fault))
    assert not c.whiteness["a2"]["cross_correlation"]["passes"]
    assert all(c.whiteness[n]["cross_correlation"]["passes"] for n in ("a1", "dz", "F_sh"))


def test_start_transient_is_excluded_by_the_default_settling_window(drive):
    """A record cut from a running drive: the model starts at rest, the car was moving. The
    default window (ten body time constants) leaves no flagged window; without it the first
    window carries the start transient and is flagged."""
    m, _ = drive
    cut = m.t >= 10.0
    running = type(m)(None, m.t[cut], {n: v[cut] for n, v in m.channels.items()}, dict(m.units), dict(m.metadata))
    settled = compare(running)
    assert settled.prediction.settle == pytest.approx(10 * settled.prediction.modes.body_time_constant)
    assert settled.settings["settle_s"] == settled.prediction.settle
    assert not any(w["flagged"] for ws in settled.windows.values() for w in ws)
    raw = compare(running, settle=0.0)
    assert any(ws[0]["flagged"] for ws in raw.windows.values())
