"""The damper's lumped temperature, with optional fading of the damping as the oil heats."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .registry import register_effect


@register_effect
class DamperTemperature(Effect):
    """Lumped thermal capacity of the damper: ``C dT/dt = P - h*S*(T - T_amb)``.

    ``P = F_sh * dv`` [W] is the damper's mechanical power (eq. 8) after every force effect;
    ``h`` [W/(m^2 K)] a constant heat-transfer coefficient, ``S`` [m^2] the cooled surface, ``C``
    [J/K] the heat capacity of the damper with its oil. With ``beta`` [1/K] > 0 the damping fades
    as the oil heats: the damper force is multiplied by ``1 - beta*(T - T_ref)`` (a linear law
    for the viscosity-driven loss of damping; ``beta = 0`` turns the fading off). The thermal
    state starts at ``T_sh(0) = T_amb``, whatever value ``T_amb`` is given.
    """

    name = "damper_temperature"
    # Bounds: a car damper with its oil weighs 1-4 kg at about 0.5 kJ/(kg K): C_th 100 J/K to
    # 20 kJ/K (truck dampers); h_conv from still air (about 5) to fast airflow (a few hundred)
    # W/(m^2 K); S_cool 10 cm^2 to 1 m^2; air and oil temperatures of -73 to 77 C and -73 to
    # 177 C; beta >= 0 (damping fades as the oil heats) up to 1 %/K (oil viscosity falls 2-3 %/K,
    # the damping force by less).
    parameters = (
        Quantity("C_th", "J/K", "heat capacity of the damper and its oil", 1500.0, 100.0, 20000.0),
        Quantity("h_conv", "W/(m^2*K)", "convective heat-transfer coefficient", 50.0, 1.0, 500.0),
        Quantity("S_cool", "m^2", "cooled outer surface of the damper", 0.05, 0.001, 1.0),
        Quantity("T_amb", "K", "ambient air temperature", 293.15, 200.0, 350.0),
        Quantity("T_ref", "K", "oil temperature at which the damping law holds", 293.15, 200.0, 450.0),
        Quantity("beta", "1/K", "relative loss of damping force per kelvin", 0.0, 0.0, 0.01, off=0.0),
    )
    states = (Quantity("T_sh", "K", "damper temperature (starts at T_amb)", 293.15),)

    def modify_forces(self, ctx: ModelContext) -> None:
        fading = 1 - ctx.p["beta"] * (ctx.x["T_sh"] - ctx.p["T_ref"])
        ctx.forces["F_sh"] = ctx.forces["F_sh"] * fading

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        power = ctx.forces["F_sh"] * ctx.kinematics["dv"]
        cooling = ctx.p["h_conv"] * ctx.p["S_cool"] * (ctx.x["T_sh"] - ctx.p["T_amb"])
        ctx.outputs["P_cool"] = (cooling, "W")
        return {"T_sh": (power - cooling) / ctx.p["C_th"]}

    def initial_state(self, p: dict[str, ca.SX]) -> dict[str, ca.SX]:
        return {"T_sh": p["T_amb"]}
