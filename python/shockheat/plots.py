"""Figures an engineer would rather look at than read, written to files.

Figures are :class:`matplotlib.figure.Figure` objects drawn on their own Agg canvas: nothing
here touches pyplot or the matplotlib backend the user has chosen (an interactive session keeps
its backend and gets no extra windows).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .io.output import atomic_files
from .road import Road
from .simulation import SimulationResult

__all__ = ["CHANNEL_LABELS", "new_figure", "plot_channels", "run_label", "save_figure"]

#: Axis labels of the result channels.
CHANNEL_LABELS = {
    "zr": "road excitation zr", "z1": "wheel bounce z1", "z2": "body bounce z2", "dz": "deflection dz",
    "dv": "relative velocity dv", "F_sh": "damper force F_sh", "F_t": "tyre force F_t", "F_s": "spring force F_s",
    "P": "heat flux P", "A": "damper work A", "a2": "body acceleration a2", "T_sh": "damper temperature T_sh",
}  # fmt: skip


def new_figure(width: float, height: float) -> Figure:
    """A figure of ``width`` x ``height`` inches on an Agg canvas of its own (no pyplot)."""
    figure = Figure(figsize=(width, height))
    FigureCanvasAgg(figure)
    return figure


def save_figure(figure: Figure, path: str | Path, dpi: int = 120) -> Path:
    """Write ``figure`` to ``path`` (format from the suffix, e.g. ``.png``), creating the folder;
    the file appears only when complete (written to a temporary name, then renamed). Returns the path."""
    path = Path(path)
    file_format = path.suffix.lstrip(".").lower() or "png"
    with atomic_files(path) as (temporary,):
        figure.savefig(temporary, dpi=dpi, format=file_format)
    return path


def run_label(result: SimulationResult) -> str:
    """What tells one run from another in a legend: the scenario's label (else its road's
    description), the speed [m/s], the mileage [km] and the mean heat flux Psr [W]."""
    scenario = result.scenario
    if scenario.label:
        name = scenario.label
    else:
        road = scenario.road
        name = road.describe().split(";")[0] if isinstance(road, Road) else "good asphalt (seed 0)"
    return f"{name}, {scenario.speed:g} m/s, {scenario.mileage_km:,.0f} km, Psr = {result.mean_heat_flux:.4g} W"


def plot_channels(
    results: Sequence[SimulationResult],
    channels: Sequence[str],
    path: str | Path,
    title: str = "",
    scale: Mapping[str, tuple[float, str]] | None = None,
) -> Path:
    """One panel per channel against time, one line per result; ``scale`` maps a channel to
    (factor, unit) for display (e.g. ``{"z1": (1e3, "mm")}``). Returns the PNG path."""
    scale = scale or {}
    fig = new_figure(9, 2.3 * len(channels))
    axes = fig.subplots(len(channels), 1, sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], channels):
        factor, unit = scale.get(name, (1.0, results[0].unit(name)))
        for r in results:
            ax.plot(r.t, r[name] * factor, lw=0.9, label=run_label(r))
        ax.set_ylabel(f"{CHANNEL_LABELS.get(name, name)} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time t [s]")
    axes[0, 0].legend(loc="upper right", ncol=min(2, len(results)), fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_figure(fig, path)
