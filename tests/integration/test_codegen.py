"""Round trips: generated C (built into the extension, or compiled at run time and loaded with
dlopen) evaluated by the core against the same CasADi functions evaluated in Python."""

import json

import numpy as np
import pytest
from shockheat import codegen
from shockheat.codegen import FUNCTION_NAMES, content_hash, contract_functions
from shockheat.engine import core_module, load_core_model
from shockheat.model import CoulombFriction, DamperTemperature, QuarterCar, TyreDamping

RNG = np.random.default_rng(7)
MODELS = {
    "built-in equilibrium": QuarterCar("equilibrium", "tanh"),
    "built-in free radius, Maclaurin": QuarterCar("free_radius", "maclaurin3"),
    "run-time with effects": QuarterCar("free_radius", "tanh", (CoulombFriction(), TyreDamping(), DamperTemperature())),
}


@pytest.mark.parametrize("name", list(MODELS))
def test_generated_functions_match_casadi(name):
    model = MODELS[name]
    handle = load_core_model(model)
    assert json.loads(handle.manifest)["hash"] == content_hash(model)
    assert (handle.nx, handle.np, handle.ny) == (len(model.states), len(model.parameters), len(model.output_names))
    functions = contract_functions(model)
    p = model.default_parameters()
    for _ in range(5):
        x = model.initial_state() + np.r_[RNG.normal(0, 0.01, 2), RNG.normal(0, 0.5, 2), RNG.normal(0, 10, 3),
                                          RNG.normal(0, 5, len(model.states) - 7)]  # fmt: skip
        u = RNG.normal(0, [0.005, 0.2])
        t = float(RNG.uniform(0, 10))
        for f in FUNCTION_NAMES:
            expected = np.asarray(functions[f](t, x, u, p), dtype=float)
            got = np.asarray(handle.evaluate(f, t, x, u, p), dtype=float).reshape(expected.shape)
            np.testing.assert_allclose(
                got, expected, rtol=1e-13, atol=1e-13 * (1 + np.max(np.abs(expected), initial=0.0)), err_msg=f
            )


def test_run_time_models_are_cached_by_content_hash(tmp_path):
    model = QuarterCar(effects=(TyreDamping(),))
    first = codegen.compile_model(model, tmp_path)
    stamp = first.stat().st_mtime_ns
    assert codegen.compile_model(model, tmp_path) == first and first.stat().st_mtime_ns == stamp
    assert codegen.compile_model(QuarterCar(effects=(CoulombFriction(),)), tmp_path) != first
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".build-")]  # no temporaries left


def test_a_wrong_library_is_refused(tmp_path):
    core = core_module()
    with pytest.raises(Exception, match="no_such.so"):
        core.load_model(str(tmp_path / "no_such.so"), "qc_x")
    library = codegen.compile_model(QuarterCar(effects=(TyreDamping(),)), tmp_path)
    with pytest.raises(Exception, match="qc_wrong_name"):
        core.load_model(str(library), "qc_wrong_name")
