"""Coulomb friction of the damper's seals and guide."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class CoulombFriction(Effect):
    """Seal and guide friction of the damper, ``F = F_c * tanh(dv / v_eps)`` added to F_sh.

    The tanh regularisation (``v_eps`` [m/s]) keeps the right-hand side smooth; it is a kink-like
    transition, not a discontinuity, so no restart is needed. Its work is damper heat.
    """

    name = "coulomb_friction"
    # Bounds: seal and guide friction of a car damper is 20-100 N, of a truck damper up to a few
    # hundred N (>= 0: friction opposes motion); v_eps from 10 um/s to 1 m/s (beyond it the
    # "friction" is a viscous damper).
    parameters = (
        Quantity("F_c", "N", "Coulomb friction force of the damper seals", 30.0, 0.0, 500.0, off=0.0),
        Quantity("v_eps", "m/s", "velocity scale of the friction regularisation", 0.01, 1e-5, 1.0),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        dv = ctx.kinematics["dv"]
        friction = ctx.p["F_c"] * ca.tanh(dv / ctx.p["v_eps"])
        ctx.forces["F_sh"] = ctx.forces["F_sh"] + friction
        ctx.outputs["F_friction"] = (friction, "N")
