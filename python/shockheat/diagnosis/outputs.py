"""The outputs of a diagnosis: its JSON, a text summary, and the figures, written atomically.

Figures (PNG, units on every axis): ``error_sequence.png``, the training and held-out NRMSE
across the model sequence (baseline, then each effect added) with the noise floor;
``screen.png``, the score test of every candidate of the first round (-log10 p against the
refit threshold); ``overlay_<channel>.png``, measured against the baseline and the final model
over the first held-out block of the first file, with both residuals.
"""

from __future__ import annotations

import io
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..io.output import write_text_atomic
from ..plots import new_figure, save_figure
from .diagnose import Diagnosis
from .fitting import ModelFit
from .sequence import ModelSequence, error_figure
from .steps import SCREEN_ALPHA

__all__ = ["CAPTIONS", "figures", "plain", "summary", "write_figures", "write_json", "write_report"]


def plain(value: Any) -> Any:
    """``value`` made JSON-ready: numpy scalars and arrays as Python numbers and lists, tuples as
    lists, NaN and infinities as null."""
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return plain(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value


def write_json(diagnosis: Diagnosis, path: str | os.PathLike[str]) -> Path:
    """The diagnosis's numbers (:meth:`Diagnosis.as_dict`) as JSON at ``path``, atomically."""
    return write_text_atomic(path, json.dumps(plain(diagnosis.as_dict()), indent=1, allow_nan=False) + "\n")


def summary(diagnosis: Diagnosis) -> str:
    """The verdict and the candidate table as text."""
    v = diagnosis.verdict
    lines = [f"verdict: {v['finding']}",
             f"held-out NRMSE {v['error_before']:.4g} -> {v['error_after']:.4g} (noise floor {v['noise_floor']:.4g})"]  # fmt: skip
    for name, p in v["parameters"].items():
        lo, hi = p["ci95"] if len(p["ci95"]) == 2 else (float("nan"), float("nan"))
        interval = (
            f"95 % CI {lo:.4g} .. {hi:.4g}"
            if math.isfinite(lo) and math.isfinite(hi)
            else ("95 % CI unbounded: not determined by these records" if len(p["ci95"]) == 2 else "no 95 % CI")
        )
        lines.append(f"  {p['effect']}: {name} = {p['value']:.4g} {p['unit']} ({interval})")
    for effect, base in v.get("indistinguishable", {}).items():
        lines.append(f"  {effect}: not testable on these records, its effect is that of a change of {base}")
    for suggestion in {s for r in v.get("residual", []) for s in r["suggested_terms"]}:
        lines.append(f"  suggested missing term: {suggestion}")
    lines.append(f"{'round':>5}  {'effect':<20} {'score p':>9}  {'refit':>5}  {'dBIC':>10}  {'held-out':>9}  outcome")
    for c in diagnosis.candidates:
        d = c.as_dict()
        bic = f"{d['delta_bic']:.4g}" if d["delta_bic"] is not None else "-"
        held = f"{d['heldout_nrmse']:.4g}" if d["heldout_nrmse"] is not None else "-"
        if c.accepted:
            outcome = "accepted"
        elif c.refitted:
            outcome = "failed: " + ", ".join(c.failed)
        elif c.score.p_value < SCREEN_ALPHA:
            outcome = "passed the screen, not among the most significant refitted"
        else:
            outcome = "not promising"
        lines.append(f"{c.round:>5}  {c.effect:<20} {c.score.p_value:>9.2g}  {'yes' if c.refitted else 'no':>5}  "
                     f"{bic:>10}  {held:>9}  {outcome}")  # fmt: skip
    return "\n".join(lines) + "\n"


def _screen(d: Diagnosis) -> Figure:
    first = [c for c in d.candidates if c.round == 1]
    fig = new_figure(7, 0.4 * len(first) + 1.5)
    ax = fig.add_subplot(1, 1, 1)
    values = [-math.log10(max(c.score.p_value, 1e-300)) for c in first]
    colours = ["tab:green" if c.accepted else "tab:blue" if c.refitted else "0.6" for c in first]
    ax.barh([c.effect for c in first], values, color=colours)
    ax.axvline(-math.log10(SCREEN_ALPHA), color="k", ls="--", lw=1, label=f"refit threshold p = {SCREEN_ALPHA:g}")
    ax.set_xlabel("score test -log10 p [-]")
    ax.legend(fontsize=8)
    return fig


def _overlay(d: Diagnosis, channel: int) -> Figure:
    base, final = d.baseline, d.sequence[-1]
    s = base.series[channel]
    held = np.flatnonzero(s.held)
    first_block = held[: np.argmax(np.diff(held) > 1) + 1] if np.any(np.diff(held) > 1) else held
    t = s.t[first_block]
    fig = new_figure(10, 5)
    top, bottom = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    unit = _unit(s.channel)
    for label, fit in (("baseline", base), ("final: " + (" + ".join(final.effects) or "baseline"), final)):
        model = _modelled(fit, channel)
        top.plot(t, model[first_block], lw=0.8, label=label)
        bottom.plot(t, (s.measured - model)[first_block], lw=0.6, label=label)
    top.plot(t, s.measured[first_block], lw=0.5, color="k", alpha=0.6, label="measured")
    top.set_ylabel(f"{s.channel} [{unit}]")
    bottom.set_ylabel(f"residual [{unit}]")
    bottom.set_xlabel("t [s] (first held-out block)")
    top.legend(fontsize=7)
    top.set_title(f"{Path(s.source).name}: {s.channel}")
    return fig


def _modelled(fit: ModelFit, index: int) -> np.ndarray:
    s = fit.series[index]
    return np.asarray(s.measured - fit.residuals[index] * s.sigma, dtype=float)


def _unit(channel: str) -> str:
    from ..model.observables import OBSERVABLES

    return {o.name: o.unit for o in OBSERVABLES}.get(channel, "-")


#: Captions of the figures, by file name (overlays are added per channel).
CAPTIONS = {
    "error_sequence.png": "Training and held-out NRMSE across the model sequence (base, then each effect "
    "accepted), with the noise floor",
    "screen.png": "Score test of every candidate at its off values (first round): -log10 p, refit threshold",
}


def figures(diagnosis: Diagnosis) -> dict[str, tuple[str, Figure]]:
    """Every figure of the diagnosis by file name, with its caption."""
    sequence = ModelSequence(diagnosis.sequence, diagnosis.noise_floor)
    out = {"error_sequence.png": (CAPTIONS["error_sequence.png"], error_figure(sequence)),
           "screen.png": (CAPTIONS["screen.png"], _screen(diagnosis))}  # fmt: skip
    first = diagnosis.baseline.series[0].source
    for i, s in enumerate(diagnosis.baseline.series):
        if s.source == first:
            caption = f"{s.channel}: measured, the base model and the final model over the first held-out block"
            out[f"overlay_{s.channel}.png"] = (caption, _overlay(diagnosis, i))
    for fig in [f for _, f in out.values()]:
        fig.tight_layout()
    return out


def write_figures(diagnosis: Diagnosis, directory: str | os.PathLike[str]) -> list[Path]:
    """Write the figures into ``directory``; returns the paths written."""
    return [save_figure(fig, Path(directory) / name, dpi=100) for name, (_, fig) in figures(diagnosis).items()]


def write_report(diagnosis: Diagnosis, path: str | os.PathLike[str], command: str | None = None) -> Path:
    """The self-contained HTML report of the diagnosis (:func:`shockheat.report.diagnosis_report`:
    verdict first, the ranked candidates, the figures inline) at ``path``."""
    from ..report.diagnosis import diagnosis_report

    pngs = {}
    for caption, fig in figures(diagnosis).values():
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=100)
        pngs[caption] = buffer.getvalue()
    files = {f"measurement {i + 1}": source for i, source in enumerate(diagnosis.sources)}
    return diagnosis_report(plain(diagnosis.as_dict()), pngs, path, option="--report",
                            model=f"base model ({diagnosis.kind})", files=files, command=command)  # fmt: skip
