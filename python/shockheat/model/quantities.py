"""Named, unit-carrying descriptions of a model's states, parameters and outputs."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Quantity:
    """A named scalar of the model.

    ``default`` is the initial value of a state or the default value of a parameter; ``lower`` and
    ``upper`` are a parameter's physical bounds (inclusive, in ``unit``): every value a run is
    given is checked against them before it starts
    (:func:`~shockheat.parameters.check_parameter_bounds`), and fitting and design keep inside
    them; a declaration states beside it where its bounds come from. ``off`` is the value of an
    effect parameter for which the effect vanishes (so the base model nests inside the extended
    one).
    """

    name: str
    unit: str
    description: str = ""
    default: float = 0.0
    lower: float = -math.inf
    upper: float = math.inf
    off: float | None = None

    @property
    def label(self) -> str:
        """The channel label ``name [unit]`` used in results and files."""
        return f"{self.name} [{self.unit}]"

    def as_dict(self) -> dict[str, str | float]:
        out: dict[str, str | float] = {
            "name": self.name,
            "unit": self.unit,
            "description": self.description,
            "default": self.default,
        }
        if math.isfinite(self.lower):
            out["lower"] = self.lower
        if math.isfinite(self.upper):
            out["upper"] = self.upper
        if self.off is not None:
            out["off"] = self.off
        return out
