"""What every model shockheat generates code for tells about itself: names, defaults, observables.

:class:`NamedModel` derives them from three things a model defines: its ``parameters`` and
``states`` (Quantity tuples, in the order of the generated code's vectors) and ``symbolic()``
(the CasADi expressions, whose outputs name the channels).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from .observables import Observable, observables_of
from .quantities import Quantity
from .symbolic import SymbolicModel

if TYPE_CHECKING:
    from .effects import Effect


@dataclass(frozen=True)
class Symbols:
    """The symbols a model's equations are written in: time ``t``, the vectors ``x``, ``u``,
    ``p`` (CasADi SX), and the states and parameters by name."""

    t: ca.SX
    x: ca.SX
    u: ca.SX
    p: ca.SX
    states: dict[str, ca.SX]
    parameters: dict[str, ca.SX]


class NamedModel(abc.ABC):
    """Names, default values and observables of a model from its parameters, states and outputs."""

    @property
    @abc.abstractmethod
    def parameters(self) -> tuple[Quantity, ...]:
        """The parameters, in the order of the parameter vector ``p``."""

    @property
    @abc.abstractmethod
    def states(self) -> tuple[Quantity, ...]:
        """The states, in the order of the state vector ``x``."""

    @abc.abstractmethod
    def symbolic(self) -> SymbolicModel:
        """The model's CasADi expressions."""

    @property
    @abc.abstractmethod
    def driving_inputs(self) -> tuple[Quantity, ...]:
        """The two inputs every model of the contract has (``zr, zr_dot``, or the dyno's ``dz, dv``)."""

    #: The effects of the model, in order.
    effects: tuple[Effect, ...] = ()

    @property
    def command_inputs(self) -> tuple[Quantity, ...]:
        """The command inputs the effects declare (``u[2:]``), in order: a measured signal each,
        e.g. ``I_valve [A]``, its ``default`` used when no signal is given."""
        return tuple(q for e in self.effects for q in e.inputs)

    @property
    def inputs(self) -> tuple[Quantity, ...]:
        """The input vector ``u``: the driving inputs, then the command inputs."""
        return self.driving_inputs + self.command_inputs

    def default_inputs(self) -> np.ndarray:
        """``u`` with the driving inputs at 0 and every command input at its default [SI]."""
        return np.array([0.0] * len(self.driving_inputs) + [q.default for q in self.command_inputs], dtype=float)

    @property
    def parameter_names(self) -> list[str]:
        return [q.name for q in self.parameters]

    @property
    def state_names(self) -> list[str]:
        return [q.name for q in self.states]

    @property
    def outputs(self) -> tuple[Quantity, ...]:
        return self.symbolic().outputs

    @property
    def output_names(self) -> list[str]:
        return [q.name for q in self.outputs]

    @property
    def observables(self) -> tuple[Observable, ...]:
        """The measurable channels among this model's outputs, with their sensor noise."""
        return observables_of(self.output_names)

    def _declare_symbols(self) -> Symbols:
        """Fresh symbols for ``symbolic()``: one per state, input and parameter."""
        x = ca.SX.sym("x", len(self.states))
        p = ca.SX.sym("p", len(self.parameters))
        return Symbols(
            t=ca.SX.sym("t"),
            x=x,
            u=ca.SX.sym("u", len(self.inputs)),
            p=p,
            states={q.name: x[i] for i, q in enumerate(self.states)},
            parameters={q.name: p[i] for i, q in enumerate(self.parameters)},
        )

    def default_parameters(self) -> np.ndarray:
        """Default parameter vector [SI]: every parameter at its declared default."""
        return np.array([q.default for q in self.parameters], dtype=float)
