"""The standalone C export compiles, runs, and agrees with the core on the same drive."""

import shutil
import subprocess

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.embed import export_c
from shockheat.model import DamperTemperature
from shockheat.model.effects import SemiActiveDamper
from shockheat.road import HarmonicRoad


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("cc") is None, reason="needs make and cc")
@pytest.mark.parametrize("effect", [DamperTemperature(), SemiActiveDamper()], ids=lambda e: e.name)
def test_exported_example_agrees_with_the_core(tmp_path, effect):
    # the semi-active damper has a command input: the example and the core both hold its default
    scenario = Scenario(vehicle="zastava1100-consistent", speed=10.0, duration=4.0, method="rk4", fixed_step=1e-3,
                        road=HarmonicRoad([0.2], [0.002], [0.0]), effects=(effect,),
                        parameters={"sigma_dz": 0.003})  # fmt: skip
    model = scenario.model()
    p = scenario.parameter_vector(model)
    files = export_c(model, tmp_path, p)
    subprocess.run(["make", "-s", "-C", str(tmp_path)], check=True, capture_output=True)
    run = subprocess.run([str(files["example"].with_suffix("")), "0.002", "2.0", "4.0", "0.001"],
                         check=True, capture_output=True, text=True)  # fmt: skip
    printed = dict(line.split() for line in run.stdout.splitlines())
    core = simulate(scenario)
    # Same RK4 at the same step; the example evaluates the road analytically, the core from a
    # 1 ms cubic-Hermite table (relative interpolation error ~ (w h)^4 / 384 ~ 1e-11).
    assert float(printed["mean_heat_flux_W"]) == pytest.approx(core.mean_heat_flux, rel=1e-7)
    assert float(printed["z2_m"]) == pytest.approx(core["z2"][-1], rel=1e-7, abs=1e-12)
    assert np.isfinite(core.mean_heat_flux) and core.mean_heat_flux > 0


def test_export_refuses_wrong_parameters(tmp_path):
    from shockheat.model import QuarterCar

    with pytest.raises(ValueError, match="finite values"):
        export_c(QuarterCar(), tmp_path, [1.0, 2.0])


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("cc") is None, reason="needs make and cc")
@pytest.mark.parametrize("h", ["0", "-0.001", "abc"])
def test_the_example_program_refuses_a_step_that_is_not_positive(tmp_path, h):
    # h = 0 made T/h infinite and the printed heat flux -nan: refused, with the argument named.
    from shockheat.model import QuarterCar

    files = export_c(QuarterCar(), tmp_path)
    subprocess.run(["make", "-s", "-C", str(tmp_path)], check=True, capture_output=True)
    run = subprocess.run([str(files["example"].with_suffix("")), "0.001", "2.0", "1.0", h],
                         capture_output=True, text=True)  # fmt: skip
    assert run.returncode == 2 and "h_s must be a step > 0 s" in run.stderr
    assert "nan" not in run.stdout


def test_export_c_states_an_embedded_sigma_dz_the_set_would_iterate(tmp_path, capsys):
    from shockheat.cli import main
    from shockheat.parameters import load_parameter_set

    pset = load_parameter_set("zastava1100-paper")
    assert pset.sigma_dz == "iterate"
    embedded = pset.model_values()["sigma_dz"]  # the start value of the iteration, the one exported
    assert main(["export-c", "--vehicle", "zastava1100-paper", "--out", str(tmp_path / "c")]) == 0
    printed = capsys.readouterr().out
    readme = (tmp_path / "c" / "README.md").read_text(encoding="utf-8")
    for text in (printed, readme):
        assert f"sigma_dz = {embedded:g} m is embedded as a fixed value" in text and "'iterate'" in text
    # A set with a fixed sigma_dz exports it without a note.
    from importlib import resources

    toml = (resources.files("shockheat.parameters") / "sets" / "zastava1100-paper.toml").read_text(encoding="utf-8")
    fixed = tmp_path / "fixed.toml"
    fixed.write_text(toml.replace('sigma_dz = "iterate"', "sigma_dz = 0.004"), encoding="utf-8")
    assert main(["export-c", "--vehicle", str(fixed), "--out", str(tmp_path / "d")]) == 0
    assert "note:" not in capsys.readouterr().out
    assert "**Note.**" not in (tmp_path / "d" / "README.md").read_text(encoding="utf-8")


def test_the_export_writes_whole_files_only(tmp_path):
    # Every file of the export appears complete and no temporary is left beside them.
    from shockheat.model import QuarterCar

    files = export_c(QuarterCar(), tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in files.values())
    assert files["source"].read_text(encoding="ascii").rstrip().endswith("}")
