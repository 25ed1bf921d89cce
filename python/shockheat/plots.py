"""Figures an engineer would rather look at than read. Matplotlib with the Agg backend."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .simulation import SimulationResult  # noqa: E402

#: Axis labels of the result channels.
CHANNEL_LABELS = {
    "zr": "road excitation zr", "z1": "wheel bounce z1", "z2": "body bounce z2", "dz": "deflection dz",
    "dv": "relative velocity dv", "F_sh": "damper force F_sh", "F_t": "tyre force F_t", "F_s": "spring force F_s",
    "P": "heat flux P", "A": "damper work A", "a2": "body acceleration a2", "T_sh": "damper temperature T_sh",
}  # fmt: skip


def _label(result: SimulationResult, index: int) -> str:
    return result.scenario.label or f"case {index + 1}"


def plot_channels(
    results: Sequence[SimulationResult],
    channels: Sequence[str],
    path: str | Path,
    title: str = "",
    scale: dict[str, tuple[float, str]] | None = None,
) -> Path:
    """One panel per channel against time, one line per result; ``scale`` maps a channel to
    (factor, unit) for display (e.g. ``{"z1": (1e3, "mm")}``). Returns the PNG path."""
    scale = scale or {}
    fig, axes = plt.subplots(len(channels), 1, figsize=(9, 2.3 * len(channels)), sharex=True, squeeze=False)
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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
