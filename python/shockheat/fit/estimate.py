"""The estimator: weighted nonlinear least squares over a :class:`~shockheat.fit.FitProblem`.

>>> from shockheat.fit import FitProblem, estimate
>>> result = estimate(FitProblem(["drive.csv"], free=["c1", "k_rebound"]))   # doctest: +SKIP
>>> result.to_dict()["parameters"]["c1"]          # {"value": .., "ci95": [lo, hi], "start": ..}

``scipy.optimize.least_squares`` with the trust-region reflective method inside the parameters'
physical bounds (their declared ``lower``/``upper``, :mod:`shockheat.parameters.resolution`),
each parameter scaled by its start value (``x_scale``: a relative step means the same for a mass
in kg and a stiffness in N/m), the Jacobian from the problem's forward sensitivities. Every
residual evaluation is one model run per file without sensitivities, every Jacobian one with.
The confidence, correlations and identifiability are those of :mod:`shockheat.fit.covariance`;
the fit metrics per channel are ``compare``'s (:func:`shockheat.compare.metrics.channel_metrics`)
over every file's compared samples, before (the start values) and after.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from ..compare.experiment import FloatArray
from ..compare.metrics import channel_metrics
from .covariance import CORRELATION_LIMIT, RELATIVE_SINGULAR_VALUE, Confidence, confidence
from .noise import REWEIGHT_CHANGE
from .problem import Evaluation, FitProblem

__all__ = ["FitResult", "UnidentifiableWarning", "estimate"]

#: Cost decrease [-] of a step below which the solver stops: a fiftieth of the 0.5 by which the
#: cost rises one standard deviation from the optimum (along unidentifiable directions the solver
#: would otherwise crawl on for many Jacobians).
COST_TOLERANCE = 0.01
#: ``progress(evaluations, cost)``: model evaluations so far and the best cost [-] so far.
FitProgress = Callable[[int, float], None]


class UnidentifiableWarning(UserWarning):
    """Some free parameters are not determined by the data (named in the message)."""


@dataclass
class FitResult:
    """The outcome of :func:`estimate`.

    ``values`` and ``start`` [SI] by name; ``ci95`` the 95 % intervals [SI] (``None`` for an
    unidentifiable parameter); ``confidence`` the covariances and identifiability; ``nrmse_before``
    and ``nrmse_after`` by channel (every file's compared samples together) and ``file_nrmse`` by
    file and channel (before, after); ``cost`` [-] half the sum of squared weighted residuals at
    start and end; ``status`` scipy's message, ``success``, ``evaluations`` (residual, Jacobian),
    ``elapsed`` [s]; ``start_evaluation`` and ``final`` the problem's evaluations (predictions for
    overlays).
    """

    problem: FitProblem
    values: dict[str, float]
    start: dict[str, float]
    ci95: dict[str, tuple[float, float] | None]
    confidence: Confidence
    nrmse_before: dict[str, float]
    nrmse_after: dict[str, float]
    file_nrmse: list[dict[str, tuple[float, float]]]
    cost_start: float
    cost: float
    status: str
    success: bool
    evaluations: tuple[int, int]
    elapsed: float
    start_evaluation: Evaluation = field(repr=False)
    final: Evaluation = field(repr=False)

    @property
    def unidentifiable(self) -> tuple[str, ...]:
        return self.confidence.unidentifiable

    def to_dict(self) -> dict[str, Any]:
        """Every number, JSON-ready, SI, names as the model's own: ``parameters`` {NAME: {value,
        ci95 [lo, hi] or null, start, unit}}, ``nrmse_before``/``nrmse_after`` {CHANNEL: ..},
        ``correlation`` {NAME: {NAME: ..}}, ``unidentifiable`` [NAMES], then cost, iterations,
        status, the identifiability test, and per file the settling window, sigma_dz and the
        noise levels with their source."""
        c, names = self.confidence, self.problem.free
        units = {n: self.problem.parameters[n].unit for n in names}
        return {
            "parameters": {
                n: {"value": self.values[n], "ci95": _interval(self.ci95[n]),
                    "start": self.start[n], "unit": units[n]}
                for n in names
            },
            "nrmse_before": dict(self.nrmse_before),
            "nrmse_after": dict(self.nrmse_after),
            "correlation": {a: {b: float(c.correlation[i, j]) for j, b in enumerate(names)}
                            for i, a in enumerate(names)},
            "unidentifiable": list(self.unidentifiable),
            "cost": {"start": self.cost_start, "final": self.cost},
            "residual_variance": c.residual_variance,
            "status": {"success": self.success, "message": self.status, "residual_evaluations": self.evaluations[0],
                       "jacobian_evaluations": self.evaluations[1], "elapsed_s": self.elapsed},
            "method": {
                "estimator": "scipy.optimize.least_squares, trust-region reflective, bounds = the parameters' "
                "physical ranges, x_scale = |start|, Jacobian from the core's forward sensitivities",
                "intervals": "value +- 1.96 sd, sd the larger of Fisher (s^2 (J^T J)^-1) and the Newey-West "
                "Bartlett-kernel HAC sandwich over each file's score series (Andrews' AR(1) bandwidth)",
                "unidentifiable": f"relative singular value of the |value|-scaled Jacobian < {RELATIVE_SINGULAR_VALUE:g} "
                f"or |correlation| > {CORRELATION_LIMIT:g}",
                "relative_singular_values": [float(v) for v in c.singular_values],
                "hac_bandwidths_samples": list(c.bandwidths),
            },
            "bounds": {n: list(self.problem.bounds[n]) for n in names},
            "files": [
                {**f.as_dict(), "nrmse": {ch: {"before": b, "after": a} for ch, (b, a) in self.file_nrmse[i].items()}}
                for i, f in enumerate(self.problem.files)
            ],
        }  # fmt: skip


def _interval(ci: tuple[float, float] | None) -> list[float] | None:
    return None if ci is None else [ci[0], ci[1]]


def _scale(problem: FitProblem) -> FloatArray:
    """Magnitude [unit] of each free parameter: |start|, else |default|, else its bound range's, else 1."""
    out = []
    for name in problem.free:
        q = problem.parameters[name]
        candidates = [abs(problem.start[name]), abs(q.default)]
        if math.isfinite(q.upper - q.lower):
            candidates.append(0.1 * (q.upper - q.lower))
        out.append(next((v for v in candidates if v > 0), 1.0))
    return np.array(out)


def _nrmse(problem: FitProblem, ev: Evaluation) -> tuple[dict[str, float], list[dict[str, float]]]:
    """NRMSE per channel over every file together, and per file."""
    measured: dict[str, list[FloatArray]] = {}
    modelled: dict[str, list[FloatArray]] = {}
    per_file = []
    for f, p in zip(problem.files, ev.predictions):
        mine = {}
        for c in f.channels:
            y, yhat = f.measured(c), np.asarray(p.channels[c][f.keep], dtype=float)
            measured.setdefault(c, []).append(y)
            modelled.setdefault(c, []).append(yhat)
            mine[c] = channel_metrics(y, yhat).nrmse
        per_file.append(mine)
    stacked = {c: channel_metrics(np.concatenate(measured[c]), np.concatenate(modelled[c])).nrmse for c in measured}
    return stacked, per_file


def _solve(
    problem: FitProblem,
    start: dict[str, float],
    max_evaluations: int,
    progress: FitProgress | None,
    cost_tolerance: float,
    step_tolerance: float,
    counts: list[int],
) -> Any:
    """One ``least_squares`` solve of ``problem`` from ``start``; ``counts`` (residual, Jacobian)
    evaluations, added to."""
    names = problem.free
    x0 = np.array([start[n] for n in names])
    lower = np.array([problem.bounds[n][0] for n in names])
    upper = np.array([problem.bounds[n][1] for n in names])
    best = [math.inf]

    def residual(theta: FloatArray) -> FloatArray:
        ev = problem.evaluate(problem.values(theta), wrt=())
        counts[0] += 1
        best[0] = min(best[0], ev.cost)
        if progress is not None:
            progress(counts[0], best[0])
        return ev.residual

    def jacobian(theta: FloatArray) -> FloatArray:
        counts[1] += 1
        ev = problem.evaluate(problem.values(theta), wrt=names)
        assert ev.jacobian is not None
        return ev.jacobian

    return least_squares(
        residual, x0, jac=jacobian, bounds=(lower, upper), method="trf", x_scale=_scale(problem),
        max_nfev=max_evaluations, ftol=cost_tolerance / max(0.5 * problem.size, 1.0), xtol=step_tolerance,
        gtol=1e-10,
    )  # fmt: skip


def estimate(
    problem: FitProblem,
    *,
    max_evaluations: int = 100,
    progress: FitProgress | None = None,
    cost_tolerance: float = COST_TOLERANCE,
    step_tolerance: float = 1e-6,
) -> FitResult:
    """Fit ``problem``'s free parameters; at most ``max_evaluations`` residual evaluations;
    ``progress(evaluations, best cost)`` after each evaluation. Warns
    (:class:`UnidentifiableWarning`) naming unidentifiable parameters.

    Stopping: when a step lowers the cost by less than ``cost_tolerance`` [-] (absolute, in units
    of half the weighted sum of squares; a parameter one standard deviation from the optimum
    raises the cost by 0.5), or moves the scaled parameters by less than ``step_tolerance``
    relatively (scipy's ``ftol`` is set to ``cost_tolerance`` over the expected cost at the
    optimum, n/2, and ``xtol`` to ``step_tolerance``). The estimated noise levels are estimated
    again at that optimum and, where one moved by more than 10 %, the fit is solved again from
    there with the new weights (:mod:`shockheat.fit.noise`); the result is on the final weights."""
    started = time.perf_counter()
    names = problem.free
    counts = [0, 0]
    solution = _solve(problem, problem.start, max_evaluations, progress, cost_tolerance, step_tolerance, counts)
    first = problem.evaluate(problem.values(solution.x), wrt=())
    again = problem.reweighted(first)
    moved = [
        abs(a.sigma / b.sigma - 1.0) for f, g in zip(again.files, problem.files)
        for a, b in zip(f.noise.values(), g.noise.values())
    ]  # fmt: skip
    if max(moved) > REWEIGHT_CHANGE:
        problem = again
        left = max(1, max_evaluations - counts[0])
        solution = _solve(problem, problem.values(solution.x), left, progress, cost_tolerance, step_tolerance, counts)
    start_evaluation = problem.evaluate(problem.start, wrt=())
    values = problem.values(solution.x)
    final = problem.evaluate(values, wrt=names)
    assert final.jacobian is not None
    files = [[problem.channel_slices(i)[c] for c in f.channels] for i, f in enumerate(problem.files)]
    conf = confidence(
        names, final.jacobian, final.residual, files, np.maximum(np.abs(solution.x), _scale(problem) * 1e-6)
    )
    ci95: dict[str, tuple[float, float] | None] = {}
    for i, n in enumerate(names):
        h = conf.half_width[i]
        ci95[n] = None if not np.isfinite(h) else (values[n] - float(h), values[n] + float(h))
    before, before_files = _nrmse(problem, start_evaluation)
    after, after_files = _nrmse(problem, final)
    file_nrmse = [{c: (b[c], a[c]) for c in b} for b, a in zip(before_files, after_files)]
    if conf.unidentifiable:
        warnings.warn(
            f"unidentifiable from these data: {', '.join(conf.unidentifiable)} (a near-singular Fisher information "
            f"or |correlation| > {CORRELATION_LIMIT:g}); fix some of them (--set) or add data that excite them",
            UnidentifiableWarning,
            stacklevel=2,
        )
    return FitResult(
        problem=problem, values=values, start=dict(problem.start), ci95=ci95, confidence=conf,
        nrmse_before=before, nrmse_after=after, file_nrmse=file_nrmse, cost_start=start_evaluation.cost,
        cost=final.cost, status=str(solution.message), success=bool(solution.success),
        evaluations=(counts[0], counts[1]), elapsed=time.perf_counter() - started,
        start_evaluation=start_evaluation, final=final,
    )  # fmt: skip
