"""What every model shockheat generates code for tells about itself: names, defaults, observables.

:class:`NamedModel` derives them from three things a model defines: its ``parameters`` and
``states`` (Quantity tuples, in the order of the generated code's vectors) and ``symbolic()``
(the CasADi expressions, whose outputs name the channels).
"""

from __future__ import annotations

import abc

import numpy as np

from .observables import Observable, observables_of
from .quantities import Quantity
from .symbolic import SymbolicModel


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

    def default_parameters(self) -> np.ndarray:
        """Default parameter vector [SI]: every parameter at its declared default."""
        return np.array([q.default for q in self.parameters], dtype=float)
