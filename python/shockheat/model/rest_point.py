"""The rest point of the quarter car on a flat road, its derivative with respect to p, and the
rates of the linearisation there.

Every run starts at rest: velocities and quadratures 0, effect states at their initial
expression, and the positions ``(z1, z2)`` where the accelerations vanish. The paper measures z
from the static equilibrium, but a damper law with a force at zero velocity (Table 1:
``k1*k5 = -42.3 N``) or an effect with a preload moves the rest point, and so does a change of
the parameters: ``x0 = x0(p)``. Forward sensitivities must start from ``dx0/dp``, given by the
implicit-function theorem on the rest-point equations ``a(q, p) = 0``::

    dq/dp = -(da/dq)^-1 da/dp,

where ``da/dp`` is the total derivative, through the effect states' initial expressions too.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ParameterError
from .symbolic import SymbolicModel

#: Indices of the position states z1, z2 and of their accelerations (dv1/dt, dv2/dt) in x.
POSITIONS = (0, 1)
ACCELERATIONS = (2, 3)


@dataclass(frozen=True)
class RestPointFunctions:
    """CasADi functions of ``(q, p)`` with ``q = (z1, z2)`` [m]: ``residual`` (the accelerations
    [m/s^2] and their Jacobian in q), ``state`` (the full rest state x0) and ``sensitivity``
    (``dx0/dp``, nx × np)."""

    residual: ca.Function
    state: ca.Function
    sensitivity: ca.Function
    jacobian: ca.Function

    @classmethod
    def of(cls, s: SymbolicModel) -> RestPointFunctions:
        q = ca.SX.sym("q", len(POSITIONS))
        rest = ca.vertcat(q, s.initial_state[len(POSITIONS) :])  # x0 as a function of (q, p)
        # flat road (zr = zr_dot = 0), every command input at its default
        flat_road = ca.vertcat(ca.SX.zeros(2), *[ca.SX(c.default) for c in s.inputs[2:]])
        accelerations = ca.vertcat(*[s.rhs[i] for i in ACCELERATIONS])
        a = ca.substitute([accelerations], [s.x, s.u, s.t], [rest, flat_road, ca.SX(0)])[0]
        da_dq, da_dp = ca.jacobian(a, q), ca.jacobian(a, s.p)
        dq_dp = -ca.solve(da_dq, da_dp)
        dx0_dp = ca.vertcat(dq_dp, ca.jacobian(rest[len(POSITIONS) :], s.p))
        at_rest = ca.substitute([ca.jacobian(s.rhs, s.x)], [s.u, s.t], [flat_road, ca.SX(0)])[0]
        return cls(
            jacobian=ca.Function("rest_jacobian", [s.x, s.p], [ca.densify(at_rest)], ["x", "p"], ["df_dx"]),
            residual=ca.Function("rest_residual", [q, s.p], [a, da_dq], ["q", "p"], ["a", "da_dq"]),
            state=ca.Function("rest_state", [q, s.p], [rest], ["q", "p"], ["x0"]),
            sensitivity=ca.Function("rest_sensitivity", [q, s.p], [dx0_dp], ["q", "p"], ["dx0_dp"]),
        )

    def fastest_rate(self, x0: np.ndarray, p: np.ndarray) -> float:
        """The largest magnitude [1/s] of the eigenvalues of ``df/dx`` at the rest state ``x0``
        (flat road): the rate of the model's fastest mode there, what makes it stiff."""
        eigenvalues = np.linalg.eigvals(np.asarray(self.jacobian(x0, p), dtype=float))
        return float(np.max(np.abs(eigenvalues))) if eigenvalues.size else 0.0

    def solve(self, p: np.ndarray, tol: float = 1e-12, max_iterations: int = 50) -> np.ndarray:
        """The positions q [m] of the rest point for the parameters p: Newton's method from 0."""
        q = np.zeros(len(POSITIONS))
        step = np.full(len(POSITIONS), np.inf)
        for _ in range(max_iterations):
            r, J = self.residual(q, p)
            jacobian = np.asarray(J, dtype=float)
            try:
                step = np.linalg.solve(jacobian, -np.asarray(r, dtype=float).ravel())
            except np.linalg.LinAlgError:
                raise _no_stiffness(q, jacobian) from None
            q = np.asarray(q + step, dtype=float)
            if np.max(np.abs(step)) < tol:
                return q
        raise ParameterError(
            f"no rest point: Newton's method on the static equilibrium did not settle in {max_iterations} "
            f"steps (last step {np.max(np.abs(step)):.3g} m); the spring and tyre parameters give no equilibrium "
            "near z1 = z2 = 0"
        )


def _no_stiffness(q: np.ndarray, jacobian: np.ndarray) -> ParameterError:
    """The error for a singular rest-point Jacobian, naming the element with no stiffness:
    the body's row (d a2/d z2) vanishes when the suspension has none, else the tyre has none."""
    suspension = abs(jacobian[1, 1]) <= 1e-12 * max(1.0, float(np.max(np.abs(jacobian))))
    what, names = ("suspension spring", "c1 (and c2)") if suspension else ("tyre", "c3 (and c4, c5)")
    return ParameterError(
        f"no rest point: the {what} has no stiffness at z1 = {q[0]:.4g} m, z2 = {q[1]:.4g} m "
        f"(a singular static equilibrium); give {names} values that hold the car up (c1 > 0, c3 > 0)",
        key=names.split()[0],
    )
