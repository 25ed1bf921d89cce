"""Thermal load of the damper: work, heat flux, mean heat flux and convection (paper eqs. 7-10).

The work ``A`` (eq. 7) and the heat flux ``P = F_sh*dv`` (eq. 8) are channels of every
simulation (``A`` integrated exactly as a state of the model); this module holds what is computed
from them, and the convective cooling the paper names but does not evaluate.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

__all__ = [
    "AIR_CONDUCTIVITY",
    "AIR_KINEMATIC_VISCOSITY",
    "AIR_PRANDTL",
    "churchill_bernstein_nusselt",
    "convection_coefficient",
    "mean_heat_flux",
    "steady_temperature_rise",
]


def mean_heat_flux(t: np.ndarray, P: np.ndarray) -> float:
    """``Psr = (1/T) ∫ P dt`` [W] (eq. 9) by the trapezoidal rule; t [s], P [W].

    For a simulation prefer :attr:`SimulationResult.mean_heat_flux`, which uses the exact
    quadrature of eq. 7; this form serves measured signals.
    """
    t, P = np.asarray(t, dtype=float), np.asarray(P, dtype=float)
    if t.shape != P.shape or t.ndim != 1 or t.size < 2:
        raise InputError("t and P must be 1-D arrays of the same length >= 2")
    return float(np.trapezoid(P, t) / (t[-1] - t[0]))


def steady_temperature_rise(mean_power: float, alpha: float, area: float) -> float:
    """Temperature difference Δt [K] between the damper surface and the air in steady state,
    from eq. 10: ``P̄ = α S Δt``; mean_power [W], alpha [W/(m^2 K)], area [m^2]."""
    if not (alpha > 0 and area > 0):
        raise InputError(f"alpha and area must be > 0, got alpha={alpha!r} W/(m^2 K), area={area!r} m^2")
    return mean_power / (alpha * area)


#: Dry air at 1 atm, 300 K (Incropera & DeWitt, Fundamentals of Heat and Mass Transfer, Table A.4).
AIR_KINEMATIC_VISCOSITY = 15.89e-6  # m^2/s
AIR_CONDUCTIVITY = 0.0263  # W/(m K)
AIR_PRANDTL = 0.707


def churchill_bernstein_nusselt(reynolds: float, prandtl: float = AIR_PRANDTL) -> float:
    """Mean Nusselt number of a cylinder in cross flow (Churchill & Bernstein 1977), valid for
    ``Re * Pr > 0.2``: ``Nu = 0.3 + 0.62 Re^0.5 Pr^(1/3) / (1 + (0.4/Pr)^(2/3))^0.25
    * (1 + (Re/282000)^(5/8))^(4/5)``."""
    if reynolds * prandtl <= 0.2:
        raise InputError(f"Churchill-Bernstein needs Re*Pr > 0.2, got {reynolds * prandtl:.3g}")
    laminar: float = (
        0.62 * math.sqrt(reynolds) * prandtl ** (1.0 / 3.0) / (1.0 + (0.4 / prandtl) ** (2.0 / 3.0)) ** 0.25
    )
    turbulent: float = (1.0 + (reynolds / 282000.0) ** (5.0 / 8.0)) ** (4.0 / 5.0)
    return 0.3 + laminar * turbulent


def convection_coefficient(air_speed: float, diameter: float) -> float:
    """Heat-transfer coefficient α [W/(m^2 K)] of a damper body (cylinder of ``diameter`` [m])
    in air flowing across it at ``air_speed`` [m/s], by :func:`churchill_bernstein_nusselt`."""
    if not (air_speed > 0 and diameter > 0):
        raise InputError(f"air_speed and diameter must be > 0, got {air_speed!r} m/s, {diameter!r} m")
    reynolds = air_speed * diameter / AIR_KINEMATIC_VISCOSITY
    return churchill_bernstein_nusselt(reynolds) * AIR_CONDUCTIVITY / diameter
