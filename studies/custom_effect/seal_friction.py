"""A user's own effect: seal friction that falls as the damper warms up.

Physics: the rod seal and the piston band of a damper rub with a Coulomb force that is largest
cold and falls as the elastomer softens and the oil thins; an exponential in the damper
temperature, ``F_c(T) = F_c_cold * exp(-(T - T_cold) / T_fric)``, is a simple fit of such
measurements (Dixon, The Shock Absorber Handbook, 2nd ed. (2007), ch. 4: seal friction; ch. 9:
temperature). The force is ``F_c(T) tanh(dv / v_fric)``, added to the damper force, so its work is
damper heat that warms the damper and lowers the friction in turn.

It reads the damper temperature ``T_sh``, a state of the shipped ``damper_temperature``
effect, so a model must list both. ``F_c_cold = 0`` removes the effect exactly.
"""

from __future__ import annotations

import casadi as ca
from shockheat.errors import InputError
from shockheat.model import Effect, ModelContext, Quantity, register_effect


@register_effect
class WarmingSealFriction(Effect):
    """Seal friction ``F_c_cold exp(-(T_sh - T_cold)/T_fric) tanh(dv/v_fric)`` [N] on F_sh."""

    name = "warming_seal_friction"
    requires = ("damper_temperature",)
    parameters = (
        Quantity("F_c_cold", "N", "seal friction force at T_cold", 60.0, 0.0, 500.0, off=0.0),
        Quantity("T_cold", "K", "temperature at which the friction is F_c_cold", 293.15, 200.0, 400.0),
        Quantity("T_fric", "K", "temperature scale of the friction's fall", 25.0, 1.0, 500.0),
        Quantity("v_fric", "m/s", "velocity scale of the friction's tanh regularisation", 0.01, 1e-5, 1.0),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        if "T_sh" not in ctx.x:
            raise InputError("warming_seal_friction reads T_sh: add the damper_temperature effect", key=self.name)
        p, T = ctx.p, ctx.x["T_sh"]
        level = p["F_c_cold"] * ca.exp(-(T - p["T_cold"]) / p["T_fric"])
        friction = level * ca.tanh(ctx.kinematics["dv"] / p["v_fric"])
        ctx.forces["F_sh"] = ctx.forces["F_sh"] + friction
        ctx.outputs["F_seal"] = (friction, "N")
        ctx.outputs["F_seal_level"] = (level, "N")
