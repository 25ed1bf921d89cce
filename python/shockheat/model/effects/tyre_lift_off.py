"""Tyre lift-off: the tyre can push the wheel up but never pull it down."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect
from .smoothing import excess_over_smooth_max


@register_effect
class TyreLiftOff(Effect):
    """No tensile tyre contact force: the contact force ``N = W - F_t`` (``W = (m1 + m2) g`` the
    static load, ``F_t`` the dynamic tyre force of eqs. 4-5, positive when the tyre unloads)
    becomes ``N* = smax(N, 0)`` (:func:`~shockheat.model.effects.smoothing.smooth_max`) of width ``F_lift_width`` [N], i.e.
    ``F_t -> F_t + lift_off * (N - N*)``.

    Physics: a tyre is a unilateral contact; when the wheel hops so far that the static
    compression is spent, the road carries no force and the wheel flies (Gillespie, Fundamentals
    of Vehicle Dynamics (1992), ch. 5, wheel hop; Pacejka, Tire and Vehicle Dynamics, 3rd ed.
    (2012), ch. 1 and 9, vertical tyre force). The base cubic of eq. 4 would instead pull the
    wheel down with a tensile force. ``smax`` is a hyperbola (always ``N* > 0``, and
    ``N* - N < F_lift_width**2 / (4N)`` for N > 0: 1e-4 N at the static load with 1 N width),
    so the right-hand side stays smooth; the rest point moves by that excess, and the rest-point
    solver finds it. ``lift_off`` [-] weighs the law: 1 on, 0 the base model exactly.

    The correction force does work on the tyre deflection D that the tyre's elastic energy of
    the base law does not hold: the state ``W_lift`` [J] integrates ``(F_t* - F_t) dD/dt`` and
    enters the stored energy, so the balance ``W_road = A + A_other + E - E(0)`` still closes
    (the correction is a function of D alone when no velocity-dependent tyre force precedes it,
    and then ``W_lift`` is a potential: it returns to 0 when D does).

    Scope: the law clips the *force*, whatever the tyre element. With eq. 4 read from the
    equilibrium the base force grows without bound as the wheel rises, and the clip is the whole
    lift-off; the cubic read from the free radius is tensile only by at most ``c3^2/(4 c4)``
    (12.5 N with Table 1) for small negative compressions and turns compressive again beyond
    ``c3/c4`` of clearance (10 mm), a branch of the cubic outside its data this force clip does
    not remove.

    Signature in the residual views: with the base law, the residual of a1 and the tyre force
    spikes in the windows where ``F_t`` would exceed ``W`` (the measured contact force clips at
    zero, the model's goes negative); wheel-hop band energy; bins of tyre deflection D beyond
    the static compression show a residual, smaller D none.
    """

    name = "tyre_lift_off"
    parameters = (
        Quantity("lift_off", "-", "weight of the lift-off law (1 on, 0 tensile base law)", 1.0, 0.0, 1.0, off=0.0),
        Quantity("F_lift_width", "N", "force width over which lift-off is rounded", 1.0, 1e-3, 100.0),
    )
    states = (Quantity("W_lift", "J", "work of the lift-off correction on the tyre deflection", 0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        p = ctx.p
        load = (p["m1"] + p["m2"]) * p["g"]
        contact = load - ctx.forces["F_t"]
        correction = p["lift_off"] * excess_over_smooth_max(contact, p["F_lift_width"])
        ctx.forces["F_t"] = ctx.forces["F_t"] + correction
        ctx.outputs["F_lift"] = (correction, "N")
        ctx.outputs["F_contact"] = (load - ctx.forces["F_t"], "N")
        ctx.stored_energy.append(ctx.x["W_lift"])

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        correction = ctx.outputs["F_lift"][0]
        return {"W_lift": correction * ctx.kinematics["D_dot"]}
