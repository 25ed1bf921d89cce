"""The Demić–Belingardi black-box damper (paper eq. 3; G. Belingardi, M. Demić (2009), Journal
of Applied Engineering Science VII/4, pp. 45-53)."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from .base import Element, ElementContext

#: Velocity units the Demić–Belingardi law may be read in, as the number of units in 1 m/s.
DAMPER_VELOCITY_UNITS = {"m/s": 1.0, "cm/s": 100.0, "mm/s": 1000.0}

#: Shapes of the position factor of the damper law: the hyperbolic tangent of eq. (3), or the
#: third-order Maclaurin polynomial the paper mentions (≈9 % error at argument 1).
DAMPER_SHAPES = ("tanh", "maclaurin3")


def damper_force(
    dz: ca.SX,
    dv: ca.SX,
    k1: ca.SX,
    k_rebound: ca.SX,
    k_compression: ca.SX,
    k4: ca.SX,
    k5: ca.SX,
    k6: ca.SX,
    sigma_dz: ca.SX,
    velocity_scale: ca.SX,
    shape: str = "tanh",
) -> ca.SX:
    """Demić–Belingardi black-box damper force [N] (eq. 3).

    ``F_sh = {k1 + k23*w + k4*w*|w|} * {k5 + k6*h(dz / (3*sigma_dz))}`` with ``w = velocity_scale*dv``
    the relative velocity in the unit the coefficients are read in, ``k23 = k_rebound`` for
    ``dv > 0`` (extension) and ``k_compression`` otherwise, and ``h = tanh`` or its third-order
    Maclaurin polynomial ``a - a**3/3``. ``sign(dv)*dv**2 = dv*|dv|`` is a kink, not a jump.

    Units: the first factor in N (k1 [N], k23 [N per velocity unit], k4 [N per velocity unit
    squared]); the second factor is dimensionless (k5, k6 [-]); dz, sigma_dz [m]; dv [m/s].
    """
    if shape not in DAMPER_SHAPES:
        raise ValueError(f"unknown damper shape {shape!r}; choose one of {DAMPER_SHAPES}")
    w = velocity_scale * dv
    k23 = ca.if_else(dv > 0, k_rebound, k_compression)
    velocity_factor = k1 + k23 * w + k4 * w * ca.fabs(w)
    a = dz / (3 * sigma_dz)
    h = ca.tanh(a) if shape == "tanh" else a - a**3 / 3
    return velocity_factor * (k5 + k6 * h)


class DemicBelingardiDamper(Element):
    """The damper law of eq. 3 with the position factor ``shape`` (``"tanh"`` or ``"maclaurin3"``).

    The velocity unit the coefficients are read in (``v_scale``) and which printed coefficient
    acts in rebound (``k_rebound`` / ``k_compression``) are run-time parameters: changing them
    never regenerates code. The damper stores no energy: all its work is heat (eq. 7).
    """

    # Bounds. The law is a product of a velocity factor [N] and a dimensionless position factor,
    # with signs free (Table 1 has k2 < 0 and k5 < 0). A road vehicle's damper gives 1-5 kN
    # (cars) to 10-20 kN (trucks) at 1 m/s, a damping of up to some 1e4 N*s/m. Each velocity
    # term may reach ten times a truck damper in the unit it is read in: |k1| <= 1e4 N (a force
    # at zero velocity; a gas damper's rod force is 0.1-0.5 kN), |k23| <= 1e5 N per velocity
    # unit, |k4| <= 1e5 N per velocity unit squared. The position factor scales it: |k5|, |k6|
    # <= 100 (Table 1: 2.091 and 0.0015). sigma_dz between 1 um and 1 m (suspension travel is
    # +-0.1 m); v_scale between 1e-3 (km/s) and 1e4 (0.1 mm/s) units per m/s.
    parameters = (
        Quantity("k1", "N", "constant term of the damper's velocity factor (eq. 3)", 20.25, -1e4, 1e4),
        Quantity("k_rebound", "N/(velocity unit)", "linear damper coefficient for dv > 0 (eq. 3)", -9.51, -1e5, 1e5),
        Quantity(
            "k_compression", "N/(velocity unit)", "linear damper coefficient for dv <= 0 (eq. 3)", 0.008, -1e5, 1e5
        ),  # fmt: skip
        Quantity("k4", "N/(velocity unit)^2", "quadratic damper coefficient (eq. 3)", 0.02, -1e5, 1e5),
        Quantity("k5", "-", "constant term of the damper's position factor (eq. 3)", -2.091, -100.0, 100.0),
        Quantity("k6", "-", "tanh term of the damper's position factor (eq. 3)", 0.0015, -100.0, 100.0),
        Quantity("sigma_dz", "m", "standard deviation of dz scaling the tanh argument (eq. 3)", 0.01, 1e-6, 1.0),
        Quantity("v_scale", "-", "damper velocity units in 1 m/s (1, 100 for cm/s, 1000 for mm/s)", 1.0, 1e-3, 1e4),
    )

    def __init__(self, shape: str = "tanh") -> None:
        if shape not in DAMPER_SHAPES:
            raise ValueError(f"unknown damper_shape {shape!r}; choose one of {DAMPER_SHAPES}")
        self.shape = shape

    def force(self, ctx: ElementContext) -> ca.SX:
        k, p = ctx.kinematics, ctx.p
        return damper_force(
            k["dz"], k["dv"], p["k1"], p["k_rebound"], p["k_compression"], p["k4"], p["k5"], p["k6"],
            p["sigma_dz"], p["v_scale"], self.shape,
        )  # fmt: skip

    def key(self) -> str:
        return f"DemicBelingardiDamper({self.shape})"

    def __repr__(self) -> str:
        return f"DemicBelingardiDamper(shape={self.shape!r})"
