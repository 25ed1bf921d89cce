"""ISO 2631-1 Wk weighting, weighted RMS, road holding and travel metrics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shockheat import Scenario, SimulationResult
from shockheat.analysis import comfort
from shockheat.errors import InputError

# ISO 2631-1 (1997), Table 3: Wk weighting factors (x 1000) at the one-third-octave band centres.
ISO_2631_WK_TABLE = {
    0.1: 31.2, 0.2: 121.0, 0.5: 418.0, 1.0: 482.0, 2.0: 531.0, 4.0: 967.0, 5.0: 1039.0, 6.3: 1054.0,
    8.0: 1036.0, 10.0: 988.0, 12.5: 902.0, 16.0: 768.0, 20.0: 636.0, 31.5: 405.0, 50.0: 246.0,
    80.0: 132.0, 100.0: 88.7, 200.0: 15.2, 400.0: 1.95,
}  # fmt: skip


@pytest.mark.parametrize("f, factor", sorted(ISO_2631_WK_TABLE.items()))
def test_wk_gain_matches_the_standard_table(f: float, factor: float) -> None:
    # The table gives three significant figures at nominal band centres (6.3 Hz for 10^0.8 Hz):
    # 1 % covers both roundings.
    assert comfort.wk_gain(f)[0] == pytest.approx(factor / 1000.0, rel=0.01)


def test_wk_without_the_100_hz_low_pass_differs_only_above_the_body_band() -> None:
    # |Hl| = 1 / sqrt(1 + (f/f2)^4) for a Butterworth low pass: 0.99992 at 20 Hz.
    f = np.array([0.5, 2.0, 8.0, 20.0])
    ratio = comfort.wk_gain(f) / comfort.wk_gain(f, band_limit_high=False)
    np.testing.assert_allclose(ratio, 1.0 / np.sqrt(1.0 + (f / comfort.WK_F2) ** 4), rtol=1e-12)
    assert comfort.wk_state_space(band_limit_high=False).order == 6
    assert comfort.wk_state_space().order == 8


@pytest.mark.parametrize("f", [1.0, 4.0, 8.0])
def test_weighted_rms_of_a_sine_is_gain_times_amplitude_over_root_two(f: float) -> None:
    # Steady state of a linear filter driven by a sine: amplitude |Wk(f)| * a0, RMS over whole periods.
    a0, settle, periods = 1.7, 10.0, 40
    t = np.arange(0.0, settle + periods / f + 5e-4, 1e-3)  # 1 kHz: >= 125 samples a period
    a = a0 * np.sin(2 * math.pi * f * t)
    expected = comfort.wk_gain(f)[0] * a0 / math.sqrt(2.0)
    assert comfort.weighted_rms(t, a, settle=settle) == pytest.approx(expected, rel=2e-3)


def _result(t: np.ndarray, **channels: np.ndarray) -> SimulationResult:
    scenario = Scenario(vehicle="zastava1100-consistent")
    parameters = {"m1": 27.5, "m2": 250.0, "g": 9.81}
    units = {"a2": "m/s^2", "F_t": "N", "dz": "m"}
    return SimulationResult(scenario, t, dict(channels), units, parameters, 0.01, {})


def test_tyre_load_and_travel_of_sines() -> None:
    # RMS of a sine over whole periods is amplitude / sqrt(2); its peak is the amplitude.
    t = np.linspace(0.0, 5.0, 50_001)
    static = (27.5 + 250.0) * 9.81
    f_t = 0.3 * static * np.sin(2 * math.pi * 2.0 * t)
    dz = 0.02 * np.cos(2 * math.pi * 1.0 * t)
    result = _result(t, a2=np.zeros_like(t), F_t=f_t, dz=dz)
    metrics = comfort.ride_metrics(result)
    assert metrics.tyre_load_ratio == pytest.approx(0.3 / math.sqrt(2), rel=1e-6)
    assert metrics.travel_rms == pytest.approx(0.02 / math.sqrt(2), rel=1e-6)
    assert metrics.travel_peak == pytest.approx(0.02, rel=1e-12)
    assert metrics.weighted_acceleration_rms == 0.0


def test_a_bad_record_is_an_input_error() -> None:
    t = np.array([0.0, 0.1, 0.1])
    with pytest.raises(InputError, match="strictly increasing"):
        comfort.weighted_rms(t, np.zeros(3))
    with pytest.raises(InputError, match="NaN"):
        comfort.weighted_rms(np.array([0.0, 1.0]), np.array([0.0, math.nan]))
    with pytest.raises(InputError, match="settle"):
        comfort.weighted_rms(np.array([0.0, 1.0]), np.zeros(2), settle=5.0)
