"""Ride comfort, road holding and suspension travel of a simulated drive.

Comfort is the ISO 2631-1 (1997) frequency-weighted RMS of the vertical body acceleration: the
acceleration ``a2`` [m/s^2] passes through the weighting ``Wk``, the product of four second-order
sections (ISO 2631-1 Annex A, with ``s = j 2π f``, ``ωi = 2π fi``):

- band limiting, high pass (f1 = 0.4 Hz) and low pass (f2 = 100 Hz), Butterworth, Q = 1/√2:
  ``Hh = s² / (s² + ω1 s/Q + ω1²)``, ``Hl = ω2² / (s² + ω2 s/Q + ω2²)``;
- acceleration-velocity transition (f3 = f4 = 12.5 Hz, Q4 = 0.63):
  ``Ht = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)``;
- upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91):
  ``Hs = (s² + s ω5/Q5 + ω5²) / (s² + s ω6/Q6 + ω6²)``.

The filter is given as a state-space system ``(A, B, C, D)`` so that an optimal-control problem can
append its states to the model's (see :mod:`shockheat.optimize`); the same matrices filter sampled
records here. Road holding is the RMS dynamic tyre load over the static load ``(m1 + m2) g``;
suspension travel is ``dz`` [m] from the static position (RMS and peak).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from ..errors import InputError

if TYPE_CHECKING:
    from .. import SimulationResult

FloatArray = NDArray[np.float64]

#: Corner frequencies [Hz] and quality factors of Wk (ISO 2631-1, Table A.1).
WK_F1, WK_F2 = 0.4, 100.0
WK_F3, WK_F4, WK_Q4 = 12.5, 12.5, 0.63
WK_F5, WK_Q5, WK_F6, WK_Q6 = 2.37, 0.91, 3.35, 0.91
BUTTERWORTH_Q = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class StateSpace:
    """A continuous-time SISO system ``x' = A x + B u``, ``y = C x + D u`` (units of ``u`` to ``y``)."""

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray

    @property
    def order(self) -> int:
        """Number of states."""
        return int(self.A.shape[0])

    def frequency_response(self, f: ArrayLike) -> NDArray[np.complex128]:
        """Complex gain ``C (j2πf I - A)^-1 B + D`` at frequencies ``f`` [Hz]."""
        freqs = np.atleast_1d(np.asarray(f, dtype=float))
        eye = np.eye(self.order)
        out = np.empty(freqs.shape, dtype=complex)
        for i, fi in enumerate(freqs.flat):
            s = 2j * math.pi * fi
            out.flat[i] = (self.C @ np.linalg.solve(s * eye - self.A, self.B) + self.D).item()
        return out


def _biquad(numerator: tuple[float, float, float], denominator: tuple[float, float, float]) -> StateSpace:
    """``(b2 s² + b1 s + b0) / (s² + a1 s + a0)`` in controllable canonical form."""
    b2, b1, b0 = numerator
    one, a1, a0 = denominator
    if one != 1.0:
        raise ValueError("biquad denominator must be monic")
    A = np.array([[0.0, 1.0], [-a0, -a1]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[b0 - a0 * b2, b1 - a1 * b2]])
    D = np.array([[b2]])
    return StateSpace(A, B, C, D)


def _series(first: StateSpace, second: StateSpace) -> StateSpace:
    """``second`` driven by the output of ``first``."""
    n1, n2 = first.order, second.order
    A = np.block([[first.A, np.zeros((n1, n2))], [second.B @ first.C, second.A]])
    B = np.vstack([first.B, second.B @ first.D])
    C = np.hstack([second.D @ first.C, second.C])
    D = second.D @ first.D
    return StateSpace(A, B, C, D)


def wk_state_space(band_limit_high: bool = True) -> StateSpace:
    """ISO 2631-1 Wk weighting as a state-space system, input and output in m/s^2.

    ``band_limit_high=False`` leaves out the 100 Hz low pass (6 states instead of 8): its gain is
    above 0.9999 below 20 Hz, and its fast poles (628 rad/s) bound the step of an explicit
    integrator that carries the filter (RK4 is unstable above about 4.4 ms).
    """
    w = {
        k: 2 * math.pi * f for k, f in {"1": WK_F1, "2": WK_F2, "3": WK_F3, "4": WK_F4, "5": WK_F5, "6": WK_F6}.items()
    }
    q = BUTTERWORTH_Q
    sections = [_biquad((1.0, 0.0, 0.0), (1.0, w["1"] / q, w["1"] ** 2))]
    if band_limit_high:
        sections.append(_biquad((0.0, 0.0, w["2"] ** 2), (1.0, w["2"] / q, w["2"] ** 2)))
    # Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s²/w4²) = (w4²/w3 s + w4²) / (s² + w4/Q4 s + w4²)
    sections.append(_biquad((0.0, w["4"] ** 2 / w["3"], w["4"] ** 2), (1.0, w["4"] / WK_Q4, w["4"] ** 2)))
    sections.append(_biquad((1.0, w["5"] / WK_Q5, w["5"] ** 2), (1.0, w["6"] / WK_Q6, w["6"] ** 2)))
    system = sections[0]
    for section in sections[1:]:
        system = _series(system, section)
    return system


def wk_gain(f: ArrayLike, band_limit_high: bool = True) -> FloatArray:
    """Magnitude ``|Wk(f)|`` [-] of the weighting at frequencies ``f`` [Hz]."""
    return np.abs(wk_state_space(band_limit_high).frequency_response(f))


def _check_record(t: ArrayLike, x: ArrayLike, name: str) -> tuple[FloatArray, FloatArray]:
    tt = np.asarray(t, dtype=float)
    xx = np.asarray(x, dtype=float)
    if tt.ndim != 1 or xx.shape != tt.shape or tt.size < 2:
        raise InputError(f"{name}: t and the signal must be 1-D arrays of one length >= 2", key=name)
    if not (np.all(np.isfinite(tt)) and np.all(np.isfinite(xx))):
        raise InputError(f"{name}: the record holds NaN or infinite values", key=name)
    if np.any(np.diff(tt) <= 0):
        raise InputError(f"{name}: times must be strictly increasing", key=name)
    return tt, xx


def _rms(t: FloatArray, x: FloatArray) -> float:
    """RMS by the trapezoidal rule, ``sqrt((1/T) ∫ x² dt)``."""
    return math.sqrt(float(np.trapezoid(x**2, t)) / float(t[-1] - t[0]))


def weighted_acceleration(t: ArrayLike, a: ArrayLike) -> FloatArray:
    """The Wk-weighted acceleration [m/s^2] of the record ``a`` [m/s^2] at times ``t`` [s].

    The filter starts at rest; the input is taken as linear between samples (exact for that).
    """
    tt, aa = _check_record(t, a, "a")
    wk = wk_state_space()
    _, y, _ = signal.lsim((wk.A, wk.B, wk.C, wk.D), aa, tt)
    return np.asarray(y, dtype=float)


def weighted_rms(t: ArrayLike, a: ArrayLike, settle: float = 0.0) -> float:
    """ISO 2631-1 weighted RMS acceleration ``a_w`` [m/s^2] of ``a`` [m/s^2] sampled at ``t`` [s].

    ``settle`` [s]: the first part of the record left out of the RMS (the filter's start-up
    transient; 0 keeps the whole record, as the optimiser's objective does).
    """
    tt, _ = _check_record(t, a, "a")
    aw = weighted_acceleration(tt, a)
    keep = tt >= tt[0] + settle
    if np.count_nonzero(keep) < 2:
        raise InputError(f"settle {settle!r} s leaves fewer than two samples of the record", key="settle")
    return _rms(tt[keep], aw[keep])


@dataclass(frozen=True)
class RideMetrics:
    """Comfort, road holding and travel of one drive.

    ``weighted_acceleration_rms`` [m/s^2] (ISO 2631-1 Wk); ``tyre_load_ratio`` [-], the RMS
    dynamic tyre load over the static load; ``travel_rms``, ``travel_peak`` [m], RMS and largest
    magnitude of the suspension deflection ``dz`` from the static position.
    """

    weighted_acceleration_rms: float
    tyre_load_ratio: float
    travel_rms: float
    travel_peak: float


def static_tyre_load(result: SimulationResult) -> float:
    """Static tyre load ``(m1 + m2) g`` [N] of the simulated car."""
    p = result.parameters
    return (p["m1"] + p["m2"]) * p["g"]


def tyre_load_ratio(result: SimulationResult) -> float:
    """RMS dynamic tyre load ``F_t`` over the static load ``(m1 + m2) g`` [-]."""
    t, ft = _check_record(result.t, result["F_t"], "F_t")
    return _rms(t, ft) / static_tyre_load(result)


def travel_rms(result: SimulationResult) -> float:
    """RMS suspension deflection ``dz`` from the static position [m]."""
    t, dz = _check_record(result.t, result["dz"], "dz")
    return _rms(t, dz)


def travel_peak(result: SimulationResult) -> float:
    """Largest magnitude of the suspension deflection ``dz`` [m] over the record."""
    return float(np.max(np.abs(result["dz"])))


def ride_metrics(result: SimulationResult) -> RideMetrics:
    """Comfort, road holding and travel of a simulation (channels ``a2``, ``F_t``, ``dz``)."""
    return RideMetrics(
        weighted_acceleration_rms=weighted_rms(result.t, result["a2"]),
        tyre_load_ratio=tyre_load_ratio(result),
        travel_rms=travel_rms(result),
        travel_peak=travel_peak(result),
    )
