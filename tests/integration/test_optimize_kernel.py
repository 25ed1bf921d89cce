"""The design kernel rolled out by the core against the casadi engine's NLP: the same states, the
same squares, their Jacobian and weighted Hessian against CasADi's AD through the whole rollout,
one compiled library for every problem of a model structure, and clear errors.

The reduced problem of ``test_optimize.py`` (consistent Zastava set, ISO 8608 class B, 10 m/s,
1.28 s, 640 RK4 steps).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from shockheat import Scenario, _core
from shockheat.optimize import DamperDesign, DesignLimits
from shockheat.optimize.compiled_nlp import CompilationWarning
from shockheat.optimize.design_kernel import DesignKernel
from shockheat.optimize.nlp import squares_vector
from shockheat.road import road_from_name

DURATION = 1.28
LIMITS = DesignLimits(weighted_acceleration_rms=0.36, tyre_load_ratio=0.1, travel_peak=0.05)


def drive(seed: int, vehicle: str = "zastava1100-consistent") -> Scenario:
    road = road_from_name("iso-B", 10.0, DURATION, seed=seed)
    return Scenario(vehicle=vehicle, speed=10.0, road=road, duration=DURATION)


def casadi_squares(design: DamperDesign) -> tuple[ca.Function, ca.Function, ca.Function]:
    """The squares' vector, its Jacobian and the Hessian of ``w · s`` by CasADi's AD through the
    casadi engine's rollout (the reference)."""
    nlp = dataclasses.replace(design, engine="casadi", jit=False).nlp
    s = ca.substitute(squares_vector(nlp.squares), nlp.record, ca.DM(nlp.record_values))
    w = ca.MX.sym("w", s.numel())
    hessian = ca.hessian(ca.dot(w, s), nlp.theta)[0]
    return (
        ca.Function("s", [nlp.theta], [s]),
        ca.Function("J", [nlp.theta], [ca.jacobian(s, nlp.theta)]),
        ca.Function("H", [nlp.theta, w], [hessian]),
    )


@pytest.fixture(scope="module")
def design() -> DamperDesign:
    return DamperDesign(drive(1), limits=LIMITS)


@pytest.mark.parametrize(
    "variables", [("k_rebound", "k_compression"), ("k_rebound",), ("k_rebound", "k_compression", "k4")]
)
def test_the_kernels_squares_and_derivatives_are_casadis(variables: tuple[str, ...]) -> None:
    design = DamperDesign(drive(1), variables=variables, limits=LIMITS)
    kernel = design._engine.drive
    s, jac, hess = casadi_squares(design)
    rng = np.random.default_rng(7)
    theta = design.nlp.theta0 * rng.uniform(0.6, 1.4, len(variables))
    weights = rng.normal(size=kernel.n_squares)
    reference = np.asarray(s(theta)).ravel()
    # the same RK4 steps in the same order: the squares to rounding
    np.testing.assert_allclose(
        kernel.squares(theta), reference, rtol=1e-12, atol=1e-15 * float(np.abs(reference).max())
    )
    # forward sensitivities against CasADi's reverse sweep through the rollout
    for order in (1, 2):
        expected = np.asarray(jac(theta))
        atol = 1e-12 * float(np.abs(expected).max())
        np.testing.assert_allclose(kernel.jacobian(theta, order), expected, rtol=1e-9, atol=atol)
    expected = np.asarray(hess(theta, weights))
    atol = 1e-10 * float(np.abs(expected).max())
    np.testing.assert_allclose(kernel.weighted_hessian(theta, weights), expected, rtol=1e-8, atol=atol)


@pytest.mark.parametrize("count", [8, 7])
def test_the_kernels_blocks_of_directions_give_casadis_jacobian(count: int) -> None:
    # the piecewise damper's slopes: 8 directions in two blocks of 4; 7 in blocks of 4, 2 and 1
    piecewise = DamperDesign.piecewise(drive(1), limits=LIMITS)
    design = dataclasses.replace(piecewise, variables=piecewise.design_variables[:count])
    _, jac, _ = casadi_squares(design)
    theta = np.clip(design.nlp.theta0, 0.2, None) * np.linspace(0.7, 1.3, count)
    expected = np.asarray(jac(theta))
    atol = 1e-12 * float(np.abs(expected).max())
    np.testing.assert_allclose(design._engine.drive.jacobian(theta, 1), expected, rtol=1e-9, atol=atol)


def test_the_kernels_rollout_is_the_casadi_engines_rollout(design: DamperDesign) -> None:
    # every state after every step, the kernel (q and d as inputs) against the casadi engine's
    # step (the vehicle's values folded in): the same arithmetic, to rounding
    shooting = design.shooting
    kernel = design._engine.drive
    theta = design.nlp.theta0
    q = kernel.q_base + kernel.directions.T @ theta
    rows = list(range(shooting.x0.size))
    _, traced = kernel.kernel.rollout(kernel.x0, q, kernel.road, kernel.directions, 0, rows)
    states = np.asarray(shooting._rollout(np.concatenate([shooting.x0, theta, shooting.constants]), shooting.road))
    reference = states[: shooting.x0.size].T
    scale = np.abs(reference).max(axis=0)
    scale[scale == 0] = 1.0  # a state the drive leaves at 0
    np.testing.assert_allclose(traced / scale, reference / scale, rtol=0, atol=1e-13)


def test_a_design_of_a_built_in_model_compiles_nothing(
    design: DamperDesign, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(tmp_path))
    # the paper's structural variants carry their kernels in the extension
    assert DesignKernel(design.augmented_model()).prefix in _core.DesignKernel.builtin_names()
    result = dataclasses.replace(design).solve()
    assert design.engine_used() == "kernel"
    assert not list(tmp_path.rglob("*.so"))
    # against the casadi engine: the same optimum to IPOPT's tolerance
    reference = dataclasses.replace(design, engine="casadi").solve()
    assert result.objective == pytest.approx(reference.objective, rel=1e-6)
    for name, value in reference.values.items():
        assert result.values[name] == pytest.approx(value, rel=1e-4), name


def test_one_compiled_kernel_serves_every_drive_of_a_model_structure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(tmp_path))
    # the piecewise-linear damper is no built-in structure: its kernel is compiled once
    piecewise = DamperDesign.piecewise(drive(1), limits=LIMITS)
    assert piecewise.solve().converged
    built = sorted(tmp_path.glob("models/dk_*.so"))
    # its 8 slopes take the limited-memory Hessian: the first-order part alone is built
    assert [p.name for p in built] == [f"{DesignKernel(piecewise.augmented_model()).prefix}_first.so"]
    first_only = piecewise._engine.drive
    with pytest.raises(ValueError, match="without its second-order functions"):
        first_only.kernel.rollout(first_only.x0, first_only.q_base, first_only.road, first_only.directions[:1], 2, [])
    # another road, record length, mileage and limits: nothing compiled
    road = road_from_name("iso-B", 10.0, 2 * DURATION, seed=2)
    worn = dataclasses.replace(drive(2), duration=2 * DURATION, road=road, mileage_km=100_000.0)
    limits = dataclasses.replace(LIMITS, weighted_acceleration_rms=0.45, travel_peak=None)
    assert DamperDesign.piecewise(worn, limits=limits).solve().converged
    assert sorted(tmp_path.glob("models/dk_*.so")) == built
    assert not list(tmp_path.glob("nlp/*.so"))  # nor any NLP of the casadi engine


def test_a_kernel_that_cannot_be_compiled_leaves_the_casadi_engine(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder")
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(blocked))
    design = DamperDesign.piecewise(drive(1), limits=LIMITS, jit=False)
    with pytest.warns(CompilationWarning, match="design kernel could not be compiled"):
        assert design.engine_used() == "casadi"
    assert design.solve().converged


def test_the_kernels_rollout_refuses_bad_requests(design: DamperDesign) -> None:
    kernel = design._engine.drive
    core, q = kernel.kernel, kernel.q_base + kernel.directions.T @ design.nlp.theta0
    with pytest.raises(ValueError, match="x0 must have"):
        core.rollout(kernel.x0[:-1], q, kernel.road, kernel.directions, 1, [])
    with pytest.raises(ValueError, match="road must be a 2-D array with 6 columns"):
        core.rollout(kernel.x0, q, kernel.road[:, :4], kernel.directions, 1, [])
    with pytest.raises(ValueError, match="second-order sensitivities take 1 to 3 directions"):
        core.rollout(kernel.x0, q, kernel.road, np.zeros((4, q.size)), 2, [])
    with pytest.raises(ValueError, match="outside the carried vector"):
        core.rollout(kernel.x0, q, kernel.road, kernel.directions, 0, [kernel.x0.size])
    with pytest.raises(_core.ModelError, match="not found"):
        _core.DesignKernel(["/nonexistent/dk_missing_first.so"], "dk_missing")
    # an RK4 step far beyond the damper's stability: a non-finite state, named, not a NaN result
    unstable = q.copy()
    unstable[-2] = 0.5
    with pytest.raises(_core.SolverError, match="non-finite at step"):
        core.rollout(kernel.x0, unstable, kernel.road, kernel.directions, 0, [])


def test_the_kernel_prefix_names_the_models_structure(design: DamperDesign) -> None:
    # the prefix depends on the equations, not on the vehicle's values or the drive
    worn = DamperDesign(dataclasses.replace(drive(3), mileage_km=200_000.0), limits=LIMITS)
    assert DesignKernel(worn.augmented_model()).prefix == DesignKernel(design.augmented_model()).prefix
    piecewise = DamperDesign.piecewise(drive(1), limits=LIMITS)
    assert DesignKernel(piecewise.augmented_model()).prefix != DesignKernel(design.augmented_model()).prefix
