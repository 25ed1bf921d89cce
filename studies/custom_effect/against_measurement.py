"""The custom effect against a measurement: compare, fit, add the effect, watch the error fall.

A damper-dyno record is made with the effect hidden in it (:func:`shockheat.diagnosis.synthesize`:
the consistent set's damper with its rebound and compression coefficients offset by a seeded
5-10 %, the warming seal friction of ``seal_friction.py`` at stated values, the damper's
temperature, the sensor noise of a load cell, 4 N, and of a thermocouple, 0.2 K). Then, as a
user with a measured file would:

1. ``compare`` the base model (the damper with its temperature, no seal friction) with it;
2. fit the base model's damper coefficients (``k_rebound``, ``k_compression``): the error falls
   only a little, because no damper coefficient makes a friction that fades as the oil warms;
3. fit with the effect added, its level ``F_c_cold`` and temperature scale ``T_fric`` free: the
   error falls to the sensor noise and the 95 % intervals hold the values the record was made with.

The noise floor of a channel is the NRMSE of a model whose residual is the sensor noise alone,
``sigma / std(measured)`` [-].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from seal_friction import WarmingSealFriction
from shockheat.compare.comparison import compare
from shockheat.diagnosis import synthesize
from shockheat.fit import FitProblem, FitResult, estimate
from shockheat.io import Measurement

#: The record's damper temperature: a small heat capacity (100 J/K) so 20 s of a hard dyno
#: programme warms the damper by about 15 K, enough to see the friction fade.
THERMAL = {"C_th": 100.0, "h_conv": 30.0, "S_cool": 0.05, "T_amb": 293.15}
#: The friction hidden in the record; the fit starts from half its level and twice its scale.
TRUTH = {"F_c_cold": 80.0, "T_cold": 293.15, "T_fric": 5.0, "v_fric": 0.005}
START = {"F_c_cold": 40.0, "T_fric": 10.0}
BASE_FREE = ("k_rebound", "k_compression")
EFFECT_FREE = ("F_c_cold", "T_fric")
BASE_EFFECTS = ("damper_temperature",)
WITH_EFFECT = ("damper_temperature", WarmingSealFriction.name)


@dataclass
class Steps:
    """The record, the comparison of the base model and the two fits."""

    record: Measurement
    compare_nrmse: dict[str, float]
    base: FitResult
    with_effect: FitResult
    noise_floor: dict[str, float]

    def truth(self) -> dict[str, float]:
        """The values [SI] the record was made with, of every fitted parameter."""
        values: Mapping[str, float] = self.record.metadata["truth"]["parameters"]
        return {n: float(values[n]) for n in (*BASE_FREE, *EFFECT_FREE)}

    def rows(self) -> list[tuple[str, str, float, float]]:
        """(model, channel, NRMSE [-], noise floor [-]) per step."""
        out = []
        for label, nrmse in (("base, nominal", self.compare_nrmse), ("base, fitted", self.base.nrmse_after),
                             ("+ warming_seal_friction, fitted", self.with_effect.nrmse_after)):  # fmt: skip
            out += [(label, c, float(v), self.noise_floor[c]) for c, v in nrmse.items()]
        return out

    def as_dict(self) -> dict[str, Any]:
        return {
            "truth": self.truth(),
            "steps": [{"model": m, "channel": c, "nrmse": v, "noise_floor": f} for m, c, v, f in self.rows()],
            "base_fit": self.base.to_dict(),
            "fit_with_effect": self.with_effect.to_dict(),
        }


def run(duration: float = 20.0, rate: float = 500.0, seed: int = 1) -> Steps:
    """The three steps on a record of ``duration`` [s] at ``rate`` [Hz] made with ``seed``."""
    record = synthesize((WarmingSealFriction.name,), kind="damper_dyno", seed=seed, duration=duration, rate=rate,
                        settings={**THERMAL, **TRUTH})  # fmt: skip
    comparison = compare(record, effects=BASE_EFFECTS, parameters=THERMAL)
    compare_nrmse = {c: m.nrmse for c, m in comparison.metrics.items()}
    base = estimate(FitProblem([record], BASE_FREE, effects=BASE_EFFECTS, fixed=THERMAL))
    fixed = {**THERMAL, **base.values, **START, "T_cold": TRUTH["T_cold"], "v_fric": TRUTH["v_fric"]}
    with_effect = estimate(FitProblem([record], (*BASE_FREE, *EFFECT_FREE), effects=WITH_EFFECT, fixed=fixed))
    sigma = record.metadata["truth"]["noise"]
    floor = {c: float(sigma[c] / np.std(record.channels[c])) for c in compare_nrmse}
    return Steps(record, compare_nrmse, base, with_effect, floor)


def plot(steps: Steps, path: Path) -> None:
    """The error across the steps (left) and the force residual over temperature (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_e, ax_r) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    labels = ["base,\nnominal", "base,\nfitted", "+ seal friction,\nfitted"]
    for channel in steps.compare_nrmse:
        values = [v for _, c, v, _ in steps.rows() if c == channel]
        (line,) = ax_e.plot(labels, values, "o-", label=channel)
        ax_e.axhline(steps.noise_floor[channel], color=line.get_color(), ls="--", lw=1)
    ax_e.set(yscale="log", ylabel="NRMSE [-] (dashed: sensor-noise floor)")
    ax_e.legend()
    record, t = steps.record, steps.record.t
    for label, fit in (("base, fitted", steps.base), ("+ seal friction, fitted", steps.with_effect)):
        modelled = fit.final.predictions[0].channels["F_sh"]
        residual = record.channels["F_sh"] - modelled
        ax_r.plot(record.channels["T_sh"][: t.size] - 273.15, residual, ".", ms=1, alpha=0.4, label=label)
    ax_r.set(xlabel="measured damper temperature T_sh [°C]", ylabel="F_sh residual, measured - model [N]")
    ax_r.legend(markerscale=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
