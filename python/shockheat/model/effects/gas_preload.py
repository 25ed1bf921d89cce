"""The gas spring of a monotube damper: a preload force plus a stiffness in the deflection."""

from __future__ import annotations

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class GasPreload(Effect):
    """Gas force of a monotube damper, ``F_gas = F_gas0 - k_gas * dz`` pushing the rod out.

    Physics: the floating piston's gas chamber (pressure ``p0``, 10-30 bar) acts on the rod area
    ``A_rod``, so the damper extends with ``F_gas0 = p0 * A_rod`` [N] at the static deflection
    (100-400 N for passenger cars); compressing the damper by ``-dz`` displaces
    ``A_rod * (-dz)`` of gas volume, a nearly linear stiffness ``k_gas = gamma p0 A_rod^2 / V_gas``
    [N/m] (a few kN/m) at small strokes. Source: Dixon, The Shock Absorber Handbook, 2nd ed.
    (2007), ch. 5 (gas pressure, rod force). The force pushes the sprung mass up and the wheel
    down, so it adds ``-F_gas`` to the spring force ``F_s`` (extension positive): it is
    conservative, not damper heat, and stores ``F_gas0*(-dz) + k_gas dz^2/2`` [J] in the balance.

    The rest point moves: the preload lifts the body by about ``F_gas0 / c1`` and the rest-point
    solver finds it (the positions at rest are not those of the base model).

    Signature in the residual views: a constant offset of the damper force at dv = 0 and a
    force-deflection slope (an upward tilt of the force-deflection loop), the same in rebound and
    compression; a dv × dz bin map whose mean residual changes with dz and not with dv; a shift
    of the static deflection.
    """

    name = "gas_preload"
    parameters = (
        Quantity("F_gas0", "N", "gas force on the rod at dz = 0 (p0 * A_rod)", 200.0, 0.0, 2000.0, off=0.0),
        Quantity("k_gas", "N/m", "gas spring stiffness in the deflection", 3000.0, 0.0, 50000.0, off=0.0),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        dz = ctx.kinematics["dz"]
        gas = ctx.p["F_gas0"] - ctx.p["k_gas"] * dz
        ctx.forces["F_s"] = ctx.forces["F_s"] - gas
        ctx.outputs["F_gas"] = (gas, "N")
        ctx.stored_energy.append(-ctx.p["F_gas0"] * dz + ctx.p["k_gas"] * dz**2 / 2)
