"""The vehicle's RK4 step follows the model's fastest state (compare.prediction.fixed_step).

What the numbers rest on: RK4's error on a state of rate λ shrinks with the product h λ; a
damper's series compliance of 2 um/N on the consistent set's compression slope is a state of
about 700 1/s (time constant 1.4 ms, the largest eigenvalue modulus of the state Jacobian at
rest), which 1 ms steps followed with an error of 0.04 sensor deviations, measured against
CVODES; the bound asks for a quarter of that.
"""

from __future__ import annotations

import numpy as np
from shockheat.compare.prediction import MAX_FIXED_STEP, MAX_STEP_RATE, MIN_FIXED_STEP, Modes, fixed_step
from shockheat.diagnosis.synth import modelled_channels, truth_model
from shockheat.model.observables import OBSERVABLES
from shockheat.road import road_from_name


def _modes(rate: float) -> Modes:
    return Modes(body_frequency=1.2, wheel_hop_frequency=9.0, sprung_mass=250.0, fastest_rate=rate)


def test_the_step_divides_the_output_step_and_resolves_the_fastest_state() -> None:
    assert fixed_step(0.005, _modes(69.0)) == MAX_FIXED_STEP  # the mechanics alone: the 1 ms cap
    step = fixed_step(0.005, _modes(704.0))
    assert step * 704.0 <= MAX_STEP_RATE
    assert abs(0.005 / step - round(0.005 / step)) < 1e-9  # equal substeps of the output step
    assert fixed_step(0.005, _modes(1e5)) < MIN_FIXED_STEP  # there prediction runs CVODES instead


def test_a_vehicle_with_a_series_compliance_matches_cvodes_well_below_the_noise() -> None:
    truth = truth_model("vehicle", ["damper_compliance"], seed=3)
    duration, rate = 6.0, 200.0
    t = np.arange(int(duration * rate) + 1) / rate
    zr = road_from_name("iso-C", speed=15.0, duration=duration + 1.0, seed=3).time_table(15.0, duration, 1 / rate).zr
    inputs = {"zr": np.asarray(zr[: t.size], dtype=float)}
    metadata = {"kind": "vehicle", "speed_m_s": 15.0}
    channels = ("a1", "F_sh")
    runs = {
        method: modelled_channels("vehicle", t, inputs, channels, metadata, effects=["damper_compliance"],
                                  parameters=truth.parameters, method=method)
        for method in ("rk4", "cvodes")
    }  # fmt: skip
    sigma = {o.name: o.sigma for o in OBSERVABLES}
    for name in channels:
        error = runs["rk4"][name][200:] - runs["cvodes"][name][200:]  # past the first second's start
        assert np.sqrt(np.mean(error**2)) < 0.01 * sigma[name]
