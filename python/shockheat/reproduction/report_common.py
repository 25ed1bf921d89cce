"""What every section of REPORT.md shares: the numbers computed once, and small formatting helpers."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import analysis
from ..parameters import load_parameter_set
from ..road import iso8608_gd0
from ..road.names import RoadName, parse_road_name
from .cases import PAPER_PSR, RATIOS, ReadingOutcome
from .config import CONSISTENT, LITERAL, StudyConfig
from .results import StudyResults
from .tables import _fmt

#: A ratio "reproduces" the paper's when within this relative tolerance.
RATIO_TOLERANCE = 0.10


def speed_exponent(psr_high: float, psr_low: float, v_high: float, v_low: float) -> float:
    """n in Psr ∝ V^n from two speeds [-] (the paper: B, D give -0.870)."""
    if not (psr_high > 0 and psr_low > 0):
        return math.nan
    return math.log(psr_high / psr_low) / math.log(v_high / v_low)


def _exponents(o: ReadingOutcome, vh: float, vl: float) -> tuple[float, float]:
    return (speed_exponent(o.psr("B"), o.psr("D"), vh, vl), speed_exponent(o.psr("C"), o.psr("E"), vh, vl))


def _damper_numbers(vehicle: str, unit: str | None = None) -> dict[str, float]:
    """Products of Table 1's damper coefficients in SI for a velocity unit (dz = 0, tanh = 0)."""
    pset = load_parameter_set(vehicle)
    if unit:
        pset = pset.replace(velocity_unit=unit)
    p = pset.model_values()
    s = p["v_scale"]
    return {
        "rebound": p["k_rebound"] * p["k5"] * s,  # N s/m
        "compression": p["k_compression"] * p["k5"] * s,  # N s/m
        "quadratic": p["k4"] * p["k5"] * s * s,  # N s^2/m^2
        "offset": p["k1"] * p["k5"],  # N
        "v_cross": (p["k_rebound"] / p["k4"]) / s
        if p["k4"]
        else math.inf,  # m/s where k23 w + k4 w|w| changes sign (rebound)
    }


def _zeta(vehicle: str, unit: str | None = None) -> float:
    """Body-mode damping ratio of the mean linear damper slope (rebound + compression)/2 [-]."""
    d = _damper_numbers(vehicle, unit)
    p = load_parameter_set(vehicle).model_values()
    return 0.5 * (d["rebound"] + d["compression"]) / (2 * math.sqrt(p["c1"] * p["m2"]))


def _iso_class_for(multiplier: float) -> str:
    """ISO 8608 class whose geometric mean Gd(n0) is nearest to multiplier x class A's [-]."""
    if not (multiplier > 0 and math.isfinite(multiplier)):
        return "—"
    k = math.log(multiplier) / math.log(4.0)
    letters = "ABCDEFGH"
    if k > 7.5:
        return f"beyond H ({multiplier:.3g} x A)"
    return letters[max(0, int(round(k)))] if k > -0.5 else f"below A ({multiplier:.3g} x A)"


def _list(keys: list[str]) -> str:
    return ", ".join(f"`{k}`" for k in keys) if keys else "none"


def _sweep(results: StudyResults, key: str) -> ReadingOutcome | None:
    return next((x for x in results.sweep if x.reading.key == key), None)


def _cases_str(o: ReadingOutcome, fmt: str = ".4g") -> str:
    return " / ".join((format(o.psr(k), fmt) if o.cases[k].ok else "failed") for k in "BCDE")


def _ratios_str(o: ReadingOutcome) -> str:
    return ", ".join(f"{n} = {_fmt(o.ratio(n), 3)}" for n, _, _ in RATIOS)


ISO8608_N0_STR = "0.1 cycles/m"


def iso8608_gd0_str(road_class: str) -> str:
    return f"{iso8608_gd0(road_class) * 1e6:g}·10⁻⁶ m³"


@dataclass(frozen=True)
class ReportContext:
    """The study's results with the numbers several sections use, computed once.

    ``lit``, ``con``: the main cases of the literal and consistent sets; ``vh``, ``vl``: the two
    speeds [m/s]; ``road``: the main cases' road; ``T``: stage timings [s]; ``nd``, ``neff``:
    segments and effective averages of the main analysis; ``sweep_nd``: segments of a sweep
    record; ``err``: the B&P errors at ``nd``; ``paper_exp``: the paper's speed exponents (new,
    worn); ``complete``/``nearest``: complete sweep readings, and sorted by distance to the
    paper's ratios; ``fb``: body-mode frequency [Hz] of the consistent set on 250 kg.
    """

    results: StudyResults
    cfg: StudyConfig
    lit: ReadingOutcome
    con: ReadingOutcome
    vh: float
    vl: float
    road: RoadName
    T: dict[str, float]
    nd: int
    neff: float
    sweep_nd: int
    err: analysis.SpectralErrors
    paper_exp: tuple[float, float]
    complete: list[ReadingOutcome]
    nearest: list[ReadingOutcome]
    fb: float

    @classmethod
    def of(cls, results: StudyResults) -> ReportContext:
        """The context of a finished study."""
        cfg = results.config
        nd = next((c.pair.n_d for o in results.main.values() for c in o.cases.values() if c.ok and c.pair), 0)
        neff = next(
            (c.pair.n_eff for o in results.main.values() for c in o.cases.values() if c.ok and c.pair), math.nan
        )
        complete = [s for s in results.sweep if s.complete]
        return cls(
            results=results,
            cfg=cfg,
            lit=results.main[LITERAL],
            con=results.main[CONSISTENT],
            vh=cfg.speeds[0],
            vl=cfg.speeds[1],
            road=parse_road_name(cfg.road),
            T=results.timings,
            nd=nd,
            neff=neff,
            sweep_nd=analysis.number_of_segments(int(round(cfg.sweep_duration / cfg.dt)), cfg.nperseg, cfg.overlap),
            err=analysis.spectral_errors(cfg.nperseg, cfg.dt, max(nd, 1)),
            paper_exp=(
                speed_exponent(PAPER_PSR["B"], PAPER_PSR["D"], 35, 10),
                speed_exponent(PAPER_PSR["C"], PAPER_PSR["E"], 35, 10),
            ),
            complete=complete,
            nearest=sorted(complete, key=lambda s: s.distance()),
            fb=math.sqrt(load_parameter_set(CONSISTENT).model_values()["c1"] / 250.0) / (2 * math.pi),
        )
