"""The diagnosis's view of a fit: the one place that talks to the estimation layer.

A :class:`ModelFit` is a model (base plus effects) fitted on the training blocks of every record
(:func:`~shockheat.diagnosis.selection.blocked_split`), with its weighted residual over the whole
record, series by series (one series per file and compared channel), so that training and
held-out statistics are read from the same run. :func:`jacobian_series` gives the weighted residual
and its Jacobian with respect to any parameters, for the score test.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from ..compare.experiment import Experiment, load_experiment
from ..compare.metrics import high_frequency_floor, norm
from ..errors import InputError
from ..fit import FitProblem, FitResult, UnidentifiableWarning, estimate
from ..fit.covariance import Z95
from ..io import Measurement, read_measurement
from .selection import blocked_split, effective_sample_size
from .training import RowView

__all__ = [
    "ModelFit",
    "Records",
    "Series",
    "base_fit",
    "fit_model",
    "jacobian_series",
    "load_records",
    "noise_floor_nrmse",
    "noise_levels",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Series:
    """One compared channel of one file: ``source``, ``channel``, the times ``t`` [s] and the
    ``measured`` values of the compared samples [channel unit], its noise level ``sigma`` [channel unit], the training and
    held-out masks, and the slice of the problem's stacked residual."""

    source: str
    channel: str
    t: FloatArray
    measured: FloatArray
    sigma: float
    train: NDArray[np.bool_]
    held: NDArray[np.bool_]
    rows: slice


@dataclass
class ModelFit:
    """A fitted model: its ``effects``, ``free`` parameters, fitted ``values`` and ``ci95`` [SI],
    and the weighted residual of each series over the whole record (``residuals``)."""

    effects: tuple[str, ...]
    free: tuple[str, ...]
    values: dict[str, float]
    ci95: dict[str, tuple[float, float]]
    series: list[Series]
    residuals: list[FloatArray]
    extra: dict[str, Any]

    def train_residuals(self) -> list[FloatArray]:
        return [r[s.train] for r, s in zip(self.residuals, self.series)]

    def held_residuals(self) -> list[FloatArray]:
        return [r[s.held] for r, s in zip(self.residuals, self.series)]

    @property
    def train_rss(self) -> float:
        return float(sum(float(r @ r) for r in self.train_residuals()))

    @property
    def train_size(self) -> int:
        return int(sum(int(s.train.sum()) for s in self.series))

    def train_n_eff(self) -> float:
        return effective_sample_size(self.train_residuals())

    def nrmse(self, which: str) -> dict[str, float]:
        """NRMSE [-] per channel (``channel`` or ``source:channel`` with several files) over the
        ``"train"`` or ``"held"`` samples: ||measured - model|| / ||measured - mean||."""
        return _nrmse(self.series, self.residuals, which)

    def combined_nrmse(self, which: str) -> float:
        """Root mean square over the series of :meth:`nrmse`."""
        values = list(self.nrmse(which).values())
        return float(np.sqrt(np.mean(np.square(values))))


def _nrmse(series: Sequence[Series], residuals: Sequence[FloatArray], which: str) -> dict[str, float]:
    several = len({s.source for s in series}) > 1
    out = {}
    for s, r in zip(series, residuals):
        mask = s.train if which == "train" else s.held
        y = s.measured[mask]
        key = f"{s.source}:{s.channel}" if several else s.channel
        out[key] = norm(r[mask] * s.sigma) / max(norm(y - y.mean()), 1e-300)
    return out


def residual_floor(fit: ModelFit) -> list[float]:
    """Per series of ``fit``, the noise level [channel unit] of its residual's high-frequency floor
    (:func:`~shockheat.compare.metrics.high_frequency_floor`; the series' weight where the floor
    is empty). Taken from a model that explains the record, it is the sensor's noise; from one
    that does not, it also holds the model error above the wheel hop, and is an upper bound."""
    out = []
    for s, r in zip(fit.series, fit.residuals):
        rate = 1.0 / float(np.median(np.diff(s.t)))
        floor = high_frequency_floor(r * s.sigma, rate)
        out.append(floor if floor > 0 else s.sigma)
    return out


def noise_floor_nrmse(fit: ModelFit, which: str = "held") -> float:
    """The combined NRMSE [-] of a model whose residual is the noise alone: each series' residual
    floor (:func:`residual_floor`) over its spread, combined as :meth:`ModelFit.combined_nrmse`."""
    values = []
    for s, sigma in zip(fit.series, residual_floor(fit)):
        y = s.measured[s.held if which == "held" else s.train]
        values.append(sigma * np.sqrt(y.size) / max(norm(y - y.mean()), 1e-300))
    return float(np.sqrt(np.mean(np.square(values))))


@dataclass(frozen=True)
class Records:
    """The records of a diagnosis and what every model fitted to them shares, so that their
    residuals compare sample for sample: the ``vehicle``, the ``noise`` level of each channel per
    file [channel unit] (stated to each problem as a sidecar states it), the settling window
    ``settle`` [s] and the compared ``channels`` (those of the base model)."""

    experiments: tuple[Experiment, ...]
    vehicle: Any
    noise: tuple[dict[str, float], ...] | None = None
    settle: float | None = None
    channels: tuple[str, ...] | None = None

    def problem(self, effects: Sequence[str], free: Sequence[str], fixed: Mapping[str, float]) -> FitProblem:
        """The estimation problem of the model with ``effects``, fitting ``free`` from ``fixed`` [SI]."""
        experiments = list(self.experiments)
        if self.noise is not None:
            experiments = [replace(e, metadata=dict(e.metadata) | {"noise": dict(n)})
                           for e, n in zip(experiments, self.noise)]  # fmt: skip
        return FitProblem(experiments, tuple(free), vehicle=self.vehicle, effects=tuple(effects), fixed=dict(fixed),
                          settle=self.settle)  # fmt: skip


def load_records(
    data: Sequence[str | os.PathLike[str] | Measurement], kind: str | None
) -> tuple[list[Measurement], list[Experiment]]:
    """Every record read and checked before any work; all of one kind."""
    if not data:
        raise InputError("diagnose needs at least one measurement file", key="data")
    measurements = [d if isinstance(d, Measurement) else read_measurement(d) for d in data]
    experiments = [load_experiment(m, kind=kind) for m in measurements]
    kinds = {e.kind for e in experiments}
    if len(kinds) > 1:
        raise InputError(f"the files are of different kinds ({', '.join(sorted(kinds))}); give one kind", key="kind")
    return measurements, experiments


def base_fit(experiments: Sequence[Experiment], vehicle: Any, free: Sequence[str]) -> tuple[Records, ModelFit]:
    """The base model fitted, and the settings every later model shares: the noise levels the
    estimation layer found for it (the sidecar's, else the high-frequency floor at the start
    values), its compared channels, and the longest of the files' default settling windows, for
    every file (so that the window does not move with the damping of a later model)."""
    problem = FitProblem(list(experiments), tuple(free), vehicle=vehicle)
    settle = max(f.settle for f in problem.files)
    records = Records(tuple(experiments), vehicle, None, settle, None)
    if any(f.settle != settle for f in problem.files):
        problem = records.problem((), free, {})
    channels = tuple(dict.fromkeys(b.channel for b in problem.blocks))
    records = replace(records, noise=tuple(noise_levels(problem)), channels=channels)
    return records, fit_model(problem, channels)


def noise_levels(problem: Any) -> list[dict[str, float]]:
    """Per file of ``problem``, the noise level [channel unit] it weights each channel by."""
    return [{c: float(level.sigma) for c, level in f.noise.items()} for f in problem.files]


def problem_series(problem: Any, channels: Sequence[str] | None) -> list[Series]:
    """The series of ``problem`` whose channel is in ``channels`` (all when None), with their
    training and held-out masks."""
    out = []
    for block in problem.blocks:
        if channels is not None and block.channel not in channels:
            continue
        f = problem.files[block.file]
        measured = np.asarray(f.measured(block.channel), dtype=float)
        train, held = blocked_split(measured.size)
        sigma = float(f.noise[block.channel].sigma)
        t = np.asarray(f.experiment.t[f.keep], dtype=float)
        out.append(Series(f.source, block.channel, t, measured, sigma, train, held, block.slice))
    return out


def jacobian_series(
    problem: Any, values: Mapping[str, float], wrt: Sequence[str], channels: Sequence[str] | None
) -> tuple[list[FloatArray], list[FloatArray]]:
    """Weighted residual series and Jacobian blocks ``∂r/∂θ`` (n_i × len(wrt)) at ``values``."""
    evaluation = problem.evaluate(dict(values), list(wrt))
    series = problem_series(problem, channels)
    r, jac = evaluation.residual, evaluation.jacobian
    return [r[s.rows] for s in series], [jac[s.rows] for s in series]


def fit_model(problem: FitProblem, channels: Sequence[str] | None) -> ModelFit:
    """Fit the problem's free parameters (:func:`shockheat.fit.estimate`) on the training blocks
    of the series of ``channels``; the residual over the whole record at the fitted values. The
    estimator's unidentifiable parameters are kept in ``extra`` (its warning is the diagnosis's
    to report, not to raise once per candidate); their intervals are the marginal ones of the
    estimator's covariance where they are only strongly correlated with another parameter (a
    poorly determined parameter, its marginal interval wide accordingly: the covariance keeps
    near-singular directions), and unbounded where that is not finite or where they take part in
    a direction below the Jacobian's numerical rank (:attr:`~shockheat.fit.covariance.Confidence.undetermined`, to which the
    pseudo-inverse gives no variance)."""
    series = problem_series(problem, channels)
    rows = np.zeros(problem.size, dtype=bool)
    for s in series:
        rows[s.rows] = s.train
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnidentifiableWarning)
        result = estimate(cast(FitProblem, RowView(problem, rows)))
    evaluation = problem.evaluate(result.values, ())
    full = evaluation.residual
    ci95 = {n: ci if ci is not None else _marginal(result, n) for n, ci in result.ci95.items()}
    extra = {"unidentifiable": list(result.unidentifiable), "status": result.status, "cost": result.cost,
             "evaluations": list(result.evaluations), "elapsed_s": result.elapsed}  # fmt: skip
    return ModelFit(tuple(problem.effects), tuple(problem.free), dict(evaluation.values), ci95, series,
                    [full[s.rows] for s in series], extra)  # fmt: skip


def _marginal(result: FitResult, name: str) -> tuple[float, float]:
    """``value ± 1.96 sd`` [SI] from the estimator's covariance, unbounded where it is not finite."""
    if name in result.confidence.undetermined:
        return (-np.inf, np.inf)
    index = list(result.problem.free).index(name)
    variance = float(result.confidence.covariance[index, index])
    value = result.values[name]
    if not (np.isfinite(variance) and variance >= 0.0):
        return (-np.inf, np.inf)
    half = Z95 * np.sqrt(variance)
    return (value - half, value + half)
