"""Compare a model with a measurement and locate where it fails: the API behind ``shockheat compare``.

>>> from shockheat.compare import compare
>>> report = compare("drive.csv", vehicle="zastava1100-paper")        # doctest: +SKIP
>>> report.as_dict()["channels"]["a2"]["fit_percent"]                  # doctest: +SKIP

Every residual is measured minus modelled, in the channel's SI unit, over the samples after the
settling window (:mod:`shockheat.compare.prediction`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..io import Measurement
from ..parameters import ParameterSet
from .experiment import Experiment, FloatArray, load_experiment
from .locate_dependence import auxiliary_dependence, state_bins
from .locate_time import band_edges, residual_bands, whiteness, window_errors
from .metrics import FALSE_ALARM, ChannelMetrics, channel_metrics, noise_level
from .prediction import Prediction, predict

__all__ = ["Comparison", "compare"]


@dataclass
class Comparison:
    """The outcome of :func:`compare`: the experiment, the prediction and every number of the views."""

    experiment: Experiment
    prediction: Prediction
    compared: tuple[str, ...]
    metrics: dict[str, ChannelMetrics]
    noise: dict[str, float]
    windows: dict[str, list[dict[str, Any]]]
    bands: dict[str, dict[str, dict[str, Any]]]
    whiteness: dict[str, dict[str, Any]]
    auxiliary: dict[str, dict[str, Any]]
    state_bins: dict[str, dict[str, dict[str, Any]]]
    settings: dict[str, Any] = field(default_factory=dict)

    def measured(self, name: str) -> FloatArray:
        """The measured channel ``name`` [SI] over the compared samples."""
        return np.asarray(self.experiment.channels[name][self.prediction.keep], dtype=float)

    def modelled(self, name: str) -> FloatArray:
        """The modelled channel ``name`` [SI] over the compared samples."""
        return np.asarray(self.prediction.channels[name][self.prediction.keep], dtype=float)

    def residual(self, name: str) -> FloatArray:
        """Measured minus modelled channel ``name`` [SI] over the compared samples."""
        return self.measured(name) - self.modelled(name)

    def unit(self, name: str) -> str:
        """The SI unit of channel ``name`` (the file's, else the model's; ``"-"`` when neither knows it)."""
        return self.experiment.units.get(name) or self.prediction.units.get(name, "-")

    @property
    def t(self) -> FloatArray:
        """Times [s] of the compared samples."""
        return np.asarray(self.experiment.t[self.prediction.keep], dtype=float)

    def as_dict(self) -> dict[str, Any]:
        """Every number, JSON-ready (SI units; see :mod:`shockheat.compare.report`)."""
        units = {n: self.experiment.units.get(n, self.prediction.units.get(n, "-")) for n in self.compared}
        return {
            "source": self.experiment.source,
            "kind": self.experiment.kind,
            "model": self.prediction.model_description,
            "settings": self.settings,
            "units": units,
            "channels": {n: dict(m.as_dict(), noise=self.noise[n]) for n, m in self.metrics.items()},
            "windows": [dict(w, channel=n) for n, ws in self.windows.items() for w in ws],
            "bands": self.bands,
            "whiteness": self.whiteness,
            "auxiliary": self.auxiliary,
            "state_bins": self.state_bins,
        }


def compare(
    data: str | os.PathLike[str] | Measurement,
    vehicle: str | ParameterSet | None = None,
    effects: tuple[str, ...] | list[str] = (),
    *,
    kind: str | None = None,
    settle: float | None = None,
    nonuniform: str = "error",
    method: str = "rk4",
    default_inputs: bool = False,
    parameters: Mapping[str, float] | None = None,
) -> Comparison:
    """Compare the model of ``vehicle`` (with ``effects``) with a measurement file.

    ``vehicle``: parameter-set name, TOML path or set (default: the sidecar's ``vehicle``, else
    ``zastava1100-consistent``);
    ``kind`` ``"vehicle"`` or ``"damper_dyno"`` (default: the sidecar's, else vehicle);
    ``settle`` [s] the settling window excluded from the start (default: ten time constants of
    the slowest mode for a vehicle, 0 for a dyno); ``nonuniform`` ``"error"`` or ``"resample"``;
    ``method`` the vehicle's integrator (see :func:`~shockheat.compare.prediction.predict`);
    ``default_inputs`` accepts an effect's declared input default where the file has no channel
    of the input's name (else that is an error). A channel read as a command input is an input of
    the comparison, not an auxiliary channel. ``parameters``: overrides of model parameter values
    by name [SI] (a fit's values). Nothing passed in is modified.
    """
    experiment = load_experiment(data, kind=kind, nonuniform=nonuniform)
    prediction = predict(experiment, vehicle, tuple(effects), settle, method, default_inputs=default_inputs,
                         parameters=parameters)  # fmt: skip
    experiment = experiment.with_command_inputs(prediction.command_inputs)
    compared = tuple(n for n in experiment.candidates if n in prediction.channels)
    if not compared:
        from ..errors import MeasurementFileError

        raise MeasurementFileError(
            f"the model predicts none of the file's channels {', '.join(experiment.candidates)} "
            "(T_sh needs the damper_temperature effect)",
            source=experiment.source,
        )
    keep = prediction.keep
    fs = experiment.sample_rate
    t = experiment.t[keep]
    metrics, noise, windows, bands, white, residuals = {}, {}, {}, {}, {}, {}
    model_input = experiment.channels[experiment.inputs[0]][keep]
    max_lag = int(min(t.size // 4, max(10, round(fs / prediction.modes.body_frequency))))
    for name in compared:
        measured = experiment.channels[name][keep]
        residual = measured - prediction.channels[name][keep]
        residuals[name] = residual
        metrics[name] = channel_metrics(measured, prediction.channels[name][keep])
        noise[name] = noise_level(name, residual, fs)
        windows[name] = window_errors(t, residual, noise[name], prediction.modes, fs)
        bands[name] = residual_bands(residual, measured, noise[name], prediction.modes, fs)
        white[name] = whiteness(residual, model_input, max_lag)
    states = state_coordinates(experiment, prediction)
    auxiliary = auxiliary_dependence(
        residuals, {n: experiment.channels[n][keep] for n in experiment.auxiliary}, states["dv"]
    )
    bins = {name: state_bins(residuals[name], states) for name in compared}
    modes = prediction.modes
    settings = {
        "settle_s": float(prediction.settle),
        "settle_rule": "excluded settling window (initial state not fitted): 10 body time constants 2 m2 / c_eq, "
        "c_eq the damper's equivalent linear coefficient over the run" if settle is None and experiment.kind == "vehicle" else "given" if settle is not None
        else "none (a damper has no mechanical start transient)",
        "false_alarm": FALSE_ALARM,
        "sample_rate_hz": fs,
        "resampled": experiment.resampled,
        "resampling": "cubic spline onto the median step" if experiment.resampled else "none (uniform)",
        "derivative_cutoff_hz": prediction.derivative_cutoff,
        "integrator": method if experiment.kind == "vehicle" else "cvodes",
        "modes": {"body_hz": float(modes.body_frequency), "wheel_hop_hz": float(modes.wheel_hop_frequency),
                  "equivalent_damping_N_s_per_m": float(modes.equivalent_damping),
                  "body_time_constant_s": float(modes.body_time_constant)},
        "band_edges_hz": {k: list(v) for k, v in band_edges(modes, fs).items()},
        "auxiliary_channels": list(experiment.auxiliary),
        "inputs": list(experiment.inputs),
    }  # fmt: skip
    return Comparison(experiment, prediction, compared, metrics, noise, windows, bands, white, auxiliary, bins,
                      settings)  # fmt: skip


def state_coordinates(experiment: Experiment, prediction: Prediction) -> dict[str, FloatArray]:
    """The state coordinates of the bin maps: measured where the file has them, else modelled."""
    keep = prediction.keep
    out: dict[str, FloatArray] = {}
    for name in ("dv", "dz", "T_sh", "D"):
        if name in experiment.channels and name != "D":
            out[name] = experiment.channels[name][keep]
        elif name in prediction.channels:
            out[name] = prediction.channels[name][keep]
    if "dv" not in out:  # pragma: no cover - both models output dv
        out["dv"] = np.zeros(int(keep.sum()))
    return out
