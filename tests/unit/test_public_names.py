"""The package layout users import from."""

import importlib
import importlib.util
import subprocess
import sys
import types
from pathlib import Path

import pytest


def test_simulate_is_the_function_and_simulation_the_package():
    import shockheat
    import shockheat.simulation

    assert isinstance(shockheat.simulation, types.ModuleType)
    assert callable(shockheat.simulate) and not isinstance(shockheat.simulate, types.ModuleType)
    assert shockheat.simulate is shockheat.simulation.simulate
    from shockheat import Scenario, SimulationResult, simulate_many

    assert (Scenario, SimulationResult, simulate_many) == (
        shockheat.simulation.Scenario, shockheat.simulation.SimulationResult, shockheat.simulation.simulate_many,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("package", "forbidden"),
    [
        ("shockheat.model", ("shockheat.codegen", "shockheat.engine", "shockheat.simulation")),
        ("shockheat.codegen", ("shockheat.engine", "shockheat.simulation")),
        ("shockheat.engine", ("shockheat.simulation",)),
    ],
)
def test_each_layer_imports_only_the_layers_below(package, forbidden):
    # In a fresh interpreter: what importing the layer pulls in (model < codegen < engine < simulation).
    code = f"import sys, {package}; print(' '.join(m for m in {forbidden!r} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=_env())
    assert done.stdout.strip() == ""


def _env():
    import os

    env = dict(os.environ)
    source = str(Path(__file__).resolve().parents[2] / "python")
    if importlib.util.find_spec("shockheat") is None:  # pure-Python unit runs from the source tree
        env["PYTHONPATH"] = source
    return env
