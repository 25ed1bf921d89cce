"""Command signals: the measured inputs an effect declares, put on the core's input table.

An effect may read a measured command signal beside the road (:attr:`shockheat.model.Effect.inputs`,
e.g. a valve current ``I_valve [A]``). The generated model then has ``u = [zr, zr_dot, c_1 .. c_m]``
(a dyno ``[dz, dv, c_1 .. c_m]``), and the core carries the command columns ``c_k`` on the nodes
of the road table, interpolated linearly between them (``cpp/README.md``, "Input table").

:func:`command_columns` is the one place a core request's command columns are made, for a
scenario (:mod:`shockheat.simulation.pass_state`) and for a measurement
(:mod:`shockheat.compare.prediction`). A command input without a signal keeps its declared
``default`` (the core's default when no column is given at all).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..io.measurement import read_measurement
from ..io.table import format_number
from ..model.named import NamedModel
from ..model.quantities import Quantity

__all__ = ["CommandSignal", "SignalSource", "check_signal_names", "check_signals", "command_columns", "command_signal"]

FloatArray = NDArray[np.float64]

#: What a signal may be given as: a :class:`CommandSignal`, a pair ``(t [s], values [SI])`` or
#: the path of a measurement CSV with a channel of the signal's name.
SignalSource = Union["CommandSignal", tuple[ArrayLike, ArrayLike], str, os.PathLike[str]]


@dataclass(frozen=True, eq=False)
class CommandSignal:
    """A measured command signal: ``values`` in the SI ``unit`` at the strictly increasing times
    ``t`` [s]; ``unit`` None when given as arrays (then taken to be the input's unit);
    ``source`` names where it came from in messages. Compared by identity (it holds arrays)."""

    name: str
    t: FloatArray
    values: FloatArray
    unit: str | None = None
    source: str = "signal"


def command_signal(name: str, data: SignalSource, *, source: str | None = None) -> CommandSignal:
    """The :class:`CommandSignal` ``name`` of ``data``, checked: at least 2 samples, finite,
    strictly increasing times. A path is read as a measurement CSV (units converted to SI) and
    must have a channel ``name``. Every fault is an :class:`~shockheat.errors.InputError` naming
    the signal, its source and the sample."""
    if isinstance(data, CommandSignal):
        return data
    t: ArrayLike
    values: ArrayLike
    unit: str | None
    if isinstance(data, (str, os.PathLike)):
        measurement = read_measurement(data)
        where = str(Path(data))
        if name not in measurement.channels:
            raise InputError(
                f"the signal file has no channel {name!r} (it has {', '.join(measurement.channels) or 'none'})",
                source=where, key=name,
            )  # fmt: skip
        t, values, unit = measurement.t, measurement.channels[name], measurement.units[name]
    else:
        where = source or f"signal {name}"
        try:
            t, values = data
        except (TypeError, ValueError):
            raise InputError(
                f"signal {name!r} must be a pair (t [s], values) or a CSV path, got {type(data).__name__}",
                source=where, key=name,
            ) from None  # fmt: skip
        unit = None
    try:
        t_array = np.array(t, dtype=float)
        v_array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"signal {name!r}: times and values must be numbers", source=where, key=name) from None
    _check_samples(name, t_array, v_array, where)
    return CommandSignal(name, t_array, v_array, unit, where)


def _check_samples(name: str, t: FloatArray, values: FloatArray, where: str) -> None:
    if t.ndim != 1 or values.ndim != 1 or t.size != values.size:
        raise InputError(
            f"signal {name!r}: t and values must be 1-D of one length, got shapes {t.shape} and {values.shape}",
            source=where, key=name,
        )  # fmt: skip
    if t.size < 2:
        raise InputError(f"signal {name!r} has {t.size} sample(s); it needs at least 2", source=where, key=name)
    for what, array in (("time", t), ("value", values)):
        bad = np.flatnonzero(~np.isfinite(array))
        if bad.size:
            raise InputError(
                f"signal {name!r}: {what} of sample {int(bad[0])} is not finite ({array[bad[0]]})",
                source=where, key=name,
            )  # fmt: skip
    steps = np.diff(t)
    back = np.flatnonzero(steps <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise InputError(
            f"signal {name!r}: the times must increase strictly; sample {i} (t = {format_number(t[i])} s) "
            f"does not come after sample {i - 1} (t = {format_number(t[i - 1])} s)",
            source=where, key=name,
        )  # fmt: skip


def _owners(model: NamedModel) -> dict[str, str]:
    """Each command input's name and the effect that declares it."""
    return {q.name: e.name for e in model.effects for q in e.inputs}


def check_signal_names(model: NamedModel, signals: Mapping[str, object]) -> None:
    """Refuse a signal no command input of ``model`` reads, naming the inputs it has."""
    owners = _owners(model)
    for name in signals:
        if name not in owners:
            known = ", ".join(f"{n} ({e})" for n, e in owners.items()) or "none (no effect declares an input)"
            raise InputError(f"no effect of the model reads a signal {name!r}; its command inputs: {known}", key=name)


def check_signals(model: NamedModel, signals: Mapping[str, CommandSignal], span: tuple[float, float]) -> None:
    """Every check :func:`command_columns` makes, at once for a whole run over ``span`` [s]: the
    names, and each signal's unit, time range and values (a long run is refused before it starts,
    not at the segment the signal ends in)."""
    if not signals:  # nothing to check (the common case: a run without command signals)
        return
    check_signal_names(model, signals)
    owners = _owners(model)
    for q in model.command_inputs:
        if q.name in signals:
            _check_fit(signals[q.name], q, owners[q.name], span)


def command_columns(
    model: NamedModel,
    signals: Mapping[str, CommandSignal],
    t0: float,
    dt: float,
    n_nodes: int,
    span: tuple[float, float],
) -> FloatArray | None:
    """The command columns of a core request: shape ``(m, n_nodes)`` for the ``m`` command
    inputs of ``model`` on the input-table nodes ``t0 + i dt`` [s]; None when the model has no
    command input or no signal is given (the core then uses the declared defaults, and a model
    without inputs runs as it always did).

    A signal is interpolated linearly onto the nodes and must cover ``span`` [s], the times the
    run integrates over (nodes a rounding beyond it hold the signal's end value); its values must
    lie within the input's declared ``lower``/``upper`` bounds, and a signal read from a file must
    be in the input's unit. An input without a signal keeps its ``default``.
    """
    if not signals:
        return None
    check_signals(model, signals, span)
    inputs = model.command_inputs
    if not inputs:
        return None
    nodes = t0 + dt * np.arange(n_nodes)
    columns = np.empty((len(inputs), n_nodes))
    for k, q in enumerate(inputs):
        signal = signals.get(q.name)
        columns[k] = q.default if signal is None else np.interp(nodes, signal.t, signal.values)
    return columns


def _check_fit(signal: CommandSignal, q: Quantity, owner: str, span: tuple[float, float]) -> None:
    """The signal's unit, time range and values against the input ``q`` of effect ``owner``."""
    where, label = signal.source, f"signal {q.name!r} (input of effect {owner})"
    if signal.unit is not None and signal.unit != q.unit:
        raise InputError(f"{label} is in {signal.unit}; the input is in {q.unit}", source=where, key=q.name)
    tolerance = 1e-9 * max(1.0, abs(span[1]))
    if signal.t[0] > span[0] + tolerance or signal.t[-1] < span[1] - tolerance:
        raise InputError(
            f"{label} covers [{format_number(signal.t[0])}, {format_number(signal.t[-1])}] s but the run needs "
            f"[{format_number(span[0])}, {format_number(span[1])}] s",
            source=where, key=q.name,
        )  # fmt: skip
    outside = np.flatnonzero((signal.values < q.lower) | (signal.values > q.upper))
    if outside.size:
        i = int(outside[0])
        raise InputError(
            f"{label}: {format_number(signal.values[i])} {q.unit} at t = {format_number(signal.t[i])} s is outside "
            f"its range [{format_number(q.lower)}, {format_number(q.upper)}] {q.unit}",
            source=where, key=q.name,
        )  # fmt: skip
