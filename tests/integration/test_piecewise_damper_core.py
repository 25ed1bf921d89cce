"""The piecewise-linear damper through the C++ core: linear limit, energy balance, sensitivities,
the C export, the command line.

Independent paths: the Demić–Belingardi law with ``k1 = k4 = k6 = 0``, ``k5 = 1`` and equal
slopes is the same linear damper ``c dv``; the energy balance ``W_road = A + A_other + E - E(0)``
is exact for the equations; sensitivities are compared with central differences of the core.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.cli import main
from shockheat.embed import export_c
from shockheat.optimize.piecewise import piecewise_vehicle
from shockheat.parameters import ParameterSet, load_parameter_set
from shockheat.parameters.damper_tables import PiecewiseDamperTable
from shockheat.road import HarmonicRoad, polyharmonic_good_asphalt

CONSISTENT = load_parameter_set("zastava1100-consistent")


def _piecewise(rebound: list[float], compression: list[float], knots: tuple[float, ...] = (0.1, 0.3)) -> ParameterSet:
    return piecewise_vehicle(CONSISTENT, PiecewiseDamperTable(knots, tuple(rebound), tuple(compression)), "pwl")


def test_equal_slopes_run_as_the_linear_demic_belingardi_damper() -> None:
    c = 1400.0
    road = polyharmonic_good_asphalt(seed=2)
    common = dict(speed=20.0, duration=3.0, road=road, rtol=1e-10, atol=1e-13)
    linear = simulate(Scenario(vehicle=CONSISTENT, parameters={"k_rebound": c, "k_compression": c, "k6": 0.0},
                               **common))  # type: ignore[arg-type]  # fmt: skip
    general = simulate(Scenario(vehicle=_piecewise([c] * 3, [c] * 3), **common))  # type: ignore[arg-type]
    assert general.sigma_dz is None
    for channel in ("z2", "F_sh", "A"):
        scale = np.max(np.abs(linear[channel]))
        assert np.max(np.abs(general[channel] - linear[channel])) < 1e-6 * scale, channel


def test_energy_balance_through_the_core() -> None:
    r = simulate(Scenario(vehicle=_piecewise([2500.0, 1200.0, 400.0], [800.0, 500.0, 300.0]), speed=35.0,
                          duration=5.0, road=polyharmonic_good_asphalt(seed=3), rtol=1e-9, atol=1e-12))  # fmt: skip
    balance = r["W_road"] - (r["A"] + r["A_other"] + r["E"] - r["E"][0])
    scale = np.max(np.abs(r["A"])) + np.max(np.abs(r["E"]))
    # exact for the equations; the bound is the integration's accumulated error (as for eq. 3)
    assert np.max(np.abs(balance)) < 1e-5 * scale
    assert np.all(r["P"] >= -1e-9)  # passive: the damper's power never flows back
    assert np.max(np.abs(r["dv"])) > 0.1  # the drive reaches past the first knot


def test_sensitivities_of_the_slopes_match_central_differences() -> None:
    vehicle = _piecewise([2000.0, 1000.0, 500.0], [700.0, 400.0, 200.0], knots=(0.05, 0.15))
    base = Scenario(vehicle=vehicle, speed=20.0, duration=2.0, road=polyharmonic_good_asphalt(seed=1),
                    rtol=1e-10, atol=1e-13)  # fmt: skip
    names = ["c_rebound_0", "c_compression_1"]
    r = simulate(base, sensitivities=names)
    for j, name in enumerate(names):
        h = 1e-3 * r.parameters[name]  # truncation O(h^2) ~ 1e-6 relative
        up, down = (simulate(Scenario(**{**base.__dict__, "parameters": {name: r.parameters[name] + s}}))
                    for s in (h, -h))  # fmt: skip
        fd = (up["z2"] - down["z2"]) / (2 * h)
        assert np.max(np.abs(r.sensitivities["z2"][:, j] - fd)) < 1e-3 * np.max(np.abs(fd)), name


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("cc") is None, reason="needs make and cc")
def test_export_round_trip(tmp_path: Path) -> None:
    vehicle = _piecewise([2000.0, 1000.0, 500.0], [700.0, 400.0, 200.0])
    scenario = Scenario(vehicle=vehicle, speed=10.0, duration=4.0, method="rk4", fixed_step=1e-3,
                        road=HarmonicRoad([0.2], [0.01], [0.0]))  # fmt: skip
    model = scenario.model()
    files = export_c(model, tmp_path, scenario.parameter_vector(model))
    subprocess.run(["make", "-s", "-C", str(tmp_path)], check=True, capture_output=True)
    run = subprocess.run([str(files["example"].with_suffix("")), "0.01", "2.0", "4.0", "0.001"],
                         check=True, capture_output=True, text=True)  # fmt: skip
    printed = dict(line.split() for line in run.stdout.splitlines())
    core = simulate(scenario)
    # same RK4 at the same step; the core reads the road from a 1 ms cubic-Hermite table
    assert float(printed["mean_heat_flux_W"]) == pytest.approx(core.mean_heat_flux, rel=1e-7)
    assert np.max(np.abs(core["dv"])) > 0.1  # the export ran through the knots


def test_simulate_and_export_c_take_a_piecewise_parameter_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from shockheat.optimize import parameter_set_toml

    path = tmp_path / "pwl.toml"
    path.write_text(parameter_set_toml(_piecewise([2000.0, 1000.0, 500.0], [700.0, 400.0, 200.0])), encoding="utf-8")
    assert main(["simulate", "--vehicle", str(path), "--duration", "1.0"]) == 0
    assert "mean heat flux" in capsys.readouterr().out
    assert main(["export-c", "--vehicle", str(path), "--out", str(tmp_path / "c")]) == 0
    assert (tmp_path / "c" / "Makefile").exists()
