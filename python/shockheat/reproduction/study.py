"""Running the study: its stages (sweep, main cases, mileage, integrator check) and eq. 10."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..analysis import thermal
from ..io.output import check_output_directory
from ..paper import PaperCase
from ..road import Road
from ..road.names import parse_road_name
from ..simulation import Scenario
from .cases import CaseOutcome, ReadingOutcome, run_isolated, summarise
from .config import CONSISTENT, LITERAL, Progress, Reading, StudyConfig, default_readings
from .figures import write_figures
from .report import write_report
from .results import StudyResults
from .tables import write_tables


# ============================================================================================
# Stages
# ============================================================================================
class _Roads:
    """Roads built once per (spec, speed, length) and shared by every reading."""

    def __init__(self, config: StudyConfig) -> None:
        self.config = config
        self.cache: dict[tuple[str, float, float], Road] = {}

    def get(self, spec: str, speed: float, duration: float) -> Road:
        key = (spec, speed, duration)
        if key not in self.cache:
            total = self.config.settle + duration
            self.cache[key] = parse_road_name(spec).build(speed, total, 1e-3, self.config.seed)
        return self.cache[key]


def _scenarios(reading: Reading, cases: Sequence[PaperCase], duration: float, config: StudyConfig,
               roads: _Roads, sigma: dict[str, float] | None = None) -> list[Scenario]:  # fmt: skip
    pset = reading.parameter_set()
    out = []
    for c in cases:
        params = {"sigma_dz": sigma[c.letter]} if sigma and c.letter in sigma else {}
        out.append(Scenario(vehicle=pset, speed=c.speed, mileage_km=c.mileage_km, duration=config.settle + duration,
                            road=roads.get(reading.road, c.speed, duration), output_step=config.dt,
                            method=config.method, fixed_step=config.fixed_step, parameters=params,
                            label=c.letter))  # fmt: skip
    return out


def run_reading(reading: Reading, cases: Sequence[PaperCase], duration: float, config: StudyConfig, roads: _Roads,
                sigma: dict[str, float] | None = None, keep: bool = False) -> ReadingOutcome:  # fmt: skip
    """Simulate the cases of one reading (one batch, failures isolated) and summarise them."""
    results = run_isolated(_scenarios(reading, cases, duration, config, roads, sigma), config.threads)
    return ReadingOutcome(
        reading, {c.letter: summarise(c.letter, r, c, config, duration, keep) for c, r in zip(cases, results)}
    )


def plan(config: StudyConfig) -> str:
    """The study's cost in simulated seconds, stated before running."""
    main = 2 * 4 * (config.settle + config.duration)
    sweep = len(config.selected_readings()) * 4 * (config.settle + config.sweep_duration)
    mileage = 2 * 2 * len(config.mileages) * (config.settle + config.sweep_duration)
    return (f"plan: main 8 runs x {config.settle + config.duration:g} s, sweep {len(config.selected_readings())} readings x 4 runs x "
            f"{config.settle + config.sweep_duration:g} s, mileage {4 * len(config.mileages)} runs; "
            f"{(main + sweep + mileage) / 3600:.1f} h of simulated time (σdz iterations re-run their cases)")  # fmt: skip


def run_study(config: StudyConfig | None = None, out: str | Path = "out/paper_reproduction",
              progress: Callable[[str], None] | None = None) -> StudyResults:  # fmt: skip
    """Run the whole study and write figures, tables and REPORT.md into ``out``.

    The configuration and the output folder are checked before anything runs; every file is
    written whole (temporary name, renamed when complete)."""
    config = config or StudyConfig()
    progress = progress or Progress()
    config.validate()
    out = check_output_directory(out, subfolders=("figures", "tables"))  # before hours of simulation
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    timings: dict[str, float] = {}
    roads = _Roads(config)
    cases = config.cases()
    progress(plan(config))

    # 1. sweep of readings (short records); the base readings also give the iterated σdz
    t0 = time.perf_counter()
    sweep: list[ReadingOutcome] = []
    readings = config.selected_readings()
    for i, reading in enumerate(readings, 1):
        outcome = run_reading(reading, cases, config.sweep_duration, config, roads)
        sweep.append(outcome)
        counts = {"failed": sum(not c.ok for c in outcome.cases.values()), "fell": len(outcome.fallen),
                  "runaway": sum(c.runaway for c in outcome.cases.values())}  # fmt: skip
        status = "all valid" if outcome.valid else ", ".join(f"{n} {what}" for what, n in counts.items() if n)
        progress(f"sweep {i}/{len(readings)} {reading.key}: " + ", ".join(
            f"{k} {c.psr:.4g} W" if c.ok else f"{k} failed" for k, c in outcome.cases.items()) + f" [{status}]")  # fmt: skip
    timings["sweep"] = time.perf_counter() - t0

    # 2. main cases, long records, σdz from an iteration on the sweep-length record
    t0 = time.perf_counter()
    main: dict[str, ReadingOutcome] = {}
    for vehicle, key in ((LITERAL, "literal"), (CONSISTENT, "consistent")):
        reading = replace(next(r for r in default_readings() if r.key == key), road=config.road)
        sigma = None
        if reading.parameter_set().sigma_dz == "iterate":
            short = next((s for s in sweep if s.reading == reading), None)
            if short is None:
                short = run_reading(reading, cases, config.sweep_duration, config, roads)
            sigma = {k: c.sigma_dz for k, c in short.cases.items() if math.isfinite(c.sigma_dz)}
        main[vehicle] = run_reading(reading, cases, config.duration, config, roads, sigma=sigma, keep=True)
        progress(f"main cases {vehicle} ({config.settle + config.duration:g} s each): " + ", ".join(
            f"{k} {c.psr:.4g} W" if c.ok else f"{k} failed" for k, c in main[vehicle].cases.items()))  # fmt: skip
    timings["main"] = time.perf_counter() - t0

    # 3. heat flux against mileage
    t0 = time.perf_counter()
    mileage: dict[str, dict[float, dict[float, CaseOutcome]]] = {}
    for vehicle, key in ((LITERAL, "literal"), (CONSISTENT, "consistent")):
        reading = replace(next(r for r in default_readings() if r.key == key), road=config.road)
        mileage[vehicle] = {}
        for speed in config.speeds:
            grid = [PaperCase(f"{speed:g}@{km:g}", speed, km, math.nan) for km in config.mileages]
            outcome = run_reading(reading, grid, config.sweep_duration, config, roads)
            mileage[vehicle][speed] = {c.mileage_km: outcome.cases[c.letter] for c in grid}
        progress(f"mileage {vehicle}: {len(config.mileages)} mileages x {len(config.speeds)} speeds")
    timings["mileage"] = time.perf_counter() - t0

    # 4. the integrator against CVODES, and thermal
    t0 = time.perf_counter()
    check = method_check(config, roads, config.check_duration) if config.check_duration > 0 else []
    roads.cache.clear()
    timings["method_check"] = time.perf_counter() - t0
    if check:
        progress("integrator check: " + ", ".join(f"{r['reading']} {r['case']} {r['rel_diff']:.1e}" for r in check))
    thermal_rows = temperature_rise_rows(main, config)
    results = StudyResults(config, main, sweep, mileage, thermal_rows, timings, check)

    # 5. outputs
    t0 = time.perf_counter()
    results.files += write_tables(results, out)
    results.files += write_figures(results, out)
    timings["outputs"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - start
    results.files.append(write_report(results, out))
    progress(f"wrote {len(results.files)} files into {out} (total {timings['total']:.1f} s)")
    return results


def method_check(config: StudyConfig, roads: _Roads, duration: float = 20.48) -> list[dict[str, Any]]:
    """Psr of B and D for the two base readings with the study's integrator and with CVODES
    (rtol 1e-8, atol 1e-11) on a short record: the relative difference bounds the integrator's
    share of every Psr in the study."""
    rows = []
    short = replace(config, settle=min(config.settle, 5.12))
    for key in ("literal", "consistent"):
        reading = replace(next(r for r in default_readings() if r.key == key), road=config.road)
        cases = [c for c in config.cases() if c.letter in ("B", "D")]
        base = _scenarios(reading, cases, duration, short, roads, sigma={c.letter: 0.01 for c in cases})
        ref = [replace(s, method="cvodes", rtol=1e-8, atol=1e-11) for s in base]
        got = run_isolated(base + ref, config.threads)
        for c, a, b in zip(cases, got[: len(cases)], got[len(cases) :]):
            if isinstance(a, BaseException) or isinstance(b, BaseException):
                rows.append(
                    {
                        "reading": key,
                        "case": c.letter,
                        "psr_method": math.nan,
                        "psr_cvodes": math.nan,
                        "rel_diff": math.nan,
                    }
                )
                continue
            pa, pb = a.mean_heat_flux, b.mean_heat_flux
            rows.append(
                {
                    "reading": key,
                    "case": c.letter,
                    "psr_method": pa,
                    "psr_cvodes": pb,
                    "rel_diff": abs(pa - pb) / abs(pb),
                }
            )
    roads.cache.clear()
    return rows


# ============================================================================================
# Thermal (eq. 10)
# ============================================================================================
def temperature_rise_rows(main: dict[str, ReadingOutcome], config: StudyConfig) -> list[dict[str, Any]]:
    """Δt = P̄/(α S) [K] for every main case, α in ``config.alphas`` and at the Churchill-Bernstein
    α for an air speed ``air_speed_fraction`` x vehicle speed, S in ``config.areas``."""
    rows = []
    for vehicle, outcome in main.items():
        for letter, c in outcome.cases.items():
            alpha_cb = thermal.convection_coefficient(config.air_speed_fraction * c.speed, config.damper_diameter)
            for alpha, source in [(a, "stated") for a in config.alphas] + [(alpha_cb, "Churchill-Bernstein")]:
                for area in config.areas:
                    dT = thermal.steady_temperature_rise(c.psr, alpha, area) if c.ok else math.nan
                    rows.append({"vehicle": vehicle, "case": letter, "speed_m_s": c.speed, "mileage_km": c.mileage_km,
                                 "Psr_W": c.psr, "alpha_W_m2K": alpha, "alpha_source": source, "S_m2": area, "dT_K": dT})  # fmt: skip
    return rows
