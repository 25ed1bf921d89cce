"""The exact Hessian of the design NLP's Lagrangian by forward sensitivities against CasADi's own.

The reference is CasADi's AD of the same NLP (forward over reverse through the rollout), an
independent derivation of the same second derivatives: they agree to rounding at any point,
for the design problem (with a limit on the travel at every step, whose squares are not linear
in the states) and for the epigraph of the least value of a metric.
"""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest
from shockheat import Scenario
from shockheat.optimize import DamperDesign, DesignLimits
from shockheat.optimize.lagrangian_hessian import lagrangian_hessian
from shockheat.optimize.nlp import design_problem, least_problem
from shockheat.road import road_from_name

DURATION = 0.32
LIMITS = DesignLimits(weighted_acceleration_rms=0.36, tyre_load_ratio=0.1, travel_peak=0.05)


def design(variables: tuple[str, ...]) -> DamperDesign:
    road = road_from_name("iso-B", 10.0, DURATION, seed=1)
    drive = Scenario(vehicle="zastava1100-consistent", speed=10.0, road=road, duration=DURATION)
    return DamperDesign(drive, variables=variables, limits=LIMITS, engine="casadi", jit=False)


@pytest.mark.parametrize("variables", [("k_rebound", "k_compression"), ("k_rebound", "k_compression", "k4")])
@pytest.mark.parametrize("kind", ["design", "least"])
def test_the_forward_hessian_is_casadis_hessian(variables: tuple[str, ...], kind: str) -> None:
    problem = design(variables)
    nlp, shooting = problem.nlp, problem.shooting
    limits = tuple(LIMITS.active())

    def build(n: object) -> dict[str, ca.MX]:
        assert isinstance(n, type(nlp))
        return design_problem(n, limits) if kind == "design" else least_problem(n, "travel_peak")

    hessian = lagrangian_hessian(nlp, shooting, lambda s: problem.squares_of(shooting.metrics_of(s)), build)
    assert hessian is not None
    nlp_problem = build(nlp)
    reference = ca.nlpsol("reference", "ipopt", nlp_problem, {"ipopt.print_level": 0, "print_time": False})
    casadi_hessian = reference.get_function("nlp_hess_l")
    rng = np.random.default_rng(7)
    n_x, n_g = nlp_problem["x"].numel(), nlp_problem["g"].numel()
    n_scales = nlp_problem["p"].numel() - nlp.record_values.size
    for _ in range(2):
        theta = nlp.theta0 * rng.uniform(0.5, 2.0, nlp.theta0.size)
        x = np.concatenate([theta, rng.uniform(0.5, 2.0, n_x - theta.size)])
        p = np.concatenate([rng.uniform(1.0, 10.0, n_scales), nlp.record_values])
        lam_f, lam_g = rng.uniform(0.1, 2.0), rng.uniform(-1.0, 1.0, n_g)
        ours = np.array(hessian(x, p, lam_f, lam_g))
        theirs = np.array(casadi_hessian(x, p, lam_f, lam_g))
        assert np.abs(theirs).max() > 0
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-11 * np.abs(theirs).max())


def test_an_nlp_not_affine_in_the_squares_is_left_to_casadi() -> None:
    problem = design(("k_rebound", "k_compression"))
    nlp, shooting = problem.nlp, problem.shooting

    def squared_heat(n: object) -> dict[str, ca.MX]:
        assert isinstance(n, type(nlp))
        return {"x": n.theta, "p": n.record, "f": n.squares["heat"] ** 2, "g": ca.MX(0, 1)}

    squares_of = lambda s: problem.squares_of(shooting.metrics_of(s))  # noqa: E731
    assert lagrangian_hessian(nlp, shooting, squares_of, squared_heat) is None
    assert (
        lagrangian_hessian(dataclasses.replace(nlp), shooting, squares_of, lambda n: design_problem(n, ())) is not None
    )
