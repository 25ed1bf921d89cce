"""Figures of the study (PNG): the counterparts of the paper's Figures 3-9 and the study's own."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..analysis import thermal
from ..parameters import load_parameter_set
from ..plots import new_figure, save_figure
from ..road.names import parse_road_name
from .cases import PAPER_RATIOS, PAPER_RESONANCE_HZ, RATIOS, CaseOutcome
from .config import CONSISTENT, LITERAL
from .results import StudyResults, middle_area

VEHICLE_LABELS = {
    LITERAL: "Table 1 literally (zastava1100-paper)",
    CONSISTENT: "consistent set (zastava1100-consistent)",
}
CASE_COLOURS = {"B": "tab:blue", "C": "tab:cyan", "D": "tab:red", "E": "tab:orange"}


class _AggFigures:
    """``subplots`` as pyplot has it, on figures with an Agg canvas of their own: the study never
    touches pyplot or the user's matplotlib backend."""

    @staticmethod
    def subplots(*shape: int, figsize: tuple[float, float], **kwargs: Any) -> tuple[Figure, Any]:
        figure = new_figure(*figsize)
        return figure, figure.subplots(*shape, **kwargs)


def _plt() -> _AggFigures:
    return _AggFigures()


def _case_label(c: CaseOutcome, psr: bool = False) -> str:
    state = "new" if c.mileage_km == 0 else f"{c.mileage_km / 1000:,.0f} 000 km"
    text = f"{c.letter}: {c.speed:g} m/s, {state}"
    return text + (f", Psr = {c.psr:.4g} W" if psr and c.ok else "")


#: Draws one case on an axis; True when it drew something.
Draw = Callable[[Any, CaseOutcome], bool]


def _panels(
    plt: _AggFigures, results: StudyResults, title: str, ylabel: str, xlabel: str, draw: Draw, sharey: bool = False
) -> Figure:
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=sharey)
    for ax, (vehicle, outcome) in zip(axes, results.main.items()):
        any_line = False
        for c in outcome.cases.values():
            if c.ok:
                any_line |= bool(draw(ax, c))
        failed = [f"{k}: {c.failure}" for k, c in outcome.cases.items() if not c.ok]
        if failed:
            ax.text(0.02, 0.02, "failed: " + "\n".join(f[:90] for f in failed), transform=ax.transAxes, fontsize=7, color="crimson",
                    va="bottom")  # fmt: skip
        ax.set_title(VEHICLE_LABELS.get(vehicle, vehicle), fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if any_line:
            ax.legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def write_figures(results: StudyResults, out: Path) -> list[Path]:
    """The counterparts of the paper's Figures 3-9 and the study's own figures (PNG)."""
    plt = _plt()
    config = results.config
    folder = out / "figures"
    files: list[Path] = []

    def save(fig: Figure, name: str) -> None:
        files.append(save_figure(fig, folder / name, dpi=config.dpi))

    road = parse_road_name(config.road).label
    low = config.speeds[1]
    # Fig. 3: excitation, wheel and body bounce at the low speed, new
    fig, axes = plt.subplots(3, 2, figsize=(12, 7), sharex=True)
    for col, (vehicle, outcome) in enumerate(results.main.items()):
        c = outcome.cases["D"]
        for row, (name, label) in enumerate(
            (("zr", "excitation zr [mm]"), ("z1", "wheel bounce z1 [mm]"), ("z2", "body bounce z2 [mm]"))
        ):
            ax = axes[row, col]
            if c.ok:
                ax.plot(c.history["start_t"], c.history[f"start_{name}"] * 1e3, lw=0.8, color=("k", "tab:green", "tab:purple")[row],
                        label=f"D: {c.speed:g} m/s, new" + (f" (fell at {c.fell_at:.2f} s)" if c.fell and row else ""))  # fmt: skip
                ax.legend(fontsize=7, loc="upper right")
            else:
                ax.text(
                    0.02,
                    0.5,
                    f"D failed: {(c.failure or '')[:100]}",
                    transform=ax.transAxes,
                    fontsize=7,
                    color="crimson",
                )
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[0, col].set_title(VEHICLE_LABELS[vehicle], fontsize=10)
        axes[-1, col].set_xlabel("time t [s]")
    fig.suptitle(f"Fig. 3 counterpart: excitation, wheel and body bounce, case D ({low:g} m/s, new), {road}; "
                 "from the start at rest", fontsize=11)  # fmt: skip
    fig.tight_layout()
    save(fig, "fig3_excitation_wheel_body.png")

    def lines(channel: str, scale: float = 1.0, psr: bool = False) -> Draw:
        def draw(ax: Any, c: CaseOutcome) -> bool:
            ax.plot(
                c.history["t"],
                c.history[channel] * scale,
                lw=0.8,
                color=CASE_COLOURS[c.letter],
                label=_case_label(c, psr),
            )
            return True

        return draw

    save(_panels(plt, results, f"Fig. 4 counterpart: damper work A(t) (eq. 7) over the first {config.nperseg} samples",
                 "mechanical work A [J]", "time t [s]", lines("A")), "fig4_work.png")  # fmt: skip
    save(_panels(plt, results, "Fig. 5 counterpart: heat flux P(t) = F_sh·dv (eq. 8), first segment; legend: mean Psr (eq. 9)",
                 "heat flux P [W]", "time t [s]", lines("P", psr=True)), "fig5_heat_flux.png")  # fmt: skip

    def corr(ax: Any, c: CaseOutcome) -> bool:
        assert c.pair is not None
        ax.plot(c.pair.lags, c.pair.rho, lw=0.9, color=CASE_COLOURS[c.letter], label=_case_label(c))
        return True

    save(_panels(plt, results, "Fig. 6 counterpart: cross-correlation coefficient ρ(τ), excitation zr → heat flux P",
                 "cross-correlation coefficient ρ [-]", "time lag τ [s]", corr, sharey=True), "fig6_cross_correlation.png")  # fmt: skip

    def spectral(quantity: str) -> Draw:
        def draw(ax: Any, c: CaseOutcome) -> bool:
            assert c.pair is not None
            f = c.pair.f
            keep = (f > 0) & (f <= 25)
            if quantity == "coherence":
                y = c.pair.coherence
            elif quantity == "magnitude":
                y = c.pair.magnitude
            else:
                y = np.degrees(c.pair.phase)
            ax.plot(f[keep], y[keep], lw=0.9, color=CASE_COLOURS[c.letter], label=_case_label(c))
            if quantity == "magnitude":
                ax.set_yscale("log")
                ax.axvline(PAPER_RESONANCE_HZ, color="grey", ls="--", lw=0.8)
            return True

        return draw

    nd = next((c.pair.n_d for o in results.main.values() for c in o.cases.values() if c.ok and c.pair), 0)
    what = f"{config.nperseg}-point Hann segments, Δt = {config.dt:g} s, n_d = {nd}"
    save(_panels(plt, results, f"Fig. 7 counterpart: ordinary coherence γ², zr → P ({what})", "ordinary coherence γ² [-]",
                 "frequency f [Hz]", spectral("coherence"), sharey=True), "fig7_coherence.png")  # fmt: skip
    save(_panels(plt, results, f"Fig. 8 counterpart: magnitude of H1 = G_zrP / G_zrzr ({what}); dashed: paper's 2.5 Hz",
                 "abs(H1), heat flux per excitation [W/m]", "frequency f [Hz]", spectral("magnitude")), "fig8_H_magnitude.png")  # fmt: skip
    save(_panels(plt, results, "Fig. 9 counterpart: phase of H1, zr → P (unwrapped)", "phase of H1 [deg]", "frequency f [Hz]",
                 spectral("phase")), "fig9_H_phase.png")  # fmt: skip

    # Mileage
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, (vehicle, by_speed) in zip(axes, results.mileage.items()):
        for speed, by_km in by_speed.items():
            km = np.array(sorted(by_km))
            psr = np.array([by_km[k].psr for k in km])
            se = np.array([by_km[k].psr_se for k in km])
            ax.errorbar(
                km / 1000, psr, yerr=np.where(np.isfinite(se), se, 0), marker="o", capsize=3, label=f"{speed:g} m/s"
            )
        ax.axvline(200, color="grey", ls=":", lw=0.8)
        ax.set_title(VEHICLE_LABELS[vehicle], fontsize=10)
        ax.set_xlabel("mileage [1000 km] (ξ linear, eq. 11; past 200 000 km extrapolated)")
        ax.set_ylabel("mean heat flux Psr [W]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Mean heat flux against mileage, {road}, {config.sweep_duration:g} s records", fontsize=11)
    fig.tight_layout()
    save(fig, "fig_mileage.png")

    # Temperature rise
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    alphas = np.linspace(min(config.alphas), max(config.alphas), 50)
    s_lo, s_hi = min(config.areas), max(config.areas)
    s_mid = middle_area(config)
    for ax, (vehicle, outcome) in zip(axes, results.main.items()):
        for k, c in outcome.cases.items():
            if not c.ok:
                continue
            colour = CASE_COLOURS[k]
            ax.fill_between(alphas, c.psr / (alphas * s_hi), c.psr / (alphas * s_lo), color=colour, alpha=0.15)
            ax.plot(alphas, c.psr / (alphas * s_mid), color=colour, label=_case_label(c))
            a_cb = thermal.convection_coefficient(config.air_speed_fraction * c.speed, config.damper_diameter)
            ax.plot([a_cb], [c.psr / (a_cb * s_mid)], "o", color=colour)
        ax.set_yscale("log")
        ax.set_title(VEHICLE_LABELS[vehicle], fontsize=10)
        ax.set_xlabel("heat-transfer coefficient α [W/(m² K)]")
        ax.set_ylabel("steady temperature rise Δt [K]")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle(f"Eq. 10: Δt = P̄/(α S); line S = {s_mid:g} m², band S = {s_lo:g}..{s_hi:g} m²; dots: Churchill-Bernstein α "
                 f"at {config.air_speed_fraction:g} × vehicle speed, d = {config.damper_diameter * 1000:g} mm", fontsize=9)  # fmt: skip
    fig.tight_layout()
    save(fig, "fig_temperature_rise.png")

    # Sweep ratios
    fig, ax = plt.subplots(figsize=(10, 0.32 * len(results.sweep) + 1.6))
    y = np.arange(len(results.sweep))
    for j, (name, _, _) in enumerate(RATIOS):
        values = np.array([s.ratio(name) for s in results.sweep])
        ax.plot(values, y + (j - 1) * 0.2, "os^"[j], label=f"{name} (paper {PAPER_RATIOS[name]:.3f})")
        ax.axvline(PAPER_RATIOS[name], color=f"C{j}", ls="--", lw=0.8)
    ax.axvline(1.0, color="k", lw=0.6)
    ax.set_yticks(y, [s.reading.key for s in results.sweep], fontsize=7)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("ratio of mean heat fluxes [-] (missing: a case failed)")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(f"Readings sweep: Psr ratios against the paper's ({config.sweep_duration:g} s records)", fontsize=10)
    fig.tight_layout()
    save(fig, "fig_sweep_ratios.png")

    # The damper laws
    save(damper_law_figure(plt), "fig_damper_law.png")
    return files


def damper_law_figure(plt: _AggFigures) -> Figure:
    """F_sh(dv) and P = F_sh·dv at dz = 0 for the literal law in m/s, cm/s, mm/s and the consistent
    set, from the model's own force law (:func:`shockheat.model.elements.damper_force`)."""
    import casadi as ca

    from ..model.elements import damper_force

    dz, dv = ca.SX.sym("dz"), ca.SX.sym("dv")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    v = np.linspace(-1.0, 1.0, 801)
    for vehicle, unit, style in (
        (LITERAL, "m/s", "-"),
        (LITERAL, "cm/s", "--"),
        (LITERAL, "mm/s", ":"),
        (CONSISTENT, "m/s", "-"),
    ):
        pset = (
            load_parameter_set(vehicle).replace(velocity_unit=unit)
            if vehicle == LITERAL
            else load_parameter_set(vehicle)
        )
        p: dict[str, Any] = dict(pset.model_values())  # numbers where the law takes casadi symbols: casadi accepts both
        f = ca.Function("f", [dz, dv], [damper_force(dz, dv, p["k1"], p["k_rebound"], p["k_compression"], p["k4"], p["k5"],
                                                     p["k6"], p["sigma_dz"], p["v_scale"], pset.damper_shape)])  # fmt: skip
        F = np.array([float(f(0.0, x)) for x in v])
        label = f"Table 1, dv in {unit}" if vehicle == LITERAL else "consistent set"
        colour = "k" if vehicle == CONSISTENT else "tab:red"
        axes[0].plot(v, F, style, color=colour, label=label)
        axes[1].plot(v, F * v, style, color=colour, label=label)
    axes[0].set_yscale("symlog", linthresh=10)
    axes[1].set_yscale("symlog", linthresh=1)
    axes[0].set_ylabel("damper force F_sh at dz = 0 [N] (symlog)")
    axes[1].set_ylabel("power F_sh·dv [W] (symlog); < 0: energy injected")
    for ax in axes:
        ax.axhline(0, color="grey", lw=0.6)
        ax.set_xlabel("relative velocity dv [m/s] (> 0 extension/rebound)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(
        "Eq. 3 with Table 1: the compression branch and the quadratic term inject energy; F(0) = k1·k5 = −42.3 N",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
