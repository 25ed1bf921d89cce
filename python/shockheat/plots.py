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

from .simulation import SimulationResult

__all__ = ["CHANNEL_LABELS", "new_figure", "plot_channels", "save_figure"]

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
    """Write ``figure`` to ``path`` (format from the suffix), creating the folder; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=dpi)
    return path


def _label(result: SimulationResult, index: int) -> str:
    return result.scenario.label or f"case {index + 1}"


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
        for i, r in enumerate(results):
            ax.plot(r.t, r[name] * factor, lw=0.9, label=_label(r, i))
        ax.set_ylabel(f"{CHANNEL_LABELS.get(name, name)} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time t [s]")
    axes[0, 0].legend(loc="upper right", ncol=min(4, len(results)), fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_figure(fig, path)
