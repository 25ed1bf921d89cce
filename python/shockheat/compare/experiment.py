"""A measurement as an experiment: which model it tests, what drives it, what it compares.

``kind = "vehicle"`` (a car on a road or a four-post rig): the quarter car driven by the
measured ``zr`` through :class:`~shockheat.road.MeasuredExcitation`, its outputs at the
measurement's times. ``kind = "damper_dyno"``: the damper alone
(:class:`~shockheat.model.damper_dyno.DamperDyno`) driven by the measured stroke ``dz`` and ``dv``
(``dv`` from the Savitzky–Golay derivative of :class:`~shockheat.road.MeasuredExcitation` when
the file has none), predicting ``F_sh``.

Channel mapping: a channel is *compared* when it is an observable of the model
(:mod:`shockheat.model.observables`) and not one of the model's inputs; every other channel of
the file (``I_valve [A]``, a second accelerometer, a temperature the model does not predict) is
*auxiliary*: it is kept and tested for what the residuals depend on. An auxiliary channel the
model reads as a command input (an effect's declared input of that name, e.g. ``I_valve`` of the
semi-active damper) is an input instead (:meth:`Experiment.with_command_inputs`): it drives the
model and is no longer tested as an explanation of the residuals.

Sampling: the file's times must be uniform to within 1e-6 of the median step. A file that is not
is refused, or with ``nonuniform="resample"`` every channel is put on the uniform grid of the
median step by a not-a-knot cubic spline through the raw samples (the method of
:class:`~shockheat.road.MeasuredExcitation`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ..errors import InputError, MeasurementFileError
from ..io import Measurement, read_measurement
from ..io.channels import FileColumn, missing_channel_message
from ..io.table import format_number
from ..model.observables import OBSERVABLES
from ..road.excitation import UNIFORM_TOLERANCE

__all__ = ["KINDS", "Experiment", "load_experiment"]

FloatArray = NDArray[np.float64]
KINDS = ("vehicle", "damper_dyno")
#: The measured inputs of each kind: required, then optional.
INPUTS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "vehicle": (("zr",), ()),
    "damper_dyno": (("dz",), ("dv",)),
}
#: Channels each kind's model predicts (the observables it can be compared on; T_sh only with
#: the damper_temperature effect, checked against the model's outputs later).
PREDICTED: dict[str, tuple[str, ...]] = {
    "vehicle": tuple(o.name for o in OBSERVABLES if o.name != "zr"),
    "damper_dyno": ("F_sh", "T_sh"),
}
#: What the channels a message may ask for hold, in words.
_MEANING = {
    "zr": "the road's displacement under the tyre",
    "dz": "the damper's stroke",
    "F_sh": "the damper force",
    "a1": "the wheel's acceleration",
    "a2": "the body's acceleration",
}


@dataclass(frozen=True)
class Experiment:
    """A measurement ready for comparison, all SI, on a uniform time grid.

    ``t`` [s] uniform, starting where the file starts; ``channels`` copies of the file's channels
    (resampled when ``resampled``); ``units`` their SI units; ``inputs`` the channels that drive the
    model; ``candidates`` the channels the model may predict; ``auxiliary`` the rest;
    ``metadata`` the sidecar; ``source`` the file name (or ``"measurement"``); ``columns`` the
    file's columns and the channel each became (empty for a measurement not read from a file).
    """

    kind: str
    t: FloatArray
    channels: dict[str, FloatArray]
    units: dict[str, str]
    inputs: tuple[str, ...]
    candidates: tuple[str, ...]
    auxiliary: tuple[str, ...]
    metadata: dict[str, Any]
    source: str
    resampled: bool
    columns: tuple[FileColumn, ...] = ()

    @property
    def sample_step(self) -> float:
        """Sampling step [s] (the record's length over its steps: uniform to 1e-6 by construction)."""
        return float((self.t[-1] - self.t[0]) / (self.t.size - 1))

    @property
    def sample_rate(self) -> float:
        """Sampling rate [Hz]."""
        return 1.0 / self.sample_step

    def with_command_inputs(self, command_inputs: Sequence[str]) -> Experiment:
        """This experiment with the auxiliary channels ``command_inputs`` read by the model as
        command inputs: they move from ``auxiliary`` to ``inputs`` (names that are not auxiliary
        channels are ignored)."""
        moved = tuple(n for n in command_inputs if n in self.auxiliary)
        if not moved:
            return self
        return replace(self, inputs=self.inputs + moved, auxiliary=tuple(n for n in self.auxiliary if n not in moved))


def load_experiment(
    data: str | os.PathLike[str] | Measurement, *, kind: str | None = None, nonuniform: str = "error"
) -> Experiment:
    """The :class:`Experiment` of a measurement file (or a read :class:`~shockheat.io.Measurement`).

    ``kind``: ``"vehicle"`` or ``"damper_dyno"``; default the sidecar's ``kind``, else
    ``"vehicle"``. ``nonuniform``: ``"error"`` (default) or ``"resample"`` (cubic spline onto the
    median step). The measurement passed in is not modified. Raises
    :class:`~shockheat.errors.MeasurementFileError` naming the file and the channel for a missing
    input (``zr`` of a vehicle, ``dz`` of a dyno), non-uniform sampling, or a file with no channel
    the model predicts.
    """
    measurement = data if isinstance(data, Measurement) else read_measurement(data)
    source = str(measurement.path) if measurement.path is not None else "measurement"
    chosen = kind if kind is not None else str(measurement.metadata.get("kind", "vehicle"))
    if chosen not in KINDS:
        raise InputError(f"kind must be one of {', '.join(KINDS)}, got {chosen!r}", source=source, key="kind")
    required, optional = INPUTS[chosen]
    inputs = required + tuple(n for n in optional if n in measurement.channels)
    candidates = tuple(n for n in PREDICTED[chosen] if n in measurement.channels and n not in inputs)
    compared = "a2" if chosen == "vehicle" else "F_sh"  # the most common sensor of each kind
    for name in required:
        if name not in measurement.channels:
            message = f"a {chosen} comparison is driven by the measured {name!r}"
            if not candidates:
                message += f" and compares a channel the model predicts ({', '.join(PREDICTED[chosen])})"
            if measurement.columns:
                needed = {name: _MEANING[name]} | ({} if candidates else {compared: _MEANING[compared]})
                message = missing_channel_message(message, needed, measurement.columns)
            else:
                message += f"; the measurement has {', '.join(measurement.channels) or 'no channels'}"
            raise MeasurementFileError(message, source=source, key=name)
    if not candidates:
        message = f"no channel the {chosen} model can be compared on: it predicts {', '.join(PREDICTED[chosen])}"
        if measurement.columns:
            message = missing_channel_message(message, {compared: _MEANING[compared]}, measurement.columns)
        else:
            message += f", the measurement has {', '.join(measurement.channels)}"
        raise MeasurementFileError(message, source=source)
    for name in (*inputs, *candidates):
        values = measurement.channels[name]
        if not np.all(np.isfinite(values)):
            raise MeasurementFileError(f"channel {name} holds a value that is not finite", source=source, key=name)
    t, channels, resampled = _uniform(measurement, source, nonuniform)
    auxiliary = tuple(n for n in channels if n not in inputs and n not in candidates)
    return Experiment(
        kind=chosen, t=t, channels=channels, units=dict(measurement.units), inputs=inputs,
        candidates=candidates, auxiliary=auxiliary, metadata=dict(measurement.metadata), source=source,
        resampled=resampled, columns=measurement.columns,
    )  # fmt: skip


def _uniform(measurement: Measurement, source: str, nonuniform: str) -> tuple[FloatArray, dict[str, FloatArray], bool]:
    """Copies of the time and channels on a uniform grid (resampled only when asked)."""
    if nonuniform not in ("error", "resample"):
        raise InputError(f"nonuniform must be 'error' or 'resample', got {nonuniform!r}", key="nonuniform")
    t = np.array(measurement.t, dtype=float)
    if t.size < 8:
        raise MeasurementFileError(f"{t.size} samples; a comparison needs at least 8", source=source)
    steps = np.diff(t)
    step = float(np.median(steps))
    off = np.flatnonzero(np.abs(steps - step) > UNIFORM_TOLERANCE * step)
    if not off.size:
        return t, {n: np.array(v, dtype=float) for n, v in measurement.channels.items()}, False
    i = int(off[0]) + 1
    if nonuniform == "error":
        raise MeasurementFileError(
            f"sample {i} (t = {format_number(t[i])} s) is {format_number(steps[i - 1])} s after the one before, the "
            f"median step is {format_number(step)} s: the sampling is not uniform; pass nonuniform='resample' "
            "(--resample) to put every channel on the median step by a cubic spline",
            source=source,
            key="t",
        )
    n_steps = int(np.floor((t[-1] - t[0]) / step + 1e-9))
    grid = t[0] + step * np.arange(n_steps + 1)
    channels = {n: np.asarray(CubicSpline(t, v)(grid), dtype=float) for n, v in measurement.channels.items()}
    return grid, channels, True
