"""Damper design: the optimum holds up in the C++ core, beats a brute-force grid, and says why it fails.

The reduced problem: the consistent Zastava set on an ISO 8608 class B road (seed 1) at 10 m/s,
1.28 s, the two linear slopes as decisions, comfort limited below what the vehicle's damper gives.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from shockheat import Scenario
from shockheat.cli import main
from shockheat.errors import InputError
from shockheat.optimize import (
    CONSTRAINT_UNITS,
    STANDARD_VARIABLES,
    DamperDesign,
    DesignCheck,
    DesignLimits,
    DesignResult,
    InfeasibleDesignError,
    verify_design,
)
from shockheat.parameters import ParameterSet, load_parameter_set
from shockheat.road import road_from_name

# The road by the name the command line uses for it, so the CLI drive below is the same drive.
SCENARIO = Scenario(
    vehicle="zastava1100-consistent", speed=10.0, road=road_from_name("iso-B", 10.0, 1.28, seed=1), duration=1.28
)
#: Between the best comfort any damper in the bounds reaches on this record (0.3525 m/s^2) and the
#: vehicle's own (0.369 m/s^2), so the limit binds at the optimum.
LIMITS = DesignLimits(weighted_acceleration_rms=0.36, tyre_load_ratio=0.1)
#: What separates the two paths besides the optimiser's step and smoothing: the core's CVODES
#: tolerances (rtol 1e-6) and, for comfort, the Wk filter run over 1 kHz samples (input linear
#: between samples) instead of inside the integration. Relative.
MODEL_FLOOR = 5e-4


@pytest.fixture(scope="module")
def design() -> DamperDesign:
    return DamperDesign(SCENARIO, limits=LIMITS)


@pytest.fixture(scope="module")
def optimum(design: DamperDesign) -> DesignResult:
    return design.solve()


@pytest.fixture(scope="module")
def design_file(optimum: DesignResult, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return optimum.write_toml(tmp_path_factory.mktemp("design") / "design.toml")


def test_the_optimum_converges_on_the_comfort_limit(optimum: DesignResult) -> None:
    assert optimum.converged, optimum.status
    # the vehicle's damper exceeds the limit, so the limit binds at the optimum
    assert optimum.initial_constraints["weighted_acceleration_rms"] > LIMITS.weighted_acceleration_rms
    assert optimum.constraints["weighted_acceleration_rms"] == pytest.approx(0.36, rel=1e-6)


@pytest.fixture(scope="module")
def check(optimum: DesignResult) -> DesignCheck:
    return verify_design(optimum, SCENARIO, length_factor=4.0)


def test_core_resimulation_reproduces_the_optimisers_numbers(
    design: DamperDesign, optimum: DesignResult, check: DesignCheck
) -> None:
    # Independent path: the C++ core (CVODES, the real switch) on the written parameter set.
    core = {"heat": check.design_drive.heat, **check.design_drive.metrics}
    ocp = {"heat": optimum.objective, **optimum.constraints}
    # The optimiser's own discretisation error, measured: the same model at half the RK4 step and a
    # switch ten times sharper.
    sharp = dataclasses.replace(design, step=design.step / 2, dv_smooth=design.dv_smooth / 10)
    refined = sharp.evaluate(optimum.values)
    for key, value in ocp.items():
        tolerance = abs(refined[key] - value) + MODEL_FLOOR * abs(value)
        assert abs(core[key] - value) <= tolerance, key
        # and what is left once the smoothing is refined away is the floor alone
        assert core[key] == pytest.approx(refined[key], rel=2 * MODEL_FLOOR), key


def test_the_optimum_balances_its_energy_on_the_design_drive_and_a_longer_one(check: DesignCheck) -> None:
    # Energy balance of the equations: W_road = A + A_other + E - E(0) (CVODES rtol 1e-6).
    for drive in (check.design_drive, check.longer_drive):
        assert abs(drive.energy_residual) <= 1e-4 * abs(drive.road_work)
    assert check.longer_drive.duration == pytest.approx(4 * check.design_drive.duration, rel=1e-9)


def test_the_optimum_is_no_worse_than_a_grid_over_the_slopes(design: DamperDesign, optimum: DesignResult) -> None:
    # Brute force on the optimiser's own model: every feasible point of a 12 x 12 grid.
    slopes = np.geomspace(200.0, 20_000.0, 12)
    best = math.inf
    for k_rebound in slopes:
        for k_compression in slopes:
            m = design.evaluate({"k_rebound": k_rebound, "k_compression": k_compression})
            if all(m[k] <= limit for k, limit in LIMITS.active().items()):
                best = min(best, m["heat"])
    assert math.isfinite(best), "no feasible grid point: the test problem is too tight"
    assert optimum.objective <= best * (1 + 1e-6)


def test_the_design_file_runs_on_the_command_line(
    optimum: DesignResult, design_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["simulate", "--vehicle", str(design_file), "--road", "iso-B", "--seed", "1", "--duration", "1.28"]
    assert main(argv) == 0
    printed = re.search(r"Psr = ([0-9.]+) W", capsys.readouterr().out)
    assert printed is not None
    # the same drive as the design's: its heat within the tolerance measured above (3 decimals printed)
    assert float(printed.group(1)) == pytest.approx(optimum.objective, rel=5e-3)


def test_an_unreachable_comfort_limit_names_the_constraint_and_the_best_value(optimum: DesignResult) -> None:
    design = DamperDesign(SCENARIO, limits=DesignLimits(weighted_acceleration_rms=0.1), max_iterations=30)
    with pytest.raises(InfeasibleDesignError, match="weighted_acceleration_rms <= 0.1 m/s\\^2") as err:
        design.solve()
    assert err.value.key == "weighted_acceleration_rms"
    # the best reachable value is a real ride: above the limit, and no worse than a damper found
    # feasible for a looser limit
    assert 0.1 < err.value.best <= optimum.constraints["weighted_acceleration_rms"] * (1 + 1e-6)
    assert f"{err.value.best:.4g}" in str(err.value)


def test_the_design_file_holds_the_designed_damper(optimum: DesignResult, design_file: Path) -> None:
    # Reading the file back through the parameter loader gives the optimiser's coefficients.
    values = ParameterSet.from_file(design_file).model_values()
    for name, value in optimum.values.items():
        assert values[name] == pytest.approx(value, rel=1e-12)


def test_a_degraded_vehicle_gets_the_design_undone_of_its_degradation() -> None:
    # The set written at 0 km, degraded to the scenario's mileage, carries the designed damper.
    base = load_parameter_set("zastava1100-consistent")
    result = dataclasses.replace(
        _stub_result(base), mileage_km=100_000.0, values={"k_rebound": 3000.0, "k_compression": 900.0}
    )
    degraded = result.to_parameter_set().at_mileage(100_000.0).model_values()
    assert degraded["k_rebound"] == pytest.approx(3000.0, rel=1e-12)
    assert degraded["k_compression"] == pytest.approx(900.0, rel=1e-12)


def _stub_result(base: ParameterSet) -> DesignResult:
    variables = tuple(STANDARD_VARIABLES[n] for n in ("k_rebound", "k_compression"))
    metrics = dict.fromkeys(CONSTRAINT_UNITS, 0.0)
    return DesignResult(
        variables, {}, 0.0, metrics, DesignLimits(), {}, 0.0, metrics, "stub", True, 0, 0.0, base, 0.0, 0.002, 0.005
    )


@pytest.mark.parametrize(
    "change, key",
    [
        ({"variables": ("k1",)}, "k1"),
        ({"step": 0.004}, "step"),
        ({"step": 0.0015}, "step"),  # 1.28 s is not a whole number of 1.5 ms steps
        ({"grid_points": 1}, "grid_points"),
    ],
)
def test_bad_design_options_are_input_errors(change: dict[str, object], key: str) -> None:
    with pytest.raises(InputError) as err:
        DamperDesign(SCENARIO, **change)  # type: ignore[arg-type]
    assert err.value.key == key


def test_a_damper_law_that_injects_energy_is_refused() -> None:
    # Table 1 read literally: k5 = -2.091 turns positive slopes into negative damping.
    with pytest.raises(InputError, match="position factor") as err:
        DamperDesign(dataclasses.replace(SCENARIO, vehicle="zastava1100-paper"))
    assert err.value.key == "k5"


def test_a_limit_must_be_positive() -> None:
    with pytest.raises(InputError, match="travel_peak") as err:
        DesignLimits(travel_peak=0.0)
    assert err.value.key == "travel_peak"


def test_the_blended_switch_is_the_blend_of_the_model_on_either_branch(design: DamperDesign) -> None:
    # Eq. 3 is affine in k23 and the rhs affine in the damper force, so the optimiser's one
    # evaluation with k23 = σ k_rebound + (1 - σ) k_compression must equal the blend of two
    # evaluations of the model itself, each with the switch held on one branch (both coefficients
    # set to that branch's value), σ = (1 + tanh(dv / dv_smooth)) / 2.
    p0, x0 = design.base_point
    smoothed = design.transcription(p0, x0).smoothed_model()
    sym = design.optimiser_model().symbolic()
    out = ca.substitute(ca.vertcat(sym.rhs, sym.output("a2"), sym.output("F_t"), sym.output("dz")), sym.t, 0)
    model = ca.Function("model", [sym.x, sym.u, sym.p], [out])
    names = design.scenario.model().parameter_names
    i_r, i_c = names.index("k_rebound"), names.index("k_compression")
    on_rebound, on_compression = p0.copy(), p0.copy()
    on_rebound[i_c] = p0[i_r]
    on_compression[i_r] = p0[i_c]
    rng = np.random.default_rng(5)
    v1, v2 = design.scenario.model().state_names.index("v1"), design.scenario.model().state_names.index("v2")
    for dv in np.linspace(-3, 3, 13) * design.dv_smooth:
        x = x0 + rng.normal(0.0, 1e-3, x0.size)
        x[v2] = x[v1] + dv
        u = rng.normal(0.0, 1e-3, 2)
        sigma = (1 + np.tanh(dv / design.dv_smooth)) / 2
        expected = sigma * np.asarray(model(x, u, on_rebound)) + (1 - sigma) * np.asarray(model(x, u, on_compression))
        np.testing.assert_allclose(np.asarray(smoothed(x, u, p0)), expected, rtol=1e-12, atol=1e-12)
