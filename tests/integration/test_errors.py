"""Bad input gets a clear error, never a crash, a hang or a silent NaN."""

import re

import numpy as np
import pytest
from shockheat import Scenario, _core, simulate
from shockheat.road import polyharmonic_good_asphalt


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"vehicle": "no-such-car"}, "unknown parameter set 'no-such-car'"),
        ({"duration": 0.0}, r"duration \[s\] must be a finite number > 0"),
        ({"duration": -1.0}, r"duration \[s\] must be"),
        ({"output_step": 0.0}, r"output_step \[s\] must be"),
        ({"output_step": 20.0}, "longer than the duration"),
        ({"speed": -10.0}, r"speed \[m/s\] must be"),
        ({"method": "euler"}, "unknown method 'euler'"),
        ({"mileage_km": -5.0}, "mileage_km must be"),
    ],
)
def test_bad_scenarios_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        simulate(Scenario(**kwargs))


def test_bad_parameter_values_are_refused():
    with pytest.raises(
        ValueError, match=r"parameter m1 = -27.5 kg is below its lower bound: it must lie in \[1, 500\] kg"
    ):
        simulate(Scenario(parameters={"m1": -27.5}))
    with pytest.raises(ValueError, match="parameter k4 must be a finite number"):
        simulate(Scenario(parameters={"k4": float("nan")}))
    with pytest.raises(ValueError, match=r"unknown parameters \['k9'\]"):
        simulate(Scenario(parameters={"k9": 1.0}))
    with pytest.raises(ValueError, match=r"no parameters \['zeta'\] for sensitivities"):
        simulate(Scenario(), sensitivities=["zeta"])


@pytest.mark.parametrize("method", ["cvodes", "rk4"])
def test_diverging_simulation_reports_time_and_cause(method):
    # A damper with a large negative coefficient in both branches pumps energy in: the motion
    # grows like exp(c t / m1) with c/m1 ~ 3600 1/s until it overflows.
    unstable = {"k_rebound": -1e5, "k_compression": -1e5, "sigma_dz": 0.01}
    scenario = Scenario(vehicle="zastava1100-consistent", parameters=unstable, method=method,
                        road=polyharmonic_good_asphalt(seed=0))  # fmt: skip
    with pytest.raises(_core.SolverError, match=r"t = [0-9.e+-]+ s") as err:
        simulate(scenario)
    # The attributes agree with the message, and the failure lies inside the run.
    stated = re.search(r"failed at t = ([0-9.e+-]+) s: (\S+)", str(err.value))
    assert stated is not None, str(err.value)
    assert err.value.t == pytest.approx(float(stated.group(1)), rel=1e-6)
    assert 0.0 < err.value.t < scenario.duration
    if method == "cvodes":
        assert err.value.flag.startswith("CV_") and err.value.flag == stated.group(2)
    else:
        assert err.value.flag == "nonfinite" and "non-finite" in str(err.value)


def test_results_are_finite():
    r = simulate(Scenario())
    assert all(np.all(np.isfinite(v)) for v in r.channels.values())


def test_a_step_that_would_run_for_hours_is_refused():
    with pytest.raises(ValueError, match="fixed_step 1e-09 s over 10.24 s asks for more than"):
        Scenario(method="rk4", fixed_step=1e-9)
    with pytest.raises(ValueError, match="road_step"):
        Scenario(road_step=1e-9)


def test_step_budget_is_enforced_and_reported():
    with pytest.raises(ValueError, match="max_steps must be an integer >= 1"):
        Scenario(max_steps=0)
    with pytest.raises(_core.SolverError, match="CV_TOO_MUCH_WORK") as err:
        simulate(Scenario(max_steps=50, parameters={"sigma_dz": 0.01}))
    assert err.value.flag == "CV_TOO_MUCH_WORK"
    assert 0.0 < err.value.t < Scenario().duration  # 50 steps cannot reach the end
