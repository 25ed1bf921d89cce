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
    (``None`` for a damper without the position factor of eq. 3);
    ``warnings``: where the run left the range in which the model describes a real car (the
    tyre cubic's far rest point, the tyre in tension, travel beyond the stated limit, the damper
    injecting energy; see :mod:`~shockheat.simulation.physical`), one sentence each.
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
        self,
        path: str | Path,
        channels: Sequence[str] | None = None,
        every: int = 1,
        metadata: Mapping[str, Any] | None = None,
    ) -> Path:
        """Write the result in the measurement format (``.csv``, ``.csv.gz`` or ``.parquet``, with
        a JSON sidecar), every ``every``-th sample; the same bytes as the run streamed by
        :func:`~shockheat.simulation.simulate_to_file`. The sidecar states how the run was made
        (:func:`sidecar_metadata`); ``metadata`` adds or replaces sidecar keys (e.g. ``road_name``
        and ``road_seed``, which only the caller knows)."""
        from ..io.stream import MeasurementWriter

        names = list(channels) if channels is not None else list(self.channels)
        for name in names:
            self[name]  # an unknown channel is refused by name before anything is written
        sidecar = {**sidecar_metadata(self.scenario, self.mean_heat_flux), **(metadata or {})}
        with MeasurementWriter(path, names, self.units, sidecar, every=every) as writer:
            writer.write(0, self.t, {n: self.channels[n] for n in names})
            return writer.commit()


def sidecar_metadata(scenario: Scenario, mean_heat_flux: float | None) -> dict[str, Any]:
    """The sidecar of a simulated measurement: how the run was made. Speed [m/s], mileage [km],
    vehicle, kind, a description stating the method and the mean heat flux [W] (when known), the
    road (its description), the effects, the parameter overrides [SI], the method and the
    shockheat version."""
    from .. import __version__

    road = scenario.road if isinstance(scenario.road, Road) else polyharmonic_good_asphalt(seed=0)
    psr = "" if mean_heat_flux is None else f"; mean heat flux {mean_heat_flux:.6g} W"
    return {
        "speed_m_s": scenario.speed,
        "mileage_km": scenario.mileage_km,
        "vehicle": scenario.parameter_set().name,
        "kind": "vehicle",
        "description": f"shockheat simulation ({scenario.method}){psr}",
        "road": road.describe(),
        "effects": [effect.name for effect in scenario.model().effects],
        "parameters": {name: float(value) for name, value in scenario.parameters.items()},
        "method": scenario.method,
        "shockheat_version": __version__,
    }
