"""The result of one simulation: named channels with units, and their sensitivities."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..road import Road, polyharmonic_good_asphalt

if TYPE_CHECKING:
    from ..analysis.comfort import RideMetrics
    from .scenario import Scenario


@dataclass
class SimulationResult:
    """Named channels of one simulation, with units (``result["F_sh"]``, ``result.unit("F_sh")``).

    ``t`` [s]; ``channels`` by name; ``units`` by name; ``sensitivities[name]`` an array
    (time, parameter) of d channel / d parameter [channel unit per parameter unit] when
    requested, for the parameters ``sensitivity_parameters``; ``sigma_dz`` [m] the value used
    (``None`` for a damper without the position factor of eq. 3).
    """

    scenario: Scenario
    t: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    parameters: dict[str, float]
    sigma_dz: float | None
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

    def ride_metrics(self) -> RideMetrics:
        """Comfort, road holding and travel of this drive
        (:func:`shockheat.analysis.comfort.ride_metrics`): ISO 2631-1 Wk-weighted RMS body
        acceleration [m/s^2], RMS dynamic tyre load over the static load [-], RMS and peak
        suspension travel [m]."""
        from ..analysis.comfort import ride_metrics

        return ride_metrics(self)

    @property
    def weighted_acceleration_rms(self) -> float:
        """ISO 2631-1 Wk-weighted RMS body acceleration [m/s^2] of the whole record."""
        return self.ride_metrics().weighted_acceleration_rms

    def to_csv(
        self, path: str | Path, channels: Sequence[str] | None = None, metadata: Mapping[str, Any] | None = None
    ) -> Path:
        """Write the result in the measurement format (CSV with a JSON sidecar).

        The sidecar states how the run was made: vehicle, speed, mileage, road (its description),
        effects, parameter overrides, method and the shockheat version; ``metadata`` adds or
        replaces sidecar keys (e.g. ``road_name`` and ``road_seed``, which only the caller knows).
        """
        from .. import __version__
        from ..io import write_measurement

        names = list(channels) if channels is not None else list(self.channels)
        scenario = self.scenario
        pset = scenario.parameter_set()
        road = scenario.road if isinstance(scenario.road, Road) else polyharmonic_good_asphalt(seed=0)
        sidecar: dict[str, Any] = {
            "speed_m_s": scenario.speed,
            "mileage_km": scenario.mileage_km,
            "vehicle": pset.name,
            "kind": "vehicle",
            "description": f"shockheat simulation ({scenario.method}); mean heat flux {self.mean_heat_flux:.6g} W",
            "road": road.describe(),
            "effects": [effect.name for effect in scenario.model().effects],
            "parameters": {name: float(value) for name, value in scenario.parameters.items()},
            "method": scenario.method,
            "shockheat_version": __version__,
        }
        sidecar.update(metadata or {})
        written: Path = write_measurement(
            path, self.t, {n: self[n] for n in names}, {n: self.units[n] for n in names}, sidecar
        )
        return written
