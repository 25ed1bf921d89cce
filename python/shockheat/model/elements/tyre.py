"""The cubic tyre (paper eq. 4), read from the static equilibrium or from the free radius."""

from __future__ import annotations

import casadi as ca

from ..quantities import Quantity
from ..smoothing import excess_over_smooth_max
from .base import Element, ElementContext

#: References of the tyre cubic: ``equilibrium`` reads eq. (4) literally with D from the static
#: equilibrium; ``free_radius`` reads it as radial compression from the unloaded radius, so the
#: dynamic force is the change about the static compression under the static load.
TYRE_REFERENCES = ("equilibrium", "free_radius")


def tyre_cubic(delta: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX) -> ca.SX:
    """Tyre cubic ``c3*δ + c4*δ**2 + c5*δ**3`` [N] (eq. 4), δ [m], c3 [N/m], c4 [N/m^2], c5 [N/m^3]."""
    return c3 * delta + c4 * delta**2 + c5 * delta**3


def tyre_cubic_increment(delta: ca.SX, e: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX) -> ca.SX:
    """``tyre_cubic(delta + e) - tyre_cubic(delta)`` [N] (δ, e [m]), summed as
    ``e (c3 + c4 (2δ + e) + c5 (3δ² + 3δe + e²))``: free of the cancellation of two forces of the
    static load's size when e is small. Change it with :func:`tyre_cubic`."""
    return e * (c3 + c4 * (2 * delta + e) + c5 * (3 * delta**2 + 3 * delta * e + e**2))


def _tyre_cubic_antiderivative(delta: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX) -> ca.SX:
    return c3 * delta**2 / 2 + c4 * delta**3 / 3 + c5 * delta**4 / 4


def static_tyre_compression(load: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX, iterations: int = 12) -> ca.SX:
    """Compression δ0 [m] at which the tyre cubic carries ``load`` [N] (c3 > 0, c4, c5 >= 0).

    Newton's method unrolled symbolically, so δ0 follows the parameters (degradation, fitting)
    without recompiling and its derivatives reach the sensitivities. The cubic is increasing and
    convex for δ > 0, so Newton from an upper bound of the root converges monotonically: each term
    alone gives one, ``δ0 <= min(load/c3, sqrt(load/c4), cbrt(load/c5))``.
    """
    start = load / c3
    start = ca.fmin(start, ca.if_else(c4 > 0, ca.sqrt(load / ca.fmax(c4, 1e-300)), start))
    start = ca.fmin(start, ca.if_else(c5 > 0, (load / ca.fmax(c5, 1e-300)) ** (1 / 3), start))
    delta = start
    for _ in range(iterations):
        residual = tyre_cubic(delta, c3, c4, c5) - load
        stiffness = c3 + 2 * c4 * delta + 3 * c5 * delta**2
        delta = delta - residual / stiffness
    return delta


def tyre_force(D: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX, reference: str, static_load: ca.SX) -> ca.SX:
    """Dynamic tyre force F_t [N] for the deflection ``D = z1 - zr`` [m] from static equilibrium.

    ``equilibrium``: ``F_t = c3*D + c4*D**2 + c5*D**3`` (eq. 4 read literally). It loses stiffness
    for D < -5 mm and has a second rest point near D = -10 mm with Table 1's coefficients.
    ``free_radius``: ``F_t = F(δ0) - F(δ0 - D)`` with F the cubic in radial compression and δ0 the
    static compression under ``static_load`` [N]; monotone for all compressions δ0 - D > 0.
    """
    if reference == "equilibrium":
        return tyre_cubic(D, c3, c4, c5)
    if reference == "free_radius":
        delta0 = static_tyre_compression(static_load, c3, c4, c5)
        return tyre_cubic(delta0, c3, c4, c5) - tyre_cubic(delta0 - D, c3, c4, c5)
    raise ValueError(f"unknown tyre reference {reference!r}; choose one of {TYRE_REFERENCES}")


def tyre_energy(D: ca.SX, c3: ca.SX, c4: ca.SX, c5: ca.SX, reference: str, static_load: ca.SX) -> ca.SX:
    """Energy stored in the tyre, ``∫ F_t dD`` from D = 0 [J], matching :func:`tyre_force`."""
    if reference == "equilibrium":
        return _tyre_cubic_antiderivative(D, c3, c4, c5)
    if reference == "free_radius":
        delta0 = static_tyre_compression(static_load, c3, c4, c5)
        return tyre_cubic(delta0, c3, c4, c5) * D - (
            _tyre_cubic_antiderivative(delta0, c3, c4, c5) - _tyre_cubic_antiderivative(delta0 - D, c3, c4, c5)
        )
    raise ValueError(f"unknown tyre reference {reference!r}; choose one of {TYRE_REFERENCES}")


class CubicTyre(Element):
    """The tyre cubic of eq. 4 on the deflection D [m], from the ``reference`` of
    :data:`TYRE_REFERENCES`; the free-radius reading uses the static compression under the
    static load (:func:`static_tyre_compression`)."""

    # Bounds: a car tyre's radial stiffness is 150-300 kN/m, a truck tyre's about 1 MN/m, and a
    # car tyre is compressed some 10-50 mm at rest. c3 from 1 kN/m (softer than any pneumatic
    # tyre; c3 <= 0 leaves the wheel without a stable rest) to 2e7 N/m; each higher term
    # at 50 mm compression within 1 MN (100 times a heavy truck's wheel load): |c4| <= 4e8 N/m^2,
    # |c5| <= 8e9 N/m^3.
    parameters = (
        Quantity("c3", "N/m", "linear tyre stiffness (eq. 4)", 5000.0, 1e3, 2e7),
        Quantity("c4", "N/m^2", "quadratic tyre stiffness (eq. 4)", 500000.0, -4e8, 4e8),
        Quantity("c5", "N/m^3", "cubic tyre stiffness (eq. 4)", 500000.0, -8e9, 8e9),
    )

    def __init__(self, reference: str = "equilibrium") -> None:
        if reference not in TYRE_REFERENCES:
            raise ValueError(f"unknown tyre_reference {reference!r}; choose one of {TYRE_REFERENCES}")
        self.reference = reference

    def _coefficients(self, ctx: ElementContext) -> tuple[ca.SX, ca.SX, ca.SX]:
        return ctx.p["c3"], ctx.p["c4"], ctx.p["c5"]

    def force(self, ctx: ElementContext) -> ca.SX:
        return tyre_force(ctx.kinematics["D"], *self._coefficients(ctx), self.reference, ctx.static_load)

    def energy(self, ctx: ElementContext) -> ca.SX:
        return tyre_energy(ctx.kinematics["D"], *self._coefficients(ctx), self.reference, ctx.static_load)

    def lift_off_correction(self, ctx: ElementContext, width: ca.SX) -> ca.SX | None:
        """The free-radius cubic on the compression ``δ = δ0 - D`` clipped at the free radius: the
        road carries ``F(smax(δ, 0))`` (width ``width / c3`` [m], the contact's stiffness at the
        free radius being c3), so the cubic's branch beyond ``c3/c4`` of clearance, which pushes a
        lifted wheel away from the road, is gone with its tension. The change of ``F_t``,
        ``F(δ) - F(δ + e)`` with ``e = smax(δ, 0) - δ >= 0``, is :func:`tyre_cubic_increment`,
        free of the cancellation of two forces of the static load's size. None for the equilibrium reading, whose cubic has no free radius
        (its contact force falls monotonically as the wheel rises for c4, c5 >= 0, and clipping
        it is the whole lift-off)."""
        if self.reference != "free_radius":
            return None
        c3, c4, c5 = self._coefficients(ctx)
        delta = static_tyre_compression(ctx.static_load, c3, c4, c5) - ctx.kinematics["D"]
        e = -excess_over_smooth_max(delta, width / c3)
        return -tyre_cubic_increment(delta, e, c3, c4, c5)

    def key(self) -> str:
        return f"CubicTyre({self.reference})"

    def __repr__(self) -> str:
        return f"CubicTyre(reference={self.reference!r})"
