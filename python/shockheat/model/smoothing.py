"""Smooth replacements of ``max`` and switches for the laws of effects and elements.

The right-hand side must stay continuously differentiable for CVODES and for the generated
Jacobians, so the effects replace a hard ``max(a, b)`` by a hyperbola of width ``w`` and a hard
threshold by a power of the positive part (``max(0, x)**n`` with ``n >= 2`` is C¹).
"""

from __future__ import annotations

import casadi as ca


def smooth_max(a: ca.SX, b: ca.SX, width: ca.SX) -> ca.SX:
    """``(a + b + sqrt((a - b)**2 + width**2)) / 2``: ``max(a, b)`` rounded over ``|a - b| ~ width``.

    Always ``>= max(a, b)``; the excess is ``width/2`` at ``a = b`` and ``width**2 / (4|a - b|)``
    far from it. ``a``, ``b``, ``width`` in one unit.
    """
    return (a + b + ca.sqrt((a - b) ** 2 + width**2)) / 2


def positive_power(x: ca.SX, n: ca.SX) -> ca.SX:
    """``max(0, x)**n``: exactly zero for ``x <= 0`` (also in its derivatives, which an
    ``if_else`` keeps free of the ``log(x)`` of ``d(x**n)/dn``), C¹ at 0 for ``n > 1``."""
    return ca.if_else(x > 0, ca.fmax(x, 0) ** n, 0)


def excess_over_smooth_max(a: ca.SX, width: ca.SX) -> ca.SX:
    """``a - smooth_max(a, 0, width)`` (``<= 0``), free of the cancellation of the difference for
    ``a >> width``: ``(a - r)/2 = -width**2 / (2 (a + r))`` with ``r = sqrt(a**2 + width**2)``."""
    r = ca.sqrt(a**2 + width**2)
    return ca.if_else(a > 0, -(width**2) / (2 * (a + r)), (a - r) / 2)
