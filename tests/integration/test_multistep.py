"""CVODES's two multistep families (BDF with Newton, Adams with fixed-point iteration), the
"auto" choice between them, and the per-state absolute tolerances of the core."""

import dataclasses

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.engine import load_core_model, run
from shockheat.errors import InputError
from shockheat.road import polyharmonic_good_asphalt
from shockheat.simulation import core_request
from shockheat.simulation.pass_state import ADAMS_RATE_LIMIT

DRIVE = Scenario(duration=20.0, road=polyharmonic_good_asphalt(seed=11), effects=("damper_temperature",),
                 parameters={"sigma_dz": 0.005})  # fmt: skip


def _rate_of_the_core_jacobian(scenario: Scenario) -> float:
    """Largest |eigenvalue| [1/s] of the core's generated ``jac_x`` (the Jacobian BDF's Newton
    iteration uses) at the rest point on a flat road. (Not finite differences: the damper's
    rebound/compression switch is a kink at dv = 0, where a central difference averages the
    two branches.)"""
    model = scenario.model()
    p = scenario.parameter_vector(model)
    jacobian = load_core_model(model).evaluate("jac_x", 0.0, model.rest_point(p), [0.0, 0.0], p)
    return float(np.max(np.abs(np.linalg.eigvals(jacobian))))


def test_fastest_rate_is_the_fastest_mode_of_the_linearisation_at_rest():
    for scenario in (DRIVE, Scenario(effects=("damper_compliance",), parameters={"C_mount": 1e-7})):
        model = scenario.model()
        assert model.fastest_rate(scenario.parameter_vector(model)) == pytest.approx(
            _rate_of_the_core_jacobian(scenario), rel=1e-9
        )


def test_auto_takes_adams_for_the_vehicle_and_bdf_for_a_stiff_damper_mount():
    # The vehicle's modes at rest are below 100 1/s; a series compliance of 1e-7 m/N behind a
    # damper of about 700 N*s/m relaxes at 1 / (C_mount c) of order 1e4 1/s.
    assert _rate_of_the_core_jacobian(DRIVE) < ADAMS_RATE_LIMIT
    stiff = Scenario(duration=1.0, effects=("damper_compliance",), parameters={"C_mount": 1e-7, "sigma_dz": 0.005})
    assert _rate_of_the_core_jacobian(stiff) > ADAMS_RATE_LIMIT
    assert simulate(dataclasses.replace(DRIVE, duration=1.0)).stats["multistep"] == "adams"
    assert simulate(stiff).stats["multistep"] == "bdf"
    assert simulate(dataclasses.replace(stiff, multistep="adams")).stats["multistep"] == "adams"  # asked for


def test_default_run_agrees_with_the_tight_tolerance_solution():
    # The default (auto: Adams here, rtol 1e-6, atol 1e-9) against BDF at rtol 1e-11: the global
    # error of a run controlled per step at rtol grows with its ~2e4 steps; the bounds are 20 rtol
    # for the quadratures (heat, temperature rise) and the displacement, 200 rtol for the force
    # (it differentiates the state through the damper law). BDF at the old default met 3e-6,
    # 2e-6 and 5e-5 on this drive.
    default = simulate(DRIVE)
    assert default.stats["multistep"] == "adams"
    tight = simulate(dataclasses.replace(DRIVE, multistep="bdf", rtol=1e-11, atol=1e-13))
    assert default.mean_heat_flux == pytest.approx(tight.mean_heat_flux, rel=2e-5)
    rise, rise_tight = (r["T_sh"][-1] - r["T_sh"][0] for r in (default, tight))
    assert rise == pytest.approx(rise_tight, rel=2e-5)
    for name, bound in (("z2", 2e-5), ("F_sh", 2e-4)):
        scale = np.max(np.abs(tight[name]))
        assert np.max(np.abs(default[name] - tight[name])) < bound * scale, name


def test_adams_and_bdf_agree_on_the_sensitivities():
    # The fixed-point iteration of the staggered sensitivities against BDF's Newton, both at
    # rtol 1e-8: the same derivatives to well within the 1e-4 of their largest value.
    short = dataclasses.replace(DRIVE, duration=3.0, rtol=1e-8, atol=1e-11)
    bdf, adams = (
        simulate(dataclasses.replace(short, multistep=m), sensitivities=["c1", "k5"]) for m in ("bdf", "adams")
    )
    for name in ("z2", "F_sh", "T_sh"):
        s_bdf, s_adams = bdf.sensitivities[name], adams.sensitivities[name]
        assert np.max(np.abs(s_adams - s_bdf), axis=0) == pytest.approx(0.0, abs=1e-4 * np.max(np.abs(s_bdf)))


def test_per_state_absolute_tolerances_reach_the_core():
    model, request = core_request(dataclasses.replace(DRIVE, duration=1.0, multistep="bdf"))
    handle = load_core_model(model)
    loose = dataclasses.replace(request, atol=np.full(len(model.states), 1e-9))
    # one value for all states and the same value per state are the same run
    np.testing.assert_array_equal(run(handle, [loose])[0]["y"], run(handle, [request])[0]["y"])
    # Looser velocities, the states whose error sets the step on this road (the positions follow
    # them; loosening only one position can as well add steps as save them): far fewer steps.
    per_state = np.full(len(model.states), 1e-9)
    for name in ("v1", "v2"):
        per_state[model.state_names.index(name)] = 1e-6
    steps = run(handle, [dataclasses.replace(request, atol=per_state)])[0]["stats"]["steps"]
    assert steps < 0.9 * run(handle, [request])[0]["stats"]["steps"]
    with pytest.raises(ValueError, match=r"atol has 3 values; give one \(every state\) or nx = 8"):
        run(handle, [dataclasses.replace(request, atol=np.ones(3))])
    bad = np.full(len(model.states), 1e-9)
    bad[model.state_names.index("T_sh")] = 0.0
    with pytest.raises(ValueError, match=r"atol\[7\] \(T_sh\) must be finite and > 0"):
        run(handle, [dataclasses.replace(request, atol=bad)])


def test_an_unknown_multistep_names_the_field():
    with pytest.raises(InputError, match="unknown multistep 'gear'") as err:
        Scenario(multistep="gear")
    assert err.value.key == "multistep"
