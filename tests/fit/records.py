"""Synthetic records for the fit tests: the model's own output at known parameters plus sensor noise.

The "measured" channels are made by the path the fit takes (:func:`shockheat.compare.prediction.predict`
on the record's inputs) with the parameters set to the truth, then white Gaussian noise of the
observables' typical sensors (:mod:`shockheat.model.observables`: a1 0.15 m/s², a2 0.03 m/s²,
dz 0.1 mm, F_sh 4 N, T_sh 0.2 K) is added. ``sigma_dz`` is given with the truth, at the value the
fit will hold (the standard deviation of the noisy measured dz over the compared samples is that
of the clean one to within 1e-4 relative).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from shockheat.compare.experiment import Experiment
from shockheat.compare.prediction import predict
from shockheat.io import Measurement
from shockheat.model.observables import OBSERVABLES
from shockheat.road import road_from_name

SIGMA = {o.name: o.sigma for o in OBSERVABLES}
UNITS = {o.name: o.unit for o in OBSERVABLES}


def _clean(base: Measurement, kind: str, channels: tuple[str, ...], truth: Mapping[str, float],
           effects: tuple[str, ...], cutoff: float | None = None) -> dict[str, np.ndarray]:  # fmt: skip
    placeholder = {n: np.zeros_like(base.t) for n in channels}
    experiment = Experiment(
        kind=kind, t=base.t, channels=dict(base.channels) | placeholder, units={}, inputs=tuple(base.channels),
        candidates=channels, auxiliary=(), metadata=dict(base.metadata), source="synthetic", resampled=False,
    )  # fmt: skip
    return dict(predict(experiment, None, effects, settle=0.0, parameters=dict(truth), cutoff=cutoff).channels)


def vehicle_record(
    truth: Mapping[str, float], seed: int, *, duration: float = 20.0, rate: float = 100.0, road: str = "iso-C",
    speed: float = 15.0, channels: tuple[str, ...] = ("a1", "a2", "dz", "F_sh"), effects: tuple[str, ...] = (),
    noise_seed: int | None = None, cutoff: float | None = None,
) -> Measurement:  # fmt: skip
    """A noisy vehicle record on ``road`` (seeded phases ``seed``) at ``speed`` [m/s]; ``cutoff``
    [Hz] the Savitzky–Golay cut-off of the road's derivative (default: that of the truth's modes)."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    zr = road_from_name(road, speed=speed, duration=duration + 1.0, seed=seed).time_table(speed, duration, 1 / rate).zr
    zr = np.asarray(zr[: t.size], dtype=float)
    metadata = {"kind": "vehicle", "speed_m_s": speed}
    clean = _clean(Measurement(None, t, {"zr": zr}, {"zr": "m"}, metadata), "vehicle", channels, truth, effects,
                   cutoff)  # fmt: skip
    rng = np.random.default_rng(10_000 + (seed if noise_seed is None else noise_seed))
    measured = {"zr": zr} | {n: clean[n] + SIGMA[n] * rng.standard_normal(t.size) for n in channels}
    return Measurement(None, t, measured, {n: UNITS[n] for n in measured}, metadata)


def dyno_record(
    truth: Mapping[str, float], seed: int, *, duration: float = 10.0, rate: float = 500.0,
    effects: tuple[str, ...] = (),
) -> Measurement:  # fmt: skip
    """A noisy damper-dyno record: a sum of four sines of seeded phases in dz (a few mm to 2 cm,
    up to about 0.35 m/s), dv exact."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    rng = np.random.default_rng(seed)
    freqs, amps = np.array([0.7, 1.9, 4.3, 9.1]), np.array([0.02, 0.01, 0.004, 0.0015])
    arg = 2 * np.pi * freqs[:, None] * t[None, :] + rng.uniform(0, 2 * np.pi, freqs.size)[:, None]
    dz = (amps[:, None] * np.sin(arg)).sum(axis=0)
    dv = (amps[:, None] * 2 * np.pi * freqs[:, None] * np.cos(arg)).sum(axis=0)
    metadata = {"kind": "damper_dyno"}
    base = Measurement(None, t, {"dz": dz, "dv": dv}, {"dz": "m", "dv": "m/s"}, metadata)
    clean = _clean(base, "damper_dyno", ("F_sh",), truth, effects)
    measured = {"dz": dz, "dv": dv, "F_sh": clean["F_sh"] + SIGMA["F_sh"] * rng.standard_normal(t.size)}
    return Measurement(None, t, measured, {"dz": "m", "dv": "m/s", "F_sh": "N"}, metadata)
