"""The damper's lumped temperature, with optional fading of the damping as the oil heats."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Effect, ModelContext
from .convection import forced_convection_increase
from .registry import register_effect


@register_effect
class DamperTemperature(Effect):
    """Lumped thermal capacity of the damper: ``C dT/dt = P - h*S*(T - T_amb)``.

    ``P = F_sh * dv`` [W] is the damper's mechanical power (eq. 8) after every force effect;
    ``S`` [m^2] the cooled surface, ``C`` [J/K] the heat capacity of the damper with its oil.
    The heat-transfer coefficient [W/(m^2 K)] is ``h = h_conv + h_forced``: ``h_conv`` the
    still-air value (natural convection and radiation), ``h_forced`` what the air flow adds, by
    the Churchill–Bernstein correlation for a cylinder in cross flow
    (:func:`~shockheat.model.effects.convection.forced_convection_increase`) at the air speed
    ``air_speed_ratio * vehicle_speed`` across a body of diameter ``D_damper``. The vehicle speed
    reaches the model as the parameter ``vehicle_speed`` [m/s], which a
    :class:`~shockheat.simulation.Scenario` sets to its own ``speed`` unless the parameters give
    it; ``air_speed_ratio`` [-] is the fraction of the vehicle speed that flows past the damper in
    the wheel house (0.2-0.5; 0, the default, keeps the paper's constant coefficient). Source of
    the cooling law: the paper's eq. 10 (``P = alpha S dT``) with alpha from Churchill & Bernstein,
    J. Heat Transfer 99 (1977); Dixon, The Shock Absorber Handbook, 2nd ed. (2007), ch. 9
    (damper temperature, cooling with speed). With ``beta`` [1/K] > 0 the damping fades
    as the oil heats: the damper force is multiplied by ``1 - beta*(T - T_ref)`` (a linear law
    for the viscosity-driven loss of damping; ``beta = 0`` turns the fading off). The thermal
    state starts at ``T_sh(0) = T_amb``, whatever value ``T_amb`` is given.

    Time constant: ``C_th / (h S_cool)`` = 1500 / (50 * 0.05) = 600 s at the defaults. The
    heat capacity is realistic (1.5-2.5 kg of steel at 0.46 kJ/(kg K) with 0.2-0.3 kg of oil
    at 1.9 kJ/(kg K): 1-1.7 kJ/K); the surface is a 50 mm tube 0.3 m long; ``h_conv = 50`` is a
    damper in moving air (natural convection and radiation in still air give 10-20
    W/(m^2 K)), so in still air the time constant is 25-50 minutes. A record heats the oil only
    as fast as ``P / C_th``: a multi-sine of 0.12 m/s per sine (some 80 W) warms it by 3 K a
    minute, a warm-up stroke of 0.25 m/s per sine (330 W) by some 12 K, a rough road (ISO
    class D at 25 m/s) by 6 K: a fade shows in a record of a minute or more at high stroke speed.

    Signature in the residual views: a slowly growing residual of the damper force over a long
    run (windowed error rising with time, not with the road), the dv × T bins moving with T;
    a temperature residual that scales with the vehicle speed when the cooling is wrong.
    """

    name = "damper_temperature"
    stage = "oil_fade"
    # Bounds: a car damper with its oil weighs 1-4 kg at about 0.5 kJ/(kg K): C_th 100 J/K to
    # 20 kJ/K (truck dampers); h_conv from still air (about 5) to fast airflow (a few hundred)
    # W/(m^2 K); S_cool 10 cm^2 to 1 m^2; air and oil temperatures of -73 to 77 C and -73 to
    # 177 C; beta >= 0 (damping fades as the oil heats) up to 1 %/K (oil viscosity falls 2-3 %/K,
    # the damping force by less); air_speed_ratio from still air (0) to the full airstream (1);
    # D_damper 10-200 mm (car dampers are 30-60 mm across).
    parameters = (
        Quantity("C_th", "J/K", "heat capacity of the damper and its oil", 1500.0, 100.0, 20000.0),
        Quantity("h_conv", "W/(m^2*K)", "heat-transfer coefficient in still air", 50.0, 1.0, 500.0),
        Quantity("S_cool", "m^2", "cooled outer surface of the damper", 0.05, 0.001, 1.0),
        Quantity("T_amb", "K", "ambient air temperature", 293.15, 200.0, 350.0),
        Quantity("T_ref", "K", "oil temperature at which the damping law holds", 293.15, 200.0, 450.0),
        Quantity("beta", "1/K", "relative loss of damping force per kelvin", 0.0, 0.0, 0.01, off=0.0),
        Quantity("air_speed_ratio", "-", "air speed past the damper / vehicle speed", 0.0, 0.0, 1.0),
        Quantity("D_damper", "m", "outer diameter of the damper body (cross flow)", 0.05, 0.01, 0.2),
        # vehicle_speed up to 150 m/s, the plausibility bound on a drive's speed (road.plausibility)
        Quantity("vehicle_speed", "m/s", "vehicle speed (set from the scenario's speed)", 10.0, 0.0, 150.0),
    )
    states = (Quantity("T_sh", "K", "damper temperature (starts at T_amb)", 293.15),)

    def modify_forces(self, ctx: ModelContext) -> None:
        fading = 1 - ctx.p["beta"] * (ctx.x["T_sh"] - ctx.p["T_ref"])
        ctx.forces["F_sh"] = ctx.forces["F_sh"] * fading

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        power = ctx.forces["F_sh"] * ctx.kinematics["dv"]
        p = ctx.p
        air_speed = p["air_speed_ratio"] * p["vehicle_speed"]
        h = p["h_conv"] + forced_convection_increase(air_speed, p["D_damper"])
        cooling = h * p["S_cool"] * (ctx.x["T_sh"] - p["T_amb"])
        ctx.outputs["P_cool"] = (cooling, "W")
        ctx.outputs["h_cool"] = (h, "W/(m^2*K)")
        return {"T_sh": (power - cooling) / ctx.p["C_th"]}

    def initial_state(self, p: dict[str, ca.SX]) -> dict[str, ca.SX]:
        return {"T_sh": p["T_amb"]}
