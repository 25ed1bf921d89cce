"""Per-case evaluation: running cases robustly, checking and summarising one run, a reading's outcome."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .. import analysis
from ..paper import PAPER_CASES, PaperCase
from ..simulation import Scenario, SimulationResult, simulate, simulate_many
from .config import Reading, StudyConfig

#: Paper's reported mean heat flux [W] (Data analysis section) by case letter.
PAPER_PSR = {c.letter: c.reported_mean_heat_flux for c in PAPER_CASES}
#: Ratios the study compares, as (name, numerator, denominator).
RATIOS = (("D/B", "D", "B"), ("B/C", "B", "C"), ("D/E", "D", "E"))
#: The paper's ratios, computed from its Psr values (2.974, 2.992, 3.696).
PAPER_RATIOS = {name: PAPER_PSR[a] / PAPER_PSR[b] for name, a, b in RATIOS}
#: The paper's heat-flux resonance (Fig. 8: "around 2.5 Hz") and the band read as "near" [Hz].
PAPER_RESONANCE_HZ = 2.5
RESONANCE_BAND_HZ = (2.0, 3.0)
#: Band searched for the |H| peak [Hz]: above the road's longest wavelengths, below the wheel hop
#: harmonics that the 0.01 s sampling still resolves.
PEAK_SEARCH_HZ = (0.5, 20.0)
#: Band of the body (sprung-mass) mode, searched for its own |H| peak [Hz]: up to 1.5 x the
#: body frequency on a rigid tyre, sqrt(c1/m2)/2pi = 2.25 Hz (any tyre in series lowers it).
BODY_BAND_HZ = (0.5, 3.4)
#: Suspension travel [m] beyond which a run is a runaway (no stops are modelled).
RUNAWAY_TRAVEL = 0.2


# ============================================================================================
# Running cases, robustly
# ============================================================================================
def _simulation_errors() -> tuple[type[BaseException], ...]:
    errors: list[type[BaseException]] = [ValueError, RuntimeError, ArithmeticError]
    try:
        from .. import _core

        errors.append(_core.SolverError)
    except (ImportError, AttributeError):  # pragma: no cover - the core provides it
        pass
    return tuple(errors)


def run_isolated(scenarios: Sequence[Scenario], threads: int = 2) -> list[SimulationResult | BaseException]:
    """``simulate_many`` as one batch; if the batch fails, each scenario alone, so a diverging
    reading becomes its own error (an exception object in the list) instead of the study's.

    A fixed-step (RK4) failure is re-run with CVODES up to 2 s past the failure time: the
    exception gets a ``confirmation`` attribute saying whether the model itself diverges or
    only the fixed step was unstable."""
    errors = _simulation_errors()
    try:
        return list(simulate_many(scenarios, threads=threads))
    except errors:
        out: list[SimulationResult | BaseException] = []
        for s in scenarios:
            try:
                out.append(simulate(s))
            except errors as err:
                if s.method == "rk4" and type(err).__name__ == "SolverError":
                    err.confirmation = _confirm_with_cvodes(s, err)  # type: ignore[attr-defined]
                out.append(err)
        return out


def _confirm_with_cvodes(scenario: Scenario, err: BaseException, max_steps: int = 50_000) -> str:
    """Re-run a case lost by the fixed-step integrator with CVODES (BDF, rtol 1e-6) up to 2 s past
    the failure, with a budget of ``max_steps`` steps (a blow-up exhausts any budget)."""
    import re

    match = re.search(r"t = ([0-9.eE+-]+) s", str(err))
    t_fail = float(match.group(1)) if match else scenario.duration
    steps = math.ceil((t_fail + 2.0) / scenario.output_step - 1e-9)  # a whole number of output steps
    duration = min(scenario.duration, steps * scenario.output_step)
    trial = replace(scenario, method="cvodes", duration=duration, max_steps=max_steps)
    try:
        simulate(trial)
    except _simulation_errors() as again:
        found = re.search(r"t = ([0-9.eE+-]+) s", str(again))
        flag = re.search(r"(CV_[A-Z_]+)", str(again))
        return (f"CVODES also fails{' (' + flag.group(1) + ')' if flag else ''}"
                + (f" at t = {float(found.group(1)):.3g} s" if found else ""))  # fmt: skip
    return f"CVODES runs to {duration:g} s: the fixed step was unstable, not the model"


def tyre_second_zero(c3: float, c4: float, c5: float) -> float | None:
    """The negative root D* [m] nearest 0 of c3 + c4 D + c5 D^2 (the equilibrium-referenced tyre
    cubic's second zero of force, a spurious rest point), or None if it has none."""
    roots = np.roots([c5, c4, c3]) if c5 != 0 else (np.array([-c3 / c4]) if c4 != 0 else np.array([]))
    real = [float(r.real) for r in np.atleast_1d(roots) if abs(r.imag) < 1e-12 and r.real < 0]
    return max(real) if real else None


def physical_check(result: SimulationResult, i0: int = 0) -> tuple[str | None, list[str], float | None]:
    """(failure or None, flags, time [s] at which the wheel fell or None) of one run from index
    ``i0`` on: non-finite values (failure); the wheel settling beyond the equilibrium-referenced
    tyre cubic's second zero of force D* (the car sinks to the cubic's far rest point near
    D = -0.99 m: a regime the model allows but no tyre has, reported with its numbers); a tyre in
    tension; travel beyond ±0.2 m."""
    flags: list[str] = []
    for name, values in result.channels.items():
        if not np.all(np.isfinite(values)):
            return f"non-finite {name}", flags, None
    p, pset = result.parameters, result.scenario.parameter_set()
    D = result["D"][i0:]
    if pset.tyre_reference == "equilibrium":
        d_star = tyre_second_zero(p["c3"], p["c4"], p["c5"])
        D_all = result["D"]
        if d_star is not None and np.any(D_all < d_star):
            tail = D[-max(1, D.size // 10) :]
            first = float(result.t[np.argmax(D_all < d_star)])
            if np.mean(tail) < d_star:
                flags.append(f"fell into the tyre cubic's far rest point at t = {first:.2f} s (D < D* = {d_star * 1e3:.2f} mm; "
                             f"mean D over the last 10 % {np.mean(tail) * 1e3:.0f} mm)")  # fmt: skip
                return None, flags, first
            flags.append(
                f"D below the tyre cubic's second zero {d_star * 1e3:.2f} mm for {100 * np.mean(D < d_star):.2f} % of the time"
            )
    else:
        from ..model.elements import static_tyre_compression

        load: Any = (p["m1"] + p["m2"]) * p["g"]
        numbers: dict[str, Any] = dict(p)  # casadi's functions take numbers where they take symbols
        delta0 = float(static_tyre_compression(load, numbers["c3"], numbers["c4"], numbers["c5"]))
        if np.any(D > delta0):
            flags.append(f"tyre in tension (would lift off) for {100 * np.mean(D > delta0):.2f} % of the time")
    travel = float(np.max(np.abs(result["dz"][i0:])))
    if travel > RUNAWAY_TRAVEL:
        flags.append(f"runaway: suspension travel {travel * 1e3:.0f} mm (no stops are modelled)")
    return None, flags, None


def damper_power_terms(result: SimulationResult, i0: int = 0) -> dict[str, np.ndarray]:
    """The damper power P = F_sh·dv [W] split by the terms of eq. 3's velocity factor:
    ``offset`` (k1), ``rebound`` (k23·w for dv > 0), ``compression`` (k23·w for dv <= 0),
    ``quadratic`` (k4·w·|w|), each times the position factor; from index ``i0`` on."""
    p = result.parameters
    dz, dv = result["dz"][i0:], result["dv"][i0:]
    a = dz / (3 * p["sigma_dz"])
    shape = result.scenario.parameter_set().damper_shape
    position = p["k5"] + p["k6"] * (np.tanh(a) if shape == "tanh" else a - a**3 / 3)
    w = p["v_scale"] * dv
    terms = {
        "offset": p["k1"] * position * dv,
        "rebound": np.where(dv > 0, p["k_rebound"] * w, 0.0) * position * dv,
        "compression": np.where(dv > 0, 0.0, p["k_compression"] * w) * position * dv,
        "quadratic": p["k4"] * w * np.abs(w) * position * dv,
    }
    total = sum(terms.values())
    scale = float(np.max(np.abs(result["P"][i0:]))) or 1.0
    if float(np.max(np.abs(total - result["P"][i0:]))) > 1e-6 * scale:  # pragma: no cover - a model change
        raise RuntimeError("damper_power_terms no longer adds up to the P channel: update it to eq. 3 of the model")
    return terms


# ============================================================================================
# Case summaries
# ============================================================================================
@dataclass
class CaseOutcome:
    """What the study keeps of one simulated case (the full result is dropped)."""

    letter: str
    speed: float
    mileage_km: float
    failure: str | None = None
    flags: list[str] = field(default_factory=list)
    fell_at: float | None = None  # [s], time the wheel fell into the tyre cubic's far rest point
    runaway: bool = False  # suspension travel beyond RUNAWAY_TRAVEL
    confirmation: str = ""  # what CVODES said about a case the fixed-step integrator lost
    psr: float = math.nan  # [W], A(T)/T over the analysed record (eq. 9 via eq. 7)
    psr_se: float = math.nan  # [W], standard error from segment means (batch means)
    psr_halves: tuple[float, float] = (math.nan, math.nan)  # [W], first and second half
    sigma_dz: float = math.nan  # [m], value used
    dv_rms: float = math.nan  # [m/s]
    p_rms: float = math.nan  # [W], rms of P
    zr_rms: float = math.nan  # [m]
    f_peak: float = math.nan  # [Hz], frequency of max |H1| (zr -> P) in PEAK_SEARCH_HZ
    f_body: float = math.nan  # [Hz], frequency of max |H1| in BODY_BAND_HZ
    h_body: float = math.nan  # [W/m], |H1| there
    f_coherence: float = math.nan  # [Hz], frequency of max γ² in PEAK_SEARCH_HZ
    road_power: float = math.nan  # [W], mean power the road puts in through the tyre
    stored_release: float = math.nan  # [W], -(E(T) - E(0))/T: stored energy given up over the record
    coherence_peak: float = math.nan  # [-], max γ² in PEAK_SEARCH_HZ
    rho_max: float = math.nan  # [-], max |ρ(τ)|
    pair: analysis.PairAnalysis | None = None
    pair_heat: analysis.PairAnalysis | None = None  # zr -> P without the offset term's power
    terms: dict[str, float] = field(default_factory=dict)  # mean [W] of each term
    terms_rms: dict[str, float] = field(default_factory=dict)  # rms [W] of each term
    negative_share: float = math.nan  # [-], ∫P⁻ / ∫P⁺
    negative_time: float = math.nan  # [-], fraction of time with P < 0
    rest_offset: float = math.nan  # [m], body rest position moved by the damper force at rest
    history: dict[str, np.ndarray] = field(default_factory=dict)  # first segment, for figures

    @property
    def ok(self) -> bool:
        return self.failure is None

    @property
    def fell(self) -> bool:
        return self.fell_at is not None

    @property
    def valid(self) -> bool:
        """Ran, stayed on the tyre's physical branch and within the travel of a real suspension."""
        return self.ok and not self.fell and not self.runaway

    @property
    def note(self) -> str:
        """A short status: '' (valid), 'fell 0.70 s', 'runaway', 'failed: ...'."""
        if not self.ok:
            return (
                f"failed ({(self.failure or '').split(':')[0]}{'; ' + self.confirmation if self.confirmation else ''})"
            )
        parts = ([f"fell {self.fell_at:.2f} s"] if self.fell else []) + (["runaway"] if self.runaway else [])
        return ", ".join(parts)


def summarise(letter: str, result: SimulationResult | BaseException, case: PaperCase, config: StudyConfig,
              duration: float, keep: bool) -> CaseOutcome:  # fmt: skip
    """Psr, its statistics, the B&P pair analysis zr -> P and checks of one run."""
    out = CaseOutcome(letter, case.speed, case.mileage_km)
    if isinstance(result, BaseException):
        out.failure = f"{type(result).__name__}: {str(result).splitlines()[0] if str(result) else ''}"
        out.confirmation = getattr(result, "confirmation", "")
        return out
    i0 = int(round(config.settle / config.dt))
    n = int(round(duration / config.dt))
    failure, flags, fell = physical_check(result, i0)
    out.failure, out.flags, out.fell_at = failure, flags, fell
    out.sigma_dz = math.nan if result.sigma_dz is None else result.sigma_dz  # None: a damper without eq. 3
    out.runaway = any(f.startswith("runaway") for f in flags)
    if failure:
        return out
    A, P, zr = result["A"], result["P"], result["zr"]
    T = n * config.dt
    out.psr = float((A[i0 + n] - A[i0]) / T)
    seg = config.nperseg
    blocks = np.array([(A[i0 + (k + 1) * seg] - A[i0 + k * seg]) / (seg * config.dt) for k in range(n // seg)])
    if blocks.size > 1:
        out.psr_se = float(np.std(blocks, ddof=1) / math.sqrt(blocks.size))
    half = n // 2
    out.psr_halves = (
        float((A[i0 + half] - A[i0]) / (half * config.dt)),
        float((A[i0 + n] - A[i0 + half]) / ((n - half) * config.dt)),
    )
    out.dv_rms = float(np.sqrt(np.mean(result["dv"][i0 : i0 + n] ** 2)))
    out.p_rms = float(np.sqrt(np.mean(P[i0 : i0 + n] ** 2)))
    out.zr_rms = float(np.std(zr[i0 : i0 + n]))
    fs = 1.0 / config.dt
    x, y = zr[i0 : i0 + n], P[i0 : i0 + n]
    pair = analysis.analyse_pair(
        x, y, fs, nperseg=config.nperseg, max_lag=min(config.max_lag, 0.5 * T), overlap=config.overlap
    )
    band = (pair.f >= PEAK_SEARCH_HZ[0]) & (pair.f <= PEAK_SEARCH_HZ[1])
    out.f_peak = float(pair.f[band][np.argmax(pair.magnitude[band])])
    out.f_body, out.h_body = body_peak(pair.f, pair.magnitude)
    out.coherence_peak = float(np.max(pair.coherence[band]))
    out.f_coherence = float(pair.f[band][np.argmax(pair.coherence[band])])
    out.road_power = float((result["W_road"][i0 + n] - result["W_road"][i0]) / T)
    out.stored_release = float(-(result["E"][i0 + n] - result["E"][i0]) / T)
    out.rho_max = float(np.max(np.abs(pair.rho)))
    terms = damper_power_terms(result, i0)
    out.terms = {k: float(np.mean(v[:n])) for k, v in terms.items()}
    out.terms_rms = {k: float(np.sqrt(np.mean(v[:n] ** 2))) for k, v in terms.items()}
    pos, neg = np.maximum(y, 0.0), np.minimum(y, 0.0)
    out.negative_share = float(-np.sum(neg) / np.sum(pos)) + 0.0 if np.sum(pos) > 0 else math.nan
    out.negative_time = float(np.mean(y < 0))
    model = result.scenario.model()
    rest = model.rest_point(result.scenario.parameter_vector(model))
    out.rest_offset = float(rest[1])
    if keep:
        out.pair = pair
        if np.any(terms["offset"] != 0):
            out.pair_heat = analysis.analyse_pair(x, y - terms["offset"][:n], fs, nperseg=config.nperseg,
                                                  max_lag=min(config.max_lag, 0.5 * T), overlap=config.overlap)  # fmt: skip
        m = min(n, config.nperseg) + 1
        out.history = {name: result[name][i0 : i0 + m].copy() for name in ("zr", "z1", "z2", "P", "A")}
        out.history["A"] = out.history["A"] - out.history["A"][0]
        out.history["t"] = result.t[i0 : i0 + m] - result.t[i0]
        for name in ("zr", "z1", "z2"):  # Fig. 3 from the start at rest (shows a fall, if any)
            out.history[f"start_{name}"] = result[name][:m].copy()
        out.history["start_t"] = result.t[:m].copy()
    return out


def body_peak(f: np.ndarray, magnitude: np.ndarray, band: tuple[float, float] = BODY_BAND_HZ) -> tuple[float, float]:
    """Frequency [Hz] and value of the largest *local* maximum of ``magnitude`` inside ``band``
    (a bin above its lower and not below its upper neighbour), so that a spectrum still rising
    at the band's edge does not report the edge as a resonance; (nan, nan) if there is none."""
    inside = np.flatnonzero((f >= band[0]) & (f <= band[1]))
    peaks = [
        i for i in inside if 0 < i < f.size - 1 and magnitude[i] > magnitude[i - 1] and magnitude[i] >= magnitude[i + 1]
    ]
    if not peaks:
        return math.nan, math.nan
    i = max(peaks, key=lambda j: magnitude[j])
    return float(f[i]), float(magnitude[i])


@dataclass
class ReadingOutcome:
    """Psr of B-E for one reading, the ratios and the paper's conclusions under it."""

    reading: Reading
    cases: dict[str, CaseOutcome]

    def psr(self, letter: str) -> float:
        return self.cases[letter].psr

    def ratio(self, name: str) -> float:
        _, a, b = next(r for r in RATIOS if r[0] == name)
        return self.psr(a) / self.psr(b) if self.complete else math.nan

    @property
    def complete(self) -> bool:
        return all(c.ok for c in self.cases.values())

    @property
    def failures(self) -> list[str]:
        return [f"{k}: {c.failure}" for k, c in self.cases.items() if c.failure]

    @property
    def flags(self) -> list[str]:
        return [f"{k}: {f}" for k, c in self.cases.items() for f in c.flags]

    @property
    def valid(self) -> bool:
        return all(c.valid for c in self.cases.values())

    @property
    def notes(self) -> str:
        return "; ".join(f"{k}: {c.note}" for k, c in self.cases.items() if c.note)

    def higher_speed_higher_at_resonance(self) -> bool | None:
        """The paper (Fig. 8): 'in the field of resonance, higher vehicle speeds cause higher heat
        flux': |H| at the body-band peak of B above D's and of C above E's."""
        if not self.complete:
            return None
        c = self.cases
        return bool(c["B"].h_body > c["D"].h_body and c["C"].h_body > c["E"].h_body)

    @property
    def fallen(self) -> list[str]:
        """Cases in which the wheel fell into the tyre cubic's far rest point."""
        return [k for k, c in self.cases.items() if c.fell]

    def lower_speed_higher(self) -> bool | None:
        return None if not self.complete else bool(self.psr("D") > self.psr("B") and self.psr("E") > self.psr("C"))

    def new_higher(self) -> bool | None:
        return None if not self.complete else bool(self.psr("B") > self.psr("C") and self.psr("D") > self.psr("E"))

    def resonance_near(self) -> bool | None:
        if not self.complete:
            return None
        return all(RESONANCE_BAND_HZ[0] <= c.f_peak <= RESONANCE_BAND_HZ[1] for c in self.cases.values())

    def distance(self) -> float:
        """rms of ln(ratio / paper ratio) over D/B, B/C, D/E [-] (0 reproduces all three)."""
        if not self.complete:
            return math.nan
        return float(np.sqrt(np.mean([math.log(self.ratio(n) / PAPER_RATIOS[n]) ** 2 for n, _, _ in RATIOS])))
