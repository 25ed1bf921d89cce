"""Every simulation result carries its comfort, road-holding and travel measures.

Independent path: on a single-frequency road the steady response is a sinusoid, so the
Wk-weighted RMS is ``|Wk(f)|`` (ISO 2631-1's table, checked in tests/unit/test_comfort.py) times the
RMS of the body acceleration, and the RMS of a sinusoid of amplitude ``a`` is ``a / sqrt(2)``.
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.analysis.comfort import wk_gain
from shockheat.road import HarmonicRoad


def test_ride_metrics_of_a_result_on_a_sinusoidal_road() -> None:
    f = 2.0  # Hz, near the body's wheel-hop-free band; Wk = 0.53 there
    speed = 10.0
    r = simulate(Scenario(vehicle="zastava1100-consistent", speed=speed, duration=60.0, output_step=1e-3,
                          road=HarmonicRoad([f / speed], [0.002], [0.0])))  # fmt: skip
    metrics = r.ride_metrics()
    steady = r.t > 20.0  # the body's and the filter's transients (< 3 s) are gone
    a_rms = float(np.sqrt(np.mean(r["a2"][steady] ** 2)))
    # the whole record holds the start-up too: the transient's share of 60 s is below 1 %
    assert metrics.weighted_acceleration_rms == pytest.approx(float(wk_gain(f)[0]) * a_rms, rel=0.02)
    assert r.weighted_acceleration_rms == metrics.weighted_acceleration_rms
    dz_amplitude = 0.5 * (np.max(r["dz"][steady]) - np.min(r["dz"][steady]))
    assert metrics.travel_rms == pytest.approx(dz_amplitude / np.sqrt(2), rel=0.02)
    assert metrics.travel_peak >= dz_amplitude
    static = (r.parameters["m1"] + r.parameters["m2"]) * r.parameters["g"]
    ft_amplitude = 0.5 * (np.max(r["F_t"][steady]) - np.min(r["F_t"][steady]))
    assert metrics.tyre_load_ratio == pytest.approx(ft_amplitude / np.sqrt(2) / static, rel=0.02)
