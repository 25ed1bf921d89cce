"""Rebound/compression asymmetry given to a damper law that has none."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class DamperAsymmetry(Effect):
    """Compression force scaled by ``compression_ratio``:
    ``F_sh *= (1 + a)/2 + (1 - a)/2 * tanh(dv / v_asym)`` with ``a = compression_ratio``.

    Physics: passenger-car dampers are built softer in compression than in rebound (the bump
    must not be passed to the body, the rebound must hold the wheel): compression/rebound force
    ratios of 1/4 to 1/2 at equal speed are usual. Sources: Dixon, The Shock Absorber Handbook,
    2nd ed. (2007), ch. 1 and 4 (the rebound:compression ratio); Gillespie, Fundamentals of
    Vehicle Dynamics (1992), ch. 5 (ride: damping). For a set whose law is symmetric, this adds
    the asymmetry; on an asymmetric law it scales the compression branch further.
    The tanh of width ``v_asym`` [m/s] joins the branches smoothly, so a law with a force at rest
    has no jump; for ``|dv| >> v_asym`` the factor is 1 in rebound and ``a`` in compression.
    ``a = 1`` is the base law exactly; the factor is positive, so the work stays damper heat.
    The default ``a = 0.5`` (a rebound/compression ratio of 2 on a symmetric law) is inside
    that realistic range.

    Identifiability: on a law whose velocity factor is one linear slope per branch (the
    consistent sets: ``k1 = k4 = 0``), ``a`` times the compression force is the law with the
    compression slope ``a k_compression``, up to the tanh's blend within a few ``v_asym`` of
    rest: with ``k_compression`` fitted, no record of any size can tell the effect from a
    different slope, and "no missing effect" is the right answer. It shows where the law's
    force is not one slope per branch, and the effect scales all of it in compression: a
    quadratic term ``k4`` (a progressive orifice law), a force at rest ``k1``, or the effects
    listed before it (a friction, a blow-off knee).

    Signature in the residual views: a residual of one sign-pattern in compression only
    (dv < 0 bins), proportional to the force there; force-velocity loops whose compression half
    is steeper or flatter than the model's while the rebound half agrees; a bias in a2 over
    rough windows (the mean damper force no longer vanishes).
    """

    name = "damper_asymmetry"
    stage = "valve_law"
    parameters = (
        Quantity("compression_ratio", "-", "compression force / rebound force at equal speed", 0.5, 0.05, 2.0, off=1.0),
        Quantity("v_asym", "m/s", "velocity width of the rebound/compression transition", 0.005, 1e-5, 0.5),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        a, dv = ctx.p["compression_ratio"], ctx.kinematics["dv"]
        factor = (1 + a) / 2 + (1 - a) / 2 * ca.tanh(dv / ctx.p["v_asym"])
        ctx.forces["F_sh"] = ctx.forces["F_sh"] * factor
        ctx.outputs["asymmetry_factor"] = (factor, "-")
