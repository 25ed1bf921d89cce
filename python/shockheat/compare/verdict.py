"""A comparison in plain words: which channels agree with the measurement, and where the others fail.

A compared channel **agrees with the measurement within its noise** when none of the locator's
views flags it: no time window, no frequency band, no state bin, and its residual passes both
the whiteness test and the test of independence from the model's input (each view at the
false-alarm probability :data:`~shockheat.compare.metrics.FALSE_ALARM`). Otherwise it
**departs** from the measurement, and :class:`ChannelVerdict` says in which views.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .comparison import Comparison

__all__ = [
    "ChannelVerdict",
    "auxiliary_sentence",
    "channel_verdict",
    "flagged_intervals",
    "band_words",
    "has_file",
    "map_name",
    "summary_sentences",
]

#: The auxiliary-dependence features in words (see :mod:`shockheat.compare.locate_dependence`).
FEATURE_WORDS = {
    "linear": "in proportion to it",
    "times_sign_dv": "as a dissipative force scaled by it (residual times sign(dv))",
    "magnitude": "in its size (|residual|)",
    "quadratic": "on its square",
}


#: The frequency bands in words (see :func:`shockheat.compare.locate_time.band_edges`).
BAND_WORDS = {
    "body_mode": "body-mode band",
    "mid_band": "mid band",
    "wheel_hop": "wheel-hop band",
    "above_wheel_hop": "band above the wheel hop",
}


def band_words(band: str) -> str:
    """A band's name in words (``wheel_hop`` -> ``wheel-hop band``)."""
    return BAND_WORDS.get(band, band.replace("_", " "))


@dataclass(frozen=True)
class ChannelVerdict:
    """Where the residual of one channel departs from the noise.

    ``windows`` the flagged time intervals [s] (adjacent flagged windows merged) and
    ``window_count`` the windows tested; ``bands`` the flagged band names; ``bins`` the number
    of significant bins per state map (maps with none left out); ``white`` and ``independent``
    the outcomes of the whiteness and input-independence tests.
    """

    name: str
    windows: tuple[tuple[float, float], ...]
    flagged_windows: int
    window_count: int
    bands: tuple[str, ...]
    bins: dict[str, int]
    white: bool
    independent: bool

    @property
    def agrees(self) -> bool:
        """Whether no view flags the channel."""
        return not (self.windows or self.bands or self.bins) and self.white and self.independent


def flagged_intervals(windows: list[dict[str, Any]]) -> tuple[tuple[float, float], ...]:
    """The flagged windows as time intervals [s], adjacent ones merged into one."""
    out: list[tuple[float, float]] = []
    previous_flagged = False
    for window in windows:
        if window["flagged"]:
            if previous_flagged:
                out[-1] = (out[-1][0], float(window["end"]))
            else:
                out.append((float(window["start"]), float(window["end"])))
        previous_flagged = bool(window["flagged"])
    return tuple(out)


def has_file(comparison: Comparison) -> bool:
    """Whether the measurement came from a file (else it was passed in as a Measurement without a path)."""
    return comparison.experiment.source != "measurement"  # the name load_experiment gives one without a path


def map_name(state_map: dict[str, Any]) -> str:
    """A state map's name from its axes: ``dv``, ``dv × dz``, ..."""
    return " × ".join(state_map["axes"])


def channel_verdict(comparison: Comparison, name: str) -> ChannelVerdict:
    """The verdict of the compared channel ``name``."""
    windows = comparison.windows[name]
    whiteness = comparison.whiteness[name]
    return ChannelVerdict(
        name=name,
        windows=flagged_intervals(windows),
        flagged_windows=sum(bool(w["flagged"]) for w in windows),
        window_count=len(windows),
        bands=tuple(band for band, v in comparison.bands[name].items() if v["flagged"]),
        bins={map_name(m): int(m["n_significant"]) for m in comparison.state_bins[name].values() if m["n_significant"]},
        white=bool(whiteness["autocorrelation"]["passes"]),
        independent=bool(whiteness["cross_correlation"]["passes"]),
    )


def _where(comparison: Comparison, verdict: ChannelVerdict) -> list[str]:
    """The views that flag a channel, each in a few words."""
    name, parts = verdict.name, []
    if verdict.windows:
        spans = ", ".join(f"{a:.3g}–{b:.3g} s" for a, b in verdict.windows)
        parts.append(f"in {verdict.flagged_windows} of {verdict.window_count} time windows (t = {spans})")
    if verdict.bands:
        bands = comparison.bands[name]
        parts.append(
            "in the "
            + ", ".join(
                f"{b.replace('_', ' ')} band ({bands[b]['f_low']:.3g}–{bands[b]['f_high']:.3g} Hz)"
                for b in verdict.bands
            )
        )
    if verdict.bins:
        count = sum(verdict.bins.values())
        maps = ", ".join(f"{n}: {k}" for n, k in verdict.bins.items())
        parts.append(f"in {count} bin{'s' if count > 1 else ''} of the state ({maps})")
    w = comparison.whiteness[name]
    if not verdict.white:
        a = w["autocorrelation"]
        parts.append(f"its residual is not white ({a['outside']} of {len(a['values'])} lags outside the 99 % bounds)")
    if not verdict.independent:
        x = w["cross_correlation"]
        parts.append(
            f"its residual correlates with the input {comparison.experiment.inputs[0]} "
            f"({x['outside']} of {len(x['values'])} lags outside the 99 % bounds)"
        )
    return parts


def channel_sentence(comparison: Comparison, verdict: ChannelVerdict) -> str:
    """One sentence on one channel: its fit, its error against the noise, and where it fails."""
    name, unit = verdict.name, comparison.unit(verdict.name)
    m = comparison.metrics[name]
    numbers = (
        f"{name} [{unit}]: fit {m.fit_percent:.1f} % (NRMSE {m.nrmse:.3g}), residual RMS {m.rms:.3g} {unit} "
        f"against a noise level of {comparison.noise[name]:.3g} {unit}"
    )
    if verdict.agrees:
        return f"{numbers}: agrees with the measurement within its noise."
    return f"{numbers}: departs from the measurement " + "; ".join(_where(comparison, verdict)) + "."


def auxiliary_sentence(comparison: Comparison) -> str | None:
    """What the residuals depend on among the file's auxiliary channels (``None`` without any)."""
    if not comparison.auxiliary:
        return None
    names = ", ".join(comparison.auxiliary)
    significant = [n for n, a in comparison.auxiliary.items() if a["significant"]]
    if not significant:
        return f"The residuals depend on none of the auxiliary channels ({names})."
    parts = []
    for n in significant:
        a = comparison.auxiliary[n]
        how = FEATURE_WORDS.get(str(a.get("feature")), str(a.get("feature")))
        parts.append(f"{n} (the {a['residual_channel']} residual follows it {how}; p = {a['p_value']:.2g})")
    return (
        f"The residuals depend on the auxiliary channel{'s' if len(parts) > 1 else ''} "
        + ", ".join(parts)
        + ": what they measure is missing from the model or its inputs."
    )


def summary_sentences(comparison: Comparison) -> tuple[str, list[str]]:
    """The lead paragraph (what was compared, how many channels agree) and one sentence per channel."""
    e, c = comparison.experiment, comparison
    verdicts = [channel_verdict(c, n) for n in c.compared]
    agree = [v.name for v in verdicts if v.agrees]
    depart = [v.name for v in verdicts if not v.agrees]
    span = float(c.t[-1] - c.t[0]) if c.t.size > 1 else 0.0
    source = e.source if has_file(c) else "the measurement passed in"
    lead = (
        f"The model was compared with {source} ({e.kind.replace('_', ' ')} "
        f"test, {span:.4g} s at {e.sample_rate:.4g} Hz after a settling window of {c.prediction.settle:.3g} s) on "
        f"{len(verdicts)} channel{'s' if len(verdicts) > 1 else ''}. "
    )
    if not depart:
        lead += (
            f"{'All of them agree' if len(agree) > 1 else 'It agrees'} with the measurement within its noise: no time "
            f"window, frequency band or state bin departs from it (false-alarm probability "
            f"{c.settings['false_alarm']:g} per view)."
        )
    else:
        verb = "departs" if len(depart) == 1 else "depart"
        lead += f"{len(depart)} of {len(verdicts)} {verb} from the measurement ({', '.join(depart)})" + (
            f"; {', '.join(agree)} agree{'s' if len(agree) == 1 else ''} with it within its noise." if agree else "."
        )
    return lead, [channel_sentence(c, v) for v in verdicts]
