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
    requested, for the parameters ``sensitivity_parameters``; ``sigma_dz`` [m] the value used;
    ``warnings``: where the run left the range in which the model describes a real car (the
    tyre cubic's far rest point, the tyre in tension, travel beyond the stated limit, the damper
    injecting energy; see :mod:`~shockheat.simulation.physical`), one sentence each.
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
    warnings: list[str] = field(default_factory=list)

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

    def to_csv(self, path: str | Path, channels: Sequence[str] | None = None, every: int = 1) -> Path:
        """Write the result in the measurement format (``.csv``, ``.csv.gz`` or ``.parquet``, with
        a JSON sidecar), every ``every``-th sample; the same bytes as the run streamed by
        :func:`~shockheat.simulation.simulate_to_file`."""
        from ..io.stream import MeasurementWriter

        names = list(channels) if channels is not None else list(self.channels)
        for name in names:
            self[name]  # an unknown channel is refused by name before anything is written
        metadata = sidecar_metadata(self.scenario, self.mean_heat_flux)
        with MeasurementWriter(path, names, self.units, metadata, every=every) as writer:
            writer.write(0, self.t, {n: self.channels[n] for n in names})
            return writer.commit()


def sidecar_metadata(scenario: Scenario, mean_heat_flux: float | None) -> dict[str, Any]:
    """The sidecar of a simulated measurement: speed [m/s], mileage [km], vehicle, kind and a
    description stating the method and the mean heat flux [W] (when known)."""
    psr = "" if mean_heat_flux is None else f"; mean heat flux {mean_heat_flux:.6g} W"
    return {
        "speed_m_s": scenario.speed,
        "mileage_km": scenario.mileage_km,
        "vehicle": scenario.parameter_set().name,
        "kind": "vehicle",
        "description": f"shockheat simulation ({scenario.method}){psr}",
    }
