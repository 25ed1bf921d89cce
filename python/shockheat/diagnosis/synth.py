"""Synthetic measurements with hidden effects: files to test a diagnosis on.

A synthetic record is made by a *truth model* the diagnosis is not told:

- **effects** at realistic magnitudes: each chosen effect at its declared default parameters
  (:mod:`shockheat.model.effects`), or at values given by ``settings``; an effect whose switch
  parameters default to ``off`` (nothing would be hidden) must be given a value;
- **base parameters offset** from the nominal set: each parameter of :data:`OFFSET_PARAMETERS`
  (per kind) is scaled by ``1 ± u`` with ``u`` uniform in :data:`OFFSET_RANGE` (5-10 %) and a
  random sign, both from ``seed`` — the manufacturing spread a baseline fit has to absorb;
- **sensor noise**: white Gaussian noise of each observable's typical sensor
  (:mod:`shockheat.model.observables`) on every measured channel; the driving inputs (the road
  ``zr`` of a vehicle, the stroke ``dz``, ``dv`` of a dyno) are exact, as a comparison takes them;
- optional **sensor bias**: a constant offset per measured channel, uniform in ±3 noise
  deviations (``bias=True``);
- the **command** of an effect that reads one (the valve current of a semi-active damper),
  recorded as a channel of its name: the input's default times ``1 + 0.6 s(t)`` with ``s`` a
  seeded slow multi-sine of peak 1.

Every record carries a damper thermocouple ``T_sh``: the truth model always holds the
``damper_temperature`` effect, at its ``off`` value (no fade, ``beta = 0``: the base model's
forces exactly) unless it is one of the chosen effects.

The drive: a vehicle on an ISO 8608 road (``road``, seeded by ``seed``) at ``speed``; a dyno
stroke by one of the :data:`DYNO_PROTOCOLS`, a multi-sine of equal velocity amplitudes with
seeded random phases: ``"multi_sine"`` (0.5-16 Hz at 0.12 m/s each: strokes from about 40 mm at
0.5 Hz to about 1 mm at 16 Hz, peak speeds near 1 m/s, some 80 W of damper heat) or
``"warm_up"`` (2-16 Hz at 0.25 m/s each: strokes of at most 20 mm, an rms stroke speed of
0.5 m/s and some 330 W of heat on the consistent set, which warms the oil by about 0.2 K/s —
a minute-long record runs through tens of kelvin, as a dyno's warm-up cycle does).

A drive shows an effect only where the motion reaches it. The default drive (class C at 15 m/s)
keeps the stroke within about ±30 mm of the design position: the end stops (50 mm of compression,
80 mm of extension before contact by default) are never reached. A poor road (``road="iso-D"``) at
15 m/s reaches 55-80 mm of compression and 40-50 mm of extension; at 35 m/s the wheel hops off the
road some 1-3 % of the time, by 20-120 mm, the record that shows ``tyre_lift_off``: more than 10 mm off the road the base free-radius cubic pushes the wheel away
(:mod:`shockheat.model.effects.tyre_lift_off`), and within 10 mm it pulls by at most
``c3^2/(4 c4)`` (12.5 N), too little to show.

The sidecar states kind, vehicle, speed and, under ``truth``, the effects with their parameter
values, the base parameters, the noise and the bias. A diagnosis never reads ``truth``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..compare.experiment import Experiment, FloatArray
from ..compare.prediction import DEFAULT_VEHICLE, predict
from ..errors import InputError
from ..io import Measurement, write_measurement
from ..model import effect_by_name
from ..model.observables import OBSERVABLES
from ..parameters import ParameterSet
from ..road import road_from_name
from ..simulation import Scenario
from .candidates import KINDS, applicable_effects, switches

__all__ = [
    "DYNO_FREQUENCIES", "DYNO_PROTOCOLS", "OFFSET_PARAMETERS", "OFFSET_RANGE", "Truth", "modelled_channels", "synthesize",
    "synthetic_name", "truth_model", "write_synthetic",
]  # fmt: skip

#: Base parameters offset from the nominal set in a truth model, per kind.
OFFSET_PARAMETERS: dict[str, tuple[str, ...]] = {
    "vehicle": ("m2", "c1", "k_rebound", "k_compression", "c3"),
    "damper_dyno": ("k_rebound", "k_compression"),
}
#: Range of the relative size of a base-parameter offset (its sign is random too).
OFFSET_RANGE = (0.05, 0.10)
#: Measured channels of a synthetic record, per kind (besides the inputs and T_sh).
MEASURED: dict[str, tuple[str, ...]] = {"vehicle": ("a1", "a2", "dz", "F_sh"), "damper_dyno": ("F_sh",)}
#: Frequencies [Hz] of the dyno's multi-sine stroke (log-spaced, 0.5-16 Hz).
DYNO_FREQUENCIES = tuple(float(f) for f in np.geomspace(0.5, 16.0, 8))
#: Velocity amplitude [m/s] of each sine of the dyno stroke.
DYNO_VELOCITY_AMPLITUDE = 0.12
#: Dyno strokes by name: the frequencies [Hz] of the multi-sine and each sine's velocity
#: amplitude [m/s] (see the module's description).
DYNO_PROTOCOLS: dict[str, tuple[tuple[float, ...], float]] = {
    "multi_sine": (DYNO_FREQUENCIES, DYNO_VELOCITY_AMPLITUDE),
    "warm_up": (tuple(float(f) for f in np.geomspace(2.0, 16.0, 8)), 0.25),
}
#: Default record length [s] and sampling rate [Hz] per kind.
DEFAULT_DURATION = {"vehicle": 60.0, "damper_dyno": 20.0}
DEFAULT_RATE = {"vehicle": 200.0, "damper_dyno": 500.0}
#: Bias of a sensor, in its noise deviations: uniform in ± this.
BIAS_DEVIATIONS = 3.0
THERMAL = "damper_temperature"
_SIGMA = {o.name: o.sigma for o in OBSERVABLES}
_UNITS = {o.name: o.unit for o in OBSERVABLES}


@dataclass(frozen=True)
class Truth:
    """What made a synthetic record: ``effects`` (name → parameter values [SI]) hidden in it,
    ``parameters`` every value given to the model [SI] (offset base parameters and the effects'),
    ``offsets`` the relative base offsets [-], ``noise`` and ``bias`` per channel [its unit]."""

    kind: str
    vehicle: str
    effects: dict[str, dict[str, float]]
    parameters: dict[str, float]
    offsets: dict[str, float]
    noise: dict[str, float] = field(default_factory=dict)
    bias: dict[str, float] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {"effects": self.effects, "parameters": self.parameters, "offsets": self.offsets,
                "noise": self.noise, "bias": self.bias}  # fmt: skip


def truth_model(
    kind: str,
    effects: Sequence[str] = (),
    seed: int = 0,
    settings: Mapping[str, float] | None = None,
    vehicle: str = DEFAULT_VEHICLE,
) -> Truth:
    """The truth of a synthetic record (see the module's description); ``settings`` override any
    parameter by name [SI] (an effect's or a base one, after the offsets)."""
    if kind not in KINDS:
        raise InputError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}", key="kind")
    settings = dict(settings or {})
    allowed = applicable_effects(kind)
    chosen: dict[str, dict[str, float]] = {}
    for name in effects:
        effect = effect_by_name(name)
        if name not in allowed:
            raise InputError(f"effect {name!r} does not act in a {kind} test; effects that do: {', '.join(allowed)}",
                             key=name)  # fmt: skip
        values = {q.name: float(settings.get(q.name, q.default)) for q in effect.parameters}
        if all(values[s.name] == s.off for s in switches(name)):
            names = ", ".join(s.name for s in switches(name))
            raise InputError(
                f"effect {name!r} at its default parameters is off ({names} at the off value): give a value with "
                f"--set, e.g. --set {switches(name)[0].name}=VALUE", key=name,
            )  # fmt: skip
        chosen[name] = values
    nominal = dict(zip(*_model_values(kind, vehicle, ())))
    rng = np.random.default_rng(seed)
    offsets = {}
    for name in OFFSET_PARAMETERS[kind]:
        size = rng.uniform(*OFFSET_RANGE)
        offsets[name] = float(size if rng.random() < 0.5 else -size)
    parameters = {n: nominal[n] * (1.0 + u) for n, u in offsets.items()}
    for values in chosen.values():
        parameters.update(values)
    # every record carries the damper temperature, so its parameters may be set too
    simulated = tuple(chosen) + (() if THERMAL in chosen else (THERMAL,))
    known = set(_model_values(kind, vehicle, simulated)[0])
    unknown = sorted(set(settings) - known)
    if unknown:
        raise InputError(f"--set {unknown[0]}: not a parameter of the truth model (effects {list(chosen)})",
                         key=unknown[0])  # fmt: skip
    parameters.update({k: float(v) for k, v in settings.items()})
    return Truth(kind, vehicle, chosen, parameters, offsets)


def _model_values(kind: str, vehicle: str, effects: tuple[str, ...]) -> tuple[list[str], list[float]]:
    scenario = Scenario(vehicle=vehicle, effects=effects)
    model = scenario.model()
    return list(model.parameter_names), scenario.parameter_vector(model).tolist()


def _input_channels(
    kind: str, seed: int, duration: float, rate: float, speed: float, road: str, protocol: str
) -> dict[str, Any]:
    t = np.arange(int(round(duration * rate)) + 1) / rate
    if kind == "vehicle":
        table = road_from_name(road, speed=speed, duration=duration + 1.0, seed=seed).time_table(
            speed, duration, 1.0 / rate
        )
        return {"t": t, "zr": np.asarray(table.zr[: t.size], dtype=float)}
    rng = np.random.default_rng(10_000 + seed)
    frequencies, speed_amplitude = DYNO_PROTOCOLS[protocol]
    freqs = np.array(frequencies)
    phases = rng.uniform(0.0, 2.0 * np.pi, freqs.size)
    arg = 2.0 * np.pi * freqs[:, None] * t[None, :] + phases[:, None]
    amplitude = speed_amplitude / (2.0 * np.pi * freqs)
    dz = (amplitude[:, None] * np.sin(arg)).sum(axis=0)
    dv = (speed_amplitude * np.cos(arg)).sum(axis=0)
    return {"t": t, "dz": dz, "dv": dv}


def modelled_channels(
    kind: str,
    t: FloatArray,
    inputs: Mapping[str, FloatArray],
    channels: Sequence[str],
    metadata: Mapping[str, Any],
    *,
    vehicle: str | ParameterSet = DEFAULT_VEHICLE,
    effects: Sequence[str] = (),
    parameters: Mapping[str, float] | None = None,
    method: str = "rk4",
) -> dict[str, FloatArray]:
    """The noise-free ``channels`` [SI] a ``kind`` test's model gives on the driving ``inputs``
    (``zr`` of a vehicle; ``dz`` and ``dv`` of a dyno) at times ``t`` [s], by the comparison's own
    path (:func:`~shockheat.compare.prediction.predict`, no settling window); ``metadata`` as a
    sidecar's (the vehicle's ``speed_m_s``)."""
    placeholder = {n: np.zeros_like(t) for n in channels}
    experiment = Experiment(
        kind=kind, t=t, channels=dict(inputs) | placeholder, units={}, inputs=tuple(inputs),
        candidates=tuple(channels), auxiliary=(), metadata=dict(metadata), source="synthetic", resampled=False,
    )  # fmt: skip
    prediction = predict(experiment, vehicle, tuple(effects), settle=0.0, method=method, parameters=parameters)
    return {n: prediction.channels[n] for n in prediction.channels}


def _command_channels(effects: Mapping[str, Any], t: FloatArray, seed: int) -> dict[str, FloatArray]:
    """The recorded command of each effect input (a valve current): the input's default times
    ``1 + 0.6 s(t)``, s a seeded sum of three sines of 0.2-1.5 Hz scaled to peak 1, inside the
    input's bounds: a command that moves over most of its range, slowly against the damper's lag."""
    rng = np.random.default_rng(30_000 + seed)
    out = {}
    for name in effects:
        for q in getattr(effect_by_name(name), "inputs", ()):
            freqs = rng.uniform(0.2, 1.5, 3)
            wave = np.sum([np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)) for f in freqs], axis=0)
            wave /= max(float(np.max(np.abs(wave))), 1e-12)
            out[q.name] = np.clip(q.default * (1.0 + 0.6 * wave), q.lower, q.upper)
    return out


def _command_units(effects: Mapping[str, Any]) -> dict[str, str]:
    return {q.name: q.unit for name in effects for q in getattr(effect_by_name(name), "inputs", ())}


def synthesize(
    effects: Sequence[str] = (),
    kind: str = "vehicle",
    seed: int = 0,
    *,
    duration: float | None = None,
    rate: float | None = None,
    bias: bool = False,
    settings: Mapping[str, float] | None = None,
    vehicle: str = DEFAULT_VEHICLE,
    speed: float = 15.0,
    road: str = "iso-C",
    protocol: str = "multi_sine",
) -> Measurement:
    """A synthetic measurement with the ``effects`` hidden in it (see the module's description).

    ``duration`` [s] and ``rate`` [Hz] default per kind (:data:`DEFAULT_DURATION`,
    :data:`DEFAULT_RATE`); ``speed`` [m/s] and ``road`` (a road name, e.g. ``"iso-C"``) are the
    vehicle's drive, ``protocol`` (a name of :data:`DYNO_PROTOCOLS`) the dyno's. The sidecar
    metadata carries ``truth`` (:meth:`Truth.as_dict`).
    """
    if protocol not in DYNO_PROTOCOLS:
        raise InputError(f"dyno protocol must be one of {', '.join(DYNO_PROTOCOLS)}, got {protocol!r}", key="protocol")
    truth = truth_model(kind, effects, seed, settings, vehicle)
    duration = float(DEFAULT_DURATION[kind] if duration is None else duration)
    rate = float(DEFAULT_RATE[kind] if rate is None else rate)
    if not (np.isfinite(duration) and duration > 0 and np.isfinite(rate) and rate > 0):
        raise InputError(f"duration {duration:g} s and rate {rate:g} Hz must be > 0", key="duration")
    drive = _input_channels(kind, seed, duration, rate, speed, road, protocol)
    t = drive.pop("t")
    commands = _command_channels(truth.effects, t, seed)
    drive |= commands
    metadata: dict[str, Any] = {"kind": kind, "vehicle": vehicle}
    if kind == "vehicle":
        metadata |= {"speed_m_s": float(speed), "road_name": road, "road_seed": int(seed)}
    else:
        frequencies, amplitude = DYNO_PROTOCOLS[protocol]
        metadata["description"] = (f"synthetic dyno record, stroke protocol {protocol!r}: a multi-sine of "
                                   f"{frequencies[0]:g}-{frequencies[-1]:g} Hz at {amplitude:g} m/s per sine")  # fmt: skip
    measured = MEASURED[kind] + ("T_sh",)
    hidden = tuple(truth.effects) + (() if THERMAL in truth.effects else (THERMAL,))
    values = dict(truth.parameters)
    if THERMAL not in truth.effects:
        values["beta"] = 0.0
    clean = modelled_channels(kind, t, drive, measured, metadata, vehicle=vehicle, effects=hidden,
                              parameters=values, method="cvodes")  # fmt: skip
    rng = np.random.default_rng(20_000 + seed)
    noise = {n: _SIGMA[n] for n in measured}
    offsets = {n: float(rng.uniform(-BIAS_DEVIATIONS, BIAS_DEVIATIONS) * _SIGMA[n]) if bias else 0.0 for n in measured}
    channels = dict(drive)
    for n in measured:
        channels[n] = clean[n] + offsets[n] + noise[n] * rng.standard_normal(t.size)
    truth = Truth(truth.kind, truth.vehicle, truth.effects, truth.parameters, truth.offsets, noise,
                  {n: b for n, b in offsets.items() if b != 0.0})  # fmt: skip
    metadata["truth"] = truth.as_dict()
    units = {n: _UNITS[n] for n in channels if n not in commands} | _command_units(truth.effects)
    return Measurement(None, t, channels, units, metadata)


def synthetic_name(kind: str, effects: Sequence[str], seed: int) -> str:
    """The file stem of a synthetic record: ``<kind>-<effects joined by +, or none>-seed<N>``."""
    return f"{kind}-{'+'.join(effects) or 'none'}-seed{seed}"


def write_synthetic(
    directory: str | os.PathLike[str], effects: Sequence[str] = (), kind: str = "vehicle", seed: int = 0,
    **options: Any,
) -> Path:  # fmt: skip
    """Write :func:`synthesize`'s record as ``DIR/<kind>-<effects>-seed<N>.csv`` with its sidecar;
    returns the CSV path (``options`` as :func:`synthesize`'s)."""
    m = synthesize(effects, kind, seed, **options)
    path = Path(directory) / f"{synthetic_name(kind, effects, seed)}.csv"
    return write_measurement(path, m.t, m.channels, m.units, m.metadata)
