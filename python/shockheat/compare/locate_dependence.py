"""What a residual depends on: auxiliary channels of the file, and regions of the state.

**Auxiliary channels.** A channel c that the model lacks may enter the residual r linearly, or
scale a dissipative force, so that r follows c·sign(dv) while corr(r, c) is near zero, or scale
the residual's size. The dependence statistic is the largest absolute correlation of c with the
features ``r``, ``r·sign(dv)``, ``|r| - mean|r|`` and of ``(c - mean c)²`` with ``r``. Its
p-value is a circular-shift permutation test: c is shifted against (r, dv) by every lag between a
tenth and nine tenths of the record (all at once by FFT); a shift keeps the autocorrelation of
both records, so the null distribution accounts for it (the block permutation of dependent
series). A channel is significant when its p-value, Bonferroni-corrected over the compared
channels, is below α / (number of auxiliary channels) with α = :data:`FALSE_ALARM`.

**State bins.** The mean residual in bins of dv (equal-count quantile bins), dv × dz, dv × T
(damper temperature, measured or modelled) and the tyre deflection D (vehicle), with its
standard error ``s / sqrt(n / τ)`` (τ the samples per independent sample of a mean, from the
residual's autocorrelation). A bin is marked when ``|mean| > z_{1 - α/(2 B)} se`` (B: bins of
the map); bins with fewer than 10 independent samples are not tested.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy import stats

from .experiment import FloatArray
from .metrics import FALSE_ALARM, effective_sizes, inner, norm

__all__ = ["auxiliary_dependence", "state_bins"]

#: Fewest independent samples of a bin that is tested.
MIN_BIN_SAMPLES = 10.0
DV_BINS, SECOND_BINS = 12, 6


def _standardise(x: FloatArray) -> FloatArray:
    x0 = x - x.mean()
    size = norm(x0)
    return np.asarray(x0 / size if size > 0 else x0, dtype=float)


def _circular_correlations(a: FloatArray, b: FloatArray) -> FloatArray:
    """corr(a, roll(b, s)) for every shift s (both standardised to unit norm beforehand)."""
    return np.asarray(np.fft.irfft(np.fft.rfft(a) * np.conj(np.fft.rfft(b)), a.size), dtype=float)


def _dependence_by_shift(
    residual: FloatArray, sign_dv: FloatArray, channel: FloatArray
) -> tuple[FloatArray, list[str]]:
    """Per shift, the largest |correlation| over the features, and the names of the features."""
    c = _standardise(channel)
    c_square = _standardise((channel - channel.mean()) ** 2)
    features = {
        "linear": (_standardise(residual), c),
        "times_sign_dv": (_standardise(residual * sign_dv), c),
        "magnitude": (_standardise(np.abs(residual)), c),
        "quadratic": (_standardise(residual), c_square),
    }
    rows = np.vstack(
        [np.abs(_circular_correlations(c_feature, r_feature)) for r_feature, c_feature in features.values()]
    )
    return rows, list(features)


def auxiliary_dependence(
    residuals: dict[str, FloatArray], auxiliary: dict[str, FloatArray], dv: FloatArray
) -> dict[str, dict[str, Any]]:
    """For each auxiliary channel: linear correlation, dependence, p-value, significance, and the
    compared channel and feature where the dependence is strongest."""
    out: dict[str, dict[str, Any]] = {}
    if not auxiliary:
        return out
    sign_dv = np.sign(dv)
    n = dv.size
    lo, hi = n // 10, n - n // 10
    for name, values in auxiliary.items():
        if np.ptp(values) == 0 or not np.all(np.isfinite(values)):
            out[name] = {"correlation": 0.0, "dependence": 0.0, "p_value": 1.0, "significant": False,
                         "note": "constant or not finite: not tested"}  # fmt: skip
            continue
        best: dict[str, Any] | None = None
        for channel, residual in residuals.items():
            rows, names = _dependence_by_shift(residual, sign_dv, values)
            observed = rows[:, 0]
            null = rows[:, lo:hi].max(axis=0)
            statistic = float(observed.max())
            p = float((1 + np.sum(null >= statistic)) / (1 + null.size))
            linear = float(inner(_standardise(residual), _standardise(values)))
            entry = {"correlation": linear, "dependence": statistic, "p_value": min(1.0, p * len(residuals)),
                     "residual_channel": channel, "feature": names[int(np.argmax(observed))]}  # fmt: skip
            if (
                best is None
                or entry["p_value"] < best["p_value"]
                or (entry["p_value"] == best["p_value"] and statistic > best["dependence"])
            ):
                best = entry
        assert best is not None
        best["significant"] = bool(best["p_value"] < FALSE_ALARM / len(auxiliary))
        out[name] = best
    return out


def _quantile_edges(x: FloatArray, count: int) -> FloatArray:
    edges = np.unique(np.quantile(x, np.linspace(0.0, 1.0, count + 1)))
    return edges if edges.size >= 2 else np.array([x.min(), x.max() + 1e-12])


def _binned_map(
    residual: FloatArray, axes: dict[str, FloatArray], counts: list[int], per_sample: float
) -> dict[str, Any]:
    names = list(axes)
    edges = [_quantile_edges(axes[k], c) for k, c in zip(names, counts)]
    index = [np.clip(np.searchsorted(e, axes[k], side="right") - 1, 0, e.size - 2) for k, e in zip(names, edges)]
    shape = tuple(e.size - 1 for e in edges)
    flat = np.ravel_multi_index(tuple(index), shape)
    total = int(np.prod(shape))
    count = np.bincount(flat, minlength=total).astype(float)
    sums = np.bincount(flat, weights=residual, minlength=total)
    squares = np.bincount(flat, weights=residual**2, minlength=total)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = sums / count
        var = np.maximum(squares / count - mean**2, 0.0) * count / np.maximum(count - 1.0, 1.0)
        n_eff = count / per_sample
        se = np.sqrt(var / n_eff)
    tested = n_eff >= MIN_BIN_SAMPLES
    z = float(stats.norm.ppf(1.0 - FALSE_ALARM / (2.0 * max(1, int(tested.sum())))))
    significant = tested & (np.abs(mean) > z * se)
    return {
        "axes": names, "edges": [e.tolist() for e in edges], "shape": list(shape),
        "count": count.reshape(shape).tolist(), "mean": np.where(count > 0, mean, 0.0).reshape(shape).tolist(),
        "standard_error": np.where(tested, se, 0.0).reshape(shape).tolist(), "z": z,
        "tested": tested.reshape(shape).tolist(), "significant": significant.reshape(shape).tolist(),
        "n_significant": int(significant.sum()),
    }  # fmt: skip


def state_bins(residual: FloatArray, states: dict[str, FloatArray]) -> dict[str, dict[str, Any]]:
    """Binned mean-residual maps over dv, dv × dz, dv × T_sh and D (those whose states are given)."""
    per_sample = max(1.0, effective_sizes(residual).of_mean)
    maps: dict[str, dict[str, Any]] = {}
    dv = states["dv"]
    maps["dv"] = _binned_map(residual, {"dv": dv}, [DV_BINS], per_sample)
    for second, key in (("dz", "dv_dz"), ("T_sh", "dv_T")):
        if second in states:
            maps[key] = _binned_map(residual, {"dv": dv, second: states[second]}, [DV_BINS // 2, SECOND_BINS],
                                    per_sample)  # fmt: skip
    if "D" in states:
        maps["tyre_deflection"] = _binned_map(residual, {"D": states["D"]}, [DV_BINS], per_sample)
    return maps
