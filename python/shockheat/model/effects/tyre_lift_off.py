"""Tyre lift-off: the tyre can push the wheel up but never pull it down."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from ..smoothing import excess_over_smooth_max
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class TyreLiftOff(Effect):
    """No tensile tyre contact force, and none once the wheel has left the road.

    Two steps, each weighed by ``lift_off`` [-] (1 on, 0 the base model exactly):

    1. where the tyre element has a separation point of its own
       (:meth:`~shockheat.model.Element.lift_off_correction`: the free-radius cubic, clipped at
       the free radius), its elastic force is replaced by that law;
    2. the contact force ``N = W - F_t`` (``W = (m1 + m2) g`` the static load, ``F_t`` the dynamic
       tyre force of eqs. 4-5 with what earlier effects added, positive when the tyre unloads)
       becomes ``N* = smax(N, 0)`` (:func:`~shockheat.model.smoothing.smooth_max`) of width
       ``F_lift_width`` [N], i.e. ``F_t -> F_t + (N - N*)``.

    Physics: a tyre is a unilateral contact; when the wheel hops so far that the static
    compression is spent, the road carries no force and the wheel flies (Gillespie, Fundamentals
    of Vehicle Dynamics (1992), ch. 5, wheel hop; Pacejka, Tire and Vehicle Dynamics, 3rd ed.
    (2012), ch. 1 and 9, vertical tyre force). The base laws instead act on a lifted wheel: eq. 4
    read from the equilibrium pulls it down with a force that grows without bound (step 2 is the
    whole lift-off); the cubic read from the free radius pulls it down by at most
    ``c3^2/(4 c4)`` (12.5 N with Table 1) within ``c3/c4`` (10 mm) of clearance and beyond it
    pushes it away from the road, a branch of the cubic outside its data that step 1 removes.
    Both smoothings are hyperbolas (the compression's of width ``F_lift_width / c3``), so the
    right-hand side stays smooth; the rest point moves by their excess (1e-4 N at the static load
    with 1 N width), and the rest-point solver finds it.

    The correction force does work on the tyre deflection D that the tyre's elastic energy of
    the base law does not hold: the state ``W_lift`` [J] integrates ``(F_t* - F_t) dD/dt`` and
    enters the stored energy, so the balance ``W_road = A + A_other + E - E(0)`` still closes
    (the correction is a function of D alone when no velocity-dependent tyre force precedes it,
    and then ``W_lift`` is a potential: it returns to 0 when D does).

    Signature in the residual views: with the base law, the residual of a1 and the tyre force
    spikes in the windows where the wheel leaves the road (the measured contact force is zero
    there, the model's is not); wheel-hop band energy; bins of tyre deflection D beyond the
    static compression show a residual, smaller D none.
    """

    name = "tyre_lift_off"
    stage = "contact"
    parameters = (
        Quantity("lift_off", "-", "weight of the lift-off law (1 on, 0 tensile base law)", 1.0, 0.0, 1.0, off=0.0),
        Quantity("F_lift_width", "N", "force width over which lift-off is rounded", 1.0, 1e-3, 100.0),
    )
    states = (Quantity("W_lift", "J", "work of the lift-off correction on the tyre deflection", 0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        p = ctx.p
        before = ctx.forces["F_t"]
        tyre = ctx.elements.get("tyre")
        elastic = None
        if tyre is not None and ctx.element_context is not None:
            elastic = tyre.lift_off_correction(ctx.element_context, p["F_lift_width"])
        # the correction summed from its parts, not as a difference of tyre forces
        correction = ca.SX(0) if elastic is None else p["lift_off"] * elastic
        load = (p["m1"] + p["m2"]) * p["g"]
        correction += p["lift_off"] * excess_over_smooth_max(load - (before + correction), p["F_lift_width"])
        F_t = before + correction
        ctx.forces["F_t"] = F_t
        ctx.outputs["F_lift"] = (correction, "N")
        ctx.outputs["F_contact"] = (load - F_t, "N")
        ctx.stored_energy.append(ctx.x["W_lift"])

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        correction = ctx.outputs["F_lift"][0]
        return {"W_lift": correction * ctx.kinematics["D_dot"]}
