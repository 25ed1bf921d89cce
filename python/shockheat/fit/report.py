"""What a fit writes: the JSON, a table of values ± intervals, before/after overlays, the TOML.

``write_outputs(result, DIR)`` writes ``fitted.toml`` (:mod:`~shockheat.fit.parameter_file`),
``fit.json`` (:meth:`~shockheat.fit.FitResult.to_dict`), ``parameters.md`` (the table of
:func:`parameter_table`) and one PNG per file and channel, ``overlay_<file>_<channel>.png``:
measured, modelled at the start values and modelled at the fit against time, over the compared
samples, units on every axis. Every file is written through a temporary name and renamed when
complete (:func:`shockheat.io.output.atomic_files`); figures are drawn on their own Agg canvas.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from matplotlib.figure import Figure

from ..compare.figures import MAX_POINTS
from ..io.output import atomic_files, write_text_atomic
from ..parameters import ParameterSet, load_parameter_set, parameter_set_toml
from ..plots import new_figure
from .estimate import FitResult
from .parameter_file import fitted_parameter_set

__all__ = ["fitted_set_of", "parameter_table", "write_json", "write_outputs"]


def _number(value: float) -> str:
    return f"{value:.6g}"


def parameter_table(result: FitResult) -> str:
    """A markdown table: parameter, unit, start, value, 95 % interval, relative half-width."""
    lines = ["| parameter | unit | start | fitted | 95 % interval | ± [%] |", "|---|---|---:|---:|---|---:|"]
    for name in result.problem.free:
        value, ci = result.values[name], result.ci95[name]
        interval = "unidentifiable" if ci is None else f"[{_number(ci[0])}, {_number(ci[1])}]"
        share = "" if ci is None or value == 0 else f"{100 * (ci[1] - ci[0]) / 2 / abs(value):.3g}"
        unit = result.problem.parameters[name].unit
        lines.append(f"| {name} | {unit} | {_number(result.start[name])} | {_number(value)} | {interval} | {share} |")
    lines += ["", "| channel | NRMSE before | NRMSE after |", "|---|---:|---:|"]
    for channel, before in result.nrmse_before.items():
        lines.append(f"| {channel} | {before:.4g} | {result.nrmse_after[channel]:.4g} |")
    if result.unidentifiable:
        lines += ["", f"Unidentifiable from these data: {', '.join(result.unidentifiable)}."]
    return "\n".join(lines) + "\n"


def fitted_set_of(result: FitResult) -> ParameterSet:
    """The fitted vehicle (:class:`~shockheat.parameters.ParameterSet`) of ``result``'s first file."""
    problem = result.problem
    first = problem.files[0]
    base = load_parameter_set(first.vehicle)
    sources = ", ".join(Path(f.source).name for f in problem.files)
    fitted = ", ".join(f"{n} = {_number(result.values[n])}" for n in problem.free)
    held = {k: v for k, v in problem.fixed.items() if k not in problem.free}
    return fitted_parameter_set(
        base, {**held, **result.values}, problem.effects, name=f"{base.name}-fit",
        description=f"{base.name} with parameters fitted to {sources}: {fitted}.",
        source=f"shockheat fit (weighted least squares, 95 % intervals in fit.json) on {sources}. "
        f"sigma_dz held per file ({first.sigma_dz_rule}). Base set: {base.source}",
    )  # fmt: skip


def write_json(result: FitResult, path: str | os.PathLike[str]) -> Path:
    """``result.to_dict()`` as JSON at ``path`` (atomically)."""
    return write_text_atomic(path, json.dumps(result.to_dict(), indent=2, allow_nan=False) + "\n")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(text).name.removesuffix(".gz").removesuffix(".csv"))


def _overlay(result: FitResult, file: int, channel: str) -> Figure:
    f = result.problem.files[file]
    unit = f.experiment.units.get(channel) or result.final.predictions[file].units.get(channel, "-")
    t = f.t
    k = slice(None, None, max(1, t.size // MAX_POINTS))
    fig = new_figure(10, 3.2)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(t[k], f.measured(channel)[k], lw=0.6, color="0.55", label="measured")
    for label, ev, style in (("start", result.start_evaluation, "--"), ("fitted", result.final, "-")):
        ax.plot(t[k], ev.predictions[file].channels[channel][f.keep][k], style, lw=0.7, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{channel} [{unit}]")
    before, after = result.file_nrmse[file][channel]
    ax.set_title(f"{Path(f.source).name}: {channel}, NRMSE {before:.3g} -> {after:.3g}", fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


def write_outputs(result: FitResult, directory: str | os.PathLike[str]) -> list[Path]:
    """Write ``fitted.toml``, ``fit.json``, ``parameters.md`` and the overlays into ``directory``
    (all of them or none); returns the paths."""
    out = Path(directory)
    texts = {
        "fitted.toml": parameter_set_toml(fitted_set_of(result)),
        "fit.json": json.dumps(result.to_dict(), indent=2, allow_nan=False) + "\n",
        "parameters.md": parameter_table(result),
    }
    figures = {}
    names = [_slug(f.source) for f in result.problem.files]
    for i, f in enumerate(result.problem.files):
        label = names[i] if names.count(names[i]) == 1 else f"{i}_{names[i]}"
        for channel in f.channels:
            figures[f"overlay_{label}_{channel}.png"] = _overlay(result, i, channel)
    targets = [out / n for n in (*texts, *figures)]
    with atomic_files(*targets) as temporaries:
        for temporary, content in zip(temporaries, texts.values()):
            temporary.write_text(content, encoding="utf-8", newline="\n")
        for temporary, figure in zip(temporaries[len(texts) :], figures.values()):
            figure.savefig(temporary, dpi=100, format="png")
    return targets
