"""Synthetic records with hidden effects: the truth they state is the truth they hold."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.diagnosis.synth import OFFSET_PARAMETERS, OFFSET_RANGE, modelled_channels, synthesize
from shockheat.errors import InputError
from shockheat.io import read_measurement
from shockheat.model.observables import OBSERVABLES

SIGMA = {o.name: o.sigma for o in OBSERVABLES}


def test_dyno_record_hides_the_friction_law_it_states() -> None:
    m = synthesize(["coulomb_friction"], "damper_dyno", seed=4, duration=6.0)
    truth = m.metadata["truth"]
    assert truth["effects"] == {"coulomb_friction": {"F_c": 30.0, "v_eps": 0.01}}
    base = {k: v for k, v in truth["parameters"].items() if k in OFFSET_PARAMETERS["damper_dyno"]}
    clean_base = modelled_channels("damper_dyno", m.t, {"dz": m["dz"], "dv": m["dv"]}, ("F_sh",), m.metadata,
                                   parameters=base)["F_sh"]  # fmt: skip
    # The hidden term is the friction law of its docstring, F_c tanh(dv / v_eps): regressing the
    # measured-minus-base force on that shape gives F_c within the noise's standard error.
    shape = np.tanh(m["dv"] / 0.01)
    excess = m["F_sh"] - clean_base
    slope = float(shape @ excess / (shape @ shape))
    se = SIGMA["F_sh"] / np.sqrt(shape @ shape)
    assert abs(slope - 30.0) < 5 * se
    rest = excess - slope * shape
    assert np.std(rest) == pytest.approx(SIGMA["F_sh"], rel=0.05)  # what is left is the load cell's noise


def test_offsets_are_seeded_within_the_stated_range_and_the_noise_is_the_sensors() -> None:
    a = synthesize([], "damper_dyno", seed=1, duration=2.0)
    b = synthesize([], "damper_dyno", seed=1, duration=2.0)
    c = synthesize([], "damper_dyno", seed=2, duration=2.0)
    assert np.array_equal(a["F_sh"], b["F_sh"])
    assert not np.array_equal(a["F_sh"], c["F_sh"])
    for name, u in a.metadata["truth"]["offsets"].items():
        assert OFFSET_RANGE[0] <= abs(u) <= OFFSET_RANGE[1], name
    assert a.metadata["truth"]["noise"] == {"F_sh": SIGMA["F_sh"], "T_sh": SIGMA["T_sh"]}
    assert "T_sh" in a.channels and "bias" in a.metadata["truth"]


def test_bias_is_constant_and_within_three_deviations() -> None:
    clean = synthesize([], "damper_dyno", seed=5, duration=2.0)
    biased = synthesize([], "damper_dyno", seed=5, duration=2.0, bias=True)
    for name, b in biased.metadata["truth"]["bias"].items():
        assert abs(b) <= 3 * SIGMA[name]
    assert set(biased.metadata["truth"]["bias"]) == {"F_sh", "T_sh"}
    # same draws of the truth; the bias shifts the mean of the difference by b
    diff = biased["F_sh"] - clean["F_sh"]
    assert float(np.mean(diff)) == pytest.approx(
        biased.metadata["truth"]["bias"]["F_sh"], abs=6 * SIGMA["F_sh"] / np.sqrt(diff.size)
    )


def test_an_effect_that_is_off_by_default_needs_a_value() -> None:
    with pytest.raises(InputError, match="beta"):
        synthesize(["damper_temperature"], "damper_dyno", duration=2.0)
    m = synthesize(["damper_temperature"], "damper_dyno", duration=2.0, settings={"beta": 0.004})
    assert m.metadata["truth"]["effects"]["damper_temperature"]["beta"] == 0.004


def test_vehicle_record_and_the_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", "--effect", "tyre_damping", "--kind", "vehicle", "--seed", "3", "--duration", "4",
                 "--rate", "100", "--out", str(tmp_path)]) == 0  # fmt: skip
    path = tmp_path / "vehicle-tyre_damping-seed3.csv"
    m = read_measurement(path)
    assert set(m.channels) == {"zr", "a1", "a2", "dz", "F_sh", "T_sh"}
    assert m.t.size == 401 and m.metadata["speed_m_s"] == 15.0
    sidecar = json.loads(path.with_suffix(".json").read_text())
    assert sidecar["truth"]["effects"]["tyre_damping"] == {"c_t": 100.0}
    assert main(["synth", "--effect", "tyre_damping", "--kind", "damper_dyno", "--out", str(tmp_path)]) == 2
    assert "does not act in a damper_dyno test" in capsys.readouterr().err


def test_an_effect_with_a_command_input_gets_its_command_recorded() -> None:
    m = synthesize(["semi_active_damper"], "damper_dyno", seed=2, duration=3.0, rate=250.0)
    current = m["I_valve"]
    assert m.units["I_valve"] == "A"
    # the input's default 0.5 A times 1 +- 0.6 at the peaks, inside its bounds [0, 3] A
    assert 0.5 * 0.4 - 1e-9 <= current.min() < 0.5 < current.max() <= 0.5 * 1.6 + 1e-9
    assert synthesize(["coulomb_friction"], "damper_dyno", seed=2, duration=1.0).channels.keys().isdisjoint({"I_valve"})


def test_the_warm_up_protocol_heats_the_oil_as_its_power_says_and_an_unknown_one_is_refused() -> None:
    """Heating over 20 s at the start, with the cooling (time constant 600 s) negligible: the
    mean damper power over the heat capacity 1500 J/K. On the consistent set (mean slope
    1326 N s/m) eight sines of 0.25 m/s give c v_rms^2 = 1326 * 8 * 0.25^2 / 2 = 330 W (4.4 K in
    20 s), eight of 0.12 m/s give 76 W (1.0 K)."""
    rises = {}
    for protocol in ("warm_up", "multi_sine"):
        m = synthesize([], "damper_dyno", 4, duration=20.0, rate=100.0, protocol=protocol)
        rises[protocol] = m.channels["T_sh"][-1] - m.channels["T_sh"][0]
    assert 3.0 < rises["warm_up"] < 6.0
    assert 0.6 < rises["multi_sine"] < 1.5
    with pytest.raises(InputError, match="protocol"):
        synthesize([], "damper_dyno", 4, duration=2.0, protocol="sprint")
