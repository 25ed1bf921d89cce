"""A general damper: a piecewise-linear force-velocity characteristic with separate rebound and
compression branches, passive and monotone by construction of its parameters.

The knots ``0 = v_0 < v_1 < ... < v_{N-1}`` [m/s] split each branch's speed range ``|dv|`` into
``N`` segments, the last one open; segment ``i`` has the slope ``c_rebound_i`` in rebound
(``dv > 0``) and ``c_compression_i`` in compression [N·s/m]. With ``ramp_i(s)``, the part of the
speed ``s`` that falls in segment ``i`` (``clamp(s - v_i, 0, v_{i+1} - v_i)``),

``F_sh = Σ_i c_rebound_i ramp_i(dv) - Σ_i c_compression_i ramp_i(-dv)``.

Every slope is bounded below by 0 (its :class:`~shockheat.model.Quantity` bounds, which parameter
sets, fitting and design respect), so ``F_sh`` is continuous, non-decreasing in ``dv``, zero at
``dv = 0`` and of the sign of ``dv``: ``F_sh · dv >= 0`` (the damper only dissipates). The damper
does not depend on the deflection and stores no energy; all its work is heat (paper eq. 7).

``smoothing`` [m/s] > 0 replaces each clamp by the difference of two smooth ramps
``(s + sqrt(s² + ε²)) / 2`` (still non-decreasing, but with a force of order ``slope · ε`` at
``dv = 0`` where the branches' first slopes differ): a surrogate for optimisers that need smooth
derivatives, whose designs are then checked on the exact characteristic. The default 0 is the
exact characteristic the simulator runs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca

from ..quantities import Quantity
from .base import Element, ElementContext

#: Largest slope a parameter set, fit or design may give [N·s/m] (a fully locked valve is stiffer
#: than the tyre; far above any passenger-car damper).
MAX_SLOPE = 1e6


def slope_names(n_segments: int) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The parameter names of the rebound and the compression slopes of ``n_segments`` segments."""
    return (
        tuple(f"c_rebound_{i}" for i in range(n_segments)),
        tuple(f"c_compression_{i}" for i in range(n_segments)),
    )


def check_knots(knots_m_s: Sequence[float]) -> tuple[float, ...]:
    """The interior knots [m/s] as a tuple: finite, > 0, strictly increasing (may be empty)."""
    knots = tuple(float(k) for k in knots_m_s)
    if any(not math.isfinite(k) or k <= 0 for k in knots):
        raise ValueError(f"damper knots must be finite speeds > 0 m/s, got {list(knots)}")
    if any(b <= a for a, b in zip(knots, knots[1:])):
        raise ValueError(f"damper knots must be strictly increasing, got {list(knots)}")
    return knots


class PiecewiseLinearDamper(Element):
    """Piecewise-linear force-velocity damper over the interior ``knots_m_s`` [m/s] (see the
    module docstring); ``len(knots_m_s) + 1`` slopes per branch, named by :func:`slope_names`."""

    def __init__(self, knots_m_s: Sequence[float] = (), smoothing: float = 0.0) -> None:
        self.knots = check_knots(knots_m_s)
        if not (math.isfinite(smoothing) and smoothing >= 0):
            raise ValueError(f"smoothing must be a speed >= 0 m/s, got {smoothing!r}")
        self.smoothing = float(smoothing)
        rebound, compression = slope_names(self.n_segments)
        self.parameters = tuple(
            Quantity(name, "N*s/m", f"{branch} slope of segment {i} of the damper characteristic", 1000.0, 0.0,
                     MAX_SLOPE)
            for branch, names in (("rebound", rebound), ("compression", compression))
            for i, name in enumerate(names)
        )  # fmt: skip

    @property
    def n_segments(self) -> int:
        """Segments per branch (the last one open)."""
        return len(self.knots) + 1

    def _ramp(self, s: ca.SX) -> ca.SX:
        if self.smoothing == 0.0:
            return ca.fmax(s, 0)
        return (s + ca.sqrt(s**2 + self.smoothing**2)) / 2

    def branch_force(self, speed: ca.SX, slopes: Sequence[ca.SX]) -> ca.SX:
        """``Σ_i slopes_i ramp_i(speed)`` [N]: one branch at the speed ``speed`` [m/s] (0 for speed <= 0)."""
        edges = (0.0, *self.knots)
        total = ca.SX(0)
        for i, slope in enumerate(slopes):
            part = self._ramp(speed - edges[i])
            if i + 1 < len(edges):
                part = part - self._ramp(speed - edges[i + 1])
            total = total + slope * part
        return total

    def force(self, ctx: ElementContext) -> ca.SX:
        dv = ctx.kinematics["dv"]
        rebound, compression = slope_names(self.n_segments)
        return self.branch_force(dv, [ctx.p[n] for n in rebound]) - self.branch_force(
            -dv, [ctx.p[n] for n in compression]
        )

    def key(self) -> str:
        knots = ",".join(repr(k) for k in self.knots)
        smooth = f";smoothing={self.smoothing!r}" if self.smoothing else ""
        return f"PiecewiseLinearDamper({knots}{smooth})"

    def __repr__(self) -> str:
        smooth = f", smoothing={self.smoothing!r}" if self.smoothing else ""
        return f"PiecewiseLinearDamper(knots_m_s={list(self.knots)!r}{smooth})"
