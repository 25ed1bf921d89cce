"""Where a comparison located the failure, as samples, and what the residual there looks like.

:func:`located_samples` turns the flagged views of a
:class:`~shockheat.compare.comparison.Comparison` into a mask over its compared samples, per
channel: the samples of the flagged windows and of the marked state bins (the views that say
*where*; a flagged band says *at which frequencies* and marks no sample).
:func:`characterise` describes the residual of a failure no registered effect explains: the
region (windows, marked bins with the sign and size of the mean residual), the bands, the phase
(the lag of the largest residual-input cross-correlation), the auxiliary channels it follows, and
a suggested form of the missing term read off the strongest view.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..compare.comparison import Comparison, state_coordinates

__all__ = ["characterise", "located_samples"]

#: The quantity each state-bin map's axes stand for, to word a suggestion.
_MAP_TERMS = {
    "dv": "a damper force term in the stroke velocity dv",
    "dv_dz": "a damper force depending on the stroke dz as well as dv (position-dependent damping or an end stop)",
    "dv_T": "a damper force depending on the damper temperature (fade)",
    "tyre_deflection": "a tyre force term in the tyre deflection D (stiffness, lift-off)",
}
_BAND_TERMS = {
    "body_mode": "a slow term near the body mode (suspension spring, preload, mass)",
    "mid_band": "a term between the modes (damper law)",
    "wheel_hop": "a term at the wheel hop (tyre, unsprung mass, damper dynamics)",
    "above_wheel_hop": "a fast term above the wheel hop (compliance, lag, sensor dynamics)",
}
#: The auxiliary-dependence features of :mod:`shockheat.compare.locate_dependence`, worded.
_AUXILIARY_FEATURES = {
    "linear": "a term linear in {c}",
    "times_sign_dv": "a dissipative force scaled by {c} (e.g. F = k {c} sign(dv))",
    "magnitude": "a gain modulated by {c}",
    "quadratic": "a term quadratic in {c}",
}


def located_samples(comparison: Comparison) -> dict[str, NDArray[np.bool_]]:
    """Per compared channel, the compared samples inside the located failure (flagged windows,
    marked state bins)."""
    t = comparison.t
    states = state_coordinates(comparison.experiment, comparison.prediction)
    out: dict[str, NDArray[np.bool_]] = {}
    for name in comparison.compared:
        mask = np.zeros(t.size, dtype=bool)
        for w in comparison.windows[name]:
            if w["flagged"]:
                mask |= (t >= w["start"]) & (t <= w["end"])
        for bins in comparison.state_bins[name].values():
            significant = np.asarray(bins["significant"], dtype=bool)
            if not significant.any():
                continue
            index = []
            for axis, edges in zip(bins["axes"], bins["edges"]):
                e = np.asarray(edges)
                index.append(np.clip(np.searchsorted(e, states[axis], side="right") - 1, 0, e.size - 2))
            mask |= significant[tuple(index)]
        out[name] = mask
    return out


def characterise(comparison: Comparison) -> dict[str, Any]:
    """The residual of the located failure: region, bands, phase, auxiliary channels and a
    suggested form of the missing term (all numbers SI)."""
    out: dict[str, Any] = {"channels": {}, "suggested_terms": []}
    suggestions: list[str] = []
    fs = comparison.experiment.sample_rate
    for name in comparison.compared:
        windows = [(w["start"], w["end"]) for w in comparison.windows[name] if w["flagged"]]
        bands = {b: v["residual_power"] / v["noise_power"] for b, v in comparison.bands[name].items() if v["flagged"]}
        marked = []
        for map_name, bins in comparison.state_bins[name].items():
            if bins["n_significant"]:
                marked.append({"map": map_name, "marked_bins": bins["n_significant"], "axes": bins["axes"],
                               "largest_mean": _largest_marked(bins)})  # fmt: skip
        white = comparison.whiteness[name]
        ccf = np.asarray(white["cross_correlation"]["values"])
        lags = np.asarray(white["cross_correlation"]["lags"])
        peak = int(np.argmax(np.abs(ccf)))
        out["channels"][name] = {
            "flagged_windows_s": windows,
            "flagged_bands_power_over_noise": bands,
            "marked_state_bins": marked,
            "input_lag_of_peak_cross_correlation_s": float(lags[peak] / fs),
            "peak_cross_correlation": float(ccf[peak]),
            "residual_is_white": bool(white["autocorrelation"]["passes"]),
        }
        if marked:
            strongest = max(marked, key=lambda m: m["marked_bins"])
            suggestions.append(_MAP_TERMS.get(strongest["map"], f"a term in {', '.join(strongest['axes'])}"))
        if bands:
            suggestions.append(_BAND_TERMS.get(max(bands, key=lambda b: bands[b]), "a term in the flagged band"))
        if not white["cross_correlation"]["passes"] and lags[peak] != 0:
            suggestions.append(f"a dynamic term lagging the input by about {abs(lags[peak]) / fs:.3g} s")
    followed = {c: a for c, a in comparison.auxiliary.items() if a.get("significant")}
    out["auxiliary_followed"] = followed
    for channel, a in followed.items():
        template = _AUXILIARY_FEATURES.get(str(a.get("feature")), "a term in {c}")
        suggestions.insert(0, template.format(c=channel))
    out["suggested_terms"] = list(dict.fromkeys(suggestions))
    return out


def _largest_marked(bins: dict[str, Any]) -> dict[str, Any]:
    """The marked bin with the largest |mean residual|: its ranges per axis and the mean."""
    mean = np.asarray(bins["mean"], dtype=float)
    significant = np.asarray(bins["significant"], dtype=bool)
    flat = np.where(significant, np.abs(mean), -1.0)
    index = np.unravel_index(int(np.argmax(flat)), flat.shape)
    ranges = {axis: [bins["edges"][k][index[k]], bins["edges"][k][index[k] + 1]] for k, axis in enumerate(bins["axes"])}
    return {"ranges": ranges, "mean_residual": float(mean[index])}
