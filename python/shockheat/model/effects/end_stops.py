"""Bump stop and rebound stop: progressive elastic contact beyond a free travel."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from ..smoothing import positive_power
from .base import Effect, ModelContext
from .registry import register_effect

#: Penetration [m] at which a stop's ``k`` is its secant stiffness (so k is in N/m for any n).
REFERENCE_PENETRATION = 0.01


def stop_force(penetration: ca.SX, k: ca.SX, n: ca.SX) -> ca.SX:
    """``k * s_ref * (max(0, s)/s_ref)**n`` [N]: zero up to contact, then progressive; k [N/m]
    is the secant stiffness at ``s_ref`` = :data:`REFERENCE_PENETRATION`, n [-] the exponent."""
    return k * REFERENCE_PENETRATION * positive_power(penetration / REFERENCE_PENETRATION, n)


def stop_energy(penetration: ca.SX, k: ca.SX, n: ca.SX) -> ca.SX:
    """``∫ stop_force ds`` from contact [J]."""
    s_ref = REFERENCE_PENETRATION
    return k * s_ref**2 * positive_power(penetration / s_ref, n + 1) / (n + 1)


_STOP_DOC = """
    Physics: a polyurethane (microcellular) bump stop or a rebound spring/stop inside the damper
    contacts after a free travel ``gap`` [m] and stiffens progressively as it is compressed; a
    power law ``F = k s_ref (s/s_ref)^n`` of the penetration ``s`` (n = 2-3) fits the measured
    curves of such stops. Sources: Dixon, The Shock Absorber Handbook, 2nd ed. (2007), ch. 6
    (rebound stops, bump stops); Reimpell, Stoll, Betzler, The Automotive Chassis, 2nd ed.
    (2001), sec. 5.6 (auxiliary springs). The force is elastic: it adds to the spring force
    ``F_s`` and its energy ``k s_ref^2 (s/s_ref)^(n+1)/(n+1)`` enters the stored energy of the
    balance. ``max(0, s)^n`` is C¹ for n > 1, so CVODES needs no restart at contact.
"""


@register_effect
class BumpStop(Effect):
    __doc__ = (
        """Bump stop: ``F_s -= k_bump s_ref (s/s_ref)^n_bump`` with ``s = -dz - gap_bump`` (compression
    beyond the free travel ``gap_bump`` [m] from the static deflection).
"""
        + _STOP_DOC
        + """
    Signature in the residual views: a residual confined to the most negative dz bins of the
    dv × dz map, growing steeply with |dz|; force spikes at large compression in the
    force-deflection loop; wheel-hop band energy on rough road sections (windowed error flags
    the windows with the largest strokes only).
    """
    )

    name = "bump_stop"
    thresholds = ("gap_bump",)
    parameters = (
        Quantity("k_bump", "N/m", "bump-stop secant stiffness at 10 mm penetration", 50000.0, 0.0, 1e6, off=0.0),
        Quantity("gap_bump", "m", "free compression travel before the bump stop", 0.05, 0.0, 0.3),
        Quantity("n_bump", "-", "exponent of the bump-stop force law", 2.0, 1.5, 4.0),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        p, dz = ctx.p, ctx.kinematics["dz"]
        s = -dz - p["gap_bump"]
        force = stop_force(s, p["k_bump"], p["n_bump"])
        ctx.forces["F_s"] = ctx.forces["F_s"] - force
        ctx.outputs["F_bump"] = (force, "N")
        ctx.stored_energy.append(stop_energy(s, p["k_bump"], p["n_bump"]))


@register_effect
class ReboundStop(Effect):
    __doc__ = (
        """Rebound stop: ``F_s += k_rebound_stop s_ref (s/s_ref)^n_rebound_stop`` with
    ``s = dz - gap_rebound_stop`` (extension beyond the free travel ``gap_rebound_stop`` [m]).
"""
        + _STOP_DOC
        + """
    Signature in the residual views: a residual confined to the most positive dz bins, where the
    wheel droops (the body lifted, or the wheel in a pothole); flattened peaks of dz in
    extension; force-deflection loops that turn up at the extension end.
    """
    )

    name = "rebound_stop"
    thresholds = ("gap_rebound_stop",)
    parameters = (
        Quantity(
            "k_rebound_stop", "N/m", "rebound-stop secant stiffness at 10 mm penetration", 100000.0, 0.0, 1e6, off=0.0
        ),
        Quantity("gap_rebound_stop", "m", "free extension travel before the rebound stop", 0.08, 0.0, 0.3),
        Quantity("n_rebound_stop", "-", "exponent of the rebound-stop force law", 2.0, 1.5, 4.0),
    )

    def modify_forces(self, ctx: ModelContext) -> None:
        p, dz = ctx.p, ctx.kinematics["dz"]
        s = dz - p["gap_rebound_stop"]
        force = stop_force(s, p["k_rebound_stop"], p["n_rebound_stop"])
        ctx.forces["F_s"] = ctx.forces["F_s"] + force
        ctx.outputs["F_rebound_stop"] = (force, "N")
        ctx.stored_energy.append(stop_energy(s, p["k_rebound_stop"], p["n_rebound_stop"]))
