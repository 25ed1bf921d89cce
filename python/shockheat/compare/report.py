"""The comparison's outputs: the JSON of every number, the summary table, written atomically.

The JSON (``Comparison.as_dict``) holds ``channels`` {NAME: nrmse, fit_percent, rms, peak, bias,
noise}, ``windows`` [one entry per channel and window], ``bands`` {CHANNEL: {BAND: ...}},
``whiteness``, ``auxiliary`` {NAME: correlation, dependence, p_value, significant, ...},
``state_bins`` {CHANNEL: {MAP: ...}} and the ``settings`` that made them (settling window,
modal frequencies, band edges, false-alarm probability). Values are SI.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from ..io.channels import describe_columns
from ..io.output import write_text_atomic
from .comparison import Comparison

__all__ = ["summary_table", "write_json"]


def _finite(value: Any) -> Any:
    """JSON has no NaN or infinity: such numbers become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def write_json(comparison: Comparison, path: str | os.PathLike[str]) -> Path:
    """The comparison's numbers as JSON at ``path`` (atomically)."""
    text = json.dumps(_finite(comparison.as_dict()), indent=1, allow_nan=False) + "\n"
    return write_text_atomic(path, text)


def summary_table(comparison: Comparison) -> str:
    """A plain-text table: per channel the fit and errors, then what the locator flagged."""
    units = comparison.as_dict()["units"]
    lines = [
        f"{comparison.experiment.source} ({comparison.experiment.kind}); settling window "
        f"{comparison.prediction.settle:.3g} s excluded; false-alarm probability {comparison.settings['false_alarm']:g} per view",
        f"{'channel':<10}{'unit':<8}{'fit %':>9}{'NRMSE':>9}{'RMS':>12}{'peak':>12}{'bias':>12}{'noise':>12}"
        f"  flagged windows / bands / bins",
    ]
    columns = comparison.experiment.columns
    if any(c.channel != c.name for c in columns):  # a rig's own names: say how they were read
        lines.insert(1, f"columns read as: {describe_columns(columns)}")
    for name, m in comparison.metrics.items():
        windows = sum(w["flagged"] for w in comparison.windows[name])
        bands = [b for b, v in comparison.bands[name].items() if v["flagged"]]
        bins = sum(v["n_significant"] for v in comparison.state_bins[name].values())
        lines.append(
            f"{name:<10}{units[name]:<8}{m.fit_percent:>9.2f}{m.nrmse:>9.4f}{m.rms:>12.4g}{m.peak:>12.4g}"
            f"{m.bias:>12.4g}{comparison.noise[name]:>12.4g}  {windows}/{len(comparison.windows[name])}"
            f" / {','.join(bands) or '-'} / {bins}"
        )
    flagged = [n for n, a in comparison.auxiliary.items() if a["significant"]]
    if comparison.auxiliary:
        lines.append(
            "auxiliary channels the residual depends on: "
            + (
                ", ".join(
                    f"{n} (p = {comparison.auxiliary[n]['p_value']:.2g}, {comparison.auxiliary[n]['feature']})"
                    for n in flagged
                )
                or "none"
            )  # fmt: skip
        )
    return "\n".join(lines) + "\n"
