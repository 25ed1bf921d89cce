"""The pieces of the damper-design NLP shared by its solves: scaled decisions, metric expressions,
one IPOPT run's account, and the conversions between squared and plain metrics."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .limits import CONSTRAINT_UNITS
from .transcription import Metrics


@dataclass(frozen=True)
class LocalSolution:
    """One IPOPT run: the scaled point, its metrics, IPOPT's status, iterations, wall time [s]."""

    theta: np.ndarray
    values: dict[str, float]
    status: str
    converged: bool
    iterations: int
    solve_time: float


@dataclass(frozen=True)
class Nlp:
    """Scaled decisions ``theta`` (start, bounds) and the drive's metrics as their expressions."""

    theta: ca.MX
    theta0: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    squares: dict[str, ca.MX]
    evaluate: ca.Function


def squared_metrics(metrics: Metrics, static_load: float) -> dict[str, ca.MX]:
    """Heat [W] and the squares of the ride metrics (the peak travel as a row of squares)."""
    return {
        "heat": metrics.heat,
        "weighted_acceleration_rms": metrics.aw_ms,
        "tyre_load_ratio": metrics.ft_ms / static_load**2,
        "travel_rms": metrics.dz_ms,
        "travel_peak": metrics.dz**2,
    }


def metrics_from_squares(squares: Mapping[str, float]) -> dict[str, float]:
    """Heat [W] and every ride metric in its unit from the heat and the metrics' squares."""
    values = {"heat": float(squares["heat"])}
    for key in CONSTRAINT_UNITS:
        values[key] = math.sqrt(max(float(squares[key]), 0.0))
    return values


def metric_values(evaluate: ca.Function, theta: np.ndarray) -> dict[str, float]:
    """Heat [W] and every ride metric in its unit at ``theta``."""
    out = [float(v) for v in evaluate(theta)]
    return metrics_from_squares(dict(zip(("heat", *CONSTRAINT_UNITS), out)))
