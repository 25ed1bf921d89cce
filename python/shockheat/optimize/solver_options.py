"""IPOPT's options for the damper-design NLPs: which Hessian, and from which record length the
casadi engine compiles the NLP's functions to C (:mod:`.compiled_nlp`).

The NLP is a single-shooting rollout of thousands of RK4 steps (:mod:`.transcription`); what an
IPOPT iteration costs is the sweeps through it. On the kernel engine (:mod:`.engines`) one
rollout of the design kernel with second-order forward sensitivities gives the squares'
Jacobian and Hessian at a point, and trial points take a rollout of the states alone. On the
casadi engine the gradient and the Jacobian are one adjoint sweep (CasADi's AD), the exact
Hessian of the Lagrangian one forward sweep of first and second-order sensitivities
(:mod:`.lagrangian_hessian`), run in CasADi's virtual machine unless the functions are compiled
(with the system C compiler, the one that builds run-time models too).

IPOPT's own options stay at their defaults but for the Hessian. Measured on the two slopes of
eq. 3 (iterations on records of 1.28, 2.56, 5.12 and 10.24 s): the defaults 9, 10, 11, 15;
``mu_init`` 1e-4 12, 15, 15, 7 (and on the 1.28 s and 10.24 s records other local optima);
``mu_init`` 1e-2 16, 11, 13, 9; ``mu_strategy`` ``adaptive`` 10 on the 10.24 s record, at another
local optimum too (0.006 % less heat, k_rebound 4308 N*s/m against 5329).
"""

from __future__ import annotations

from typing import Any

__all__ = ["ENGINES", "EXACT_HESSIAN_DECISIONS", "HESSIANS", "JIT_STEPS", "hessian_method", "ipopt_options"]

#: Most decisions for which ``hessian="auto"`` takes the exact Hessian (m(m + 1)/2 second-order
#: sensitivities through the rollout for m decisions), beyond which IPOPT's limited-memory update:
#: with the 2 slopes of eq. 3 exact second derivatives are cheap (limited-memory BFGS had not
#: converged after 200 iterations on a prototype); with the 8 of the piecewise characteristic one
#: exact Hessian by CasADi's AD cost 6x the gradient and Jacobian (10.24 s record) and limited-memory BFGS reached
#: the same optimum in 49 iterations (exact: 13) in 0.64 of the time.
EXACT_HESSIAN_DECISIONS = 3
HESSIANS = ("auto", "exact", "limited-memory")
#: What evaluates the design NLP (:class:`~.problem.DamperDesign`'s ``engine``).
ENGINES = ("kernel", "casadi")
#: RK4 steps of the rollout from which ``jit=None`` compiles the casadi engine's NLP functions to C (the system
#: C compiler, once per problem shape: :mod:`.compiled_nlp`) instead of running them in CasADi's
#: virtual machine. Measured on the two slopes of eq. 3 (wall time of the whole solve): 1280
#: steps 1.5 s uncompiled, 2.5 s compiled the first time, 0.27 s with the library cached; 2560
#: steps 2.4 s, 2.1 s and 0.45 s; so a first solve gains from compiling from about 2500 steps on.
JIT_STEPS = 2500


def hessian_method(choice: str, n_decisions: int) -> str:
    """``"exact"`` or ``"limited-memory"``: ``choice`` itself, or for ``"auto"`` exact up to
    :data:`EXACT_HESSIAN_DECISIONS` decisions."""
    if choice != "auto":
        return choice
    return "exact" if n_decisions <= EXACT_HESSIAN_DECISIONS else "limited-memory"


def ipopt_options(max_iterations: int, tolerance: float, exact_hessian: bool) -> dict[str, Any]:
    """The options of ``casadi.nlpsol(..., "ipopt", ...)``: silent, ``max_iter``, ``tol`` (of the
    scaled problem) and the Hessian."""
    return {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.max_iter": max_iterations,
        "ipopt.tol": tolerance,
        "ipopt.hessian_approximation": "exact" if exact_hessian else "limited-memory",
    }
