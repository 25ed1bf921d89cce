"""Decision variables of damper design: coefficients of the Demić–Belingardi law with bounds.

The law (eq. 3 of M. Demić, Đ. Diligenski, M. Milovanović, Journal of Applied Engineering
Science, Vol. 11, No. 1, article 246; G. Belingardi, M. Demić (2009)) is
``F_sh = {k1 + k23 w + k4 w|w|} {k5 + k6 tanh(dz / (3 σdz))}`` with ``w`` the relative velocity in
the parameter set's velocity unit. A design variable is given in SI (``k_rebound`` and
``k_compression`` in N·s/m, ``k4`` in N·s²/m²) and converted to the model's unit here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class DesignVariable:
    """One damper coefficient the optimiser chooses.

    ``name``: the model parameter (``k_rebound``, ``k_compression`` or ``k4``); ``lower``,
    ``upper``: physical bounds in SI (``unit``); ``scale``: the SI value that maps to 1 for the
    solver; ``velocity_power``: the power of the damper's velocity in the term (1 for the slopes,
    2 for ``k4``), which converts SI to the model's velocity unit; ``group``: variables of one
    group (e.g. the rebound slopes of a piecewise characteristic) share a value on the coarse
    grid that seeds a second start (default: the variable alone).
    """

    name: str
    unit: str
    lower: float
    upper: float
    scale: float
    velocity_power: int
    group: str = ""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lower) and math.isfinite(self.upper) and self.lower < self.upper):
            raise InputError(f"bounds of {self.name} must be finite with lower < upper", key=self.name)
        if not (math.isfinite(self.scale) and self.scale > 0):
            raise InputError(f"scale of {self.name} must be > 0", key=self.name)

    def to_model(self, value_si: float, v_scale: float) -> float:
        """The model parameter's value for ``value_si`` [SI] when velocities are read in ``1/v_scale`` m/s."""
        return value_si / v_scale**self.velocity_power

    def to_si(self, value_model: float, v_scale: float) -> float:
        """Inverse of :meth:`to_model`."""
        return value_model * v_scale**self.velocity_power


#: The variables a design may choose, with the bounds of a passenger-car damper: linear slopes
#: from a nearly open valve (200 N·s/m) to a nearly locked one (20 kN·s/m), and a quadratic term
#: up to 20 kN·s²/m² (the same force as the largest slope at 1 m/s).
STANDARD_VARIABLES: dict[str, DesignVariable] = {
    "k_rebound": DesignVariable("k_rebound", "N*s/m", 200.0, 20_000.0, 1_000.0, 1),
    "k_compression": DesignVariable("k_compression", "N*s/m", 200.0, 20_000.0, 1_000.0, 1),
    "k4": DesignVariable("k4", "N*s^2/m^2", 0.0, 20_000.0, 1_000.0, 2),
}


def design_variables(spec: tuple[str | DesignVariable, ...]) -> tuple[DesignVariable, ...]:
    """Resolve variable names to :data:`STANDARD_VARIABLES` and check the set (that each names a
    parameter of the design's model is checked by the design).

    ``k1`` (a force at rest) is not offered: it moves the static rest point, so the initial
    state would depend on the decision.
    """
    resolved = []
    for item in spec:
        if isinstance(item, DesignVariable):
            resolved.append(item)
        elif item in STANDARD_VARIABLES:
            resolved.append(STANDARD_VARIABLES[item])
        else:
            raise InputError(
                f"unknown design variable {item!r}; choose from {sorted(STANDARD_VARIABLES)}", key=str(item)
            )
    names = [v.name for v in resolved]
    if len(set(names)) != len(names):
        raise InputError(f"design variables named twice: {names}", key="variables")
    return tuple(resolved)


def grid_points(variables: Sequence[DesignVariable], points_per_group: int) -> np.ndarray:
    """Every point [SI] (a column per point) of a grid log-spaced over the bounds: the variables of
    one group share the grid's value (from a zero lower bound, the grid starts at 1 % of the upper)."""
    groups = list(dict.fromkeys(v.group or v.name for v in variables))
    member = [groups.index(v.group or v.name) for v in variables]
    axes = []
    for g in range(len(groups)):
        lo = max(v.lower for v, m in zip(variables, member) if m == g)
        hi = min(v.upper for v, m in zip(variables, member) if m == g)
        axes.append(np.geomspace(lo if lo > 0 else hi / 100, hi, points_per_group))
    grid: np.ndarray = np.array(np.meshgrid(*axes, indexing="ij")).reshape(len(axes), -1)[member, :]
    return grid
