"""The comparison as one self-contained HTML page (``shockheat compare ... --report OUT.html``).

Reading order: the verdict in plain words (:mod:`shockheat.compare.verdict`), the facts of the
comparison, the fit table and what the locator flags per channel, the tables of the failure location (flagged windows, bands, state
bins, auxiliary channels; flagged rows highlighted), every figure of
:func:`~shockheat.compare.figures.render_figures` with a caption, and how the report was made.
Numbers are SI, each column's unit in its header ("channel unit": the unit of the row's channel).
"""

from __future__ import annotations

import datetime as _dt
import os
from collections.abc import Mapping
from pathlib import Path

from ..io.output import check_output_file
from ..report import Bullets, Cell, Column, Facts, Figure, Report, Section, Table, made_with, write_report
from .comparison import Comparison
from .verdict import auxiliary_sentence, band_words, channel_verdict, has_file, map_name, summary_sentences

__all__ = ["comparison_report", "write_html_report"]

_CHANNEL_UNIT = "channel unit"

#: Caption of each view of :func:`~shockheat.compare.figures.render_figures`, by file stem.
CAPTIONS = {
    "overlay": "Measured and modelled channels against time, after the settling window.",
    "windows": "RMS error in each time window against the bound of the noise alone; flagged windows marked.",
    "bands": "Power spectral density of each measured channel and of its residual; the frequency bands shaded "
    "(red: the residual's power exceeds the noise's).",
    "whiteness": "Autocorrelation of each residual, and its cross-correlation with the prewhitened input, with "
    "the 99 % bounds of white noise (dashed).",
    "loops": "Damper force against relative velocity and against deflection, measured and modelled.",
    "auxiliary": "Linear correlation and dependence of the residuals on each auxiliary channel, with p-values "
    "(red: significant).",
    "state_bins": "Mean residual of {channel} in bins of the state, with its 99 % interval; significant bins marked.",
}


def _fit_table(c: Comparison) -> Table:
    rows = [(n, c.unit(n), c.metrics[n].fit_percent, c.metrics[n].nrmse, c.metrics[n].rms, c.metrics[n].peak,
             c.metrics[n].bias, c.noise[n]) for n in c.compared]  # fmt: skip
    columns = [
        Column("channel"), Column("unit"), Column("fit", "%", ".1f"), Column("NRMSE", "-", ".4f"),
        Column("RMS error", _CHANNEL_UNIT), Column("peak error", _CHANNEL_UNIT), Column("bias", _CHANNEL_UNIT),
        Column("noise level", _CHANNEL_UNIT),
    ]  # fmt: skip
    return Table.build("Fit per channel: residual = measured − modelled over the compared samples.", columns, rows)


def _flag_table(c: Comparison) -> Table:
    rows: list[tuple[Cell, ...]] = []
    departs: list[int] = []
    for i, name in enumerate(c.compared):
        v = channel_verdict(c, name)
        rows.append((name, f"{v.flagged_windows} of {v.window_count}", ", ".join(band_words(b) for b in v.bands)
                     or "none", sum(v.bins.values()), v.white, v.independent))  # fmt: skip
        if not v.agrees:
            departs.append(i)
    columns = [Column("channel"), Column("flagged time windows"), Column("flagged bands"),
               Column("significant state bins"), Column("residual white"), Column("residual independent of input")]  # fmt: skip
    return Table.build("What the failure locator flags per channel.", columns, rows, highlight=departs,
                       highlight_label="departs from the measurement")  # fmt: skip


def _window_table(c: Comparison) -> Table | str:
    rows = [(n, w["start"], w["end"], w["rms"], w["bound"], w["ratio"])
            for n in c.compared for w in c.windows[n] if w["flagged"]]  # fmt: skip
    if not rows:
        return "No time window is flagged: in every window the RMS error stays below the bound of the noise alone."
    columns = [Column("channel"), Column("start", "s", ".3f"), Column("end", "s", ".3f"),
               Column("RMS error", _CHANNEL_UNIT), Column("noise bound", _CHANNEL_UNIT), Column("ratio", "-", ".2f")]  # fmt: skip
    return Table.build("Flagged time windows (the RMS error above the bound of the noise alone).", columns, rows)


def _band_table(c: Comparison) -> Table:
    rows: list[tuple[Cell, ...]] = []
    flagged: list[int] = []
    for name in c.compared:
        for band, v in c.bands[name].items():
            if v["flagged"]:
                flagged.append(len(rows))
            rows.append((name, band_words(band), v["f_low"], v["f_high"], v["residual_power"], v["bound"],
                         v["residual_to_measured"], v["flagged"]))  # fmt: skip
    columns = [Column("channel"), Column("band"), Column("from", "Hz", ".3g"), Column("to", "Hz", ".3g"),
               Column("residual power", "(channel unit)²"), Column("noise bound", "(channel unit)²"),
               Column("residual / measured power", "-", ".3g"), Column("flagged")]  # fmt: skip
    return Table.build("Residual power per frequency band against the bound of the noise alone.", columns, rows,
                       highlight=flagged, highlight_label="flagged")  # fmt: skip


def _bin_table(c: Comparison) -> Table:
    rows: list[tuple[Cell, ...]] = []
    flagged: list[int] = []
    for name in c.compared:
        for m in c.state_bins[name].values():
            tested = sum(bool(x) for x in _flat(m["tested"]))
            if m["n_significant"]:
                flagged.append(len(rows))
            rows.append((name, map_name(m), len(_flat(m["count"])), tested, int(m["n_significant"])))
    columns = [Column("channel"), Column("state map"), Column("bins"), Column("bins tested"),
               Column("significant bins")]  # fmt: skip
    return Table.build("Mean residual in bins of the state: bins whose mean departs from zero.", columns, rows,
                       highlight=flagged, highlight_label="has significant bins")  # fmt: skip


def _flat(nested: object) -> list[object]:
    """The leaves of a nested list (a state map's 1-D or 2-D values)."""
    if isinstance(nested, list):
        return [leaf for item in nested for leaf in _flat(item)]
    return [nested]


def _auxiliary_table(c: Comparison) -> Table:
    rows: list[tuple[Cell, ...]] = []
    flagged: list[int] = []
    for i, (name, a) in enumerate(c.auxiliary.items()):
        if a["significant"]:
            flagged.append(i)
        rows.append((name, c.unit(name), a["correlation"], a["dependence"], a["p_value"],
                     str(a.get("feature", a.get("note", "–"))), str(a.get("residual_channel", "–")), a["significant"]))  # fmt: skip
    columns = [Column("auxiliary channel"), Column("unit"), Column("linear correlation", "-", ".3f"),
               Column("dependence", "-", ".3f"), Column("p-value", "-", ".2g"), Column("strongest feature"),
               Column("residual of"), Column("significant")]  # fmt: skip
    return Table.build("Dependence of the residuals on the auxiliary channels of the file.", columns, rows,
                       highlight=flagged, highlight_label="significant")  # fmt: skip


def _figures(c: Comparison, images: Mapping[str, bytes]) -> tuple[Figure, ...]:
    out = []
    for file, data in images.items():
        stem = Path(file).stem
        if stem.startswith("state_bins_"):
            channel = stem.removeprefix("state_bins_")
            caption = CAPTIONS["state_bins"].format(channel=channel)
            alt = f"Maps of the mean {channel} residual over " + ", ".join(
                map_name(m) for m in c.state_bins[channel].values()
            )
        else:
            caption = CAPTIONS.get(stem, file)
            alt = f"{caption} Channels: {', '.join(c.compared)}."
        out.append(Figure(data, alt=alt, caption=caption, name=file))
    return tuple(out)


def comparison_report(
    comparison: Comparison,
    images: Mapping[str, bytes] | None = None,
    *,
    command: str | None = None,
    created: _dt.datetime | None = None,
) -> Report:
    """The :class:`~shockheat.report.Report` of a comparison. ``images``: the views drawn by
    :func:`~shockheat.compare.figures.render_figures` (drawn here when not given); ``command``:
    the command line shown under "how this was made"; ``created``: its date (default: now, UTC)."""
    from .figures import render_figures

    c = comparison
    lead, channels = summary_sentences(c)
    auxiliary = auxiliary_sentence(c)
    summary: tuple[str | Bullets, ...] = (lead, Bullets(tuple(channels))) + ((auxiliary,) if auxiliary else ())
    e, modes = c.experiment, c.prediction.modes
    facts = Facts({
        "measurement": e.source, "test kind": e.kind.replace("_", " "), "model": c.prediction.model_description,
        "inputs": ", ".join(e.inputs), "compared channels": ", ".join(f"{n} [{c.unit(n)}]" for n in c.compared),
        "auxiliary channels": ", ".join(f"{n} [{c.unit(n)}]" for n in e.auxiliary) or "none",
        "compared samples": f"{c.t.size} at {e.sample_rate:.6g} Hz" + (" (resampled)" if e.resampled else ""),
        "settling window": f"{c.prediction.settle:.4g} s: {c.settings['settle_rule']}",
        "modal frequencies": f"body {modes.body_frequency:.3g} Hz, wheel hop {modes.wheel_hop_frequency:.3g} Hz",
        "false-alarm probability": f"{c.settings['false_alarm']:g} per view and channel",
    })  # fmt: skip
    location: list[Table | str] = [_window_table(c), _band_table(c), _bin_table(c)]
    if c.auxiliary:
        location.append(_auxiliary_table(c))
    sections = (
        Section("The comparison", (facts, _fit_table(c), _flag_table(c))),
        Section("Where the model fails", tuple(location)),
        Section("Figures", _figures(c, render_figures(c) if images is None else images)),
    )
    provenance = made_with(
        model=c.prediction.model_description, files={"measurement": e.source}, command=command, created=created,
        settings={"integrator": str(c.settings["integrator"]),
                  "resampling": str(c.settings["resampling"])},
    )  # fmt: skip
    title = f"Model against measurement: {Path(e.source).name}" if has_file(c) else "Model against measurement"
    return Report(title, summary, sections, provenance)


def write_html_report(
    comparison: Comparison,
    path: str | os.PathLike[str],
    images: Mapping[str, bytes] | None = None,
    *,
    option: str | None = None,
    command: str | None = None,
    created: _dt.datetime | None = None,
) -> Path:
    """Write the comparison's self-contained HTML report to ``path`` (atomically); returns it.

    ``path`` must end in ``.html`` or ``.htm`` and is checked before the figures are drawn
    (:class:`~shockheat.errors.OutputPathError` naming ``option``, e.g. ``"--report"``); see
    :func:`comparison_report` for the other arguments.
    """
    check_output_file(path, option, suffixes=(".html", ".htm"), what="HTML report")
    return write_report(comparison_report(comparison, images, command=command, created=created), path)
