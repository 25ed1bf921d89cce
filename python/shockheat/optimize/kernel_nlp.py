"""The design NLP evaluated by the core's rollout of the design kernel: no code per problem.

:class:`KernelDrive` holds one drive as the kernel rolls it out (the augmented initial state, the
kernel's parameters ``q`` with the decisions' entries along their directions, the road) and
gives the drive's squared metrics ``s(θ)`` (:func:`~.nlp.squared_metrics`, as one vector in the
order of :func:`~.nlp.squares_vector`), their Jacobian ``∂s/∂θ`` from the first-order
sensitivities and their weighted second derivatives ``Σ_k w_k ∇²s_k`` from the second-order
ones (:mod:`.design_kernel`). The chain rule through the metrics' map from the states::

    heat, mean squares:  s = c · x_N + s0       ∇s = c · S_N          ∇²s = c · W_N
    peak travel:         s_k = dz_k²            ∇s_k = 2 dz_k ∂dz_k   ∇²s_k = 2 (∂dz_k ∂dz_k^T + dz_k ∂²dz_k)

with ``dz = z2 - z1`` after every step. :class:`SquaresFunction` makes ``s(θ)`` a CasADi
function with that Jacobian, so that the NLPs of :func:`~.nlp.design_problem` and
:func:`~.nlp.least_problem` are posed on it unchanged, and :func:`squares_hessian` their
Lagrangian's Hessian (:func:`~.lagrangian_hessian.weighted_hessian_function`). A rollout serves
every request at its point: the second-order one (which IPOPT's Jacobian and Hessian at a point
share) is kept for the last point asked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import casadi as ca
import numpy as np

from .nlp import SQUARE_KEYS
from .transcription import AugmentedModel

if TYPE_CHECKING:
    from .. import _core

__all__ = ["KernelDrive", "SquaresFunction", "SquaresHessian"]

FloatArray = np.ndarray


@dataclass
class _Rollout:
    theta: bytes
    order: int
    final: FloatArray
    traced: FloatArray


@dataclass
class KernelDrive:
    """One drive as the design kernel rolls it out.

    ``kernel``: the core's loop over the compiled kernel; ``augmented``: the model it was
    generated from (for the layout of the state); ``x0``: the augmented initial state [SI];
    ``q_base``: the kernel's parameters with the decisions' entries zero; ``directions``
    (m x nq): ``q(θ) = q_base + directions^T θ``; ``road`` (N x 6): (zr [m], zr_dot [m/s]) at each
    step's start, middle and end; ``duration`` [s]; ``static_load`` [N]: the tyre's static load.
    """

    kernel: _core.DesignKernel
    augmented: AugmentedModel
    x0: FloatArray
    q_base: FloatArray
    directions: FloatArray
    road: FloatArray
    duration: float
    static_load: float
    _last: dict[int, _Rollout] = field(default_factory=dict, repr=False)

    @property
    def n_decisions(self) -> int:
        return int(self.directions.shape[0])

    @property
    def n_squares(self) -> int:
        """Length of the squares' vector: four scalars and the peak travel's square per step."""
        return len(SQUARE_KEYS) - 1 + int(self.road.shape[0])

    # ------------------------------------------------------------------ rollouts
    def _rollout(self, theta: FloatArray, order: int) -> _Rollout:
        """The rollout at ``theta`` of at least ``order`` (a kept one when it serves)."""
        key = np.asarray(theta, dtype=float).tobytes()
        for kept in self._last.values():
            if kept.theta == key and kept.order >= order:
                return kept
        n, m = self.augmented.size, self.n_decisions
        z1, z2 = self.augmented.state_index("z1"), self.augmented.state_index("z2")
        blocks = 1 + (m if order >= 1 else 0) + (m * (m + 1) // 2 if order == 2 else 0)
        rows = [b * n + i for b in range(blocks) for i in (z1, z2)]
        q = self.q_base + self.directions.T @ np.asarray(theta, dtype=float)
        final, traced = self.kernel.rollout(self.x0, q, self.road, self.directions, order, rows)
        kept = _Rollout(key, order, np.asarray(final), np.asarray(traced))
        self._last[order] = kept
        return kept

    def _linear_rows(self) -> tuple[list[int], FloatArray]:
        """The states the four scalar squares are linear in, and their coefficients (4 x 4)."""
        aug, T = self.augmented, self.duration
        quad = aug.quadrature_start
        rows = [aug.state_index("A"), quad, quad + 1, quad + 2]
        coefficients = np.diag([1 / T, 1 / T, 1 / (T * self.static_load**2), 1 / T])
        return rows, coefficients

    def squares(self, theta: FloatArray) -> FloatArray:
        """The squares' vector at ``theta`` (the order of :func:`~.nlp.squares_vector`)."""
        r = self._rollout(theta, 0)
        rows, c = self._linear_rows()
        scalars = c @ r.final[rows]
        scalars[0] -= self.x0[rows[0]] / self.duration  # the heat: A(T) - A(0)
        dz = r.traced[:, 1] - r.traced[:, 0]
        return np.concatenate([scalars, dz**2])

    def jacobian(self, theta: FloatArray, order: int = 1) -> FloatArray:
        """``∂s/∂θ`` (n_squares x m) at ``theta`` from a rollout of ``order`` (2: kept for the
        Hessian at the same point)."""
        r = self._rollout(theta, order)
        n, m = self.augmented.size, self.n_decisions
        rows, c = self._linear_rows()
        sens = np.stack([r.final[(1 + i) * n + np.array(rows)] for i in range(m)], axis=1)
        dz = r.traced[:, 1] - r.traced[:, 0]
        ddz = np.stack([r.traced[:, 2 * (1 + i) + 1] - r.traced[:, 2 * (1 + i)] for i in range(m)], axis=1)
        return np.vstack([c @ sens, 2 * dz[:, None] * ddz])

    def weighted_hessian(self, theta: FloatArray, weights: FloatArray) -> FloatArray:
        """``Σ_k w_k ∇²s_k`` (m x m) at ``theta`` for the weights ``w`` (one per square)."""
        r = self._rollout(theta, 2)
        n, m = self.augmented.size, self.n_decisions
        rows, c = self._linear_rows()
        w = np.asarray(weights, dtype=float).ravel()
        dz = r.traced[:, 1] - r.traced[:, 0]
        ddz = [r.traced[:, 2 * (1 + i) + 1] - r.traced[:, 2 * (1 + i)] for i in range(m)]
        scalar_w, step_w = c.T @ w[:4], w[4:]
        hessian = np.zeros((m, m))
        k = 0
        for i in range(m):
            for j in range(i, m):
                block = 1 + m + k
                second = r.final[block * n + np.array(rows)]
                d2dz = r.traced[:, 2 * block + 1] - r.traced[:, 2 * block]
                value = scalar_w @ second + 2 * step_w @ (ddz[i] * ddz[j] + dz * d2dz)
                hessian[i, j] = hessian[j, i] = value
                k += 1
        return hessian


class _DriveCallback(ca.Callback):
    """A CasADi function of dense inputs and one dense output computed by a :class:`KernelDrive`."""

    def __init__(self, name: str, drive: KernelDrive, inputs: list[int], output: tuple[int, int], opts: Any) -> None:
        ca.Callback.__init__(self)
        self.drive, self._inputs, self._output = drive, inputs, output
        self.construct(name, dict(opts))

    def get_n_in(self) -> int:
        return len(self._inputs)

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._inputs[i], 1)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(*self._output)


class SquaresJacobian(_DriveCallback):
    """``(θ, s) -> ∂s/∂θ``, CasADi's form of a Jacobian (the nominal output an input)."""

    def __init__(self, name: str, drive: KernelDrive, order: int, opts: Any) -> None:
        self.order = order
        m, ns = drive.n_decisions, drive.n_squares
        super().__init__(name, drive, [m, ns], (ns, m), opts)

    def eval(self, arg: Sequence[ca.DM]) -> list[ca.DM]:
        return [ca.DM(self.drive.jacobian(np.asarray(arg[0], dtype=float).ravel(), self.order))]


class SquaresFunction(_DriveCallback):
    """``θ -> s(θ)``, the squares' vector of a :class:`KernelDrive`, with its Jacobian from
    first-order sensitivities (``order`` 1) or second-order ones kept for the Hessian (2)."""

    def __init__(self, drive: KernelDrive, order: int = 1, name: str = "squares") -> None:
        self.order = order
        self._jacobians: list[SquaresJacobian] = []  # CasADi holds no reference to them
        super().__init__(name, drive, [drive.n_decisions], (drive.n_squares, 1), {})

    def eval(self, arg: Sequence[ca.DM]) -> list[ca.DM]:
        return [ca.DM(self.drive.squares(np.asarray(arg[0], dtype=float).ravel()))]

    def has_jacobian(self) -> bool:
        return True

    def get_jacobian(self, name: str, inames: Sequence[str], onames: Sequence[str], opts: Any) -> ca.Function:
        jacobian = SquaresJacobian(name, self.drive, self.order, opts)
        self._jacobians.append(jacobian)
        return jacobian


class SquaresHessian(_DriveCallback):
    """``(θ, w) -> Σ_k w_k ∇²s_k`` (m x m) of a :class:`KernelDrive`."""

    def __init__(self, drive: KernelDrive, name: str = "squares_hessian") -> None:
        m = drive.n_decisions
        super().__init__(name, drive, [m, drive.n_squares], (m, m), {})

    def eval(self, arg: Sequence[ca.DM]) -> list[ca.DM]:
        theta = np.asarray(arg[0], dtype=float).ravel()
        return [ca.DM(self.drive.weighted_hessian(theta, np.asarray(arg[1], dtype=float).ravel()))]
