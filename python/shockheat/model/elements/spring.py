"""The cubic suspension spring (paper eq. 2)."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Element, ElementContext


def spring_force(dz: ca.SX, c1: ca.SX, c2: ca.SX) -> ca.SX:
    """Spring force ``F_s = c1*dz + c2*dz**3`` [N] (eq. 2), dz [m], c1 [N/m], c2 [N/m^3]."""
    return c1 * dz + c2 * dz**3


def spring_energy(dz: ca.SX, c1: ca.SX, c2: ca.SX) -> ca.SX:
    """Energy stored in the spring, ``∫ F_s d(dz)`` from dz = 0 [J]."""
    return c1 * dz**2 / 2 + c2 * dz**4 / 4


class CubicSpring(Element):
    """``F_s = c1*dz + c2*dz**3`` (eq. 2) on the suspension deflection dz [m]."""

    # Bounds: a suspension spring of a road vehicle has a wheel rate of about 15-60 kN/m (cars)
    # up to a few hundred kN/m (trucks). c1 from 1 kN/m (a 0.3 Hz body mode on 250 kg, softer
    # than any road vehicle; c1 <= 0 has no stable rest) to 1e7 N/m (1 MN at 100 mm travel).
    # The cubic term may harden or soften; |c2| <= 1e9 N/m^3 keeps it at 100 mm travel within the
    # same 1 MN.
    parameters = (
        Quantity("c1", "N/m", "linear spring stiffness (eq. 2)", 50000.0, 1e3, 1e7),
        Quantity("c2", "N/m^3", "cubic spring stiffness (eq. 2)", 10000.0, -1e9, 1e9),
    )

    def force(self, ctx: ElementContext) -> ca.SX:
        return spring_force(ctx.kinematics["dz"], ctx.p["c1"], ctx.p["c2"])

    def energy(self, ctx: ElementContext) -> ca.SX:
        return spring_energy(ctx.kinematics["dz"], ctx.p["c1"], ctx.p["c2"])
