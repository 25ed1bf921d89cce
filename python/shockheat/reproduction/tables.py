"""Tables of the study: the Psr table and the readings sweep (CSV, Markdown), and their formatters."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from ..io.output import atomic_files, write_text_atomic
from .cases import PAPER_PSR, PAPER_RATIOS, RATIOS, RUNAWAY_TRAVEL, CaseOutcome
from .config import CONSISTENT, LITERAL
from .results import StudyResults


def _write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> Path:
    """Write ``header`` and ``rows`` to the CSV file ``path`` (whole or not at all); return ``path``."""
    with atomic_files(path) as (temporary,), temporary.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def _fmt(x: float, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return f"{x:.{digits}g}"


def _yes(flag: bool | None) -> str:
    return "—" if flag is None else ("yes" if flag else "no")


def psr_table_rows(results: StudyResults) -> list[list[Any]]:
    """Rows (quantity, paper, literal, consistent): Psr of B-E [W], then D/B, B/C, D/E [-]; the
    ratios are computed from the Psr values in the same rows."""
    lit, con = results.main[LITERAL], results.main[CONSISTENT]
    rows = [[f"Psr {k} [W]", PAPER_PSR[k], lit.psr(k), con.psr(k)] for k in "BCDE"]
    rows += [[f"{name} [-]", PAPER_RATIOS[name], lit.ratio(name), con.ratio(name)] for name, _, _ in RATIOS]
    return rows


def write_tables(results: StudyResults, out: Path) -> list[Path]:
    """psr_table.csv/.md, sweep.csv/.md, mileage.csv, temperature_rise.csv, main_cases.csv."""
    tables = out / "tables"
    files = []
    files.append(_write_csv(tables / "psr_table.csv", ["quantity", "paper", "literal", "consistent"],
                            ([q] + [repr(float(v)) for v in values] for q, *values in psr_table_rows(results))))  # fmt: skip
    files.append(write_text_atomic(tables / "psr_table.md", psr_table_markdown(results) + "\n"))

    header = ["vehicle", "case", "speed_m_s", "mileage_km", "status", "Psr_W", "Psr_se_W", "Psr_first_half_W",
              "Psr_second_half_W", "sigma_dz_m", "dv_rms_m_s", "zr_rms_m", "f_peak_Hz", "coherence_max", "rho_max",
              "P_offset_mean_W", "P_rebound_mean_W", "P_compression_mean_W", "P_quadratic_mean_W",
              "P_offset_rms_W", "P_rms_W", "negative_share", "negative_time", "road_power_W", "stored_release_W",
              "f_body_Hz", "H_body_W_per_m", "f_coherence_max_Hz", "rest_offset_m", "n_d", "flags"]  # fmt: skip
    rows = ([vehicle, k, c.speed, c.mileage_km, c.failure or "ok", c.psr, c.psr_se, *c.psr_halves, c.sigma_dz,
             c.dv_rms, c.zr_rms, c.f_peak, c.coherence_peak, c.rho_max,
             *(c.terms.get(t, math.nan) for t in ("offset", "rebound", "compression", "quadratic")),
             c.terms_rms.get("offset", math.nan), c.p_rms, c.negative_share, c.negative_time, c.road_power,
             c.stored_release, c.f_body, c.h_body, c.f_coherence, c.rest_offset,
             c.pair.n_d if c.pair else "", "; ".join(c.flags)]
            for vehicle, outcome in results.main.items() for k, c in outcome.cases.items())  # fmt: skip
    files.append(_write_csv(tables / "main_cases.csv", header, rows))

    header = ["reading", "group", "description", "road", *[f"Psr_{k}_W" for k in "BCDE"], *[n for n, _, _ in RATIOS],
              "lower_speed_higher", "new_higher", *[f"f_peak_{k}_Hz" for k in "BCDE"], *[f"f_body_{k}_Hz" for k in "BCDE"],
              "resonance_near_2.5Hz", "higher_speed_higher_at_resonance", "log_distance_to_paper_ratios", "valid",
              "notes", "failures", "flags"]  # fmt: skip
    rows = ([s.reading.key, s.reading.group, s.reading.label, s.reading.road, *[s.psr(k) for k in "BCDE"],
             *[s.ratio(n) for n, _, _ in RATIOS], _yes(s.lower_speed_higher()), _yes(s.new_higher()),
             *[s.cases[k].f_peak for k in "BCDE"], *[s.cases[k].f_body for k in "BCDE"], _yes(s.resonance_near()),
             _yes(s.higher_speed_higher_at_resonance()), s.distance(), _yes(s.valid), s.notes,
             "; ".join(s.failures + [f"{k}: {c.confirmation}" for k, c in s.cases.items() if c.confirmation]),
             "; ".join(s.flags)]
            for s in results.sweep)  # fmt: skip
    files.append(_write_csv(tables / "sweep.csv", header, rows))
    files.append(write_text_atomic(tables / "sweep.md", sweep_markdown(results) + "\n"))

    rows = ([vehicle, speed, km, c.failure or "ok", c.psr, c.psr_se]
            for vehicle, by_speed in results.mileage.items() for speed, by_km in by_speed.items()
            for km, c in by_km.items())  # fmt: skip
    files.append(_write_csv(tables / "mileage.csv",
                            ["vehicle", "speed_m_s", "mileage_km", "status", "Psr_W", "Psr_se_W"], rows))  # fmt: skip

    header = list(results.thermal_rows[0]) if results.thermal_rows else ["vehicle"]
    rows = ([row[name] for name in header] for row in results.thermal_rows)
    files.append(_write_csv(tables / "temperature_rise.csv", header, rows))
    return files


def psr_table_markdown(results: StudyResults) -> str:
    lit, con = results.main[LITERAL], results.main[CONSISTENT]
    lines = ["| case | paper Psr [W] | literal Psr [W] | literal / paper | consistent Psr [W] | consistent / paper |",
             "|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for case in results.config.cases():
        k = case.letter
        a, b = lit.cases[k], con.cases[k]

        def cell(c: CaseOutcome) -> str:
            return f"{_psr_cell(c)} ± {_se(c.psr_se)}" if c.ok else "failed"

        lines.append(f"| {k} ({case.speed:g} m/s, {case.mileage_km:,.0f} km) | {PAPER_PSR[k]:.3f} | {cell(a)} | "
                     f"{_fmt(a.psr / PAPER_PSR[k], 3)} | {cell(b)} | {_fmt(b.psr / PAPER_PSR[k], 3)} |")  # fmt: skip
    for name, _, _ in RATIOS:
        lines.append(
            f"| ratio {name} | {PAPER_RATIOS[name]:.3f} | {_fmt(lit.ratio(name), 4)} | | {_fmt(con.ratio(name), 4)} | |"
        )
    if any(c.fell for o in (lit, con) for c in o.cases.values()):
        lines.append("")
        lines.append(
            "† the wheel fell into the equilibrium-referenced tyre cubic's far rest point (D ≈ −0.99 m) during the settling time."
        )
    return "\n".join(lines)


def _se(x: float) -> str:
    """A standard error to two significant digits, without exponent notation."""
    if not math.isfinite(x):
        return "—"
    if x == 0:
        return "0"
    digits = max(0, 1 - int(math.floor(math.log10(abs(x)))))
    return f"{round(x, digits):.{digits}f}"


def _psr_cell(c: CaseOutcome, digits: int = 4) -> str:
    """Psr, marked † when the wheel fell into the tyre cubic's far rest point, ‡ for a runaway."""
    if not c.ok:
        return "failed"
    return _fmt(c.psr, digits) + ("†" if c.fell else "") + ("‡" if c.runaway else "")


def sweep_markdown(results: StudyResults) -> str:
    lines = ["| reading | Psr B | Psr C | Psr D | Psr E [W] | D/B | B/C | D/E | lower speed → higher | new → higher | "
             "abs(H) max B/C/D/E [Hz] | body-band peak [Hz] | max near 2.5 Hz | distance | notes |",
             "|---|---:|---:|---:|---:|---:|---:|---:|:-:|:-:|---|---|:-:|---:|---|"]  # fmt: skip
    lines.append(f"| **paper** | {PAPER_PSR['B']:.1f} | {PAPER_PSR['C']:.1f} | {PAPER_PSR['D']:.1f} | {PAPER_PSR['E']:.1f} | "
                 + " | ".join(f"{PAPER_RATIOS[n]:.3f}" for n, _, _ in RATIOS) + " | yes | yes | 2.5 | 2.5 | yes | 0 | |")  # fmt: skip
    for s in results.sweep:
        peaks = "/".join(_fmt(s.cases[k].f_peak, 3) for k in "BCDE")
        body = "/".join(_fmt(s.cases[k].f_body, 3) for k in "BCDE")
        lines.append(f"| `{s.reading.key}` | " + " | ".join(_psr_cell(s.cases[k]) for k in "BCDE")
                     + " | " + " | ".join(_fmt(s.ratio(n), 3) for n, _, _ in RATIOS)
                     + f" | {_yes(s.lower_speed_higher())} | {_yes(s.new_higher())} | {peaks} | {body} | {_yes(s.resonance_near())} | "
                     f"{_fmt(s.distance(), 3)} | {s.notes} |")  # fmt: skip
    lines.append("")
    lines.append("† the wheel fell into the equilibrium-referenced tyre cubic's far rest point (D ≈ −0.99 m) at the time in the notes; "
                 f"‡ runaway (suspension travel beyond {RUNAWAY_TRAVEL * 1e3:.0f} mm); failed: the integrator stopped (non-finite "
                 "state), with what CVODES said when re-run.")  # fmt: skip
    return "\n".join(lines)
