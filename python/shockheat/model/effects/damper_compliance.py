"""Damper compliance: the series stiffness of the mounts and the oil, a state with lag."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from ..smoothing import smooth_max
from .base import Effect, ModelContext
from .registry import register_effect

#: Half width [m/s] of the velocity interval over which the law's tangent damping is taken as a
#: secant: small against the stroke speeds (0.1-1 m/s), large against the rounding of a kink.
SECANT_HALF_WIDTH = 0.005


@register_effect
class DamperCompliance(Effect):
    """The damper force passes through a series spring of compliance ``C_mount = 1/k`` [m/N]:
    the transmitted force ``F_mount`` [N] is a state, and ``F_sh`` becomes ``F_mount``.

    Physics: rubber top mounts, bushings and the compressibility of the oil (with any entrained
    gas) put a spring in series with the valves; the damper then lags the stroke: a Maxwell
    element (spring k in series with a dashpot c) transmits ``F = c dv / (1 + j w tau)`` with
    ``tau = c/k``, a phase lag ``atan(w tau)`` growing with frequency and a force-velocity loop
    that opens into a hysteresis loop. Sources: Dixon, The Shock Absorber Handbook, 2nd ed.
    (2007), ch. 4 (hysteresis, compressibility, mount stiffness); Duym, Vehicle System Dynamics
    33 (2000) (oil compressibility in damper models).

    Equations: the mount deflects by ``e = C_mount F_mount``, so the piston sees
    ``dz - e`` and ``dv - de/dt``; with ``F_d(dz, dv)`` the damper force the elements and the
    effects listed before this one give, the series law ``F_mount = F_d(dz - e, dv - de/dt)`` is
    solved for the rate by one Newton step from ``dv`` with the tangent damping
    ``c_d = dF_d/d(dv)``, taken as the central secant over ``dv ± SECANT_HALF_WIDTH`` (5 mm/s):
    where the law's slope jumps (the rebound and compression slopes meet at ``dv = 0``) the
    secant passes from one to the other continuously, so the lag's rate has no jump (a jump
    makes any fixed-step integrator first-order accurate: at 1 ms RK4 steps the truth's channels
    were missed by a fifth of the sensors' noise)::

        C_mount c_eff dF_mount/dt = F_d(dz - C_mount F_mount, dv) - F_mount,
        c_eff = smax(c_d, c_mount_min),

    exact for a linear dashpot (then ``tau = C_mount c``), and the tangent (Maxwell) model of a
    nonlinear law. ``c_mount_min`` [N s/m] keeps ``c_eff`` positive where the law is flat or not
    monotone. List this effect after the damper effects whose force it lags.

    Off value: ``C_mount = 0`` (infinite stiffness) gives ``F_sh = F_d`` and
    ``dF_mount/dt = 0`` exactly (an if-else on ``C_mount > 0``, so the singular ``0/0`` is never
    taken). For small ``C_mount`` the state is stiff, time constant ``C_mount c_eff`` (2 ms at the
    default with 1000 N s/m): CVODES (BDF, Newton with the generated Jacobian) follows it at no
    cost; the fixed-step RK4 needs ``dt < 2.8 C_mount c_eff`` to stay stable.

    Start: ``F_mount(0) = 0``, the rest force of a law without force at rest (as in the
    consistent sets); a law with a force at rest (paper Table 1: ``k1 k5``) starts with a
    transient of time constant ``tau``.

    Energy: ``A = ∫ F_sh dv`` still closes the mechanical balance, and it now includes the
    mount's elastic energy ``E_mount = C_mount F_mount^2 / 2`` (a channel); the damper's heat is
    ``A - E_mount``, equal to A over whole cycles.

    Signature in the residual views: a residual in quadrature with the force (largest where the
    force changes fastest, near dv reversals), growing with frequency: small in the body-mode
    band, large in the wheel-hop band; force-velocity loops whose measured curve is a loop where
    the model's is a line; residual-input cross-correlation peaking at a lag of tau.
    """

    name = "damper_compliance"
    stage = "series"
    parameters = (
        Quantity("C_mount", "m/N", "series compliance of mounts and oil (1/stiffness)", 2e-6, 0.0, 1e-4, off=0.0),
        Quantity("c_mount_min", "N*s/m", "floor of the tangent damping in the lag", 200.0, 1.0, 1e5),
    )
    states = (Quantity("F_mount", "N", "damper force transmitted through the series spring", 0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        p, x = ctx.p, ctx.x
        compliance, transmitted = p["C_mount"], x["F_mount"]
        rigid = ctx.forces["F_sh"]
        deflection, velocity = _stroke_symbols(ctx)
        at_piston = ca.substitute(rigid, deflection, deflection - compliance * transmitted)
        # dF_d/d(dv) as the central secant over ±SECANT_HALF_WIDTH: continuous where the law's slope
        # jumps (the rebound/compression switch at dv = 0), so that the lag's rate has no jump
        shifted = [ca.substitute(rigid, velocity, velocity + h) for h in (SECANT_HALF_WIDTH, -SECANT_HALF_WIDTH)]
        tangent = (shifted[0] - shifted[1]) / (2 * SECANT_HALF_WIDTH)
        c_eff = smooth_max(tangent, p["c_mount_min"], p["c_mount_min"])
        rate = (at_piston - transmitted) / (compliance * c_eff)
        stiff = compliance > 0
        ctx.forces["F_sh"] = ca.if_else(stiff, transmitted, rigid)
        ctx.outputs["F_rigid"] = (rigid, "N")
        ctx.outputs["dF_mount_dt"] = (ca.if_else(stiff, rate, 0), "N/s")
        ctx.outputs["E_mount"] = (compliance * transmitted**2 / 2, "J")

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        return {"F_mount": ctx.outputs["dF_mount_dt"][0]}


def _stroke_symbols(ctx: ModelContext) -> tuple[ca.SX, ca.SX]:
    """The symbols through which the damper force reads its stroke: ``dz`` and ``dv`` when they
    are symbols (a model driven by a measured stroke), else ``z2`` and ``v2`` (the quarter car,
    where ``dz = z2 - z1``: shifting z2 alone moves the piston by ``-e``, and ``d/dv2 = d/d(dv)``)."""
    dz, dv = ctx.kinematics["dz"], ctx.kinematics["dv"]
    if dz.is_symbolic() and dv.is_symbolic():
        return dz, dv
    return ctx.x["z2"], ctx.x["v2"]
