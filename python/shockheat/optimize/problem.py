"""Damper design for least heat: an NLP over a few damper coefficients, solved by IPOPT.

Minimise the mean damper heat flux ``Psr = A(T)/T`` (eqs. 7-9 of M. Demić, Đ. Diligenski,
M. Milovanović, Journal of Applied Engineering Science, Vol. 11, No. 1, article 246) over the
drive of a :class:`~shockheat.Scenario`, subject to limits on the ISO 2631-1 weighted RMS body
acceleration, the RMS dynamic tyre load and the suspension travel (:class:`DesignLimits`).

Transcription: single shooting (:class:`~shockheat.optimize.transcription.ShootingTranscription`),
decision variables scaled to O(1), objective scaled by the warm start's heat, mean-square
constraints scaled by their limits squared, the exact Hessian of the Lagrangian by second-order
forward sensitivities of the rollout (:mod:`.lagrangian_hessian`) for a few decisions, IPOPT's limited-memory update for more (:data:`~.solver_options.EXACT_HESSIAN_DECISIONS`;
``benchmarks/bench_optimize.py``). The record (initial state, road, ``sigma_dz``), the heat scale
and the limits are parameters of the NLP, so its compiled functions serve every drive of one
length, vehicle and set of decisions (:mod:`.compiled_nlp`). On an earlier prototype,
full-horizon multiple shooting (1024 intervals x 4 states) ran 500 iterations in 560 s without
converging.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from .. import Scenario, simulate
from ..errors import InputError
from ..model import QuarterCar
from ..model.elements import DemicBelingardiDamper, PiecewiseLinearDamper
from . import compiled_nlp
from .lagrangian_hessian import HESSIAN_TAG, lagrangian_hessian
from .limits import CONSTRAINT_UNITS, DesignLimits
from .nlp import LocalSolution, Nlp, design_problem, least_problem, metric_values, squared_metrics
from .piecewise import DEFAULT_KNOTS, fit_piecewise, piecewise_variables, piecewise_vehicle
from .result import DesignResult, InfeasibleDesignError, describe_point
from .solver_options import HESSIANS, JIT_STEPS, hessian_method, ipopt_options
from .transcription import Metrics, ShootingTranscription, check_rk4_step
from .variables import DesignVariable, design_variables, grid_points

#: Relative violation of a limit above which a solver's point counts as infeasible.
FEASIBILITY_TOLERANCE = 1e-6
#: Starts of the search for the least value of a limit that cannot be met.
LEAST_STARTS = 3
#: Model parameters that the warm start's run sets for each drive (``sigma_dz`` as iterated).
DRIVE_PARAMETERS = ("sigma_dz",)


@dataclass(frozen=True)
class DamperDesign:
    """A damper design problem on one drive.

    ``scenario``: the drive (vehicle, speed, road, duration) and the warm start (the vehicle's
    damper); ``variables``: names from :data:`~shockheat.optimize.variables.STANDARD_VARIABLES`
    or :class:`DesignVariable` objects; ``limits``: :class:`DesignLimits`; ``step`` [s]: the
    RK4 step of the optimiser's model; ``dv_smooth`` [m/s]: the velocity over which the
    rebound/compression switch (and, for a piecewise-linear damper, each knot) is smoothed inside
    the problem; ``max_iterations``, ``tolerance``: IPOPT's ``max_iter`` and ``tol`` (on the scaled
    problem); ``grid_points``: points per variable group of the coarse grid that seeds a second
    start (see :meth:`solve`); ``hessian``: ``"exact"`` (forward sensitivities of the rollout),
    ``"limited-memory"`` (IPOPT's quasi-Newton update) or ``"auto"`` (exact up to
    :data:`~.solver_options.EXACT_HESSIAN_DECISIONS` decisions); ``jit``: compile the NLP's functions to C (None:
    from :data:`~.solver_options.JIT_STEPS` RK4 steps on), once per problem shape into the cache of
    :mod:`~shockheat.optimize.compiled_nlp`. :meth:`piecewise` designs the slopes of a piecewise-linear
    characteristic instead of the coefficients of eq. 3.
    """

    scenario: Scenario
    variables: tuple[str | DesignVariable, ...] = ("k_rebound", "k_compression")
    limits: DesignLimits = field(default_factory=DesignLimits)
    step: float = 0.002
    dv_smooth: float = 0.005
    max_iterations: int = 200
    tolerance: float = 1e-8
    grid_points: int = 5
    hessian: str = "auto"
    jit: bool | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "variables", design_variables(tuple(self.variables)))
        for name in ("step", "dv_smooth", "tolerance"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not (math.isfinite(value) and value > 0)
            ):
                raise InputError(f"{name} must be a number > 0, got {value!r}", key=name)
        if self.hessian not in HESSIANS:
            raise InputError(f"hessian must be one of {HESSIANS}, got {self.hessian!r}", key="hessian")
        if isinstance(self.grid_points, bool) or not isinstance(self.grid_points, int) or self.grid_points < 2:
            raise InputError(f"grid_points must be an integer >= 2, got {self.grid_points!r}", key="grid_points")
        n = self.scenario.duration / self.step
        if abs(n - round(n)) > 1e-6 * n:
            raise InputError(
                f"the duration {self.scenario.duration} s must be a whole number of RK4 steps of {self.step} s",
                key="step",
            )
        check_rk4_step(self.step, self.scenario.parameter_set().model_values(), self.design_variables)
        values = self.scenario.parameter_set().model_values()
        names = self.scenario.model().parameter_names
        unknown = [v.name for v in self.design_variables if v.name not in names]
        if unknown:
            raise InputError(
                f"design variables {unknown} are no parameters of the vehicle's model; it has {names}", key=unknown[0]
            )
        if "k5" in values and values["k5"] - abs(values["k6"]) <= 0:
            raise InputError(
                f"the damper's position factor k5 + k6*tanh(...) of {self.scenario.parameter_set().name!r} is not "
                f"positive (k5 = {values['k5']:g}, k6 = {values['k6']:g}): positive slopes would not dissipate",
                key="k5",
            )
        if self.scenario.effects:
            raise InputError(
                "damper design is built for the base model; the scenario's effects "
                f"{[str(e) for e in self.scenario.effects]} are not supported",
                key="effects",
            )

    @classmethod
    def piecewise(cls, scenario: Scenario, knots_m_s: Sequence[float] = DEFAULT_KNOTS, **options: Any) -> DamperDesign:
        """Design every slope of a piecewise-linear characteristic over ``knots_m_s`` [m/s],
        warm-started from the fit of the scenario's vehicle damper (:func:`fit_piecewise`);
        ``options``: the other fields (``limits``, ``step``, ...)."""
        vehicle = scenario.parameter_set()
        table = fit_piecewise(vehicle, knots_m_s)
        drive = dataclasses.replace(scenario, vehicle=piecewise_vehicle(vehicle.at_mileage(0.0), table))
        return cls(drive, variables=piecewise_variables(len(table.knots_m_s) + 1), **options)

    def optimiser_model(self) -> QuarterCar:
        """The scenario's model with a piecewise-linear damper's knots smoothed over
        :attr:`dv_smooth` (the same element and parameters; eq. 3 is blended in the transcription)."""
        model = self.scenario.model()
        if isinstance(model.damper, PiecewiseLinearDamper):
            smooth = PiecewiseLinearDamper(model.damper.knots, smoothing=self.dv_smooth)
            return QuarterCar(model.tyre_reference, effects=model.effects, damper=smooth, tyre=model.tyre)
        return model

    @property
    def design_variables(self) -> tuple[DesignVariable, ...]:
        """The resolved decision variables."""
        return self.variables  # type: ignore[return-value]

    # ------------------------------------------------------------------ setup
    def transcription(self, p0: np.ndarray, x0: np.ndarray) -> ShootingTranscription:
        """The optimiser's model of the drive about the base parameters ``p0`` (model order, SI)
        from the initial state ``x0`` [SI] (the damper's slopes do not move the rest point)."""
        model = self.optimiser_model()
        names = self.scenario.model().parameter_names
        table = dataclasses.replace(self.scenario, road_step=self.step / 2).road_table()
        n = round(self.scenario.duration / self.step)
        zr, zr_dot = table.zr[: 2 * n + 1], table.zr_dot[: 2 * n + 1]
        return ShootingTranscription(
            model, x0, zr, zr_dot, self.step, self.dv_smooth,
            lambda theta, drive: self.parameter_expression(theta, p0, drive), len(self.design_variables),
            constants=np.array([p0[names.index(name)] for name in self.drive_parameters()]),
            blend_switch=isinstance(model.damper, DemicBelingardiDamper),
        )  # fmt: skip

    def drive_parameters(self) -> tuple[str, ...]:
        """The model parameters the warm start's run sets for the drive (:data:`DRIVE_PARAMETERS`
        the model has): inputs of the NLP, so that one compiled NLP serves every record."""
        names = self.scenario.model().parameter_names
        return tuple(n for n in DRIVE_PARAMETERS if n in names)

    def parameter_expression(self, theta: ca.SX, p0: np.ndarray, drive: ca.SX | None = None) -> ca.SX:
        """The model's parameter vector with the decisions ``theta`` (scaled) put in, and the
        :meth:`drive_parameters` from ``drive`` (their values in ``p0`` when ``None``)."""
        names = self.scenario.model().parameter_names
        v_scale = float(p0[names.index("v_scale")]) if "v_scale" in names else 1.0
        entries: list[Any] = [float(v) for v in p0]
        if drive is not None:
            for i, name in enumerate(self.drive_parameters()):
                entries[names.index(name)] = drive[i]
        for i, var in enumerate(self.design_variables):
            entries[names.index(var.name)] = var.to_model(1.0, v_scale) * var.scale * theta[i]
        p: ca.SX = ca.vertcat(*entries)
        return p

    # ------------------------------------------------------------------ the NLP
    @cached_property
    def base_point(self) -> tuple[np.ndarray, np.ndarray]:
        """The model's parameter vector ``p0`` [SI] (``sigma_dz`` as iterated) and the initial
        state ``x0`` [SI] of the warm start's run on the core (at rest on the road where the
        drive starts)."""
        warm = simulate(dataclasses.replace(self.scenario, output_step=self.step))
        p0 = np.array([warm.parameters[n] for n in self.scenario.model().parameter_names], dtype=float)
        x0 = np.array([warm[q.name][0] for q in self.scenario.model().states], dtype=float)
        return p0, x0

    @cached_property
    def _shooting(self) -> ShootingTranscription:  # the optimiser's model of the drive
        return self.transcription(*self.base_point)

    def _squares_of(self, metrics: Metrics) -> dict[str, ca.MX]:
        """The squared metrics (:func:`~.nlp.squared_metrics`) with the vehicle's static tyre load."""
        p0, names = self.base_point[0], self.scenario.model().parameter_names
        return squared_metrics(metrics, (p0[names.index("m1")] + p0[names.index("m2")]) * p0[names.index("g")])

    @cached_property
    def _nlp(self) -> Nlp:
        """The NLP's pieces, built once: the warm start's simulation fixes ``sigma_dz`` and the
        initial state."""
        p0 = self.base_point[0]
        names = self.scenario.model().parameter_names
        v_scale = float(p0[names.index("v_scale")]) if "v_scale" in names else 1.0
        variables = self.design_variables
        theta = ca.MX.sym("theta", len(variables))
        shooting = self._shooting
        start = ca.MX.sym("x0", shooting.x0.size)
        constants = ca.MX.sym("constants", shooting.constants.size)
        road = ca.MX.sym("road", *shooting.road.shape)
        squares = self._squares_of(shooting.metrics(theta, start, road, constants))
        record = ca.vertcat(start, constants, ca.vec(road))
        return Nlp(
            theta=theta,
            theta0=np.array([var.to_si(p0[names.index(var.name)], v_scale) / var.scale for var in variables]),
            lower=np.array([var.lower / var.scale for var in variables]),
            upper=np.array([var.upper / var.scale for var in variables]),
            record=record,
            record_values=np.concatenate([shooting.x0, shooting.constants, shooting.road.ravel(order="F")]),
            squares=squares,
            evaluate=ca.Function("evaluate", [theta, record], [ca.mmax(e) for e in squares.values()]),
        )

    def evaluate(self, values: Mapping[str, float]) -> dict[str, float]:
        """Heat [W] and ride metrics (units: :data:`CONSTRAINT_UNITS`) of the optimiser's model
        for the design variables ``values`` [SI] (RK4 step :attr:`step`, smoothed switch)."""
        missing = [v.name for v in self.design_variables if v.name not in values]
        if missing:
            raise InputError(f"no values for the design variables {missing}", key=missing[0])
        theta = np.array([values[v.name] / v.scale for v in self.design_variables])
        return self._values(theta)

    def _values(self, theta: np.ndarray) -> dict[str, float]:
        """Heat [W] and ride metrics of the optimiser's model at the scaled decisions ``theta``."""
        return metric_values(self._evaluate(), theta, self._nlp.record_values)

    def _evaluate(self) -> ca.Function:
        """:attr:`Nlp.evaluate`, compiled beside the solver when the NLP is (:meth:`_compile_c`)."""
        return self._design_nlp.functions["evaluate"] if self._compile_c() else self._nlp.evaluate

    # ------------------------------------------------------------------ solving
    def solve(self) -> DesignResult:
        """Solve the design problem; see :class:`DesignResult`.

        The heat is not convex in the slopes (it falls both towards an open and towards a
        locked valve), so IPOPT starts from the vehicle's damper and, where a coarse grid of
        :attr:`grid_points` per variable (log-spaced over the bounds) holds a feasible point with
        less heat than that first optimum, once more from that point; the better optimum wins.

        Raises :class:`~shockheat.optimize.result.InfeasibleDesignError` when no damper within the
        bounds meets the limits, naming the binding limit and the best value reachable.
        """
        nlp = self._nlp
        initial = self._values(nlp.theta0)
        start = np.clip(nlp.theta0, nlp.lower, nlp.upper)
        grid = [(start, self._values(start)), *self._grid()]  # the warm start is a candidate too
        if not any(self._worst_violation(values) is None for _, values in grid):
            self._check_reachable(grid)
        best = self._local_solve(start, initial["heat"])
        feasible = [(theta, v) for theta, v in grid if self._worst_violation(v) is None]
        if feasible:
            theta, values = min(feasible, key=lambda item: item[1]["heat"])
            if values["heat"] < best.values["heat"] or self._worst_violation(best.values) is not None:
                second = self._local_solve(theta, initial["heat"])
                best = min(
                    (best, second), key=lambda s: (self._worst_violation(s.values) is not None, s.values["heat"])
                )
        violated = self._worst_violation(best.values)
        if violated is not None:
            self._raise_infeasible(violated, best.theta)
        variables = self.design_variables
        return DesignResult(
            variables=variables,
            values={var.name: float(best.theta[i] * var.scale) for i, var in enumerate(variables)},
            objective=best.values["heat"],
            constraints={k: best.values[k] for k in CONSTRAINT_UNITS},
            limits=self.limits,
            initial_values={var.name: float(nlp.theta0[i] * var.scale) for i, var in enumerate(variables)},
            initial_objective=initial["heat"],
            initial_constraints={k: initial[k] for k in CONSTRAINT_UNITS},
            status=best.status,
            converged=best.converged,
            iterations=best.iterations,
            solve_time=best.solve_time,
            base=self.scenario.parameter_set().at_mileage(0.0),
            mileage_km=self.scenario.mileage_km,
            step=self.step,
            dv_smooth=self.dv_smooth,
        )

    @cached_property
    def _design_nlp(self) -> compiled_nlp.CompiledNlp:
        """IPOPT's solver of the design NLP (and :attr:`Nlp.evaluate` beside it). Its parameters:
        the heat scale [W] (the warm start's heat), the inverse squares of the active limits,
        the record (:attr:`Nlp.record`)."""
        limits = tuple(self.limits.active())
        return self._solver("damper_design", lambda nlp: design_problem(nlp, limits), (self._nlp.evaluate,))

    def _solver(
        self, name: str, build: Callable[[Nlp], Mapping[str, ca.MX]], functions: tuple[ca.Function, ...] = ()
    ) -> compiled_nlp.CompiledNlp:
        """IPOPT's solver of the NLP ``build(nlp)``, compiled when :meth:`_compile_c`; the exact
        Hessian, where it is used, by forward sensitivities (:mod:`.lagrangian_hessian`: a third
        of the time of CasADi's AD through the rollout, a fifth of the time to build)."""
        exact = self.hessian_method() == "exact"
        squares_of = lambda states: self._squares_of(self._shooting.metrics_of(states))  # noqa: E731
        forward = lambda: lagrangian_hessian(self._nlp, self._shooting, squares_of, build)  # noqa: E731
        hessian = compiled_nlp.LazyHessian(forward, HESSIAN_TAG) if exact else None
        options = ipopt_options(self.max_iterations, self.tolerance, exact)
        return compiled_nlp.solver(name, build(self._nlp), options, functions, self._compile_c(), hessian)

    def _local_solve(self, start: np.ndarray, heat0: float) -> LocalSolution:
        nlp = self._nlp
        solver = self._design_nlp.solver
        inverse_squares = [limit**-2 for limit in self.limits.active().values()]
        parameters = np.concatenate([[max(abs(heat0), 1e-3)], inverse_squares, nlp.record_values])
        began = time.perf_counter()
        sol = solver(x0=start, p=parameters, lbx=nlp.lower, ubx=nlp.upper, ubg=0)
        elapsed = time.perf_counter() - began
        stats = solver.stats()
        # onto the bounds: IPOPT relaxes them by 1e-8 (a slope bound at 0 comes back as -1e-5 N*s/m)
        theta = np.clip(np.asarray(sol["x"], dtype=float).ravel(), nlp.lower, nlp.upper)
        return LocalSolution(
            theta, self._values(theta), str(stats["return_status"]), bool(stats["success"]),
            int(stats["iter_count"]), elapsed,
        )  # fmt: skip

    def _grid(self) -> list[tuple[np.ndarray, dict[str, float]]]:
        """Every point of a log-spaced grid over the bounds and its metrics; the variables of one
        group share the grid's value (from a zero lower bound, the grid starts at 1 % of the upper)."""
        scales = np.array([[v.scale] for v in self.design_variables])
        return [
            (theta, self._values(theta)) for theta in (grid_points(self.design_variables, self.grid_points) / scales).T
        ]

    def _check_reachable(self, grid: list[tuple[np.ndarray, dict[str, float]]]) -> None:
        """No grid point is feasible: for the limit the grid misses most, find its least value."""
        limits = self.limits.active()
        key = max(limits, key=lambda k: min(v[k] for _, v in grid) / limits[k])
        best, at = self._least(key, grid)
        if best > limits[key] * (1 + FEASIBILITY_TOLERANCE):
            raise InfeasibleDesignError.unreachable(key, limits[key], best, self.design_variables, at)

    def hessian_method(self) -> str:
        """The Hessian IPOPT uses: ``"exact"`` or ``"limited-memory"`` (:attr:`hessian` resolved)."""
        return hessian_method(self.hessian, len(self.design_variables))

    def _compile_c(self) -> bool:
        """Whether the NLP's functions are compiled to C: :attr:`jit`, or by the record's length."""
        return bool(self.jit) if self.jit is not None else round(self.scenario.duration / self.step) >= JIT_STEPS

    def _worst_violation(self, values: dict[str, float]) -> str | None:
        """The limit exceeded most (relatively), if any is exceeded beyond the tolerance."""
        worst, name = FEASIBILITY_TOLERANCE, None
        for key, limit in self.limits.active().items():
            excess = values[key] / limit - 1.0
            if excess > worst:
                worst, name = excess, key
        return name

    def _least(self, key: str, grid: list[tuple[np.ndarray, dict[str, float]]]) -> tuple[float, np.ndarray]:
        """Least value of the metric ``key`` (its unit) within the bounds alone, and where.

        The metric is not convex in the slopes either: IPOPT starts from the :data:`LEAST_STARTS`
        grid points where it is least, and the best of those local minima is taken.
        """
        nlp = self._nlp
        limit = self.limits.active()[key]
        solver = self._solver("least_" + key, lambda n: least_problem(n, key)).solver
        lbx, ubx = np.append(nlp.lower, 0.0), np.append(nlp.upper, np.inf)
        parameters = np.concatenate([[limit**-2], nlp.record_values])
        best, where = math.inf, nlp.theta0
        for theta, values in sorted(grid, key=lambda item: item[1][key])[:LEAST_STARTS]:
            x0 = np.append(theta, (values[key] / limit) ** 2)  # the level: where the start is
            x = np.asarray(solver(x0=x0, p=parameters, lbx=lbx, ubx=ubx, ubg=0)["x"], dtype=float).ravel()
            value = self._values(x[:-1])[key]
            if value < best:
                best, where = value, x[:-1]
        return best, where

    def _raise_infeasible(self, key: str, start: np.ndarray) -> None:
        """The solver ended outside ``key``'s limit: say whether the limit is reachable at all."""
        best, at = self._least(key, [(start, self._values(start)), *self._grid()])
        limit, unit = self.limits.active()[key], CONSTRAINT_UNITS[key]
        if best > limit * (1 + FEASIBILITY_TOLERANCE):
            raise InfeasibleDesignError.unreachable(key, limit, best, self.design_variables, at)
        others = ", ".join(k for k in self.limits.active() if k != key)
        where = describe_point(self.design_variables, at)
        message = f"{key} <= {limit:.4g} {unit} is reachable alone (best {best:.4g} {unit} at {where})"
        raise InfeasibleDesignError(
            f"the limits cannot be met together: {message} but not together with {others}", key=key, best=best
        )
