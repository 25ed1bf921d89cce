"""The design kernel: one RK4 step of the augmented model and its forward sensitivities, compiled
once per model structure, that the core rolls out over any record.

The design NLP's every evaluation is a rollout of thousands of RK4 steps of the augmented model
(:class:`~.transcription.AugmentedModel`: the quarter car with its switch blended, the Wk filter,
the quadratures). Generated from the symbolic model with *every* parameter an input, the step's
code depends on the model's structure alone, not on the vehicle's values, the record, its length,
the decisions or the limits: it is compiled once per structure (into the cache of run-time
compiled models, beside them) and :class:`shockheat._core.DesignKernel` rolls it out, with the
GIL released, from a C++ loop. A new design problem then compiles nothing; the kernels of the
built-in models (the paper's structural variants) are compiled into the extension when it is
built (``generate_builtin_kernels.py``), so their designs need no C compiler at all.

The kernel's parameter vector is ``q = (p; h; dv_smooth)``: the model's parameters [SI], the
RK4 step [s] and the switch's smoothing velocity [m/s]. Every subexpression of the step that
depends on ``q`` alone (such as the static tyre compression, Newton steps on p) is a *derived*
parameter ``d = D(q)``, computed once per rollout (CasADi's ``extract_parametric``, as the
simulation core treats the model's own), so that the step ``x' = Φ(x, q, d, road)`` is as short
as a step with the parameters folded in as numbers. Decisions ``θ`` enter ``q`` affinely, along
directions ``dq_i``; with ``z = (x, q, d)`` the kernel's functions carry::

    s_i'  = Φ_z (s_i, dq_i, dd_i)                               dd_i  = D'(q)[dq_i]
    w_ij' = Φ_z (w_ij, 0, ddd_ij) + (Φ_z (s_j, dq_j, dd_j))_z (s_i, dq_i, dd_i)
                                                                 ddd_ij = D''(q)[dq_i, dq_j]

exact to rounding (the derivatives of the discrete map, as :mod:`.lagrangian_hessian` takes
them). Its functions, named ``{prefix}_{name}`` (:data:`KERNEL_FUNCTIONS`):

- ``derived(q) -> d``, ``derived_first(q, dq) -> dd``, ``derived_second(q, dq_i, dq_j) -> ddd``;
- ``step(x, q, d, road) -> x'``, ``road`` the (zr [m], zr_dot [m/s]) at the step's start,
  middle and end;
- ``first{b}(x, q, d, road, S, DZ) -> (x'; vec S')`` for ``b`` directions ``dz = (dq; dd)``
  (:data:`FIRST_ORDER_BLOCKS`);
- ``second{m}(x, q, d, road, S, DZ, W, DDD) -> (x'; vec S'; vec W')`` for ``m`` directions
  (:data:`SECOND_ORDER_DIRECTIONS`), ``W`` the pairs ``i <= j`` in order, ``DDD`` their ``ddd``.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import casadi as ca

from ..codegen import cache_directory
from ..codegen.contract import content_hash
from .c_units import LibraryBuildError, cached_library
from .transcription import AugmentedModel

if TYPE_CHECKING:  # the extension is not built yet when generate_builtin_kernels.py runs
    from .. import _core

__all__ = [
    "FIRST_ORDER_BLOCKS",
    "KERNEL_FUNCTIONS",
    "KERNEL_PARTS",
    "KERNEL_PARAMETERS",
    "SECOND_ORDER_DIRECTIONS",
    "DesignKernel",
    "KernelUnavailable",
]

#: Decision counts with a fused second-order function (the exact Hessian's use:
#: :data:`~.solver_options.EXACT_HESSIAN_DECISIONS`); one fused function per count, since the
#: pairs share the step's and the first-order terms.
SECOND_ORDER_DIRECTIONS = (1, 2, 3)
#: Direction counts with a fused first-order function: a rollout along m directions takes them
#: in blocks of these sizes, the largest first (the step's own terms shared within a block).
FIRST_ORDER_BLOCKS = (4, 2, 1)
#: The kernel's parameters beyond the model's, appended in this order: the RK4 step [s] and the
#: switch's smoothing velocity [m/s].
KERNEL_PARAMETERS = ("rk4_step", "dv_smooth")
#: The kernel's parts, compiled apart where it is not built in: the first-order functions, and
#: the second-order ones (70 % of the code), built only for a design with the exact Hessian.
KERNEL_PARTS = ("first", "second")
#: The kernel's functions (names after the prefix).
KERNEL_FUNCTIONS = (
    "derived",
    "derived_first",
    "derived_second",
    "step",
    *(f"first{b}" for b in FIRST_ORDER_BLOCKS),
    *(f"second{m}" for m in SECOND_ORDER_DIRECTIONS),
)


class KernelUnavailable(RuntimeError):
    """The design kernel could not be compiled (no C compiler, a cache folder that cannot be
    written, a compiler failure)."""


def _pairs(m: int) -> list[tuple[int, int]]:
    return [(i, j) for i in range(m) for j in range(i, m)]


@dataclass(frozen=True)
class DesignKernel:
    """The design kernel of ``augmented`` (:class:`~.transcription.AugmentedModel`): its CasADi
    functions (:meth:`functions`), their C compiled once into the cache (:meth:`library`), and
    the core's loop over them (:meth:`core`)."""

    augmented: AugmentedModel

    @property
    def n_states(self) -> int:
        """Length of the augmented state."""
        return self.augmented.size

    @property
    def n_parameters(self) -> int:
        """Length of ``q``: the model's parameters and :data:`KERNEL_PARAMETERS`."""
        return self.augmented.symbolic.p.numel() + len(KERNEL_PARAMETERS)

    @cached_property
    def prefix(self) -> str:
        """The C prefix of the kernel's functions: a hash of the model's equations, the switch's
        blending and this module's code (so that a change of either builds a new library)."""
        digest = hashlib.sha256(content_hash(self.augmented.model).encode())
        digest.update(f"blend={self.augmented.blend_switch}".encode())
        for module in ("design_kernel.py", "transcription.py"):
            digest.update(Path(__file__).with_name(module).read_bytes())
        return f"dk_{digest.hexdigest()[:16]}"

    def functions(self, part: str | None = None) -> list[ca.Function]:
        """The kernel's CasADi functions (:data:`KERNEL_FUNCTIONS`, module docstring): those of
        ``part`` (:data:`KERNEL_PARTS`), or all."""
        aug, n = self.augmented, self.n_states
        np_ = aug.symbolic.p.numel()
        x = ca.SX.sym("x", n)
        q = ca.SX.sym("q", self.n_parameters)
        road = ca.SX.sym("road", 6)
        p, h, dv_smooth = q[:np_], q[np_], q[np_ + 1]
        stepped = aug.rk4_step(x, road, p, h, dv_smooth)
        reduced, symbols, parametric = ca.extract_parametric(stepped, q, {"prefix": "d_"})
        d = ca.veccat(*symbols) if symbols else ca.SX(0, 1)
        derived = ca.veccat(*parametric) if parametric else ca.SX(0, 1)
        nz = q.numel() + d.numel()
        z = ca.vertcat(x, q, d)

        def named(name: str) -> str:
            return f"{self.prefix}_{name}"

        dq, dq2 = ca.SX.sym("dq", q.numel()), ca.SX.sym("dq2", q.numel())
        dd = ca.jtimes(derived, q, dq)
        out = [
            ca.Function(named("derived"), [q], [derived], ["q"], ["d"]),
            ca.Function(named("derived_first"), [q, dq], [dd], ["q", "dq"], ["dd"]),
            ca.Function(named("step"), [x, q, d, road], [reduced], ["x", "q", "d", "road"], ["x_next"]),
        ]
        for b in FIRST_ORDER_BLOCKS:
            S, DZ = ca.SX.sym("S", n, b), ca.SX.sym("DZ", nz, b)
            directions = ca.vertcat(S, DZ)
            s_next = [ca.jtimes(reduced, z, directions[:, j]) for j in range(b)]
            out.append(
                ca.Function(
                    named(f"first{b}"),
                    [x, q, d, road, ca.vec(S), ca.vec(DZ)],
                    [ca.vertcat(reduced, *s_next)],
                    ["x", "q", "d", "road", "S", "DZ"],
                    ["next"],
                    {"cse": True},
                )
            )
        if part == "first":
            return out
        second = [
            ca.Function(named("derived_second"), [q, dq, dq2], [ca.jtimes(dd, q, dq2)], ["q", "dq", "dq2"], ["ddd"])
        ]
        for m in SECOND_ORDER_DIRECTIONS:
            pairs = _pairs(m)
            S, DZ = ca.SX.sym("S", n, m), ca.SX.sym("DZ", nz, m)
            W, DDD = ca.SX.sym("W", n, len(pairs)), ca.SX.sym("DDD", d.numel(), len(pairs))
            directions = ca.vertcat(S, DZ)
            s_next = [ca.jtimes(reduced, z, directions[:, j]) for j in range(m)]
            zero_q = ca.SX.zeros(q.numel())
            w_next = [
                ca.jtimes(reduced, z, ca.vertcat(W[:, k], zero_q, DDD[:, k]))
                + ca.jtimes(s_next[j], z, directions[:, i])
                for k, (i, j) in enumerate(pairs)
            ]
            second.append(
                ca.Function(
                    named(f"second{m}"),
                    [x, q, d, road, ca.vec(S), ca.vec(DZ), ca.vec(W), ca.vec(DDD)],
                    [ca.vertcat(reduced, *s_next, *w_next)],
                    ["x", "q", "d", "road", "S", "DZ", "W", "DDD"],
                    ["next"],
                    {"cse": True},
                )
            )
        return second if part == "second" else out + second

    def library(self, part: str) -> Path:
        """The functions of ``part`` (:data:`KERNEL_PARTS`) compiled into a shared library in the
        cache (built when missing, in concurrent translation units: :mod:`.c_units`). Raises
        :class:`KernelUnavailable` where it cannot be built."""
        try:
            name = f"{self.prefix}_{part}"
            return cached_library(cache_directory() / f"{name}.so", name, lambda: self.functions(part))
        except LibraryBuildError as err:
            raise KernelUnavailable(str(err)) from err

    def core(self, second_order: bool = True) -> _core.DesignKernel:
        """The core's loop over the kernel: built into the extension for the built-in models
        (``generate_builtin_kernels.py``), else compiled once into the cache (:meth:`library`),
        its second-order part only when ``second_order``."""
        from .. import _core

        if self.prefix in _core.DesignKernel.builtin_names():
            return _core.DesignKernel.builtin(self.prefix)
        parts = KERNEL_PARTS if second_order else KERNEL_PARTS[:1]
        return _core.DesignKernel([str(self.library(part)) for part in parts], self.prefix)
