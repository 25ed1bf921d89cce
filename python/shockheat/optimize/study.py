"""The damper-design study: Pareto fronts of heat against comfort, optimal characteristics, the
semi-active bound, for two speeds and two mileages of one vehicle on one road record.

:func:`run_design_study` computes everything (:class:`DesignStudy`); :mod:`.study_report`
draws the figures and writes ``REPORT.md`` from it. Every number in the report comes from here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

from .. import Scenario, simulate
from ..analysis.comfort import ride_metrics
from ..road import road_from_name
from .limits import DesignLimits
from .problem import DamperDesign
from .result import DesignResult, InfeasibleDesignError
from .semi_active import SemiActiveBound, SemiActiveResult
from .verify import verify_design


@dataclass(frozen=True)
class StudyConfig:
    """What the study computes.

    ``vehicle``; ``road`` (a road name) with ``seed``; ``duration`` [s] of the record;
    ``speeds`` [m/s]; ``mileages`` [km]; ``comfort_factors``: the comfort limits of each front as
    multiples of the Wk-weighted RMS of the least-heat linear damper without a comfort limit (the
    front's end; tighter limits trade heat for comfort); ``tyre_load_limit`` [-];
    ``semi_active_mileages`` [km]: the conditions that get the semi-active bound (at the vehicle's
    own comfort), with ``control_interval`` [s] and ``damping_range`` [N·s/m].
    """

    vehicle: str = "zastava1100-consistent"
    road: str = "iso-B"
    seed: int = 1
    duration: float = 2.56
    speeds: tuple[float, ...] = (10.0, 35.0)
    mileages: tuple[float, ...] = (0.0, 200_000.0)
    comfort_factors: tuple[float, ...] = (0.98, 0.8, 0.68, 0.64)
    tyre_load_limit: float = 1.0 / 3.0
    semi_active_mileages: tuple[float, ...] = (0.0,)
    control_interval: float = 0.02
    damping_range: tuple[float, float] = (200.0, 20_000.0)


@dataclass(frozen=True)
class DesignRow:
    """One design of one condition: the optimiser's account and the core's re-simulation.

    ``kind``: ``"vehicle"`` (its own damper, core only), ``"linear"`` (rebound and compression
    slopes of eq. 3), ``"piecewise"``; ``comfort_limit`` [m/s^2] or ``None``; ``heat`` [W] and
    ``metrics`` (ride metrics by name, SI) on the core; ``optimiser_heat`` [W]; ``design`` the
    result (``None`` for the vehicle); ``infeasible``: the solver's message where no damper met
    the limits (then ``heat`` and ``metrics`` are those of the best reachable value only).
    """

    kind: str
    comfort_limit: float | None
    heat: float
    metrics: dict[str, float]
    optimiser_heat: float | None = None
    design: DesignResult | None = None
    infeasible: str = ""


@dataclass
class Condition:
    """One speed [m/s] and mileage [km]: the vehicle's own damper, the designs, the bound."""

    speed: float
    mileage_km: float
    scenario: Scenario
    rows: list[DesignRow] = field(default_factory=list)
    semi_active: SemiActiveResult | None = None


@dataclass
class DesignStudy:
    """Everything the report shows."""

    config: StudyConfig
    conditions: list[Condition]


def _drive(config: StudyConfig, speed: float, mileage: float) -> Scenario:
    road = road_from_name(config.road, speed, config.duration, seed=config.seed)
    return Scenario(vehicle=config.vehicle, speed=speed, mileage_km=mileage, road=road, duration=config.duration)


def _row(kind: str, limit: float | None, design: DamperDesign, scenario: Scenario) -> DesignRow:
    try:
        result = design.solve()
    except InfeasibleDesignError as err:
        return DesignRow(kind, limit, float("nan"), {"weighted_acceleration_rms": err.best}, infeasible=err.reason)
    drive = verify_design(result, scenario, length_factor=1.0).design_drive
    return DesignRow(kind, limit, drive.heat, drive.metrics, result.objective, result)


def run_design_study(config: StudyConfig, progress: Callable[[str], None] = print) -> DesignStudy:
    """Compute the study (``progress`` gets a line per design)."""
    conditions = []
    for mileage in config.mileages:
        for speed in config.speeds:
            scenario = _drive(config, speed, mileage)
            own = simulate(dataclasses.replace(scenario, output_step=1e-3))
            own_metrics = dataclasses.asdict(ride_metrics(own))
            cond = Condition(speed, mileage, scenario, [DesignRow("vehicle", None, own.mean_heat_flux, own_metrics)])
            a_own = own_metrics["weighted_acceleration_rms"]
            free = DesignLimits(weighted_acceleration_rms=None, tyre_load_ratio=config.tyre_load_limit)
            cond.rows.append(_row("linear", None, DamperDesign(scenario, limits=free), scenario))
            progress(f"{speed:g} m/s, {mileage:g} km, linear, no comfort limit: {_brief(cond.rows[-1])}")
            a_free = cond.rows[-1].metrics["weighted_acceleration_rms"]
            for factor in config.comfort_factors:
                limits = DesignLimits(weighted_acceleration_rms=factor * a_free, tyre_load_ratio=config.tyre_load_limit)
                cond.rows.append(_row("linear", limits.active()["weighted_acceleration_rms"],
                                      DamperDesign(scenario, limits=limits), scenario))  # fmt: skip
                progress(f"{speed:g} m/s, {mileage:g} km, linear, a_w <= {factor:g} x free: {_brief(cond.rows[-1])}")
            limits = DesignLimits(weighted_acceleration_rms=a_own, tyre_load_ratio=config.tyre_load_limit)
            cond.rows.append(_row("piecewise", a_own, DamperDesign.piecewise(scenario, limits=limits), scenario))
            progress(f"{speed:g} m/s, {mileage:g} km, piecewise, a_w <= own: {_brief(cond.rows[-1])}")
            if mileage in config.semi_active_mileages:
                bound = SemiActiveBound(scenario, limits, config.damping_range, config.control_interval)
                cond.semi_active = bound.solve()
                progress(f"{speed:g} m/s, {mileage:g} km, semi-active bound: {cond.semi_active.objective:.4g} W "
                         f"({cond.semi_active.status}, {cond.semi_active.solve_time:.1f} s)")  # fmt: skip
            conditions.append(cond)
    return DesignStudy(config, conditions)


def _brief(row: DesignRow) -> str:
    if row.infeasible:
        return "infeasible"
    return f"{row.heat:.4g} W at a_w {row.metrics['weighted_acceleration_rms']:.4g} m/s^2"
