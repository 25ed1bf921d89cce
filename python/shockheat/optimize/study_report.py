"""Figures, table and ``REPORT.md`` of the damper-design study, written from its computed numbers."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..parameters import load_parameter_set
from .piecewise import damper_curve
from .study import Condition, DesignRow, DesignStudy

TABLE_COLUMNS = (
    "speed_m_s", "mileage_km", "design", "comfort_limit_m_s2", "heat_W", "wk_rms_m_s2", "tyre_load_rms_rel",
    "travel_rms_mm", "travel_peak_mm", "optimiser_heat_W", "note",
)  # fmt: skip


def _label(cond: Condition) -> str:
    return f"{cond.speed:g} m/s, {cond.mileage_km / 1000:g} 000 km" if cond.mileage_km else f"{cond.speed:g} m/s, new"


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def write_table(study: DesignStudy, path: Path) -> None:
    """One line per design and condition (core re-simulation; SI, travel in mm)."""
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(TABLE_COLUMNS)
        for cond in study.conditions:
            for row in cond.rows:
                m = row.metrics
                writer.writerow([
                    cond.speed, cond.mileage_km, row.kind, _num(row.comfort_limit), _num(row.heat),
                    _num(m.get("weighted_acceleration_rms")), _num(m.get("tyre_load_ratio")),
                    _num(1e3 * m["travel_rms"]) if "travel_rms" in m else "",
                    _num(1e3 * m["travel_peak"]) if "travel_peak" in m else "", _num(row.optimiser_heat),
                    "infeasible: best reachable a_w" if row.infeasible else "",
                ])  # fmt: skip
            if cond.semi_active is not None:
                s = cond.semi_active
                writer.writerow([
                    cond.speed, cond.mileage_km, "semi-active bound", _num(cond.rows[-1].comfort_limit), "",
                    _num(s.constraints["weighted_acceleration_rms"]), _num(s.constraints["tyre_load_ratio"]),
                    _num(1e3 * s.constraints["travel_rms"]), _num(1e3 * s.constraints["travel_peak"]),
                    _num(s.objective), f"IPOPT {s.status}, {s.iterations} iterations",
                ])  # fmt: skip


def _num(value: float | None) -> str:
    return "" if value is None or not math.isfinite(value) else f"{value:.6g}"


def pareto_figure(study: DesignStudy, path: Path) -> None:
    """Heat against Wk-weighted RMS: the linear fronts, piecewise designs, own dampers, bounds."""
    fig = _figure(9, 4)
    axes = fig.subplots(1, len(study.config.speeds), squeeze=False)[0]
    for ax, speed in zip(axes, study.config.speeds):
        for cond, color in zip([c for c in study.conditions if c.speed == speed], ("C0", "C3")):
            front = sorted(
                (r.metrics["weighted_acceleration_rms"], r.heat)
                for r in cond.rows if r.kind == "linear" and not r.infeasible
            )  # fmt: skip
            label = _label(cond)
            if front:
                ax.plot(*zip(*front), "o-", color=color, label=f"{label}: linear slopes")
            for r in cond.rows:
                if r.kind == "vehicle":
                    ax.plot(r.metrics["weighted_acceleration_rms"], r.heat, "s", color=color, mfc="none",
                            label=f"{label}: vehicle's damper")  # fmt: skip
                elif r.kind == "piecewise" and not r.infeasible:
                    ax.plot(r.metrics["weighted_acceleration_rms"], r.heat, "D", color=color,
                            label=f"{label}: piecewise")  # fmt: skip
            if cond.semi_active is not None:
                s = cond.semi_active
                ax.plot(s.constraints["weighted_acceleration_rms"], s.objective, "*", ms=12, color=color,
                        label=f"{label}: semi-active bound")  # fmt: skip
        ax.set_title(f"{speed:g} m/s")
        ax.set_xlabel("Wk-weighted RMS body acceleration [m/s$^2$]")
        ax.set_ylabel("mean damper heat flux [W]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def curves_figure(study: DesignStudy, path: Path) -> None:
    """Force against relative velocity: the paper's damper (Table 1 literally and the consistent
    reading) beside the designed characteristics."""
    dv = np.linspace(-0.5, 0.5, 401)  # the range of dv on these drives
    fig = _figure(6, 4.5)
    ax = fig.subplots()
    for name, style in (("zastava1100-paper", "k:"), (study.config.vehicle, "k--")):
        ax.plot(dv, damper_curve(load_parameter_set(name), dv), style, label=f"{name} (eq. 3)")
    for cond in study.conditions:
        for r in cond.rows:
            if r.kind == "piecewise" and r.design is not None:
                ax.plot(dv, damper_curve(r.design.to_parameter_set().at_mileage(cond.mileage_km), dv),
                        label=f"piecewise optimum, {_label(cond)}")  # fmt: skip
    ax.set_xlabel("relative velocity dv [m/s] (rebound > 0)")
    ax.set_ylabel("damper force [N]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def semi_active_figure(study: DesignStudy, path: Path) -> None:
    """The semi-active bound's rebound and compression coefficients against time."""
    bounded = [c for c in study.conditions if c.semi_active is not None]
    fig = _figure(8, 2.2 * max(len(bounded), 1))
    axes = fig.subplots(max(len(bounded), 1), 1, squeeze=False)[:, 0]
    for ax, cond in zip(axes, bounded):
        s = cond.semi_active
        assert s is not None
        ax.step(s.times, s.rebound, where="post", label="rebound")
        ax.step(s.times, s.compression, where="post", label="compression")
        ax.set_yscale("log")
        ax.set_title(_label(cond), fontsize=9)
        ax.set_ylabel("c [N s/m]")
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _row_of(cond: Condition, kind: str, limit: float | None = None) -> DesignRow | None:
    for r in cond.rows:
        if r.kind == kind and (limit is None or r.comfort_limit == limit):
            return r
    return None


def report_text(study: DesignStudy) -> str:
    """``REPORT.md``: setup, findings per condition, the table, the figures."""
    c = study.config
    lines = [
        "# Damper design for least heat: Pareto fronts, optimal characteristics, the semi-active bound",
        "",
        "Generated by `studies/damper_design/run.py` (`make design-study`); every number below is computed.",
        "",
        f"Drive: `{c.vehicle}` on the `{c.road}` road (seed {c.seed}), a {c.duration:g} s record, speeds "
        f"{', '.join(f'{v:g}' for v in c.speeds)} m/s, mileages {', '.join(f'{m:g}' for m in c.mileages)} km. "
        "Objective: the mean damper heat flux Psr = A(T)/T (eqs. 7-9 of M. Demić, Đ. Diligenski, M. Milovanović, "
        "Journal of Applied Engineering Science, Vol. 11, No. 1, article 246). Limits: the ISO 2631-1 Wk-weighted "
        "RMS body acceleration none, then "
        f"{', '.join(f'{f:g}' for f in c.comfort_factors)} x the value of the least-heat linear damper without it "
        "(a front), and the vehicle's own value for the piecewise design and the semi-active bound; "
        f"RMS dynamic tyre load <= {c.tyre_load_limit:.3g} of the static load. Designs: `linear` (rebound and "
        "compression slopes of the Demić–Belingardi law, 200-20 000 N s/m), `piecewise` (a piecewise-linear "
        "characteristic, 4 segments per branch, slopes 0-20 000 N s/m, at the vehicle's own comfort), the "
        f"semi-active bound (rebound and compression coefficients in {c.damping_range[0]:g}-{c.damping_range[1]:g} "
        f"N s/m chosen every {c.control_interval * 1e3:g} ms). Heat and metrics of the designs are the C++ core's "
        "re-simulation of the written parameter set (CVODES, the exact switch); the semi-active bound is the "
        "optimiser's model (RK4 2 ms, switch smoothed over 5 mm/s).",
        "",
        "## Findings",
        "",
    ]
    for cond in study.conditions:
        own, pw = _row_of(cond, "vehicle"), _row_of(cond, "piecewise")
        assert own is not None
        lin = _best_within(cond, own.metrics["weighted_acceleration_rms"])
        text = f"- **{_label(cond)}**: the vehicle's damper gives {own.heat:.3g} W at a_w = " \
               f"{own.metrics['weighted_acceleration_rms']:.3g} m/s²"  # fmt: skip
        if lin is not None and not lin.infeasible:
            text += (
                f"; the least-heat linear slopes at no worse comfort give {lin.heat:.3g} W "
                f"({_change(lin.heat, own.heat)}, a_w = {lin.metrics['weighted_acceleration_rms']:.3g} m/s²)"
            )
        if pw is not None and not pw.infeasible:
            text += f", the piecewise characteristic {pw.heat:.3g} W ({_change(pw.heat, own.heat)})"
        if cond.semi_active is not None:
            s = cond.semi_active
            text += f"; the semi-active bound is {s.objective:.3g} W ({_change(s.objective, own.heat)})"
        infeasible = [r for r in cond.rows if r.infeasible]
        if infeasible:
            text += "; unreachable: " + "; ".join(r.infeasible for r in infeasible)
        lines.append(text + ".")
    lines += [
        "",
        "## Table (core re-simulation; travel in mm)",
        "",
        "| speed [m/s] | mileage [km] | design | a_w limit | heat [W] | a_w [m/s²] | tyre load [-] | travel RMS | travel peak |",
        "|---:|---:|---|---:|---:|---:|---:|---:|---:|",
    ]  # fmt: skip
    for cond in study.conditions:
        for r in cond.rows:
            m = r.metrics
            heat = "infeasible" if r.infeasible else f"{r.heat:.4g}"
            lines.append(
                f"| {cond.speed:g} | {cond.mileage_km:g} | {r.kind} | {_num(r.comfort_limit)[:6]} | {heat} | "
                f"{m['weighted_acceleration_rms']:.4g} | {_fmt(m, 'tyre_load_ratio')} | {_fmt(m, 'travel_rms', 1e3)} | "
                f"{_fmt(m, 'travel_peak', 1e3)} |"
            )
        if cond.semi_active is not None:
            sc = cond.semi_active.constraints
            lines.append(
                f"| {cond.speed:g} | {cond.mileage_km:g} | semi-active bound | | {cond.semi_active.objective:.4g} | "
                f"{sc['weighted_acceleration_rms']:.4g} | {sc['tyre_load_ratio']:.4g} | {1e3 * sc['travel_rms']:.3g} | "
                f"{1e3 * sc['travel_peak']:.3g} |"
            )
    lines += [
        "",
        "## Figures",
        "",
        "![Pareto fronts](figures/pareto.png)",
        "",
        "![Force-velocity curves](figures/force_velocity.png)",
        "",
        "![Semi-active coefficients](figures/semi_active.png)",
        "",
        "Tables: `tables/designs.csv`.",
    ]
    return "\n".join(lines) + "\n"


def _best_within(cond: Condition, a_w: float) -> DesignRow | None:
    """The linear design of least heat whose comfort is no worse than ``a_w`` [m/s^2]."""
    rows = [r for r in cond.rows if r.kind == "linear" and not r.infeasible
            and r.metrics["weighted_acceleration_rms"] <= a_w * (1 + 1e-3)]  # fmt: skip
    return min(rows, key=lambda r: r.heat, default=None)


def _change(value: float, reference: float) -> str:
    return f"{100 * (value / reference - 1):+.1f} %"


def _fmt(m: dict[str, float], key: str, scale: float = 1.0) -> str:
    return f"{scale * m[key]:.4g}" if key in m else ""


def write_report(study: DesignStudy, out: Path) -> Path:
    """Figures, the table and REPORT.md into ``out``."""
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    write_table(study, out / "tables" / "designs.csv")
    pareto_figure(study, out / "figures" / "pareto.png")
    curves_figure(study, out / "figures" / "force_velocity.png")
    semi_active_figure(study, out / "figures" / "semi_active.png")
    path = out / "REPORT.md"
    path.write_text(report_text(study), encoding="utf-8")
    return path
