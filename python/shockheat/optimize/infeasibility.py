"""What a design says when its limits cannot be met: the least value of a limit within the
bounds alone, and whether the limits are out of reach each or only together."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Protocol

import casadi as ca
import numpy as np

from .compiled_nlp import CompiledNlp
from .limits import CONSTRAINT_UNITS, DesignLimits
from .nlp import Nlp, least_problem
from .result import InfeasibleDesignError, describe_point
from .variables import DesignVariable

__all__ = [
    "FEASIBILITY_TOLERANCE",
    "LEAST_STARTS",
    "check_reachable",
    "least_value",
    "raise_infeasible",
    "worst_violation",
]

#: Relative violation of a limit above which a solver's point counts as infeasible.
FEASIBILITY_TOLERANCE = 1e-6
#: Starts of the search for the least value of a limit that cannot be met.
LEAST_STARTS = 3

Grid = list[tuple[np.ndarray, dict[str, float]]]


class DamperDesign(Protocol):
    """What this module asks of a design (:class:`~.problem.DamperDesign`)."""

    @property
    def limits(self) -> DesignLimits: ...
    @property
    def design_variables(self) -> tuple[DesignVariable, ...]: ...
    @property
    def nlp(self) -> Nlp: ...
    def solver(
        self, name: str, build: Callable[[Nlp], Mapping[str, ca.MX]], functions: tuple[ca.Function, ...] = ()
    ) -> CompiledNlp: ...
    def values_at(self, theta: np.ndarray) -> dict[str, float]: ...


def worst_violation(design: DamperDesign, values: dict[str, float]) -> str | None:
    """The limit of ``design`` that ``values`` exceed most (relatively), if any is exceeded beyond
    :data:`FEASIBILITY_TOLERANCE`."""
    worst, name = FEASIBILITY_TOLERANCE, None
    for key, limit in design.limits.active().items():
        excess = values[key] / limit - 1.0
        if excess > worst:
            worst, name = excess, key
    return name


def least_value(design: DamperDesign, key: str, grid: Grid) -> tuple[float, np.ndarray]:
    """Least value of the metric ``key`` (its unit) within the bounds alone, and where (scaled).

    The metric is not convex in the slopes either: IPOPT starts from the :data:`LEAST_STARTS`
    points of ``grid`` (scaled points and their metrics) where it is least, and the best of those
    local minima is taken.
    """
    nlp = design.nlp
    limit = design.limits.active()[key]
    solver = design.solver("least_" + key, lambda n: least_problem(n, key)).solver
    lbx, ubx = np.append(nlp.lower, 0.0), np.append(nlp.upper, np.inf)
    parameters = np.concatenate([[limit**-2], nlp.record_values])
    best, where = math.inf, nlp.theta0
    for theta, values in sorted(grid, key=lambda item: item[1][key])[:LEAST_STARTS]:
        x0 = np.append(theta, (values[key] / limit) ** 2)  # the level: where the start is
        x = np.asarray(solver(x0=x0, p=parameters, lbx=lbx, ubx=ubx, ubg=0)["x"], dtype=float).ravel()
        x = np.clip(x, lbx, ubx)  # onto the bounds: IPOPT relaxes them by 1e-8
        value = design.values_at(x[:-1])[key]
        if value < best:
            best, where = value, x[:-1]
    return best, where


def check_reachable(design: DamperDesign, grid: Grid) -> None:
    """No point of ``grid`` is feasible: for the limit the grid misses most, find its least value
    and raise :class:`InfeasibleDesignError` when it is out of reach."""
    limits = design.limits.active()
    key = max(limits, key=lambda k: min(v[k] for _, v in grid) / limits[k])
    best, at = least_value(design, key, grid)
    if best > limits[key] * (1 + FEASIBILITY_TOLERANCE):
        raise InfeasibleDesignError.unreachable(key, limits[key], best, design.design_variables, at)


def raise_infeasible(design: DamperDesign, key: str, start: np.ndarray, grid: Grid) -> None:
    """The solver ended outside ``key``'s limit (from ``start``, scaled): say whether the limit is
    reachable at all, or only apart from the others."""
    best, at = least_value(design, key, [(start, design.values_at(start)), *grid])
    limit, unit = design.limits.active()[key], CONSTRAINT_UNITS[key]
    if best > limit * (1 + FEASIBILITY_TOLERANCE):
        raise InfeasibleDesignError.unreachable(key, limit, best, design.design_variables, at)
    others = ", ".join(k for k in design.limits.active() if k != key)
    where = describe_point(design.design_variables, at)
    message = f"{key} <= {limit:.4g} {unit} is reachable alone (best {best:.4g} {unit} at {where})"
    raise InfeasibleDesignError(
        f"the limits cannot be met together: {message} but not together with {others}", key=key, best=best
    )
