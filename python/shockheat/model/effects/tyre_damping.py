"""Viscous damping of the tyre carcass."""

from __future__ import annotations

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class TyreDamping(Effect):
    """Viscous damping of the tyre carcass, ``c_t * dD/dt`` added to F_t (c_t [N s/m]).

    Its power ``c_t * D_dot**2`` [W] is dissipated in the tyre, not the damper: it goes to the
    quadrature ``A_other`` so that the energy balance closes.
    """

    name = "tyre_damping"
    stage = "tyre"
    # Bounds: the carcass damping of a car tyre is 50-500 N*s/m; >= 0 (it dissipates), up to
    # 2000 N*s/m.
    parameters = (Quantity("c_t", "N*s/m", "tyre damping coefficient", 100.0, 0.0, 2000.0, off=0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        D_dot = ctx.kinematics["D_dot"]
        ctx.forces["F_t"] = ctx.forces["F_t"] + ctx.p["c_t"] * D_dot
        ctx.other_dissipation.append(ctx.p["c_t"] * D_dot**2)
