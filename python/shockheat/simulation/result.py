"""The result of one simulation: named channels with units, and their sensitivities."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .scenario import Scenario


@dataclass
class SimulationResult:
    """Named channels of one simulation, with units (``result["F_sh"]``, ``result.unit("F_sh")``).

    ``t`` [s]; ``channels`` by name; ``units`` by name; ``sensitivities[name]`` an array
    (time, parameter) of d channel / d parameter [channel unit per parameter unit] when
    requested, for the parameters ``sensitivity_parameters``; ``sigma_dz`` [m] the value used.
    """

    scenario: Scenario
    t: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    parameters: dict[str, float]
    sigma_dz: float
    stats: dict[str, Any]
    sensitivities: dict[str, np.ndarray] = field(default_factory=dict)
    sensitivity_parameters: tuple[str, ...] = ()

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel {name!r}; channels: {', '.join(self.channels)}") from None

    def unit(self, name: str) -> str:
        return "s" if name == "t" else self.units[name]

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def mean_heat_flux(self) -> float:
        """Mean damper heat flux ``Psr = (1/T) ∫ P dt = A(T)/T`` [W] (eq. 9), from the exact
        quadrature state A of eq. 7."""
        A = self.channels["A"]
        return float((A[-1] - A[0]) / self.duration)

    def to_csv(self, path: str | Path, channels: Sequence[str] | None = None) -> Path:
        """Write the result in the measurement format (CSV with a JSON sidecar)."""
        from ..io import write_measurement

        names = list(channels) if channels is not None else list(self.channels)
        pset = self.scenario.parameter_set()
        metadata = {
            "speed_m_s": self.scenario.speed,
            "mileage_km": self.scenario.mileage_km,
            "vehicle": pset.name,
            "kind": "vehicle",
            "description": f"shockheat simulation ({self.scenario.method}); mean heat flux {self.mean_heat_flux:.6g} W",
        }
        written: Path = write_measurement(
            path, self.t, {n: self[n] for n in names}, {n: self.units[n] for n in names}, metadata
        )
        return written
