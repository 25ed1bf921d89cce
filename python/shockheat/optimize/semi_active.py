"""The semi-active bound: the least heat any damping that varies in time within the damper's
physical range gives on the same record and under the same limits.

The semi-active damper is a linear damper whose rebound and compression coefficients are chosen
anew on every control interval, ``F_sh = c_r(t) max(dv, 0) - c_c(t) max(-dv, 0)`` with
``c_r(t), c_c(t) ∈ [c_min, c_max]`` [N·s/m], piecewise constant on intervals of
``control_interval`` [s] (a coarser grid than the RK4 step of the model, ``step``). A passive
damper with constant slopes is one of these controls, so the bound is never worse than the best
passive design of that family (:meth:`SemiActiveBound.passive_design`), which also warm-starts it.

Transcription: multiple shooting. The decisions are the augmented states (model, ISO 2631-1 Wk
filter, quadratures; :class:`~shockheat.optimize.transcription.ShootingTranscription`) at every
interval's end, scaled by their range on the warm start, and the two coefficients per interval;
each interval is ``control_interval / step`` RK4 steps of the model's own rhs, mapped over the
intervals, so the constraint Jacobian and the Lagrangian's Hessian (exact, by CasADi's AD) are
block-sparse and IPOPT solves a sparse system per iteration. The peak-travel limit is checked at
the interval ends.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from .. import Scenario
from ..errors import InputError
from .limits import CONSTRAINT_UNITS, DesignLimits
from .nlp import metrics_from_squares, squared_metrics
from .piecewise import piecewise_variables
from .problem import DamperDesign
from .result import DesignResult


@dataclass(frozen=True)
class SemiActiveResult:
    """The semi-active bound on one drive.

    ``objective`` [W] mean damper heat flux; ``constraints`` the ride metrics (units:
    :data:`~shockheat.optimize.limits.CONSTRAINT_UNITS`; the peak travel at interval ends);
    ``times`` [s] the start of each control interval; ``rebound``, ``compression`` [N·s/m] the
    coefficients on each interval; ``status``, ``converged``, ``iterations``, ``solve_time`` [s]
    of IPOPT; ``passive`` the best passive design of the same family, its warm start.
    """

    objective: float
    constraints: dict[str, float]
    times: np.ndarray
    rebound: np.ndarray
    compression: np.ndarray
    status: str
    converged: bool
    iterations: int
    solve_time: float
    passive: DesignResult


@dataclass(frozen=True)
class SemiActiveBound:
    """The semi-active damping problem on ``scenario``'s drive under ``limits``.

    ``damping_range`` [N·s/m] ``(c_min, c_max)``; ``control_interval`` [s], a whole number of RK4
    ``step`` [s]; ``dv_smooth`` [m/s] the smoothing of the rebound/compression switch (as in
    :class:`DamperDesign`); ``max_iterations``, ``tolerance``: IPOPT's.
    """

    scenario: Scenario
    limits: DesignLimits = field(default_factory=DesignLimits)
    damping_range: tuple[float, float] = (200.0, 20_000.0)
    control_interval: float = 0.01
    step: float = 0.002
    dv_smooth: float = 0.005
    max_iterations: int = 500
    tolerance: float = 1e-8

    def __post_init__(self) -> None:
        lo, hi = self.damping_range
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
            raise InputError(
                f"damping_range must be 0 <= c_min < c_max, got {self.damping_range!r}", key="damping_range"
            )
        ratio = self.control_interval / self.step
        if ratio < 1 or abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise InputError(
                f"control_interval {self.control_interval} s must be a whole number of RK4 steps of {self.step} s",
                key="control_interval",
            )
        n = self.scenario.duration / self.control_interval
        if abs(n - round(n)) > 1e-6 * n:
            raise InputError(
                f"the duration {self.scenario.duration} s must be a whole number of control intervals "
                f"of {self.control_interval} s",
                key="control_interval",
            )

    def passive_design(self) -> DamperDesign:
        """The passive family inside the semi-active one: constant rebound and compression
        coefficients within :attr:`damping_range`, on the same model, step and smoothing."""
        lo, hi = self.damping_range
        base = DamperDesign.piecewise(self.scenario, (), limits=self.limits, step=self.step, dv_smooth=self.dv_smooth)
        variables = tuple(dataclasses.replace(v, lower=lo, upper=hi) for v in piecewise_variables(1))
        return dataclasses.replace(base, variables=variables)

    def solve(self, passive: DesignResult | None = None) -> SemiActiveResult:
        """Solve from the best passive design (``passive``, solved here when not given)."""
        design = self.passive_design()
        passive = passive if passive is not None else design.solve()
        p0, x0 = design.base_point
        shooting = design.transcription(p0, x0)
        names = design.scenario.model().parameter_names
        static_load = (p0[names.index("m1")] + p0[names.index("m2")]) * p0[names.index("g")]
        variables = design.design_variables
        theta_passive = np.array([passive.values[v.name] / v.scale for v in variables])

        sub = round(self.control_interval / self.step)
        m = shooting.n_steps // sub
        n = shooting.x0.size
        interval = shooting.step_function.mapaccum("interval", sub)
        fixed = shooting.constants  # the drive's constants ride along beside the coefficients
        carried = ca.MX.sym("carried", n + len(variables) + fixed.size)
        road = ca.MX.sym("road", 6, sub)
        end = ca.Function("interval_end", [carried, road], [interval(carried, road)[:n, -1]]).map(m)

        # warm start: the passive optimum's trajectory at the interval ends, and its ranges for scaling
        steps = shooting.step_function.mapaccum("rollout", shooting.n_steps)
        rollout = np.asarray(steps(np.concatenate([shooting.x0, theta_passive, fixed]), shooting.road), dtype=float)
        nodes0 = rollout[:n, sub - 1 :: sub]
        scale = np.maximum(np.max(np.abs(np.hstack([shooting.x0[:, None], nodes0])), axis=1), 1e-6)

        xs = ca.MX.sym("xs", n, m)  # scaled states at the interval ends
        th = ca.MX.sym("theta", len(variables), m)  # scaled coefficients per interval
        states = ca.DM(scale) * xs
        starts = ca.horzcat(ca.DM(shooting.x0), states[:, :-1])
        ends = end(ca.vertcat(starts, th, ca.repmat(ca.DM(fixed), 1, m)), ca.DM(shooting.road))
        gaps = (ends - states) / ca.DM(scale)
        squares = squared_metrics(shooting.metrics_of(states), static_load)
        limits = self.limits.active()
        g = ca.vertcat(ca.vec(gaps), *[ca.vec(squares[k]) / limits[k] ** 2 - 1 for k in limits])
        heat_scale = max(abs(passive.objective), 1e-3)
        w = ca.vertcat(ca.vec(xs), ca.vec(th))
        solver = ca.nlpsol(
            "semi_active", "ipopt", {"x": w, "f": squares["heat"] / heat_scale, "g": g},
            {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
             "ipopt.max_iter": self.max_iterations, "ipopt.tol": self.tolerance},
        )  # fmt: skip
        lo = np.array([self.damping_range[0] / v.scale for v in variables])
        hi = np.array([self.damping_range[1] / v.scale for v in variables])
        n_gaps = n * m
        lbg = np.concatenate([np.zeros(n_gaps), np.full(g.numel() - n_gaps, -np.inf)])
        ubg = np.zeros(g.numel())
        w0 = np.concatenate([(nodes0 / scale[:, None]).ravel(order="F"), np.tile(theta_passive, m)])
        lbw = np.concatenate([np.full(n * m, -np.inf), np.tile(lo, m)])
        ubw = np.concatenate([np.full(n * m, np.inf), np.tile(hi, m)])
        began = time.perf_counter()
        sol = solver(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        elapsed = time.perf_counter() - began
        stats: dict[str, Any] = solver.stats()
        w_opt = np.asarray(sol["x"], dtype=float).ravel()
        evaluate = ca.Function("values", [w], [ca.mmax(e) for e in squares.values()])
        values = metrics_from_squares(dict(zip(("heat", *CONSTRAINT_UNITS), (float(v) for v in evaluate(w_opt)))))
        coefficients = w_opt[n * m :].reshape(m, len(variables)).T * np.array([v.scale for v in variables])[:, None]
        return SemiActiveResult(
            objective=values["heat"],
            constraints={k: values[k] for k in CONSTRAINT_UNITS},
            times=np.arange(m) * self.control_interval,
            rebound=coefficients[0],
            compression=coefficients[1],
            status=str(stats["return_status"]),
            converged=bool(stats["success"]),
            iterations=int(stats["iter_count"]),
            solve_time=elapsed,
            passive=passive,
        )
