"""Damper design for least heat: an NLP over a few damper coefficients, solved by IPOPT.

Minimise the mean damper heat flux ``Psr = A(T)/T`` (eqs. 7-9 of M. Demić, Đ. Diligenski,
M. Milovanović, Journal of Applied Engineering Science, Vol. 11, No. 1, article 246) over the
drive of a :class:`~shockheat.Scenario`, subject to limits on the ISO 2631-1 weighted RMS body
acceleration, the RMS dynamic tyre load and the suspension travel (:class:`DesignLimits`).

Transcription: single shooting of the augmented model by RK4
(:class:`~shockheat.optimize.transcription.AugmentedModel`), decision variables scaled to O(1),
objective scaled by the warm start's heat, mean-square constraints scaled by their limits
squared, the exact Hessian of the Lagrangian by second-order forward sensitivities of the rollout
for a few decisions, IPOPT's limited-memory update for more
(:data:`~.solver_options.EXACT_HESSIAN_DECISIONS`; ``benchmarks/bench_optimize.py``). What
evaluates the NLP is an engine (:mod:`.engines`): by default the core's rollout of the design
kernel (:mod:`.design_kernel`), compiled once per model structure (built into the extension for
the paper's vehicles), so that no problem compiles code of its own; or the NLP as CasADi
expressions, compiled per problem shape (:mod:`.compiled_nlp`). On an earlier prototype,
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
from . import compiled_nlp, engines
from .infeasibility import check_reachable, raise_infeasible, worst_violation
from .limits import CONSTRAINT_UNITS, DesignLimits
from .nlp import LocalSolution, Nlp, design_problem, metric_values, squared_metrics
from .piecewise import DEFAULT_KNOTS, fit_piecewise, piecewise_variables, piecewise_vehicle
from .result import DesignResult
from .solver_options import ENGINES, HESSIANS, hessian_method
from .transcription import AugmentedModel, Metrics, ShootingTranscription, check_rk4_step
from .variables import DesignVariable, design_variables, grid_points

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
    :data:`~.solver_options.EXACT_HESSIAN_DECISIONS` decisions); ``engine``: ``"kernel"`` (the
    core rolls out the design kernel, compiled once per model structure: :mod:`.design_kernel`;
    a new problem compiles nothing) or ``"casadi"`` (the NLP as CasADi expressions through the
    whole rollout; where the kernel cannot be compiled, or an exact Hessian is asked for more
    than :data:`~.design_kernel.SECOND_ORDER_DIRECTIONS` decisions, the kernel engine runs this
    one, the first with a :class:`~.compiled_nlp.CompilationWarning`); ``jit``: for the casadi
    engine, compile the NLP's functions to C (None: from :data:`~.solver_options.JIT_STEPS` RK4
    steps on), once per problem shape into the cache of :mod:`~shockheat.optimize.compiled_nlp`.
    :meth:`piecewise` designs the slopes of a piecewise-linear characteristic instead of the
    coefficients of eq. 3.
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
    engine: str = "kernel"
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
        if self.engine not in ENGINES:
            raise InputError(f"engine must be one of {ENGINES}, got {self.engine!r}", key="engine")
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
        zr, zr_dot = self.road()
        return ShootingTranscription(
            model, x0, zr, zr_dot, self.step, self.dv_smooth,
            lambda theta, drive: self.parameter_expression(theta, p0, drive), len(self.design_variables),
            constants=np.array([p0[names.index(name)] for name in self.drive_parameters()]),
            blend_switch=isinstance(model.damper, DemicBelingardiDamper),
        )  # fmt: skip

    def augmented_model(self) -> AugmentedModel:
        """The optimiser's model with the Wk filter and the quadratures, its switch blended when
        the damper is eq. 3's."""
        model = self.optimiser_model()
        return AugmentedModel(model, blend_switch=isinstance(model.damper, DemicBelingardiDamper))

    def road(self) -> tuple[np.ndarray, np.ndarray]:
        """The drive's road elevation [m] and velocity [m/s] at every half RK4 step."""
        table = dataclasses.replace(self.scenario, road_step=self.step / 2).road_table()
        n = round(self.scenario.duration / self.step)
        return table.zr[: 2 * n + 1], table.zr_dot[: 2 * n + 1]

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
    def shooting(self) -> ShootingTranscription:
        """The optimiser's model of the drive as CasADi expressions (:meth:`transcription` at
        :attr:`base_point`)."""
        return self.transcription(*self.base_point)

    def static_load(self) -> float:
        """The tyre's static load [N], ``(m1 + m2) g``."""
        p0, names = self.base_point[0], self.scenario.model().parameter_names
        return float((p0[names.index("m1")] + p0[names.index("m2")]) * p0[names.index("g")])

    def squares_of(self, metrics: Metrics) -> dict[str, ca.MX]:
        """The squared metrics (:func:`~.nlp.squared_metrics`) with the vehicle's static tyre load."""
        return squared_metrics(metrics, self.static_load())

    def v_scale(self) -> float:
        """The model's velocity scale ``v_scale`` [m/s] (1 where it has none)."""
        p0, names = self.base_point[0], self.scenario.model().parameter_names
        return float(p0[names.index("v_scale")]) if "v_scale" in names else 1.0

    @cached_property
    def _engine(self) -> engines.Engine:
        """What evaluates the NLP (:func:`~.engines.engine_for`)."""
        return engines.engine_for(self)

    @property
    def nlp(self) -> Nlp:
        """The NLP's pieces, built once by the engine: the warm start's simulation fixes
        ``sigma_dz`` and the initial state."""
        return self._engine.nlp

    def evaluate(self, values: Mapping[str, float]) -> dict[str, float]:
        """Heat [W] and ride metrics (units: :data:`CONSTRAINT_UNITS`) of the optimiser's model
        for the design variables ``values`` [SI] (RK4 step :attr:`step`, smoothed switch)."""
        missing = [v.name for v in self.design_variables if v.name not in values]
        if missing:
            raise InputError(f"no values for the design variables {missing}", key=missing[0])
        theta = np.array([values[v.name] / v.scale for v in self.design_variables])
        return self.values_at(theta)

    def values_at(self, theta: np.ndarray) -> dict[str, float]:
        """Heat [W] and ride metrics of the optimiser's model at the scaled decisions ``theta``."""
        return metric_values(self._evaluate(), theta, self.nlp.record_values)

    def _evaluate(self) -> ca.Function:
        """:attr:`Nlp.evaluate`, compiled beside the solver when the NLP is (:meth:`_compile_c`)."""
        return self._design_nlp.functions["evaluate"] if self._compile_c() else self.nlp.evaluate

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
        nlp = self.nlp
        initial = self.values_at(nlp.theta0)
        start = np.clip(nlp.theta0, nlp.lower, nlp.upper)
        grid = [(start, self.values_at(start)), *self._grid()]  # the warm start is a candidate too
        if not any(worst_violation(self, values) is None for _, values in grid):
            check_reachable(self, grid)
        best = self._local_solve(start, initial["heat"])
        feasible = [(theta, v) for theta, v in grid if worst_violation(self, v) is None]
        if feasible:
            theta, values = min(feasible, key=lambda item: item[1]["heat"])
            if values["heat"] < best.values["heat"] or worst_violation(self, best.values) is not None:
                second = self._local_solve(theta, initial["heat"])
                best = min(
                    (best, second), key=lambda s: (worst_violation(self, s.values) is not None, s.values["heat"])
                )
        violated = worst_violation(self, best.values)
        if violated is not None:
            raise_infeasible(self, violated, best.theta, self._grid())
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
        return self.solver("damper_design", lambda nlp: design_problem(nlp, limits), (self.nlp.evaluate,))

    def solver(
        self, name: str, build: Callable[[Nlp], Mapping[str, ca.MX]], functions: tuple[ca.Function, ...] = ()
    ) -> compiled_nlp.CompiledNlp:
        """IPOPT's solver of the NLP ``build(nlp)`` on the engine (and ``functions`` beside it)."""
        return self._engine.solver(name, build, functions)

    def _local_solve(self, start: np.ndarray, heat0: float) -> LocalSolution:
        nlp = self.nlp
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
            theta, self.values_at(theta), str(stats["return_status"]), bool(stats["success"]),
            int(stats["iter_count"]), elapsed,
        )  # fmt: skip

    def _grid(self) -> list[tuple[np.ndarray, dict[str, float]]]:
        """Every point of a log-spaced grid over the bounds and its metrics; the variables of one
        group share the grid's value (from a zero lower bound, the grid starts at 1 % of the upper)."""
        scales = np.array([[v.scale] for v in self.design_variables])
        return [
            (theta, self.values_at(theta))
            for theta in (grid_points(self.design_variables, self.grid_points) / scales).T
        ]

    def hessian_method(self) -> str:
        """The Hessian IPOPT uses: ``"exact"`` or ``"limited-memory"`` (:attr:`hessian` resolved)."""
        return hessian_method(self.hessian, len(self.design_variables))

    def engine_used(self) -> str:
        """The engine that runs the problem: ``"kernel"`` or ``"casadi"`` (:attr:`engine`)."""
        return self._engine.name

    def _compile_c(self) -> bool:
        """Whether the NLP's functions are compiled to C (the casadi engine's ``jit``)."""
        return isinstance(self._engine, engines.CasadiEngine) and self._engine.compile_c
