"""Forced convection from a damper body in cross flow, as a CasADi expression.

The Churchill–Bernstein correlation for a cylinder in cross flow (S. W. Churchill, M. Bernstein,
J. Heat Transfer 99 (1977) 300-306; Incropera & DeWitt, Fundamentals of Heat and Mass Transfer,
eq. 7.54), the same one :func:`shockheat.analysis.thermal.churchill_bernstein_nusselt` evaluates
for numbers, written here for symbols so the damper's cooling follows the air speed inside the
model (and its derivatives reach the sensitivities)::

    Nu = 0.3 + 0.62 Re^(1/2) Pr^(1/3) / (1 + (0.4/Pr)^(2/3))^(1/4) * (1 + (Re/282000)^(5/8))^(4/5)

Air properties are those of :mod:`shockheat.analysis.thermal` (dry air, 1 atm, 300 K).
"""

from __future__ import annotations

import casadi as ca

#: Dry air at 1 atm, 300 K (Incropera & DeWitt, Table A.4); the values of analysis.thermal.
AIR_KINEMATIC_VISCOSITY = 15.89e-6  # m^2/s
AIR_CONDUCTIVITY = 0.0263  # W/(m K)
AIR_PRANDTL = 0.707

#: Reynolds number below which the powers Re^(1/2), Re^(5/8) are regularised: their derivative
#: is infinite at Re = 0 (still air); ``(Re + eps)^a - eps^a`` keeps it finite (large: the
#: physical one is infinite) and changes the laminar term by < 1e-4 relative for Re > 100 (air
#: speeds above 3 cm/s across a 50 mm body).
REYNOLDS_REGULARISATION = 1e-6


def _power(reynolds: ca.SX, exponent: float) -> ca.SX:
    eps = REYNOLDS_REGULARISATION
    power: ca.SX = (reynolds + eps) ** exponent - eps**exponent
    return power


def churchill_bernstein_nusselt(reynolds: ca.SX, prandtl: float = AIR_PRANDTL) -> ca.SX:
    """Mean Nusselt number [-] of a cylinder in cross flow at the Reynolds number ``reynolds``
    (>= 0; the powers are regularised below :data:`REYNOLDS_REGULARISATION`, so Nu(0) = 0.3)."""
    laminar = 0.62 * _power(reynolds, 0.5) * prandtl ** (1 / 3) / (1 + (0.4 / prandtl) ** (2 / 3)) ** 0.25
    turbulent = (1 + _power(reynolds, 5 / 8) / 282000.0 ** (5 / 8)) ** (4 / 5)
    nusselt: ca.SX = 0.3 + laminar * turbulent
    return nusselt


def forced_convection_increase(air_speed: ca.SX, diameter: ca.SX) -> ca.SX:
    """``(Nu(Re) - Nu(0)) k_air / d`` [W/(m^2 K)]: the heat-transfer coefficient the air flow
    adds to the still-air one, ``Re = |air_speed| d / nu_air``; air_speed [m/s], diameter d [m].
    Zero at zero air speed."""
    reynolds = ca.fabs(air_speed) * diameter / AIR_KINEMATIC_VISCOSITY
    return (churchill_bernstein_nusselt(reynolds) - 0.3) * AIR_CONDUCTIVITY / diameter
