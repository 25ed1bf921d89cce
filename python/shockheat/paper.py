"""The four cases of the paper and its reported mean heat flux (Data analysis section)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .parameters import ParameterSet
from .road import Road
from .simulation import Scenario


@dataclass(frozen=True)
class PaperCase:
    """A case of the paper: letter, vehicle speed [m/s], mileage [km], reported Psr [W]."""

    letter: str
    speed: float
    mileage_km: float
    reported_mean_heat_flux: float

    @property
    def description(self) -> str:
        state = "new" if self.mileage_km == 0 else f"{self.mileage_km:,.0f} km"
        return f"{self.letter}: {self.speed:g} m/s, {state}"

    def scenario(
        self, vehicle: str | ParameterSet = "zastava1100-paper", road: Road | None = None, **kwargs: Any
    ) -> Scenario:
        """The case as a :class:`~shockheat.Scenario` (further Scenario fields as keywords)."""
        return Scenario(vehicle=vehicle, speed=self.speed, mileage_km=self.mileage_km, road=road,
                        label=self.description, **kwargs)  # fmt: skip


#: B, C, D, E with the mean heat flux the paper reports (680.878, 227.549, 2024.819, 547.802 W).
PAPER_CASES = (
    PaperCase("B", 35.0, 0.0, 680.878),
    PaperCase("C", 35.0, 200_000.0, 227.549),
    PaperCase("D", 10.0, 0.0, 2024.819),
    PaperCase("E", 10.0, 200_000.0, 547.802),
)
