"""studies/custom_effect: the user's effect registers, runs, follows its law and nests the base."""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.errors import InputError
from shockheat.model import effect_by_name
from shockheat.model.effects import unregister_effect

STUDY = Path(__file__).resolve().parents[2] / "studies" / "custom_effect"


@pytest.fixture
def seal_friction():
    spec = importlib.util.spec_from_file_location("seal_friction", STUDY / "seal_friction.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["seal_friction"] = module
    spec.loader.exec_module(module)
    yield module.WarmingSealFriction
    unregister_effect(module.WarmingSealFriction.name)
    sys.modules.pop("seal_friction", None)


def test_the_study_effect_runs_and_follows_its_law(seal_friction):
    assert isinstance(effect_by_name("warming_seal_friction"), seal_friction)
    law = {"F_c_cold": 80.0, "T_cold": 293.15, "T_fric": 5.0, "v_fric": 0.005}
    thermal = {"C_th": 100.0, "h_conv": 30.0, "S_cool": 0.05}  # the lowest heat capacity the bounds accept

    def run(effects, parameters):
        return simulate(Scenario(vehicle="zastava1100-consistent", speed=25.0, duration=2.0,
                                 effects=effects, parameters={**thermal, **parameters}))  # fmt: skip

    r = run(("damper_temperature", "warming_seal_friction"), law)
    expected = law["F_c_cold"] * np.exp(-(r["T_sh"] - law["T_cold"]) / law["T_fric"])
    np.testing.assert_allclose(r["F_seal_level"], expected, rtol=1e-12)
    assert r["T_sh"][-1] > r["T_sh"][0]  # the damper warms and the friction falls with it
    base = run(("damper_temperature",), {})
    off = run(("damper_temperature", "warming_seal_friction"), {**law, "F_c_cold": 0.0})
    np.testing.assert_array_equal(off["T_sh"], base["T_sh"])


def test_the_study_effect_without_the_temperature_says_what_is_missing(seal_friction):
    with pytest.raises(InputError, match="add the damper_temperature effect"):
        simulate(Scenario(vehicle="zastava1100-consistent", duration=0.1, effects=("warming_seal_friction",)))


def test_the_study_effect_fitted_to_a_record_brings_the_error_to_the_noise(seal_friction):
    """The study's measurement steps on a shorter record: the record is made with the friction
    at known values and a load cell's noise; fitting the base model cannot remove the
    temperature-dependent residual, adding the effect brings the force NRMSE to within 10 % of
    the noise floor sigma / std(F_sh) and its 95 % intervals hold the truth."""
    spec = importlib.util.spec_from_file_location("against_measurement", STUDY / "against_measurement.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["against_measurement"] = module  # its dataclass looks its module up by name
    try:
        spec.loader.exec_module(module)
        steps = module.run(duration=10.0, rate=250.0, seed=2)
    finally:
        sys.modules.pop("against_measurement", None)
    floor = steps.noise_floor["F_sh"]
    assert steps.base.nrmse_after["F_sh"] > 2.0 * floor  # the base model cannot make the fading friction
    assert steps.with_effect.nrmse_after["F_sh"] <= 1.1 * floor
    for name, value in steps.truth().items():
        lo, hi = steps.with_effect.ci95[name]
        assert lo <= value <= hi, (name, value, lo, hi)


def test_an_effect_that_requires_another_is_a_candidate_only_beside_it(seal_friction):
    from shockheat.diagnosis.candidates import applicable_effects, requirements_met

    assert "warming_seal_friction" in applicable_effects("damper_dyno")  # built with what it requires
    assert not requirements_met("warming_seal_friction", ())
    assert requirements_met("warming_seal_friction", ("damper_temperature",))
