"""The exact Hessian of the design NLP's Lagrangian by second-order forward sensitivities.

CasADi's own Hessian of the Lagrangian of a single-shooting NLP (:mod:`.transcription`) is a
forward sweep over the reverse sweep of the whole rollout. Measured on the 10.24 s standard
problem (5120 RK4 steps, 2 decisions): 0.36 s to build, about half the generated C (so half the
compile time) and 32 ms a call, the most of an IPOPT iteration (57 ms).

The objectives and constraints of :func:`~.nlp.design_problem` and :func:`~.nlp.least_problem`
are affine in the drive's squared metrics ``q`` (:func:`~.nlp.squared_metrics`) with weights
that depend on the parameters and multipliers only. The Hessian of the Lagrangian is then
``Σ_k w_k ∇²q_k`` in the decisions ``θ`` (zero in any other decision), ``w = ∂L/∂q``, and
``∇²q`` follows from one forward rollout of each RK4 step ``x' = Φ(z)``, ``z = (x, θ)``, carrying
``S = dx/dθ`` and ``W_ij = d²x/dθ_i dθ_j`` (``i <= j``)::

    S'_j  = Φ_z s_j                          s_j = (S_j, e_j): the direction of θ_j in z
    W'_ij = Φ_x W_ij + (Φ_z s_j)_z s_i       (exact to rounding: directional derivatives of Φ)

and the chain rule through the metrics' map from the states, ``∇²q[i, j] = q'(X)[W_ij] +
q''(X)[S_i, S_j]``. On the standard problem, compiled: 7 ms a call (4500 operations a step), no
reverse sweep.
"""

from __future__ import annotations

import dataclasses
import hashlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from .nlp import Nlp, squares_from_vector, squares_vector
from .transcription import ShootingTranscription

__all__ = [
    "HESSIAN_TAG",
    "SECOND_ORDER_BASE",
    "LagrangianWeights",
    "hessian_function",
    "lagrangian_hessian",
    "lagrangian_weights",
    "second_order_step",
]

#: Steps per level of the second-order rollout's tower of loops (``mapaccum``'s ``base``). The
#: time to build the tower of this long step (4500 operations) depends on how the base divides
#: the record's steps; measured [s] for 1280, 2560, 5120, 10240 steps: base 8 0.03, 0.03, 0.28,
#: 0.33; 10: 0.07, 0.07, 0.08, 0.88; 12: 0.01, 0.16, 0.16, 0.18; 16: 0.03, 0.03, 0.55, 0.57;
#: 32: 0.25, 0.24, 0.26, 0.28.
SECOND_ORDER_BASE = 12


#: What the Hessian is made of beyond the NLP's own graph, for the names of compiled libraries
#: (:class:`~.compiled_nlp.LazyHessian`): a hash of the code that builds it (this module and the
#: squares' layout of :mod:`.nlp`), which holds :data:`SECOND_ORDER_BASE`.
HESSIAN_TAG = (
    "forward-sensitivities-"
    + hashlib.sha256(
        b"".join(Path(__file__).with_name(f).read_bytes() for f in ("lagrangian_hessian.py", "nlp.py"))
    ).hexdigest()[:16]
)


def _pairs(m: int) -> list[tuple[int, int]]:
    return [(i, j) for i in range(m) for j in range(i, m)]


def second_order_step(shooting: ShootingTranscription) -> ca.Function:
    """The RK4 step of ``shooting`` carrying first and second-order sensitivities:
    ``(carried; vec S; vec W), road -> (carried; vec S; vec W)`` with ``carried`` as in
    :attr:`ShootingTranscription.step_function`, S: n x m, W: n x m(m+1)/2 (pairs i <= j in
    order), n the augmented state's length, m the number of decisions."""
    n, m = shooting.x0.size, shooting.n_decisions
    carried = ca.SX.sym("carried", n + m + shooting.constants.size)
    road = ca.SX.sym("road", 6)
    stepped = shooting.step_function(carried, road)
    z = carried[: n + m]
    s = ca.SX.sym("S", n, m)
    directions = ca.vertcat(s, ca.SX.eye(m))
    s_next = [ca.jtimes(stepped[:n], z, directions[:, j]) for j in range(m)]
    pairs = _pairs(m)
    w = ca.SX.sym("W", n, len(pairs))
    w_next = [
        ca.jtimes(stepped[:n], carried[:n], w[:, k]) + ca.jtimes(s_next[j], z, directions[:, i])
        for k, (i, j) in enumerate(pairs)
    ]
    inputs = ca.vertcat(carried, ca.vec(s), ca.vec(w))
    return ca.Function("rk4_second_order", [inputs, road], [ca.vertcat(stepped, *s_next, *w_next)], {"cse": True})


@dataclass(frozen=True)
class LagrangianWeights:
    """The Lagrangian of an NLP affine in the squares ``q`` as ``Σ_k w_k q_k`` plus terms free
    of the decisions' second derivatives: IPOPT's Hessian inputs ``x``, ``p``, ``lam_f``,
    ``lam_g`` and the weights ``w = ∂L/∂q`` in terms of them."""

    x: ca.MX
    p: ca.MX
    lam_f: ca.MX
    lam_g: ca.MX
    weights: ca.MX


def lagrangian_weights(
    nlp: Nlp, build: Callable[[Nlp], Mapping[str, ca.MX]], n_squares: int
) -> LagrangianWeights | None:
    """The weights of the squares (``n_squares`` long, :func:`~.nlp.squares_vector`) in the
    Lagrangian of ``build(nlp)``; ``None`` when that NLP is not affine in the squares with
    weights free of the decisions (then CasADi's AD is the way)."""
    q = ca.MX.sym("q", n_squares)
    problem = build(dataclasses.replace(nlp, squares=squares_from_vector(q)))
    x, p, f, g = problem["x"], problem["p"], problem["f"], problem["g"]
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    lagrangian = lam_f * f + ca.dot(lam_g, g)
    weights = ca.gradient(lagrangian, q)
    if ca.depends_on(weights, ca.vertcat(q, x)) or ca.depends_on(ca.gradient(lagrangian, x), x):
        return None
    return LagrangianWeights(x, p, lam_f, lam_g, weights)


def hessian_function(lagrangian: LagrangianWeights, hessian: ca.MX) -> ca.Function:
    """IPOPT's ``hess_lag``, ``nlp_hess_l: (x, p, lam_f, lam_g) -> triu(∇²L)``, from the Hessian
    in the decisions ``θ`` (the first entries of ``x``; zero in any other decision)."""
    x, m = lagrangian.x, hessian.size1()
    full = ca.diagcat(hessian, ca.MX(x.numel() - m, x.numel() - m))
    return ca.Function(
        "nlp_hess_l",
        [x, lagrangian.p, lagrangian.lam_f, lagrangian.lam_g],
        [ca.triu(full)],
        ["x", "p", "lam_f", "lam_g"],
        ["triu_hess_gamma_x_x"],
    )


def lagrangian_hessian(
    nlp: Nlp,
    shooting: ShootingTranscription,
    squares_of: Callable[[ca.MX], Mapping[str, ca.MX]],
    build: Callable[[Nlp], Mapping[str, ca.MX]],
) -> ca.Function | None:
    """IPOPT's ``hess_lag`` (:func:`hessian_function`) of the NLP ``build(nlp)`` (such as
    :func:`~.nlp.design_problem`; its decisions ``x`` begin with ``nlp.theta``) by forward
    sensitivities; ``None`` when :func:`lagrangian_weights` finds no weights.

    ``squares_of``: the squares of :func:`~.nlp.squared_metrics` from the augmented states at
    the step ends (n x N); ``nlp.record``: the initial augmented state, the drive's constants and
    the road (column-major), as :meth:`ShootingTranscription.metrics` takes them.
    """
    n, m, c, steps = shooting.x0.size, shooting.n_decisions, shooting.constants.size, shooting.n_steps
    states = ca.MX.sym("states", n * steps)
    q_of_states = squares_vector(squares_of(ca.reshape(states, n, steps)))
    lagrangian = lagrangian_weights(nlp, build, q_of_states.numel())
    if lagrangian is None:
        return None

    # the weighted second derivatives of the squares in terms of the states and sensitivities
    pairs = _pairs(m)
    s_dirs = [ca.MX.sym(f"s{j}", n * steps) for j in range(m)]
    w_dirs = [ca.MX.sym(f"w{k}", n * steps) for k in range(len(pairs))]
    weighted = ca.dot(lagrangian.weights, q_of_states)
    first = [ca.jtimes(weighted, states, s_dirs[j]) for j in range(m)]
    blocks = {
        (i, j): ca.jtimes(weighted, states, w_dirs[k]) + ca.jtimes(first[j], states, s_dirs[i])
        for k, (i, j) in enumerate(pairs)
    }
    hessian = ca.MX(m, m)
    for (i, j), block in blocks.items():
        hessian[i, j] = block
        if i != j:
            hessian[j, i] = block

    record = nlp.record
    start, constants = record[:n], record[n : n + c]
    road = ca.reshape(record[n + c :], *shooting.road.shape)
    rollout = second_order_step(shooting).mapaccum("rollout_second_order", steps, 1, {"base": SECOND_ORDER_BASE})
    initial = ca.vertcat(start, nlp.theta, constants, ca.DM.zeros(n * (m + len(pairs))))
    trajectory = rollout(initial, road)
    base = n + m + c
    blocks_of = [ca.vec(trajectory[base + k * n : base + (k + 1) * n, :]) for k in range(m + len(pairs))]
    hessian = ca.substitute(
        hessian, ca.vertcat(states, *s_dirs, *w_dirs), ca.vertcat(ca.vec(trajectory[:n, :]), *blocks_of)
    )
    return hessian_function(lagrangian, hessian)
