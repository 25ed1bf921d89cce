"""The semi-active damper: damping and yield force set by a valve current, through an actuator lag."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class SemiActiveDamper(Effect):
    """A continuously variable damper: a command current ``I_valve`` [A] adds viscous damping
    and a yield force to the passive law, through the first-order lag of the valve.

    Physics: a continuously damping-controlled (CDC) damper's proportional solenoid valve, or a
    magnetorheological damper's coil, changes the damping with its current. The Bingham reading
    of an MR damper (Spencer, Dyke, Sain, Carlson, "Phenomenological model for magnetorheological
    dampers", J. Eng. Mech. 123(3), 1997, 230-238) makes the viscous coefficient and the yield
    force affine in the effective current and gives the current a first-order filter
    ``du/dt = -eta (u - v)``; the same structure describes a CDC valve (Savaresi, Poussot-Vassal,
    Spelta, Sename, Dugard, *Semi-Active Suspension Control Design for Vehicles*,
    Butterworth-Heinemann 2010, ch. 2, technologies and models: the damper's response to its
    command as a first-order lag of finite bandwidth). Equations::

        tau_valve di_eff/dt = I_valve - i_eff,
        F_valve_force = i⁺ (c_valve dv + F_valve tanh(dv / v_valve)),   i⁺ = max(i_eff, 0),

    added to ``F_sh``; the passive element law is the damper at zero current. The tanh keeps
    the yield force smooth (a kink-like transition over ``v_valve``, no restart needed).

    Passive: ``F_valve_force dv = i⁺ (c_valve dv² + F_valve dv tanh(dv/v_valve)) >= 0`` for
    ``c_valve, F_valve >= 0``: the valve only dissipates; its work is damper heat.

    Input: ``I_valve`` [A], the measured command current (a scenario's ``signals``, or the
    auxiliary channel ``I_valve [A]`` of a measurement file); without a signal it stays at its
    default, a constant nominal current of 0.5 A. The effective current starts at that nominal
    value, so a signal that starts elsewhere gives a transient of a few ``tau_valve``.

    Off values: ``c_valve = F_valve = 0`` remove the current's influence exactly (the base law
    is recovered; ``i_eff`` still follows the command but acts on nothing).

    Signature in the residual views: a model without this effect misses a force
    ``∝ I_valve · sign(dv)`` (and ``∝ I_valve · dv``): the residual of ``F_sh`` depends on the
    auxiliary channel ``I_valve`` signed by dv, and its cross-correlation with the current
    peaks at a lag of ``tau_valve``.
    """

    name = "semi_active_damper"
    stage = "valve_added"
    # Bounds: a CDC or MR car damper spans about 300-5000 N s/m and 0-1500 N of yield force
    # between its softest and hardest current (0-2 A): up to some 2e4 N s/(m A) and 5e3 N/A. A
    # solenoid valve answers in 5-20 ms, an MR coil in 10-50 ms: tau from 1 ms to 0.2 s.
    # v_valve from 0.1 mm/s to 1 m/s (beyond it the "yield" is a viscous term).
    parameters = (
        Quantity(
            "c_valve", "N*s/(m*A)", "viscous damping added per ampere of valve current", 1000.0, 0.0, 2e4, off=0.0
        ),
        Quantity("F_valve", "N/A", "yield force added per ampere of valve current", 200.0, 0.0, 5e3, off=0.0),
        Quantity("tau_valve", "s", "time constant of the valve's response to its current", 0.015, 1e-3, 0.2),
        Quantity("v_valve", "m/s", "velocity scale of the yield force's regularisation", 0.02, 1e-4, 1.0),
    )
    # Range of the current: the driver's 0-3 A (a signal outside it is refused).
    inputs = (Quantity("I_valve", "A", "command current of the damper valve", 0.5, 0.0, 3.0),)
    states = (Quantity("i_eff", "A", "effective valve current, the command after the valve's lag", 0.5),)

    def modify_forces(self, ctx: ModelContext) -> None:
        p, dv = ctx.p, ctx.kinematics["dv"]
        current = ca.fmax(ctx.x["i_eff"], 0)
        force = current * (p["c_valve"] * dv + p["F_valve"] * ca.tanh(dv / p["v_valve"]))
        ctx.forces["F_sh"] = ctx.forces["F_sh"] + force
        ctx.outputs["F_valve_force"] = (force, "N")

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        return {"i_eff": (ctx.inputs["I_valve"] - ctx.x["i_eff"]) / ctx.p["tau_valve"]}

    def initial_state(self, p: dict[str, ca.SX]) -> dict[str, ca.SX]:
        return {"i_eff": ca.SX(self.inputs[0].default)}
