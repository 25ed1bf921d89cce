"""Check a designed damper on the C++ core: the real switch, its energy balance, a longer drive.

The optimiser's model smooths the rebound/compression switch and integrates with a fixed RK4 step;
:func:`verify_design` re-simulates the written parameter set with CVODES and the switch as it is,
over the design drive and over a drive ``length_factor`` times longer on the same road, so a
design that only works on its own record (a suspension that packs down and stays locked, a
transient the record ends in) shows.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import Scenario, SimulationResult, simulate
from ..analysis.comfort import ride_metrics
from ..errors import InputError
from .result import DesignResult


@dataclass(frozen=True)
class DriveCheck:
    """One drive of the designed damper on the core.

    ``duration`` [s]; ``heat`` [W] mean damper heat flux (eq. 9); ``metrics`` the ride metrics by
    name (units: :data:`~shockheat.optimize.limits.CONSTRAINT_UNITS`); ``energy_residual`` [J]
    ``W_road - (A + A_other + E - E(0))`` at the end, zero for the exact equations, and
    ``road_work`` [J] ``W_road`` to compare it with; ``mean_travel_by_quarter`` [m] the mean
    suspension deflection over each quarter of the drive (a drift shows packing down).
    """

    duration: float
    heat: float
    metrics: dict[str, float]
    energy_residual: float
    road_work: float
    mean_travel_by_quarter: tuple[float, float, float, float]


@dataclass(frozen=True)
class DesignCheck:
    """The design drive and the longer drive, both on the core."""

    design_drive: DriveCheck
    longer_drive: DriveCheck


def _check(result: SimulationResult) -> DriveCheck:
    quarters = np.array_split(result["dz"], 4)
    residual = result["W_road"][-1] - (result["A"][-1] + result["A_other"][-1] + result["E"][-1] - result["E"][0])
    means = tuple(float(np.mean(q)) for q in quarters)
    return DriveCheck(
        duration=result.duration,
        heat=result.mean_heat_flux,
        metrics=dataclasses.asdict(ride_metrics(result)),
        energy_residual=float(residual),
        road_work=float(result["W_road"][-1]),
        mean_travel_by_quarter=(means[0], means[1], means[2], means[3]),
    )


def verify_design(
    design: DesignResult, scenario: Scenario, length_factor: float = 4.0, output_step: float = 1e-3
) -> DesignCheck:
    """Re-simulate ``design`` on the core over ``scenario``'s drive and one ``length_factor``
    times longer; ``output_step`` [s] of the re-simulation (the comfort metric filters samples)."""
    if not length_factor >= 1.0:
        raise InputError(f"length_factor must be >= 1, got {length_factor!r}", key="length_factor")
    vehicle = design.to_parameter_set()
    drive = dataclasses.replace(scenario, vehicle=vehicle, output_step=output_step)
    longer = dataclasses.replace(drive, duration=scenario.duration * length_factor)
    return DesignCheck(_check(simulate(drive)), _check(simulate(longer)))
