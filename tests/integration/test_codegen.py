"""Round trips: generated C (built into the extension, or compiled at run time and loaded with
dlopen) evaluated by the core against the model's full CasADi expressions evaluated in Python,
before the derived parameters were taken out of them."""

import json

import casadi as ca
import numpy as np
import pytest
from shockheat import codegen
from shockheat.codegen import STEP_FUNCTION_NAMES, content_hash, contract_functions, full_expressions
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
    s = model.symbolic()
    functions = {
        name: ca.Function(name, [s.t, s.x, s.u, s.p], [ca.densify(expr)])
        for name, expr in full_expressions(model).items()
    }
    p = model.default_parameters()
    for _ in range(5):
        x = model.initial_state() + np.r_[RNG.normal(0, 0.01, 2), RNG.normal(0, 0.5, 2), RNG.normal(0, 10, 3),
                                          RNG.normal(0, 5, len(model.states) - 7)]  # fmt: skip
        u = RNG.normal(0, [0.005, 0.2])
        t = float(RNG.uniform(0, 10))
        for f in STEP_FUNCTION_NAMES:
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


def test_derived_parameters_leave_no_parameter_only_work_in_the_step_functions():
    """The free-radius tyre's static compression (Newton on p alone) moves into derived(p): the
    right-hand side then holds no operation on p alone, and it costs fewer operations than the full
    expression (the reason for the precompute)."""
    model = QuarterCar("free_radius", "tanh")
    functions = contract_functions(model)
    s = model.symbolic()
    full_rhs = ca.Function("full", [s.t, s.x, s.u, s.p], [s.rhs])
    assert functions["derived"].size1_out(0) > 0
    again, extracted, _ = ca.extract_parametric(
        functions["rhs"].call([s.t, s.x, s.u, s.p, ca.SX.sym("d", functions["derived"].size1_out(0))])[0], s.p
    )
    assert not extracted  # nothing parameter-only is left to take out
    assert functions["rhs"].n_instructions() < full_rhs.n_instructions() / 2
