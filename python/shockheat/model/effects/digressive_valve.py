"""Digressive (blow-off) valve: the damping slope drops above a knee velocity, per branch."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from ..smoothing import smooth_max
from .base import Effect, ModelContext
from .registry import register_effect


def knee_factor(speed: ca.SX, ratio: ca.SX, v_knee: ca.SX, width: ca.SX) -> ca.SX:
    """``ratio + (1 - ratio) v_knee / smax(speed, v_knee)`` [-] for ``speed = |dv|`` [m/s].

    Below the knee it is 1; above it, times a force ``c*speed`` linear in the speed it gives
    ``c*(v_knee + ratio*(speed - v_knee))``: the slope drops to ``ratio`` times the low-speed one.
    ``smax`` is :func:`~shockheat.model.smoothing.smooth_max` of width ``width`` [m/s].
    """
    return ratio + (1 - ratio) * v_knee / smooth_max(speed, v_knee, width)


@register_effect
class DigressiveValve(Effect):
    """Blow-off knee of the damper valves: ``F_sh *= knee_factor(|dv|)`` with the rebound knee
    for dv > 0 and the compression knee for dv <= 0.

    Physics: the shim stacks of a damper piston open against their preload at a knee (blow-off)
    velocity ``v_knee`` (typically 0.05-0.3 m/s); above it the flow area grows with pressure and
    the force-velocity curve turns digressive, its slope falling to a fraction ``ratio`` of the
    low-speed slope (0.2-0.5). Sources: Dixon, The Shock Absorber Handbook, 2nd ed. (2007),
    ch. 7-8 (valve characteristics, blow-off); Duym, Simulation tools, modelling and
    identification for an automotive shock absorber, Vehicle System Dynamics 33 (2000). The
    factor multiplies the whole damper force (the base law and the effects before this one), so
    on a linear law it is exactly the two-slope curve; on the Demić–Belingardi law it bends the
    curve by the same factor. ``ratio = 1`` in a branch removes that branch's knee exactly.
    The work stays damper heat (the factor is positive: the force keeps its sign).

    Signature in the residual views: a residual that grows with |dv| above the knee and keeps
    the sign of dv (the model too stiff at high speed), zero in the low-speed dv bins; a
    force-velocity loop whose measured envelope bends over at ±v_knee; strongest on rough road
    windows and in the wheel-hop band, where the damper speeds are highest.
    """

    name = "digressive_valve"
    stage = "valve_law"
    parameters = (
        Quantity("ratio_rebound", "-", "rebound slope above the knee / below it", 0.35, 0.01, 1.0, off=1.0),
        Quantity("v_knee_rebound", "m/s", "rebound blow-off knee velocity", 0.15, 0.005, 2.0),
        Quantity("ratio_compression", "-", "compression slope above the knee / below it", 0.35, 0.01, 1.0, off=1.0),
        Quantity("v_knee_compression", "m/s", "compression blow-off knee velocity", 0.15, 0.005, 2.0),
        Quantity("knee_width", "m/s", "velocity width over which the knee is rounded", 0.01, 1e-4, 0.5),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        p, dv = ctx.p, ctx.kinematics["dv"]
        speed = ca.fabs(dv)
        rebound = knee_factor(speed, p["ratio_rebound"], p["v_knee_rebound"], p["knee_width"])
        compression = knee_factor(speed, p["ratio_compression"], p["v_knee_compression"], p["knee_width"])
        factor = ca.if_else(dv > 0, rebound, compression)
        ctx.forces["F_sh"] = ctx.forces["F_sh"] * factor
        ctx.outputs["digressive_factor"] = (factor, "-")
