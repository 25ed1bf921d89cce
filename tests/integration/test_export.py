"""The standalone C export compiles, runs, and agrees with the core on the same drive."""

import shutil
import subprocess

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.embed import export_c
from shockheat.model import DamperTemperature
from shockheat.road import HarmonicRoad


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("cc") is None, reason="needs make and cc")
def test_exported_example_agrees_with_the_core(tmp_path):
    scenario = Scenario(vehicle="zastava1100-consistent", speed=10.0, duration=4.0, method="rk4", fixed_step=1e-3,
                        road=HarmonicRoad([0.2], [0.002], [0.0]), effects=(DamperTemperature(),),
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
