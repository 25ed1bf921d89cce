"""REPORT.md, second part: speed and road, the literal damper, absolute level, mileage, eq. 10, errors, limits."""

from __future__ import annotations

import math

import numpy as np

from .. import analysis
from ..analysis import thermal
from ..road.names import parse_road_name
from .cases import (
    PAPER_PSR,
    PAPER_RATIOS,
)
from .config import CONSISTENT, LITERAL
from .report_common import ReportContext, _damper_numbers, _exponents, _iso_class_for, _list, _sweep, _zeta
from .results import middle_area
from .tables import _fmt, _psr_cell, _yes


def section_road_and_speed(ctx: ReportContext) -> list[str]:
    """The section 'Speed, and the road the paper must have used'."""
    out: list[str] = []
    w = out.append
    results, vh, vl, paper_exp = ctx.results, ctx.vh, ctx.vl, ctx.paper_exp
    w("## Speed, and the road the paper must have used\n")
    w("A road defined in space with displacement PSD Gd(n) = Gd(n0)(n/n0)^−w, driven at speed V, has a road *velocity* PSD in time "
      "G_żr(f) = (2πf)² Gd(f/V)/V = 4π² Gd(n0) n0^w f^(2−w) V^(w−1). For ISO 8608 roads (w = 2) it is white with a level "
      "proportional to V, so a linear quarter car dissipates Psr ∝ V (speed exponent +1, once the road band covers the suspension "
      "modes). Lower speed → higher load needs w < 1, or an excitation that does not scale with speed at all. A road defined in "
      "*time* (the same zr(t) at both speeds) removes speed from the model (eqs. 5–6 contain no V): exponent 0, B = D and C = E.\n")  # fmt: skip
    rows = [
        "| reading | road | speed exponent new | worn | D/B | lower speed → higher |",
        "|---|---|---:|---:|---:|:-:|",
    ]
    for s in results.sweep:
        if s.reading.group not in ("road", "base"):
            continue
        ex = _exponents(s, vh, vl) if s.complete else (math.nan, math.nan)
        rows.append(f"| `{s.reading.key}` | {parse_road_name(s.reading.road).label} | {_fmt(ex[0], 3)} | {_fmt(ex[1], 3)} | "
                    f"{_fmt(s.ratio('D/B'), 3)} | {_yes(s.lower_speed_higher())} |")  # fmt: skip
    rows.append(
        f'| paper | "polyharmonic", good asphalt | {paper_exp[0]:.3f} | {paper_exp[1]:.3f} | {PAPER_RATIOS["D/B"]:.3f} | yes |'
    )
    w("\n".join(rows) + "\n")
    road_yes = [
        s.reading.key
        for s in results.sweep
        if s.reading.group in ("road", "base") and s.lower_speed_higher() and s.valid
    ]
    w(f"Road readings on the physical branch that give lower speed → higher load: {_list(road_yes)}. " + (
        "The paper's finding is what a road *white in space* gives (equal harmonic amplitudes at every spatial frequency, w ≈ 0; a "
        "naive \"polyharmonic\" sum with equal amplitudes is one) — a profile whose slope, and so the road velocity V·dz/dx, is "
        "dominated by short wavelengths; real roads (w ≈ 2) give the opposite trend, and a time-defined road gives none."
        if any(k.endswith("/w0") for k in road_yes) else
        "None of the tested road assumptions on the physical branch reproduces it.") + "\n")  # fmt: skip
    return out


def section_literal_damper(ctx: ReportContext) -> list[str]:
    """The section 'What is physically wrong with the literal Table 1 damper'."""
    out: list[str] = []
    w = out.append
    results, lit, con = ctx.results, ctx.lit, ctx.con
    w("## What is physically wrong with the literal Table 1 damper\n")
    rows = ["| dv read in | rebound slope k2·k5 [N·s/m] | compression slope k3·k5 [N·s/m] | quadratic k4·k5 [N·s²/m²] | "
            "force at rest k1·k5 [N] | body damping ratio ζ of the mean slope |", "|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for unit in ("m/s", "cm/s", "mm/s"):
        d = _damper_numbers(LITERAL, unit)
        rows.append(f"| {unit} | {d['rebound']:.4g} | {d['compression']:.4g} | {d['quadratic']:.4g} | {d['offset']:.4g} | "
                    f"{_zeta(LITERAL, unit):.4f} |")  # fmt: skip
    d = _damper_numbers(CONSISTENT)
    rows.append(f"| consistent set | {d['rebound']:.4g} | {d['compression']:.4g} | {d['quadratic']:.4g} | {d['offset']:.4g} | "
                f"{_zeta(CONSISTENT):.4f} |")  # fmt: skip
    w("\n".join(rows) + "\n")
    dm = _damper_numbers(LITERAL, "m/s")
    w(f"With k5 = −2.091 < 0 every coefficient's sign flips in the force. The compression slope k3·k5 is negative and the quadratic "
      f"term k4·k5·dv·|dv| opposes dissipation in *both* directions, so F·dv < 0 (energy injected) throughout compression and, in "
      f"rebound, beyond |w| = k2/k4 = {abs(dm['v_cross']):.0f} velocity units, where the quadratic term overtakes the linear one: "
      f"{abs(dm['v_cross']):.0f} m/s if dv is in m/s, {abs(dm['v_cross']) / 100:.2f} m/s in cm/s, {abs(dm['v_cross']) / 1000:.3f} m/s "
      "in mm/s. In m/s the rebound slope is a token 20 N·s/m (the car is almost undamped); in cm/s and mm/s it is a car damper's "
      "2–20 kN·s/m but the injecting terms grow with it and the runs diverge. The force at rest k1·k5 = "
      f"{dm['offset']:.1f} N is a preload, not damping: its power −42.3 N·dv integrates to −42.3 N·(dz(T) − dz(0)), bounded, with zero "
      "mean over a long record, yet it dominates the *instantaneous* P. It moves the rest point: "
      + (f"the body rests {1e3 * lit.cases['D'].rest_offset:.3f} mm from the spring's static equilibrium (consistent set: "
         f"{1e3 * con.cases['D'].rest_offset:.3f} mm).\n" if con.cases["D"].ok and lit.cases["D"].ok
         else "(rest point not available: case D failed).\n"))  # fmt: skip
    w("![Damper laws](figures/fig_damper_law.png)\n")
    w("Split of the damper power over the record by the terms of eq. 3 (mean of each term; the k3 and k4 columns are energy the law "
      "*injects* when negative; ∫P⁻/∫P⁺ is the share of the damper's positive work it gives back, 0 for a passive damper):\n")  # fmt: skip
    rows = ["| set | case | Psr [W] | k1 offset [W] | rebound k2 [W] | compression k3 [W] | quadratic k4 [W] | "
            "rms of the offset power [W] | rms of P [W] | ∫P⁻/∫P⁺ | time with P < 0 |",
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for vehicle, o in results.main.items():
        for k, c in o.cases.items():
            if not c.ok:
                rows.append(f"| {vehicle} | {k} | failed | | | | | | | | |")
                continue
            rows.append(f"| {vehicle} | {k} | {c.psr:.4g} | {c.terms['offset']:.3g} | {c.terms['rebound']:.4g} | "
                        f"{c.terms['compression']:.3g} | {c.terms['quadratic']:.3g} | {c.terms_rms['offset']:.4g} | "
                        f"{c.p_rms:.4g} | {c.negative_share:.3f} | {100 * c.negative_time:.1f} % |")  # fmt: skip
    w("\n".join(rows) + "\n")
    w("Term means from the 0.01 s samples; their sum differs from the exact Psr only by that sampling.\n")
    if lit.complete and con.complete:
        w(f"What it does to the numbers: ζ = {_zeta(LITERAL, 'm/s'):.4f} against the consistent set's {_zeta(CONSISTENT):.3f}; dv rms in D "
          f"{lit.cases['D'].dv_rms:.3g} m/s against {con.cases['D'].dv_rms:.3g} m/s; Psr in D {lit.psr('D'):.4g} W against "
          f"{con.psr('D'):.4g} W; and an |H| with sharp undamped peaks at the fallen state's body and wheel modes "
          + "/".join(f"{lit.cases[k].f_body:.2f}" for k in "BCDE") + " Hz and " + "/".join(f"{lit.cases[k].f_peak:.1f}" for k in "BCDE")
          + " Hz.\n")  # fmt: skip
    return out


def section_absolute_level(ctx: ReportContext) -> list[str]:
    """The section 'The absolute level of the paper's Psr'."""
    out: list[str] = []
    w = out.append
    results = ctx.results
    w("## The absolute level of the paper's Psr\n")
    rows = ["| reading | Psr D [W] | dv rms in D [m/s] | effective damping Psr/dv² [N·s/m] | dv rms the paper's 2024.8 W needs [m/s] | "
            "road PSD multiplier for 2024.8 W (linear scaling) | ISO class of that road |", "|---|---:|---:|---:|---:|---:|---|"]  # fmt: skip
    for key in ("literal", "literal/free-radius", "literal/cm-s+free-radius", "consistent", "consistent/iso-C"):
        s = _sweep(results, key)
        if s is None or not s.cases["D"].ok:
            continue
        c = s.cases["D"]
        ceff = c.psr / c.dv_rms**2
        mult = PAPER_PSR["D"] / c.psr
        rows.append(f"| `{key}`{' (fell)' if c.fell else ''} | {c.psr:.4g} | {c.dv_rms:.3g} | {ceff:.4g} | "
                    f"{math.sqrt(PAPER_PSR['D'] / ceff):.3g} | {mult:.3g} | {_iso_class_for(mult * (4.0 ** 'ABCDEFGH'.index(parse_road_name(s.reading.road).road_class)))} |")  # fmt: skip
    w("\n".join(rows) + "\n")
    w("The multiplier scales the road PSD (class A has Gd(n0) = 16·10⁻⁶ m³, each class 4× the previous); it assumes Psr ∝ PSD, true for "
      "a linear model only, so for the nonlinear literal law it is an order of magnitude, not a fit.\n")  # fmt: skip
    return out


def section_mileage(ctx: ReportContext) -> list[str]:
    """The section 'Heat flux against mileage (0–300 000 km)'."""
    out: list[str] = []
    w = out.append
    results, cfg, road = ctx.results, ctx.cfg, ctx.road
    w("## Heat flux against mileage (0–300 000 km)\n")
    w(f"ξ falls linearly from 1 at 0 km to Table 2's values at 200 000 km and continues on the same line beyond (at 300 000 km: "
      f"ξ1 = {1 - 0.05 * 1.5:.3f}, ξ2 = {1 - 0.17 * 1.5:.3f}, ξ3 = {1 - 0.30 * 1.5:.3f}); {cfg.settle:g} s + {cfg.sweep_duration:g} s "
      f"records, {road.label}. CSV: [`tables/mileage.csv`](tables/mileage.csv).\n")  # fmt: skip
    header = "| set | speed [m/s] | " + " | ".join(f"{km / 1000:g}k km" for km in cfg.mileages) + " | change 0 → 200k |"
    rows = [header, "|---|---:|" + "---:|" * len(cfg.mileages) + "---:|"]
    for vehicle, by_speed in results.mileage.items():
        for speed, by_km in by_speed.items():
            cells = [_psr_cell(by_km[km]) for km in cfg.mileages]
            change = "—"
            if 0.0 in by_km and 200_000.0 in by_km and by_km[0.0].ok and by_km[200_000.0].ok:
                change = f"{100 * (by_km[200_000.0].psr / by_km[0.0].psr - 1):+.1f} %"
            rows.append(f"| {vehicle} | {speed:g} | " + " | ".join(cells) + f" | {change} |")
    w("\n".join(rows) + "\n")
    w("![Psr against mileage](figures/fig_mileage.png)\n")
    return out


def section_temperature_rise(ctx: ReportContext) -> list[str]:
    """The section 'Steady temperature rise, eq. 10'."""
    out: list[str] = []
    w = out.append
    results, cfg, vh, vl, road = ctx.results, ctx.cfg, ctx.vh, ctx.vl, ctx.road
    w("## Steady temperature rise, eq. 10\n")
    w(f"Δt = P̄/(α·S) with α = {min(cfg.alphas):g}–{max(cfg.alphas):g} W/(m²K) and S = {min(cfg.areas):g}–{max(cfg.areas):g} m² "
      f"(stated ranges; the paper gives neither), and α from Churchill–Bernstein (cylinder in cross flow, d = "
      f"{1000 * cfg.damper_diameter:g} mm, air at 300 K) at an air speed of {cfg.air_speed_fraction:g} × vehicle speed: "
      f"α = {thermal.convection_coefficient(cfg.air_speed_fraction * vh, cfg.damper_diameter):.1f} W/(m²K) at {vh:g} m/s, "
      f"{thermal.convection_coefficient(cfg.air_speed_fraction * vl, cfg.damper_diameter):.1f} W/(m²K) at {vl:g} m/s. Steady state "
      "only (no heat capacity, radiation or conduction into the body). CSV: [`tables/temperature_rise.csv`](tables/temperature_rise.csv).\n")  # fmt: skip
    s_mid = middle_area(cfg)
    rows = ["| set | case | Psr [W] | Δt over the α, S ranges [K] | Δt at Churchill–Bernstein α, S = " f"{s_mid:g} m² [K] |",
            "|---|---|---:|---|---:|"]  # fmt: skip
    for vehicle, o in results.main.items():
        for k, c in o.cases.items():
            sel = [
                r
                for r in results.thermal_rows
                if r["vehicle"] == vehicle and r["case"] == k and r["alpha_source"] == "stated"
            ]
            cb = [r for r in results.thermal_rows if r["vehicle"] == vehicle and r["case"] == k
                  and r["alpha_source"] != "stated" and r["S_m2"] == s_mid]  # fmt: skip
            if not c.ok or not sel:
                rows.append(f"| {vehicle} | {k} | failed | | |")
                continue
            lo, hi = min(r["dT_K"] for r in sel), max(r["dT_K"] for r in sel)
            rows.append(
                f"| {vehicle} | {k} | {_psr_cell(c)} | {lo:.3g} – {hi:.3g} | {(cb[0]['dT_K'] if cb else math.nan):.3g} |"
            )
    paper_lo = [PAPER_PSR[k] / (max(cfg.alphas) * max(cfg.areas)) for k in "BCDE"]
    paper_hi = [PAPER_PSR[k] / (min(cfg.alphas) * min(cfg.areas)) for k in "BCDE"]
    rows.append("| paper's Psr | B/C/D/E | " + " / ".join(f"{PAPER_PSR[k]:.0f}" for k in "BCDE") + " | "
                + " / ".join(f"{a:.0f}–{b:.0f}" for a, b in zip(paper_lo, paper_hi)) + " | |")  # fmt: skip
    w("\n".join(rows) + "\n")
    con_dt = [r["dT_K"] for r in results.thermal_rows if r["vehicle"] == CONSISTENT and r["alpha_source"] == "stated"]
    w(f"Over the stated α and S ranges the paper's own Psr would mean a steady rise of {min(paper_lo):.0f}–{max(paper_hi):.0f} K; "
      f"the consistent set's on {road.label} {_fmt(min(con_dt), 2)}–{_fmt(max(con_dt), 2)} K.\n" if con_dt else "")  # fmt: skip
    w("![Temperature rise](figures/fig_temperature_rise.png)\n")
    return out


def section_statistical_errors(ctx: ReportContext) -> list[str]:
    """The section 'The paper's statistical error figures against Bendat & Piersol'."""
    out: list[str] = []
    w = out.append
    e256 = analysis.spectral_errors(1024, 0.01, 256)
    results, cfg, fb = ctx.results, ctx.cfg, ctx.fb
    w("## The paper's statistical error figures against Bendat & Piersol\n")
    w("The paper: 1024 points, Δt = 0.01, 256 averages → bias 0.003, random error 0.10 (one signal) and 0.118 (two signals). Readings "
      "tried (`analysis.paper_error_readings()`; 'reproduces' = rounds to the paper's figure at its printed precision; rows that "
      "solve for an unstated parameter give that parameter as the value):\n")  # fmt: skip
    rows = ["| quantity | reading | value | paper | reproduces |", "|---|---|---:|---:|:-:|"]
    for r in analysis.paper_error_readings():
        rows.append(f"| {r.quantity} | {r.reading} | {r.value:.4g} | {r.paper:g} | {'yes' if r.reproduces else 'no'} |")
    w("\n".join(rows) + "\n")
    w(f"With the stated parameters the normalised random error of an auto-spectrum is 1/√256 = {e256.auto:.4f}, not 0.10; 0.10 matches "
      "n_d = 100 or a 90 % two-sided normal half-width 1.645/√256 = 0.103. The bias 0.003 = (1/3)(B_e/B_r)² needs a resonance "
      f"half-power bandwidth B_r = {e256.resolution_bandwidth / math.sqrt(0.009):.2f} Hz, ζ ≈ "
      f"{e256.resolution_bandwidth / math.sqrt(0.009) / (2 * fb):.2f} at {fb:.2f} Hz — a damped car, which the literal damper "
      f"(ζ = {_zeta(LITERAL, 'm/s'):.4f}, B_r = {2 * _zeta(LITERAL, 'm/s') * fb:.4f} Hz < B_e = {e256.resolution_bandwidth:.4f} Hz) is "
      "not: its resonance is narrower than one analysis bin and the bias formula no longer applies. Our analysis at the |H| "
      "maximum of case D:\n")  # fmt: skip
    rows = ["| set | n_d | n_eff | B_e [Hz] | ε_r auto | γ² at the abs(H) maximum | ε_r of abs(H) there | σ of the phase there [rad] |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for vehicle, o in results.main.items():
        c = o.cases["D"]
        if not c.ok or c.pair is None:
            continue
        i = int(np.argmin(np.abs(c.pair.f - c.f_peak)))
        g2 = float(c.pair.coherence[i])
        e = analysis.spectral_errors(cfg.nperseg, cfg.dt, c.pair.n_d, coherence=g2 if g2 > 0 else None)
        rows.append(f"| {vehicle} | {c.pair.n_d} | {c.pair.n_eff:.1f} | {e.resolution_bandwidth:.4f} | {1 / math.sqrt(c.pair.n_eff):.4f} | "
                    f"{g2:.3f} | {_fmt(e.gain if e.gain is not None else math.nan, 3)} | "
                    f"{_fmt(e.phase if e.phase is not None else math.nan, 3)} |")  # fmt: skip
    w("\n".join(rows) + "\n")
    return out


def section_integrator_check(ctx: ReportContext) -> list[str]:
    """The section 'Integrator check'."""
    out: list[str] = []
    w = out.append
    results, cfg = ctx.results, ctx.cfg
    if results.method_check:
        w("## Integrator check\n")
        w(f"Psr of B and D for both base readings on a {5.12:g} s + 20.48 s record, the study's integrator ({cfg.method}, "
          f"{1e3 * cfg.fixed_step:g} ms) against CVODES (rtol 1e-8, atol 1e-11), σdz = 10 mm:\n")  # fmt: skip
        rows = [
            "| reading | case | Psr, study's integrator [W] | Psr, CVODES [W] | relative difference |",
            "|---|---|---:|---:|---:|",
        ]
        for r in results.method_check:
            rows.append(
                f"| {r['reading']} | {r['case']} | {r['psr_method']:.6g} | {r['psr_cvodes']:.6g} | {r['rel_diff']:.1e} |"
            )
        w("\n".join(rows) + "\n")
    return out


def section_limits(ctx: ReportContext) -> list[str]:
    """The section 'What this study cannot settle'."""
    out: list[str] = []
    w = out.append
    cfg, sweep_nd = ctx.cfg, ctx.sweep_nd
    w("## What this study cannot settle\n")
    w(
        '- The paper\'s road is not given ("polyharmonic", good asphalt, Fig. 2 in time). Absolute Psr scales with its PSD; only '
        "ratios and trends are compared, and the road that reproduces the speed trend (w = 0) is inferred, not known."
    )
    w("- The sweep varies one choice at a time (plus the listed combination); interactions are not explored further.")
    w(
        f"- Sweep and mileage records are {cfg.sweep_duration:g} s (n_d = {sweep_nd}); their Psr carry larger standard errors than the "
        "main table's (CSV columns)."
    )
    w(
        "- The literal readings that fall into the tyre cubic's far rest point are not stationary: their Psr depends on the record "
        "length (the energy of the fall is still being dissipated), so their ratios are not properties of the car."
    )
    w("- Degradation past 200 000 km extrapolates the paper's straight line; the paper's Fig. 2 data end there.")
    w("- Eq. 10 is a steady balance; α and S are stated ranges, not measurements.")
    return out
