"""The symbolic model: the single description code generation, optimisation and estimation use."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .quantities import Quantity


@dataclass(frozen=True, eq=False)
class SymbolicModel:
    """The quarter car's equations as CasADi SX, all SI.

    ``t`` time [s]; ``x`` (nx) states; ``u`` (nu) inputs; ``p`` (np) parameters; ``rhs`` (nx) the
    time derivatives ``dx/dt = rhs(t, x, u, p)``; ``y`` (ny) the output channels; ``g`` the
    switching functions (may be 0×1). ``states``, ``inputs``, ``parameters``, ``outputs`` describe
    the entries in order. ``initial_state`` (nx) is the state at the start of every run as an
    expression of ``p``: velocities and quadratures 0, effect states at their initial expression
    (e.g. ``T_sh(0) = T_amb``); its two position entries ``z1, z2`` are 0 placeholders, as the
    positions of the rest point are found numerically
    (:meth:`shockheat.model.QuarterCar.rest_point`).
    """

    t: ca.SX
    x: ca.SX
    u: ca.SX
    p: ca.SX
    rhs: ca.SX
    y: ca.SX
    g: ca.SX
    states: tuple[Quantity, ...]
    inputs: tuple[Quantity, ...]
    parameters: tuple[Quantity, ...]
    outputs: tuple[Quantity, ...]
    initial_state: ca.SX

    def state(self, name: str) -> ca.SX:
        """The state symbol called ``name``."""
        return self.x[_index(self.states, name, "state")]

    def parameter(self, name: str) -> ca.SX:
        """The parameter symbol called ``name``."""
        return self.p[_index(self.parameters, name, "parameter")]

    def output(self, name: str) -> ca.SX:
        """The output expression called ``name``."""
        return self.y[_index(self.outputs, name, "output")]

    def input(self, name: str) -> ca.SX:
        """The input symbol called ``name``."""
        return self.u[_index(self.inputs, name, "input")]


def _index(quantities: tuple[Quantity, ...], name: str, kind: str) -> int:
    for i, q in enumerate(quantities):
        if q.name == name:
            return i
    raise KeyError(f"no {kind} {name!r}; the model has {', '.join(q.name for q in quantities)}")
