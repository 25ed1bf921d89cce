"""The pieces of the damper-design NLP shared by its solves: scaled decisions, metric expressions,
one IPOPT run's account, and the conversions between squared and plain metrics."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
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
    """Scaled decisions ``theta`` (start, bounds) and the drive's metrics as their expressions.

    ``record``: the drive's data as a symbol (the initial state [SI], the model parameters the
    drive sets [SI], then the road's column (zr [m], zr_dot [m/s]) per half step), so that the
    expressions, and the code compiled from them, serve every record of one length;
    ``record_values``: its values for this drive; ``evaluate``: ``(theta, record) ->`` heat [W]
    and the metrics' squares (the peak travel's largest).
    """

    theta: ca.MX
    theta0: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    record: ca.MX
    record_values: np.ndarray
    squares: dict[str, ca.MX]
    evaluate: ca.Function


#: The keys of :func:`squared_metrics`, in order.
SQUARE_KEYS = ("heat", "weighted_acceleration_rms", "tyre_load_ratio", "travel_rms", "travel_peak")


def squared_metrics(metrics: Metrics, static_load: float) -> dict[str, ca.MX]:
    """Heat [W] and the squares of the ride metrics (the peak travel as a row of squares)."""
    return {
        "heat": metrics.heat,
        "weighted_acceleration_rms": metrics.aw_ms,
        "tyre_load_ratio": metrics.ft_ms / static_load**2,
        "travel_rms": metrics.dz_ms,
        "travel_peak": metrics.dz**2,
    }


def squares_vector(squares: Mapping[str, ca.MX]) -> ca.MX:
    """The squares of :func:`squared_metrics` as one column, in that order (the peak travel's
    row last)."""
    return ca.vertcat(*[ca.vec(squares[k]) for k in SQUARE_KEYS])


def squares_from_vector(vector: ca.MX) -> dict[str, ca.MX]:
    """The inverse of :func:`squares_vector`: the peak travel's squares as a row again."""
    scalars = {k: vector[i] for i, k in enumerate(SQUARE_KEYS[:-1])}
    return {**scalars, SQUARE_KEYS[-1]: vector[len(scalars) :].T}


def design_problem(nlp: Nlp, limits: Sequence[str]) -> dict[str, ca.MX]:
    """The design NLP for ``casadi.nlpsol``: least heat over the heat scale, each metric of
    ``limits`` (keys of :data:`CONSTRAINT_UNITS`) at most its limit. Parameters ``p``: the heat
    scale [W], the limits' inverse squares (in their units), the record (:attr:`Nlp.record`)."""
    heat_scale = ca.MX.sym("heat_scale")
    inverse_squares = ca.MX.sym("inverse_squares", len(limits))
    g = ca.vertcat(*[ca.vec(nlp.squares[k]) * inverse_squares[i] - 1 for i, k in enumerate(limits)])
    p = ca.vertcat(heat_scale, inverse_squares, nlp.record)
    return {"x": nlp.theta, "p": p, "f": nlp.squares["heat"] / heat_scale, "g": g}


def least_problem(nlp: Nlp, key: str) -> dict[str, ca.MX]:
    """The least value of the metric ``key`` over the bounds alone, as an epigraph: the least
    level with every squared value (over the limit's square) below it. Parameters ``p``: the
    limit's inverse square, the record."""
    level = ca.MX.sym("level")
    inverse_square = ca.MX.sym("inverse_square")
    g = ca.vec(nlp.squares[key]) * inverse_square - level
    return {"x": ca.vertcat(nlp.theta, level), "p": ca.vertcat(inverse_square, nlp.record), "f": level, "g": g}


def metrics_from_squares(squares: Mapping[str, float]) -> dict[str, float]:
    """Heat [W] and every ride metric in its unit from the heat and the metrics' squares."""
    values = {"heat": float(squares["heat"])}
    for key in CONSTRAINT_UNITS:
        values[key] = math.sqrt(max(float(squares[key]), 0.0))
    return values


def metric_values(evaluate: ca.Function, theta: np.ndarray, record: np.ndarray) -> dict[str, float]:
    """Heat [W] and every ride metric in its unit at ``theta`` on the drive ``record``
    (:attr:`Nlp.record_values`)."""
    out = [float(v) for v in evaluate(theta, record)]
    return metrics_from_squares(dict(zip(("heat", *CONSTRAINT_UNITS), out)))
