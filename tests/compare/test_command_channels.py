"""Files with a valve current ``I_valve [A]``: compared without and with the semi-active damper.

The "measured" force is the passive damper's (the synthetic dyno file, with sensor noise) plus
the valve's force computed here by an independent path: the exact solution of the valve's
first-order lag for a current linear between samples, times the effect's law at the measured dv.
With the effect (and the gains the force was made with) the residual is the sensor noise; without
it, the residual follows I_valve signed by dv, and the auxiliary-channel view says so.
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat.compare import compare
from shockheat.compare.experiment import Experiment
from shockheat.compare.prediction import predict
from shockheat.errors import InputError
from shockheat.io import Measurement
from shockheat.model import effect_by_name
from synthetic import SIGMA, dyno_measurement, vehicle_measurement


def _exact_lag(current: np.ndarray, i0: float, tau: float, h: float) -> np.ndarray:
    i = np.empty_like(current)
    i[0] = i0
    for k in range(current.size - 1):
        a = (current[k + 1] - current[k]) / h
        i[k + 1] = current[k + 1] - tau * a + (i[k] - current[k] + tau * a) * np.exp(-h / tau)
    return i


@pytest.fixture(scope="module")
def valve_file() -> Measurement:
    m, _ = dyno_measurement(duration=20.0, rate=1000.0, seed=4)
    rng = np.random.default_rng(40)
    levels = rng.uniform(0.2, 1.6, int(m.t.size / 500) + 1)  # a new current every 0.5 s
    current = np.repeat(levels, 500)[: m.t.size]
    effect = effect_by_name("semi_active_damper")
    q = {p.name: p.default for p in effect.parameters}
    i_eff = _exact_lag(current, effect.inputs[0].default, q["tau_valve"], float(m.t[1] - m.t[0]))
    dv = m.channels["dv"]
    valve_force = i_eff * (q["c_valve"] * dv + q["F_valve"] * np.tanh(dv / q["v_valve"]))
    channels = dict(m.channels) | {"F_sh": m.channels["F_sh"] + valve_force, "I_valve": current}
    return Measurement(None, m.t, channels, dict(m.units) | {"I_valve": "A"}, dict(m.metadata))


def test_without_the_effect_the_residual_follows_the_valve_current(valve_file):
    c = compare(valve_file)
    assert c.experiment.auxiliary == ("I_valve",)
    assert np.std(c.residual("F_sh")) > 10 * SIGMA["F_sh"]
    assert c.auxiliary["I_valve"]["significant"] and c.auxiliary["I_valve"]["residual_channel"] == "F_sh"


def test_with_the_effect_the_residual_falls_to_the_noise_and_the_current_is_an_input(valve_file):
    c = compare(valve_file, effects=("semi_active_damper",))
    assert "I_valve" in c.experiment.inputs and "I_valve" not in c.experiment.auxiliary
    assert "I_valve" not in c.auxiliary
    residual = c.residual("F_sh")
    # the residual is the sensor noise: its standard deviation within 5 % of the noise's
    # (20 001 samples: the sample deviation's own spread is 0.5 %), and no mean
    assert abs(np.std(residual) / SIGMA["F_sh"] - 1) < 0.05
    assert abs(np.mean(residual)) < 5 * SIGMA["F_sh"] / np.sqrt(residual.size)


def test_a_file_without_the_channel_is_refused_unless_the_default_is_accepted(valve_file):
    channels = {n: v for n, v in valve_file.channels.items() if n != "I_valve"}
    units = {n: u for n, u in valve_file.units.items() if n != "I_valve"}
    plain = Measurement(None, valve_file.t, channels, units, dict(valve_file.metadata))
    with pytest.raises(InputError, match="effect 'semi_active_damper' reads the command input I_valve") as caught:
        compare(plain, effects=("semi_active_damper",))
    assert caught.value.key == "I_valve" and "--default-inputs" in str(caught.value)
    c = compare(plain, effects=("semi_active_damper",), default_inputs=True)
    default = effect_by_name("semi_active_damper").inputs[0].default
    np.testing.assert_array_equal(c.prediction.channels["I_valve"], default)


def test_a_vehicle_file_with_the_valve_current_drives_the_cars_semi_active_damper():
    """The vehicle path (a scenario's signals): a file made by the semi-active car on its measured
    zr and I_valve (the comparison's own path, plus sensor noise) is matched to the noise with the
    effect; without it the residuals are far above the noise and the current explains the damper
    force's."""
    compared = ("a2", "dz", "F_sh")
    base, _ = vehicle_measurement(duration=30.0, seed=2, channels=compared)
    rng = np.random.default_rng(20)
    current = np.repeat(rng.uniform(0.0, 2.0, base.t.size // 200 + 1), 200)[: base.t.size]  # 1 s levels
    made = Experiment(
        kind="vehicle", t=base.t, channels={"zr": base.channels["zr"], "I_valve": current}, units={"I_valve": "A"},
        inputs=("zr",), candidates=(), auxiliary=("I_valve",), metadata=dict(base.metadata), source="synthetic",
        resampled=False,
    )  # fmt: skip
    clean = predict(made, effects=("semi_active_damper",), settle=0.0).channels
    noisy = {n: clean[n] + SIGMA[n] * rng.standard_normal(base.t.size) for n in compared}
    channels = {"zr": base.channels["zr"], "I_valve": current} | noisy
    units = {"zr": "m", "I_valve": "A", "a2": "m/s^2", "dz": "m", "F_sh": "N"}
    m = Measurement(None, base.t, channels, units, dict(base.metadata))
    with_effect = compare(m, effects=("semi_active_damper",))
    assert with_effect.experiment.inputs == ("zr", "I_valve")
    for name in compared:
        assert abs(np.std(with_effect.residual(name)) / SIGMA[name] - 1) < 0.05, name
    without = compare(m)
    for name in compared:
        assert np.std(without.residual(name)) > 10 * SIGMA[name], name
    assert without.auxiliary["I_valve"]["significant"] and without.auxiliary["I_valve"]["residual_channel"] == "F_sh"


def test_a_current_channel_in_the_wrong_unit_is_refused(valve_file):
    volts = Measurement(None, valve_file.t, dict(valve_file.channels), dict(valve_file.units) | {"I_valve": "V"},
                        dict(valve_file.metadata))  # fmt: skip
    with pytest.raises(InputError, match="is in V; the input is in A"):
        compare(volts, effects=("semi_active_damper",))
