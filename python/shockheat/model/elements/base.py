"""The interface of a force element of the quarter car (spring, damper, tyre).

An element is a small object that declares its own parameters (:class:`~shockheat.model.Quantity`
tuples, in the order they take in the model's parameter vector) and gives its force and stored
energy as CasADi expressions of the symbolic context. Swapping an element (for instance a general
force-velocity damper for the Demić–Belingardi law) is passing another instance to
:class:`~shockheat.model.QuarterCar`.

Sign conventions: z positive up from the static equilibrium; suspension deflection
``dz = z2 - z1`` (extension positive), ``dv = v2 - v1``; tyre deflection ``D = z1 - zr``. A
positive element force acts *up* on the unsprung mass and *down* on the sprung mass
(``m1 z1'' = F_s + F_sh - F_t``, ``m2 z2'' = -F_s - F_sh``, paper eqs. 5-6).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from ..quantities import Quantity


@dataclass(frozen=True)
class ElementContext:
    """What an element's law may read, all symbolic and SI.

    ``kinematics``: ``dz`` [m], ``dv`` [m/s], ``D`` [m], ``D_dot`` [m/s]; ``p``: parameter symbols
    by name; ``static_load`` [N]: the weight ``(m1 + m2) g`` the tyre carries at rest.
    """

    kinematics: Mapping[str, ca.SX]
    p: Mapping[str, ca.SX]
    static_load: ca.SX


class Element(ABC):
    """A force law with its parameters. Subclasses set ``parameters`` and implement :meth:`force`."""

    #: The element's parameters, in the order they take in the parameter vector.
    parameters: tuple[Quantity, ...] = ()

    @abstractmethod
    def force(self, ctx: ElementContext) -> ca.SX:
        """The element force [N] in the sign convention of the module docstring."""

    def energy(self, ctx: ElementContext) -> ca.SX:
        """Energy [J] stored in the element, zero at the reference deflection (default: none,
        a purely dissipative element)."""
        return ca.SX(0)

    def lift_off_correction(self, ctx: ElementContext, width: ca.SX) -> ca.SX | None:
        """For a contact element (a tyre): the change [N] of its force when the contact can only
        push and carries nothing once separated, rounded over ``width`` [N] of contact force;
        None (the default) where the law has no separation point of its own, and a lift-off can
        only clip the contact force it gives."""
        return None

    def key(self) -> str:
        """What distinguishes this element's equations (enters the model's identity)."""
        return type(self).__name__

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"
