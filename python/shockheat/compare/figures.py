"""One PNG per view of a comparison, units on every axis, written atomically.

Figures are :class:`matplotlib.figure.Figure` objects on their own Agg canvas
(:func:`shockheat.plots.new_figure`): the user's pyplot backend is never touched.
:func:`render_figures` draws each view once as PNG bytes (for the folder of ``--out`` and the
HTML report alike); :func:`write_figures` writes them as files.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..io.output import atomic_files
from ..plots import new_figure
from .comparison import Comparison

__all__ = ["render_figures", "write_figures"]

#: Resolution of the figures [dots per inch].
DPI = 100


def _png(figure: Figure) -> bytes:
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, dpi=DPI, format="png")
    return buffer.getvalue()


#: Most points a line or scatter of a figure draws (longer records are decimated for drawing only).
MAX_POINTS = 20_000


def _every(n: int) -> slice:
    return slice(None, None, max(1, n // MAX_POINTS))


def _overlay(c: Comparison) -> Figure:
    names = c.compared
    fig = new_figure(10, 2.2 * len(names))
    for i, name in enumerate(names):
        ax = fig.add_subplot(len(names), 1, i + 1)
        k = _every(c.t.size)
        ax.plot(c.t[k], c.measured(name)[k], lw=0.6, label="measured")
        ax.plot(c.t[k], c.modelled(name)[k], lw=0.6, label="modelled")
        ax.set_ylabel(f"{name} [{c.unit(name)}]")
        ax.set_xlabel("t [s]")
        ax.legend(loc="upper right", fontsize=7)
    return fig


def _windows(c: Comparison) -> Figure:
    fig = new_figure(10, 2.2 * len(c.compared))
    for i, name in enumerate(c.compared):
        ax = fig.add_subplot(len(c.compared), 1, i + 1)
        ws = c.windows[name]
        mid = [(w["start"] + w["end"]) / 2 for w in ws]
        ax.step(mid, [w["rms"] for w in ws], where="mid", label="window RMS error")
        ax.step(mid, [w["bound"] for w in ws], where="mid", ls="--", label="noise bound")
        flagged = [(m, w["rms"]) for m, w in zip(mid, ws) if w["flagged"]]
        if flagged:
            ax.plot(*zip(*flagged), "rv", label="flagged")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"RMS {name} error [{c.unit(name)}]")
        ax.legend(loc="upper right", fontsize=7)
    return fig


def _bands(c: Comparison) -> Figure:
    fig = new_figure(10, 2.6 * len(c.compared))
    fs = c.experiment.sample_rate
    for i, name in enumerate(c.compared):
        ax = fig.add_subplot(len(c.compared), 1, i + 1)
        for label, x in (("measured", c.measured(name)), ("residual", c.residual(name))):
            f = np.fft.rfftfreq(x.size, 1 / fs)
            psd = np.abs(np.fft.rfft(x - x.mean())) ** 2 * 2 / (fs * x.size)
            k = max(1, x.size // 2048)
            ax.loglog(f[1:][::k], psd[1:][::k], lw=0.6, label=label)
        for band, v in c.bands[name].items():
            ax.axvspan(max(v["f_low"], f[1]), v["f_high"], alpha=0.15 if v["flagged"] else 0.04,
                       color="red" if v["flagged"] else "grey")  # fmt: skip
            ax.text(max(v["f_low"], f[1]), ax.get_ylim()[1], band, fontsize=6, va="top")
        ax.set_xlabel("f [Hz]")
        ax.set_ylabel(f"PSD {name} [({c.unit(name)})²/Hz]")
        ax.legend(loc="lower left", fontsize=7)
    return fig


def _whiteness(c: Comparison) -> Figure:
    fig = new_figure(10, 2.4 * len(c.compared))
    fs = c.experiment.sample_rate
    for i, name in enumerate(c.compared):
        w = c.whiteness[name]
        ax = fig.add_subplot(len(c.compared), 2, 2 * i + 1)
        lags = np.arange(1, len(w["autocorrelation"]["values"]) + 1) / fs
        ax.plot(lags, w["autocorrelation"]["values"], lw=0.8)
        ax.axhline(w["bound"], ls="--", color="k", lw=0.6)
        ax.axhline(-w["bound"], ls="--", color="k", lw=0.6)
        ax.set_xlabel("lag [s]")
        ax.set_ylabel(f"ACF {name} residual [-]")
        ax = fig.add_subplot(len(c.compared), 2, 2 * i + 2)
        ax.plot(np.asarray(w["cross_correlation"]["lags"]) / fs, w["cross_correlation"]["values"], lw=0.8)
        ax.axhline(w["bound"], ls="--", color="k", lw=0.6)
        ax.axhline(-w["bound"], ls="--", color="k", lw=0.6)
        ax.set_xlabel("lag [s]")
        ax.set_ylabel(f"CCF {name} residual, {c.experiment.inputs[0]} [-]")
    return fig


def _auxiliary(c: Comparison) -> Figure:
    fig = new_figure(8, 3.5)
    ax = fig.add_subplot(1, 1, 1)
    names = list(c.auxiliary)
    x = np.arange(len(names))
    ax.bar(x - 0.2, [abs(c.auxiliary[n]["correlation"]) for n in names], 0.4, label="|linear correlation|")
    ax.bar(x + 0.2, [c.auxiliary[n]["dependence"] for n in names], 0.4, label="dependence (max over features)")
    for k, n in enumerate(names):
        ax.text(k, c.auxiliary[n]["dependence"], f"p={c.auxiliary[n]['p_value']:.2g}", ha="center", fontsize=7,
                color="red" if c.auxiliary[n]["significant"] else "black")  # fmt: skip
    ax.set_xticks(x, [f"{n} [{c.unit(n)}]" for n in names])
    ax.set_ylabel("correlation with residual [-]")
    ax.legend(fontsize=7)
    return fig


def _state_map(c: Comparison, name: str) -> Figure:
    maps = c.state_bins[name]
    fig = new_figure(5 * len(maps), 4)
    for i, (key, m) in enumerate(maps.items()):
        ax = fig.add_subplot(1, len(maps), i + 1)
        mean = np.asarray(m["mean"], dtype=float)
        significant = np.asarray(m["significant"], dtype=bool)
        e0 = np.asarray(m["edges"][0])
        if mean.ndim == 1:
            centres = (e0[1:] + e0[:-1]) / 2
            se = np.asarray(m["standard_error"]) * m["z"]
            ax.errorbar(centres, mean, yerr=se, fmt="o", ms=3)
            ax.plot(centres[significant], mean[significant], "rs", label="significant")
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_xlabel(f"{m['axes'][0]} [{c.unit(m['axes'][0])}]")
            ax.set_ylabel(f"mean {name} residual [{c.unit(name)}]")
        else:
            e1 = np.asarray(m["edges"][1])
            mesh = ax.pcolormesh(e0, e1, mean.T, cmap="coolwarm", shading="flat")
            fig.colorbar(mesh, ax=ax, label=f"mean {name} residual [{c.unit(name)}]")
            rows, cols = np.nonzero(significant)
            ax.plot((e0[rows] + e0[rows + 1]) / 2, (e1[cols] + e1[cols + 1]) / 2, "kx", label="significant")
            ax.set_xlabel(f"{m['axes'][0]} [{c.unit(m['axes'][0])}]")
            ax.set_ylabel(f"{m['axes'][1]} [{c.unit(m['axes'][1])}]")
        ax.set_title(key, fontsize=8)
    return fig


def _loops(c: Comparison) -> Figure | None:
    if "F_sh" not in c.compared:
        return None
    fig = new_figure(10, 4)
    for i, axis in enumerate(("dv", "dz")):
        ax = fig.add_subplot(1, 2, i + 1)
        x_meas = c.experiment.channels.get(axis, c.prediction.channels[axis])[c.prediction.keep]
        k = _every(x_meas.size)
        ax.plot(x_meas[k], c.measured("F_sh")[k], ".", ms=1, label="measured")
        ax.plot(c.prediction.channels[axis][c.prediction.keep][k], c.modelled("F_sh")[k], ".", ms=1, label="modelled")
        ax.set_xlabel(f"{axis} [{c.unit(axis)}]")
        ax.set_ylabel("F_sh [N]")
        ax.legend(fontsize=7, markerscale=6)
    return fig


def render_figures(comparison: Comparison) -> dict[str, bytes]:
    """Every view as PNG bytes, by file name (``overlay.png``, ``windows.png``, ``bands.png``,
    ``whiteness.png``, ``loops.png`` when F_sh is compared, ``auxiliary.png`` when the file has
    auxiliary channels, ``state_bins_NAME.png`` per compared channel)."""
    views: dict[str, Figure | None] = {
        "overlay.png": _overlay(comparison), "windows.png": _windows(comparison), "bands.png": _bands(comparison),
        "whiteness.png": _whiteness(comparison), "loops.png": _loops(comparison),
        "auxiliary.png": _auxiliary(comparison) if comparison.auxiliary else None,
    }  # fmt: skip
    for name in comparison.compared:
        views[f"state_bins_{name}.png"] = _state_map(comparison, name)
    return {file: _png(figure) for file, figure in views.items() if figure is not None}


def write_figures(
    comparison: Comparison, directory: str | os.PathLike[str], images: Mapping[str, bytes] | None = None
) -> list[Path]:
    """Write every view as a PNG into ``directory`` (all together, atomically); returns the paths.
    ``images``: the views already drawn by :func:`render_figures` (drawn here when not given)."""
    images = render_figures(comparison) if images is None else images
    paths = [Path(directory) / file for file in images]
    with atomic_files(*paths) as temporaries:
        for temporary, data in zip(temporaries, images.values()):
            temporary.write_bytes(data)
    return paths
