"""Design of the general damper: its slopes as decisions, the warm start, the command line.

The reduced problem of tests/integration/test_optimize.py (consistent Zastava set, ISO 8608 class B,
seed 1, 10 m/s, 1.28 s; comfort limited below the vehicle's own). Expected values come from the
vehicle's parameter file (a linear damper fits its own slopes exactly), from the nesting of the
design families (every linear damper within the bounds is a piecewise-linear one), and from the
core's independent re-simulation.
"""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest
from shockheat import Scenario
from shockheat.cli import build_parser, main
from shockheat.errors import InputError
from shockheat.optimize import DamperDesign, DesignLimits, DesignResult, verify_design
from shockheat.optimize.piecewise import DEFAULT_KNOTS, fit_piecewise
from shockheat.parameters import ParameterSet, load_parameter_set
from shockheat.road import road_from_name

SCENARIO = Scenario(
    vehicle="zastava1100-consistent", speed=10.0, road=road_from_name("iso-B", 10.0, 1.28, seed=1), duration=1.28
)
LIMITS = DesignLimits(weighted_acceleration_rms=0.36, tyre_load_ratio=0.1)
#: Relative agreement of the core (CVODES rtol 1e-6, Wk over 1 kHz samples) with the optimiser's
#: model beyond the model's own step and smoothing error (as in tests/integration/test_optimize.py).
MODEL_FLOOR = 5e-4


@pytest.fixture(scope="module")
def design() -> DamperDesign:
    return DamperDesign.piecewise(SCENARIO, limits=LIMITS)


@pytest.fixture(scope="module")
def optimum(design: DamperDesign) -> DesignResult:
    return design.solve()


def test_the_warm_start_fits_a_linear_damper_exactly() -> None:
    vehicle = load_parameter_set("zastava1100-consistent")
    for mileage in (0.0, 200_000.0):
        table = fit_piecewise(vehicle.at_mileage(mileage))
        # the set's damper is linear at dz = 0: k2 in rebound, k3 in compression (k5 + k6 tanh 0 = k5 = 1);
        # the table is at 0 km, so the degradation is undone
        assert table.knots_m_s == DEFAULT_KNOTS
        assert table.rebound_N_s_m == pytest.approx([vehicle.values["k2"]] * 4, rel=1e-9)
        assert table.compression_N_s_m == pytest.approx([vehicle.values["k3"]] * 4, rel=1e-9)


def test_the_fit_of_the_literal_table_1_damper_is_passive() -> None:
    # Table 1 read literally injects energy in compression; the nearest passive fit has slopes >= 0
    table = fit_piecewise(load_parameter_set("zastava1100-paper"))
    assert min(table.rebound_N_s_m + table.compression_N_s_m) >= 0.0


def test_the_piecewise_optimum_is_no_worse_than_the_linear_one(optimum: DesignResult) -> None:
    linear = DamperDesign(SCENARIO, limits=LIMITS).solve()
    assert optimum.converged, optimum.status
    assert optimum.constraints["weighted_acceleration_rms"] <= LIMITS.weighted_acceleration_rms * (1 + 1e-6)
    # every linear damper of the bounds [200, 20 000] N*s/m is in the piecewise family ([0, 20 000] per segment);
    # the two optimisers smooth the switch at dv = 0 differently, by up to ~1e-3 of the heat
    assert optimum.objective <= linear.objective * (1 + 1e-3)


def test_core_resimulation_reproduces_the_piecewise_optimum(design: DamperDesign, optimum: DesignResult) -> None:
    check = verify_design(optimum, SCENARIO, length_factor=1.0)
    core = {"heat": check.design_drive.heat, **check.design_drive.metrics}
    ocp = {"heat": optimum.objective, **optimum.constraints}
    # the optimiser's own discretisation error, measured: half the RK4 step, knots ten times sharper
    sharp = dataclasses.replace(design, step=design.step / 2, dv_smooth=design.dv_smooth / 10)
    refined = sharp.evaluate(optimum.values)
    for key, value in ocp.items():
        assert abs(core[key] - value) <= abs(refined[key] - value) + MODEL_FLOOR * abs(value), key
    assert abs(check.design_drive.energy_residual) <= 1e-4 * abs(check.design_drive.road_work)


def test_the_design_file_holds_the_designed_slopes(optimum: DesignResult, tmp_path: Path) -> None:
    values = ParameterSet.from_file(optimum.write_toml(tmp_path / "design.toml")).model_values()
    for name, value in optimum.values.items():
        assert values[name] == pytest.approx(value, rel=1e-12)


def test_the_command_writes_a_design_that_simulate_runs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    drive = ["--vehicle", "zastava1100-consistent", "--road", "iso-B", "--seed", "1", "--duration", "1.28"]
    out = tmp_path / "design"
    assert (
        main(
            [
                "optimize",
                *drive,
                "--damper",
                "piecewise",
                "--comfort-limit",
                "0.36",
                "--tyre-load",
                "0.1",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    account = json.loads((out / "result.json").read_text(encoding="utf-8"))
    for key in ("objective_W", "wk_rms_m_s2", "tyre_load_rms_rel", "travel_rms_m"):
        assert isinstance(account[key], float)
    assert account["limits"]["weighted_acceleration_rms"] == 0.36
    assert account["solver"]["status"] == "Solve_Succeeded" and account["solver"]["iterations"] > 0
    assert account["wk_rms_m_s2"] <= 0.36 * (1 + 1e-6)
    capsys.readouterr()
    assert main(["simulate", "--vehicle", str(out / "design.toml"), *drive[2:]]) == 0
    printed = re.search(r"Psr = ([0-9.]+) W", capsys.readouterr().out)
    assert printed is not None
    # simulate runs the same drive on the core as the command's own re-simulation (3 decimals printed)
    assert float(printed.group(1)) == pytest.approx(account["core_resimulation"]["objective_W"], abs=1e-3)


def test_the_command_takes_the_drive_defaults_of_simulate() -> None:
    parser = build_parser()
    simulate = parser.parse_args(["simulate"])
    optimize = parser.parse_args(["optimize", "--out", "x"])
    for name in ("vehicle", "speed", "mileage", "road", "seed", "duration"):
        assert getattr(optimize, name) == getattr(simulate, name), name


def test_the_command_names_a_bad_limit_option(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["optimize", "--out", str(tmp_path / "d"), "--comfort-limit", "-1"]) == 2
    message = capsys.readouterr().err
    assert "--comfort-limit" in message and "weighted_acceleration_rms must be a number > 0" in message
    assert not (tmp_path / "d").exists()


def test_the_command_refuses_a_toml_file_as_its_output_folder(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["optimize", "--out", str(tmp_path / "d.toml")]) == 2
    assert "--out is a folder" in capsys.readouterr().err


def test_the_limited_memory_hessian_reaches_the_exact_hessians_optimum(
    design: DamperDesign, optimum: DesignResult
) -> None:
    # eight decisions: "auto" takes IPOPT's limited-memory update; the exact Hessian (CasADi's AD)
    # solves the same NLP, so both stop at the same local optimum to IPOPT's tolerance
    assert design.hessian_method() == "limited-memory"
    exact = dataclasses.replace(design, hessian="exact").solve()
    assert exact.converged, exact.status
    assert optimum.objective == pytest.approx(exact.objective, rel=1e-6)
    for name, value in exact.values.items():
        assert optimum.values[name] == pytest.approx(value, abs=1e-3 * 20_000.0), name  # 0.1 % of the slope bound


def test_the_hessian_option_is_checked() -> None:
    assert DamperDesign(SCENARIO, limits=LIMITS).hessian_method() == "exact"  # the two slopes of eq. 3
    with pytest.raises(InputError, match="hessian must be one of") as err:
        DamperDesign(SCENARIO, limits=LIMITS, hessian="bfgs")
    assert err.value.key == "hessian"


def test_the_engines_solve_to_the_same_design() -> None:
    # the design kernel rolled out by the core (the default), the casadi engine's NLP compiled
    # to C (jit=True; 640 RK4 steps here: by default not compiled) and the same NLP in CasADi's
    # virtual machine: the same functions in other arithmetic order, so the same optimum to
    # IPOPT's tolerance
    linear = DamperDesign(SCENARIO, limits=LIMITS)
    reference = dataclasses.replace(linear, engine="casadi").solve()
    for other in (linear, dataclasses.replace(linear, engine="casadi", jit=True)):
        result = other.solve()
        assert result.converged, result.status
        assert result.objective == pytest.approx(reference.objective, rel=1e-6)
        for name, value in reference.values.items():
            assert result.values[name] == pytest.approx(value, rel=1e-4), name
