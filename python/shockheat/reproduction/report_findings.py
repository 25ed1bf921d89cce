"""REPORT.md, first part: the answer, what was run, Psr, the figures, the readings, the conclusions."""

from __future__ import annotations

import math

import numpy as np

from .. import analysis
from .cases import (
    BODY_BAND_HZ,
    PAPER_PSR,
    PAPER_RATIOS,
    PAPER_RESONANCE_HZ,
    PEAK_SEARCH_HZ,
    RATIOS,
    RESONANCE_BAND_HZ,
)
from .config import LITERAL
from .report_common import (
    ISO8608_N0_STR,
    RATIO_TOLERANCE,
    ReportContext,
    _cases_str,
    _exponents,
    _iso_class_for,
    _list,
    _ratios_str,
    _sweep,
    _zeta,
    iso8608_gd0_str,
)
from .tables import _fmt, _yes, psr_table_markdown, sweep_markdown


def section_answer_in_brief(ctx: ReportContext) -> list[str]:
    """The section 'Answer in brief'."""
    out: list[str] = []
    w = out.append
    results, cfg, lit, con, vh, vl, road, paper_exp, nearest, fb = (
        ctx.results,
        ctx.cfg,
        ctx.lit,
        ctx.con,
        ctx.vh,
        ctx.vl,
        ctx.road,
        ctx.paper_exp,
        ctx.nearest,
        ctx.fb,
    )
    w("## Answer in brief\n")
    w(f"- **The paper**: Psr B/C/D/E = {PAPER_PSR['B']:.3f} / {PAPER_PSR['C']:.3f} / {PAPER_PSR['D']:.3f} / {PAPER_PSR['E']:.3f} W; "
      f"D/B = {PAPER_RATIOS['D/B']:.3f}, B/C = {PAPER_RATIOS['B/C']:.3f}, D/E = {PAPER_RATIOS['D/E']:.3f}; as a speed exponent "
      f"(Psr ∝ V^n between {vl:g} and {vh:g} m/s) n = {paper_exp[0]:.3f} new, {paper_exp[1]:.3f} worn.")  # fmt: skip
    eq_tyre = [s for s in results.sweep if s.reading.parameter_set().tyre_reference == "equilibrium"]
    eq_cases = [c for s in eq_tyre for c in s.cases.values()]
    eq_fell = sum(c.fell for c in eq_cases)
    eq_failed = sum(not c.ok for c in eq_cases)
    if lit.fallen:
        d = lit.cases["D"]
        share = d.stored_release / d.psr if d.ok and d.psr else math.nan
        w(f"- **Table 1 read literally** does not stay on its tyre: in the long records (case{'s' if len(lit.fallen) > 1 else ''} "
          f"{', '.join(lit.fallen)}) the wheel falls, within " + ", ".join(f"{lit.cases[k].fell_at:.2f}" for k in lit.fallen)
          + " s, past the tyre cubic's second zero of force (D* = −10.1 mm) into its far rest point at D ≈ −0.99 m; over the "
          f"{len(eq_tyre)} sweep readings that keep the tyre from equilibrium, "
          + (f"every one of the {len(eq_cases)} cases either falls ({eq_fell}) or diverges ({eq_failed})"
             if eq_fell + eq_failed == len(eq_cases) else f"{eq_fell} of {len(eq_cases)} cases fall and {eq_failed} diverge")
          + ". The car sinks "
          "a metre into a tyre that has no such state. The model keeps running there (tyre tangent stiffness ≈ 485 kN/m, damping "
          f"ratio {_zeta(LITERAL, 'm/s'):.4f}). Its Psr B/C/D/E = {_cases_str(lit)} W over {cfg.duration:g} s ({_ratios_str(lit)}) "
          + ("is mostly" if share > 0.5 else "includes") + " the slow dissipation of the energy released by the fall: in D the stored "
          f"energy given up over the record is {_fmt(d.stored_release, 3)} W of its {_fmt(d.psr, 4)} W ({_fmt(100 * share, 3)} %), the "
          f"rest is road work on a car sitting in a state no tyre has, and Psr is not stationary (first half {_fmt(d.psr_halves[0], 4)} W, "
          f"second half {_fmt(d.psr_halves[1], 4)} W). "
          f"Lower speed → higher load: **{_yes(lit.lower_speed_higher())}**; new → higher: **{_yes(lit.new_higher())}**.")  # fmt: skip
    else:
        w(f"- **Table 1 read literally** on {road.label}: Psr B/C/D/E = {_cases_str(lit)} W ({_ratios_str(lit)}); lower speed → "
          f"higher load: **{_yes(lit.lower_speed_higher())}**; new → higher: **{_yes(lit.new_higher())}**.")  # fmt: skip
    for unit in ("cm/s", "mm/s"):
        s = _sweep(results, f"literal/{unit.replace('/', '-')}")
        if s is not None and not s.complete:
            conf = [c.confirmation for c in s.cases.values() if c.confirmation]
            times = [
                (c.failure or "").split("t = ")[1].split(" s")[0]
                for c in s.cases.values()
                if not c.ok and "t = " in (c.failure or "")
            ]
            w(f"- With dv read in **{unit}** the literal damper diverges in {len(s.failures)} of 4 cases (state non-finite at t = "
              f"{', '.join(times)} s){'; CVODES diverges too, so it is the model, not the step' if conf and all('also fails' in c for c in conf) else ''}.")  # fmt: skip
    if con.complete:
        ex = _exponents(con, vh, vl)
        w(f"- **The consistent set** (dissipative damper, tyre from the free radius) on {road.label}: Psr B/C/D/E = {_cases_str(con)} W "
          f"({_ratios_str(con)}); speed exponent {ex[0]:+.3f} new, {ex[1]:+.3f} worn. Lower speed → higher load: "
          f"**{_yes(con.lower_speed_higher())}**; new → higher load: **{_yes(con.new_higher())}** (by {100 * (con.ratio('B/C') - 1):.0f} % "
          f"and {100 * (con.ratio('D/E') - 1):.0f} %, not by a factor 3); the |H| maximum in {PEAK_SEARCH_HZ[0]:g}–{PEAK_SEARCH_HZ[1]:g} Hz "
          "lies at " + "/".join(f"{con.cases[k].f_peak:.1f}" for k in "BCDE") + " Hz, the body-band peak at "
          + "/".join(f"{con.cases[k].f_body:.2f}" for k in "BCDE") + " Hz (paper: 2.5 Hz).")  # fmt: skip
    w0, t0, iso_b = (
        _sweep(results, "consistent/w0"),
        _sweep(results, "consistent/time"),
        _sweep(results, "consistent/iso-B"),
    )
    if w0 is not None and w0.complete:
        ex = _exponents(w0, vh, vl)
        w(f"- **Speed**: on every ISO 8608 road (w = 2) the load *rises* with speed (consistent set: exponent "
          f"{_exponents(con, vh, vl)[0]:+.3f}" + (f", class B {_exponents(iso_b, vh, vl)[0]:+.3f}" if iso_b and iso_b.complete else "")
          + "; theory for a linear car: +1). A road defined in time gives exactly no speed effect"
          + (f" (D/B = {t0.ratio('D/B'):.3f})" if t0 and t0.complete else "") + ". The paper's \"lower speed → higher load\" is what a "
          f"road **white in space** gives (waviness w = 0, equal harmonic amplitudes at every spatial frequency): D/B = {w0.ratio('D/B'):.3f} "
          f"(paper {PAPER_RATIOS['D/B']:.3f}), exponent {ex[0]:+.3f} new (paper {paper_exp[0]:+.3f}), {ex[1]:+.3f} worn (paper {paper_exp[1]:+.3f}).")  # fmt: skip
    if nearest:
        best = nearest[0]
        w(f"- **Nearest reading** to the paper's three ratios (rms of ln(ratio/paper)): `{best.reading.key}` (distance "
          f"{best.distance():.3f}; {_ratios_str(best)}); next " + ", ".join(f"`{s.reading.key}` ({s.distance():.3f})" for s in nearest[1:4])
          + ". No reading reproduces B/C ≈ 3 or D/E ≈ 3.7: degradation (ξ2 = 0.83 on the damper, 0.70 on the tyre) changes Psr by "
          "tens of per cent, not by a factor 3.")  # fmt: skip
    xi = _sweep(results, "consistent/xi-all")
    base = _sweep(results, "consistent")
    if xi is not None and base is not None and xi.complete and con.complete:
        w(f"- **How ξ applies** hardly matters: Psr C = {base.psr('C'):.4g} W with ξ2 on the force, {xi.psr('C'):.4g} W with ξ2 on every "
          "coefficient (force × ξ2²): a damper driven by a broadband road velocity dissipates roughly what the road puts in, whatever "
          "its own coefficient (the motion grows as the damping falls).")  # fmt: skip
    if con.cases["D"].ok:
        mult = PAPER_PSR["D"] / con.psr("D")
        w(f"- **Absolute level**: the paper's {PAPER_PSR['D']:.1f} W in D is {mult:.0f}× the consistent set's {con.psr('D'):.4g} W on "
          f"ISO class A; Psr ∝ road PSD in a linear model, so it would need a road {mult:.0f}× class A's PSD (ISO class "
          f"{_iso_class_for(mult)}), not a good asphalt. For eq. 10 the paper's values mean Δt ≥ "
          f"{PAPER_PSR['C'] / (max(cfg.alphas) * max(cfg.areas)):.0f} K even with the best cooling assumed here.")  # fmt: skip
    e256 = analysis.spectral_errors(1024, 0.01, 256)
    w(f"- **Statistical errors**: 256 averages give a random error 1/√256 = {e256.auto:.4f} (Bendat & Piersol), not the paper's 0.10; "
      "0.10 matches 100 averages or a 90 % confidence half-width. The bias 0.003 is consistent with a body mode of ζ ≈ "
      f"{e256.resolution_bandwidth / math.sqrt(0.009) / (2 * fb):.2f}, which the literal damper (ζ = {_zeta(LITERAL, 'm/s'):.4f}) "
      "does not have.\n")  # fmt: skip
    return out


def section_what_was_run(ctx: ReportContext) -> list[str]:
    """The section 'What was run'."""
    out: list[str] = []
    w = out.append
    cfg, lit, con, vh, vl, road, nd, neff, sweep_nd, err = (
        ctx.cfg,
        ctx.lit,
        ctx.con,
        ctx.vh,
        ctx.vl,
        ctx.road,
        ctx.nd,
        ctx.neff,
        ctx.sweep_nd,
        ctx.err,
    )
    w("## What was run\n")
    w(f"- Cases: B ({vh:g} m/s, new), C ({vh:g} m/s, 200 000 km), D ({vl:g} m/s, new), E ({vl:g} m/s, 200 000 km); degradation "
      "ξ1 = 0.95 (springs), ξ2 = 0.83 (damper), ξ3 = 0.70 (tyre) at 200 000 km, linear in mileage (Table 2, eq. 11).")  # fmt: skip
    zr = [c.zr_rms for c in con.cases.values() if c.ok]
    if road.kind in ("iso", "time"):
        w(f"- Road of the main cases: {road.label}, Gd(n) = {iso8608_gd0_str(road.road_class)}·(n/{ISO8608_N0_STR})^−{road.waviness:g}, "
          f"a random-phase harmonic sum with harmonics 1/L apart over 0.011–2.83 cycles/m (wavelengths 0.35–91 m; "
          f"`PeriodicHarmonicRoad`, seed {cfg.seed}, one realisation per speed shared by every reading); rms elevation "
          f"{1e3 * np.mean(zr):.2f} mm. The paper's \"polyharmonic good asphalt\" is not given; this is our stated reading.")  # fmt: skip
    else:
        w(f"- Road of the main cases: {road.label}.")
    w(f"- Main records: {cfg.settle:g} s settling (simulated, discarded; the car starts at rest at its computed rest point) + "
      f"{cfg.duration:g} s analysed, output every {cfg.dt:g} s; {cfg.method.upper()} with a {1e3 * cfg.fixed_step:g} ms step "
      "(checked against CVODES below). σdz for the literal set (\"iterate\": the standard deviation of dz) iterated on the "
      "sweep-length record of each case, then held fixed for the long record: "
      + ", ".join(f"{k} {1e3 * c.sigma_dz:.3f} mm" for k, c in lit.cases.items() if math.isfinite(c.sigma_dz)) + ".")  # fmt: skip
    w(f"- Spectral analysis (Bendat & Piersol): excitation zr → heat flux P, {cfg.nperseg}-point Hann segments, Δt = {cfg.dt:g} s, "
      f"overlap {cfg.overlap:g}, **n_d = {nd} averages**{' as in the paper' if nd == 256 else ' (the paper: 256)'} (n_eff = {neff:.1f}); resolution 1/T = "
      f"{err.resolution_bandwidth:.4f} Hz; normalised random error of an auto-spectrum 1/√n_d = {err.auto:.4f}. Sweep and mileage "
      f"records: {cfg.settle:g} s + {cfg.sweep_duration:g} s (n_d = {sweep_nd}, random error {1 / math.sqrt(max(sweep_nd, 1)):.3f}). "
      f"Psr ± values are batch-means standard errors of the {cfg.nperseg}-sample segment means.\n")  # fmt: skip
    return out


def section_psr_table(ctx: ReportContext) -> list[str]:
    """The section 'Mean heat flux Psr (eq. 9) against the paper'."""
    out: list[str] = []
    w = out.append
    results = ctx.results
    w("## Mean heat flux Psr (eq. 9) against the paper\n")
    w(psr_table_markdown(results) + "\n")
    w("Psr = A(T)/T from the exact quadrature of eq. 7 over the analysed record. CSV: [`tables/psr_table.csv`](tables/psr_table.csv); "
      "per case with every column: [`tables/main_cases.csv`](tables/main_cases.csv).\n")  # fmt: skip
    w("Where the heat comes from (energy balance W_road = A + ΔE, exact for the model): mean power the road puts in through the tyre, "
      "and stored mechanical energy given up over the record.\n")  # fmt: skip
    rows = ["| set | case | Psr [W] | road power [W] | stored energy given up [W] | Psr first half / second half [W] | status |",
            "|---|---|---:|---:|---:|---|---|"]  # fmt: skip
    for vehicle, o in results.main.items():
        for k, c in o.cases.items():
            if not c.ok:
                rows.append(f"| {vehicle} | {k} | failed | | | | {c.note} |")
                continue
            rows.append(f"| {vehicle} | {k} | {c.psr:.4g} | {c.road_power:.4g} | {c.stored_release:.3g} | "
                        f"{c.psr_halves[0]:.4g} / {c.psr_halves[1]:.4g} | {c.note or 'valid'} |")  # fmt: skip
    w("\n".join(rows) + "\n")
    return out


def section_figures(ctx: ReportContext) -> list[str]:
    """The section 'Figures 3–9'."""
    out: list[str] = []
    w = out.append
    results, cfg, nd, fb = ctx.results, ctx.cfg, ctx.nd, ctx.fb
    w("## Figures 3–9\n")
    w("Left panels: Table 1 read literally; right: the consistent set. Fig. 3 shows the first "
      f"{cfg.nperseg * cfg.dt:g} s from the start at rest; Figs. 4–5 the first {cfg.nperseg * cfg.dt:g} s of the analysed record; "
      f"Figs. 6–9 the whole analysed record ({nd} segments).\n")  # fmt: skip
    figs = [
        ("fig3_excitation_wheel_body.png", "Fig. 3: excitation, wheel and body bounce, case D"),
        ("fig4_work.png", "Fig. 4: mechanical work A(t)"),
        ("fig5_heat_flux.png", "Fig. 5: heat flux P(t)"),
        ("fig6_cross_correlation.png", "Fig. 6: cross-correlation coefficient excitation → heat flux"),
        ("fig7_coherence.png", "Fig. 7: ordinary coherence"),
        ("fig8_H_magnitude.png", "Fig. 8: |H| excitation → heat flux"),
        ("fig9_H_phase.png", "Fig. 9: phase of H"),
    ]
    for name, caption in figs:
        w(f"![{caption}](figures/{name})\n")
    rows = [f"| set | case | abs(H) max in {PEAK_SEARCH_HZ[0]:g}–{PEAK_SEARCH_HZ[1]:g} Hz [Hz] | body-band ({BODY_BAND_HZ[0]:g}–"
            f"{BODY_BAND_HZ[1]:g} Hz) peak [Hz] | abs(H) there [W/m] | max γ² [-] at [Hz] | max γ² without the offset term's power | "
            "max abs(ρ) | dv rms [m/s] |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for vehicle, o in results.main.items():
        for k, c in o.cases.items():
            if not c.ok:
                rows.append(f"| {vehicle} | {k} | failed | | | | | | |")
                continue
            heat = "—"
            if c.pair_heat is not None:
                band = (c.pair_heat.f >= PEAK_SEARCH_HZ[0]) & (c.pair_heat.f <= PEAK_SEARCH_HZ[1])
                heat = f"{np.max(c.pair_heat.coherence[band]):.3f}"
            rows.append(f"| {vehicle} | {k} | {c.f_peak:.2f} | {c.f_body:.2f} | {c.h_body:.4g} | {c.coherence_peak:.3f} at "
                        f"{c.f_coherence:.2f} | {heat} | {c.rho_max:.3f} | {c.dv_rms:.4g} |")  # fmt: skip
    w("\n".join(rows) + "\n")
    w(f"The body mode of the linear spring alone, √(c1/m2)/2π, is at {fb:.2f} Hz (with the tyre in series lower); the paper reads its "
      f"Fig. 8 resonance at {PAPER_RESONANCE_HZ:g} Hz. Heat flux is quadratic in the motion (P = F·dv): H1 and the coherence between "
      "a Gaussian road and P capture only the part of P linear in the road. For a symmetric linear damper that part vanishes "
      "(E[zr·dv²] = 0 for jointly Gaussian signals); what coherence there is comes from the damper's rebound/compression asymmetry "
      "and, in the literal law, from the offset force k1·k5, whose power −42.3 N·dv is linear in the motion (compare the two "
      "coherence columns).\n")  # fmt: skip
    return out


def section_readings(ctx: ReportContext) -> list[str]:
    """The section 'The readings of the paper's ambiguities'."""
    out: list[str] = []
    w = out.append
    results, cfg, complete = ctx.results, ctx.cfg, ctx.complete
    w("## The readings of the paper's ambiguities\n")
    w(f"Each reading changes one choice the paper leaves open from the literal Table 1 set or from the consistent set; {cfg.settle:g} s + "
      f"{cfg.sweep_duration:g} s records, the same road realisation for every reading of a road and speed. 'distance' = rms of "
      "ln(ratio / paper ratio) over D/B, B/C, D/E (0 would reproduce all three). CSV with the full messages: "
      "[`tables/sweep.csv`](tables/sweep.csv).\n")  # fmt: skip
    w(sweep_markdown(results) + "\n")
    w("![Readings sweep ratios](figures/fig_sweep_ratios.png)\n")
    w("### Which reading reproduces which result\n")
    for name, _, _ in RATIOS:
        keys = [s.reading.key for s in complete if abs(s.ratio(name) / PAPER_RATIOS[name] - 1) <= RATIO_TOLERANCE]
        w(f"- {name} = {PAPER_RATIOS[name]:.3f} within ±{100 * RATIO_TOLERANCE:.0f} %: {_list(keys)}.")
    all3 = [
        s.reading.key
        for s in complete
        if all(abs(s.ratio(n) / PAPER_RATIOS[n] - 1) <= RATIO_TOLERANCE for n, _, _ in RATIOS)
    ]
    w(f"- All three ratios within ±{100 * RATIO_TOLERANCE:.0f} %: {_list(all3)}.")
    for label, fn in (("Lower speed → higher load (D > B and E > C)", "lower_speed_higher"),
                      ("New elements → higher load (B > C and D > E)", "new_higher"),
                      (f"|H| maximum within {RESONANCE_BAND_HZ[0]:g}–{RESONANCE_BAND_HZ[1]:g} Hz in all four cases", "resonance_near"),
                      ("At the body resonance, higher speed → higher |H| (B > D and C > E)", "higher_speed_higher_at_resonance")):  # fmt: skip
        keys = [s.reading.key for s in results.sweep if getattr(s, fn)()]
        valid = [k for k in keys if (found := _sweep(results, k)) is not None and found.valid]
        w(
            f"- {label}: {_list(keys)}"
            + (f"; of these on the physical branch in every case: {_list(valid)}" if keys != valid else "")
            + "."
        )
    abs_near = sorted(complete, key=lambda s: abs(math.log(s.psr("D") / PAPER_PSR["D"])))
    if abs_near:
        s = abs_near[0]
        w(
            f"- Absolute level: the nearest Psr of D is `{s.reading.key}`'s {s.psr('D'):.4g} W against {PAPER_PSR['D']:.1f} W."
        )
    failed = [s for s in results.sweep if not s.complete]
    w(f"- Readings with failed cases: {_list([s.reading.key for s in failed])}; readings whose wheel fell into the tyre cubic's far "
      f"rest point: {_list([s.reading.key for s in results.sweep if s.fallen])}.\n")  # fmt: skip
    return out


def section_conclusions(ctx: ReportContext) -> list[str]:
    """The section 'Do the paper's conclusions hold?'."""
    out: list[str] = []
    w = out.append
    results, cfg, lit, con, vh, vl, paper_exp = ctx.results, ctx.cfg, ctx.lit, ctx.con, ctx.vh, ctx.vl, ctx.paper_exp
    w("## Do the paper's conclusions hold?\n")
    w("| reading | physical branch in all cases | lower speed → higher load | new → higher load | abs(H) max near 2.5 Hz | "
      "higher speed → higher abs(H) at resonance | speed exponent new / worn |")  # fmt: skip
    w("|---|:-:|:-:|:-:|:-:|:-:|---|")
    w(f"| paper | — | yes | yes | yes | yes | {paper_exp[0]:.3f} / {paper_exp[1]:.3f} |")
    rows_for = [(f"`{k}` ({s.reading.road})", s) for k in
                ("literal", "literal/iso-B", "literal/iso-C", "consistent", "consistent/iso-B", "consistent/iso-C")
                if (s := _sweep(results, k)) is not None]  # fmt: skip
    rows_for += [(f"literal, long record ({cfg.road})", lit), (f"consistent, long record ({cfg.road})", con)]
    for name, s in rows_for:
        ex = _exponents(s, vh, vl) if s.complete else (math.nan, math.nan)
        w(f"| {name} | {_yes(s.valid)} | {_yes(s.lower_speed_higher())} | {_yes(s.new_higher())} | {_yes(s.resonance_near())} | "
          f"{_yes(s.higher_speed_higher_at_resonance())} | {_fmt(ex[0], 3)} / {_fmt(ex[1], 3)} |")  # fmt: skip
    w("")
    return out
