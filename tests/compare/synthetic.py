"""Synthetic measurements for the comparison tests: the model's own output with sensor noise.

The "measured" drive is made by the same path the comparison takes (the quarter car driven by a
:class:`~shockheat.road.MeasuredExcitation` of the sampled zr, or the damper dyno driven by a
sampled stroke), so that without a planted fault the residual is the added sensor noise only.
The noise deviations are the observables' (``shockheat.model.observables``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from shockheat.diagnosis.synth import modelled_channels
from shockheat.io import Measurement
from shockheat.model.observables import OBSERVABLES
from shockheat.road import road_from_name

SIGMA = {o.name: o.sigma for o in OBSERVABLES}
UNITS = {"zr": "m", "a1": "m/s^2", "a2": "m/s^2", "dz": "m", "dv": "m/s", "F_sh": "N", "F_t": "N"}


def vehicle_measurement(
    duration: float = 60.0,
    rate: float = 200.0,
    seed: int = 0,
    channels: tuple[str, ...] = ("a1", "a2", "dz", "F_sh"),
    speed: float = 15.0,
    road: str = "iso-C",
) -> tuple[Measurement, dict[str, np.ndarray]]:
    """A noisy vehicle measurement and the noise-free modelled channels it was made from."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    zr = (
        road_from_name(road, speed=speed, duration=duration + 1.0, seed=seed).time_table(speed, duration, 1.0 / rate).zr
    )
    zr = np.asarray(zr[: t.size], dtype=float)
    base = Measurement(None, t, {"zr": zr}, {"zr": "m"}, {"kind": "vehicle", "speed_m_s": speed})
    clean = _clean_prediction(base, "vehicle", channels)
    rng = np.random.default_rng(1000 + seed)
    measured = {"zr": zr} | {n: clean[n] + SIGMA[n] * rng.standard_normal(t.size) for n in channels}
    m = Measurement(None, t, measured, {n: UNITS[n] for n in measured}, {"kind": "vehicle", "speed_m_s": speed})
    return m, clean


def _clean_prediction(base: Measurement, kind: str, channels: tuple[str, ...]) -> dict[str, np.ndarray]:
    return modelled_channels(kind, base.t, base.channels, channels, base.metadata)


def dyno_measurement(
    duration: float = 20.0, rate: float = 1000.0, seed: int = 0
) -> tuple[Measurement, dict[str, np.ndarray]]:
    """A noisy damper-dyno measurement (a sum of sines in dz, dv exact) and its clean prediction."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    rng = np.random.default_rng(seed)
    freqs, amps = np.array([0.7, 1.9, 4.3, 9.1]), np.array([0.02, 0.01, 0.004, 0.0015])
    phases = rng.uniform(0, 2 * np.pi, freqs.size)
    arg = 2 * np.pi * freqs[:, None] * t[None, :] + phases[:, None]
    dz = (amps[:, None] * np.sin(arg)).sum(axis=0)
    dv = (amps[:, None] * 2 * np.pi * freqs[:, None] * np.cos(arg)).sum(axis=0)
    base = Measurement(None, t, {"dz": dz, "dv": dv}, {"dz": "m", "dv": "m/s"}, {"kind": "damper_dyno"})
    clean = _clean_prediction(base, "damper_dyno", ("F_sh",))
    measured = {"dz": dz, "dv": dv, "F_sh": clean["F_sh"] + SIGMA["F_sh"] * rng.standard_normal(t.size)}
    return Measurement(None, t, measured, {"dz": "m", "dv": "m/s", "F_sh": "N"}, {"kind": "damper_dyno"}), clean


def with_channels(m: Measurement, **extra: np.ndarray) -> Measurement:
    """A copy of ``m`` with channels replaced or added (units: the known ones, else '-')."""
    channels = dict(m.channels) | {k: np.asarray(v, dtype=float) for k, v in extra.items()}
    units = dict(m.units) | {k: UNITS.get(k, "-") for k in extra}
    return Measurement(m.path, m.t.copy(), channels, units, dict(m.metadata))


def write(m: Measurement, path: Path) -> Path:
    from shockheat.io import write_measurement

    return write_measurement(path, m.t, m.channels, m.units, m.metadata)
