"""Damper design for least heat: an NLP over a few damper coefficients, solved by IPOPT.

Minimise the mean damper heat flux ``Psr = A(T)/T`` (eqs. 7-9 of M. Demić, Đ. Diligenski,
M. Milovanović, Journal of Applied Engineering Science, Vol. 11, No. 1, article 246) over the
drive of a :class:`~shockheat.Scenario`, subject to limits on the ISO 2631-1 weighted RMS body
acceleration, the RMS dynamic tyre load and the suspension travel (:class:`DesignLimits`).

Transcription: single shooting (:class:`~shockheat.optimize.transcription.ShootingTranscription`),
decision variables scaled to O(1), objective scaled by the warm start's heat, mean-square
constraints scaled by their limits squared, exact Hessian of the Lagrangian by CasADi's AD. With
two or three decisions the Hessian is a few sweeps through the rollout, so exact second
derivatives cost little and IPOPT converges in tens of iterations, where limited-memory BFGS
stalls on this problem and full-horizon multiple shooting (thousands of states) is far slower.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from ..errors import InputError
from ..simulate import Scenario, simulate
from .limits import CONSTRAINT_UNITS, DesignLimits
from .result import DesignResult, InfeasibleDesignError
from .transcription import Metrics, ShootingTranscription
from .variables import DesignVariable, design_variables

#: Relative violation of a limit above which a solver's point counts as infeasible.
FEASIBILITY_TOLERANCE = 1e-6
#: Largest product of the RK4 step and the damper's relaxation rate accepted (stability ends at 2.78).
RK4_STEP_LIMIT = 2.0


@dataclass(frozen=True)
class DamperDesign:
    """A damper design problem on one drive.

    ``scenario``: the drive (vehicle, speed, road, duration) and the warm start (the vehicle's
    damper); ``variables``: names from :data:`~shockheat.optimize.variables.STANDARD_VARIABLES`
    or :class:`DesignVariable` objects; ``limits``: :class:`DesignLimits`; ``step`` [s]: the
    RK4 step of the optimiser's model; ``dv_smooth`` [m/s]: the velocity over which the
    rebound/compression switch is smoothed inside the problem; ``max_iterations``,
    ``tolerance``: IPOPT's ``max_iter`` and ``tol`` (on the scaled problem).
    """

    scenario: Scenario
    variables: tuple[str | DesignVariable, ...] = ("k_rebound", "k_compression")
    limits: DesignLimits = field(default_factory=DesignLimits)
    step: float = 0.002
    dv_smooth: float = 0.005
    max_iterations: int = 200
    tolerance: float = 1e-8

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
        n = self.scenario.duration / self.step
        if abs(n - round(n)) > 1e-6 * n:
            raise InputError(
                f"the duration {self.scenario.duration} s must be a whole number of RK4 steps of {self.step} s",
                key="step",
            )
        self._check_step_stability()
        if self.scenario.effects:
            raise InputError(
                "damper design is built for the base model; the scenario's effects "
                f"{[str(e) for e in self.scenario.effects]} are not supported",
                key="effects",
            )

    def _check_step_stability(self) -> None:
        """Refuse an RK4 step the stiffest damper within the bounds would make unstable.

        The damper's fastest mode relaxes at about ``c / μ`` [1/s], c the largest slope and
        ``μ = m1 m2 / (m1 + m2)`` the reduced mass; classic RK4 is stable for ``h λ < 2.78`` on the
        real axis, and accurate well inside (kept below 2).
        """
        slopes = [v.upper for v in self.design_variables if v.velocity_power == 1]
        if not slopes:
            return
        values = self.scenario.parameter_set().model_values()
        mu = values["m1"] * values["m2"] / (values["m1"] + values["m2"])
        rate = max(slopes) / mu
        if self.step * rate > RK4_STEP_LIMIT:
            raise InputError(
                f"RK4 step {self.step} s is too long for a damper slope of {max(slopes):.4g} N*s/m "
                f"(relaxation rate {rate:.4g} 1/s); use step <= {RK4_STEP_LIMIT / rate:.3g} s or a lower bound",
                key="step",
            )

    @property
    def design_variables(self) -> tuple[DesignVariable, ...]:
        """The resolved decision variables."""
        return self.variables  # type: ignore[return-value]

    # ------------------------------------------------------------------ setup
    def transcription(self, p0: np.ndarray) -> ShootingTranscription:
        """The optimiser's model of the drive at the base parameters ``p0`` (model order, SI)."""
        model = self.scenario.model()
        table = dataclasses.replace(self.scenario, road_step=self.step / 2).road_table()
        n = round(self.scenario.duration / self.step)
        zr, zr_dot = table.zr[: 2 * n + 1], table.zr_dot[: 2 * n + 1]
        x0 = model.equilibrium(p0)
        x0[0] += zr[0]  # at rest on the road where it starts, as simulate() starts
        x0[1] += zr[0]
        return ShootingTranscription(model, x0, zr, zr_dot, self.step, self.dv_smooth)

    def parameter_expression(self, theta: ca.MX, p0: np.ndarray) -> ca.MX:
        """The model's parameter vector with the decisions ``theta`` (scaled) put in."""
        names = self.scenario.model().parameter_names
        v_scale = float(p0[names.index("v_scale")])
        entries: list[Any] = [float(v) for v in p0]
        for i, var in enumerate(self.design_variables):
            entries[names.index(var.name)] = var.to_model(1.0, v_scale) * var.scale * theta[i]
        p: ca.MX = ca.vertcat(*entries)
        return p

    # ------------------------------------------------------------------ solving
    def solve(self) -> DesignResult:
        """Solve the design problem from the vehicle's damper; see :class:`DesignResult`.

        Raises :class:`~shockheat.optimize.result.InfeasibleDesignError` when no damper within the
        bounds meets the limits, naming the binding limit and the best value reachable.
        """
        warm = simulate(dataclasses.replace(self.scenario, output_step=self.step))
        names = self.scenario.model().parameter_names
        p0 = np.array([warm.parameters[n] for n in names], dtype=float)  # sigma_dz as iterated
        v_scale = float(p0[names.index("v_scale")])
        variables = self.design_variables
        theta0 = np.array([var.to_si(p0[names.index(var.name)], v_scale) / var.scale for var in variables])
        lower = np.array([var.lower / var.scale for var in variables])
        upper = np.array([var.upper / var.scale for var in variables])

        shooting = self.transcription(p0)
        static_load = (p0[names.index("m1")] + p0[names.index("m2")]) * p0[names.index("g")]
        theta = ca.MX.sym("theta", len(variables))
        squares = _squared_metrics(shooting.metrics(self.parameter_expression(theta, p0)), static_load)
        heat = squares.pop("heat")
        evaluate = ca.Function("evaluate", [theta], [heat, *(ca.mmax(e) for e in squares.values())])
        initial = _values(evaluate, theta0)
        heat_scale = max(abs(initial["heat"]), 1e-3)
        limits = self.limits.active()
        g = ca.vertcat(*[ca.vec(squares[k]) / limits[k] ** 2 - 1 for k in limits])
        solver = ca.nlpsol(
            "damper_design", "ipopt", {"x": theta, "f": heat / heat_scale, "g": g}, self._ipopt_options()
        )
        start = time.perf_counter()
        sol = solver(x0=np.clip(theta0, lower, upper), lbx=lower, ubx=upper, ubg=0)
        elapsed = time.perf_counter() - start
        stats = solver.stats()
        theta_opt = np.asarray(sol["x"], dtype=float).ravel()

        values = _values(evaluate, theta_opt)
        violated = self._worst_violation(values)
        if violated is not None:
            self._raise_infeasible(violated, theta, squares[violated], lower, upper, theta_opt)
        return DesignResult(
            variables=variables,
            values={var.name: float(theta_opt[i] * var.scale) for i, var in enumerate(variables)},
            objective=values["heat"],
            constraints={k: values[k] for k in CONSTRAINT_UNITS},
            limits=self.limits,
            initial_values={var.name: float(theta0[i] * var.scale) for i, var in enumerate(variables)},
            initial_objective=initial["heat"],
            initial_constraints={k: initial[k] for k in CONSTRAINT_UNITS},
            status=str(stats["return_status"]),
            converged=bool(stats["success"]),
            iterations=int(stats["iter_count"]),
            solve_time=elapsed,
            base=self.scenario.parameter_set().at_mileage(0.0),
            mileage_km=self.scenario.mileage_km,
            step=self.step,
            dv_smooth=self.dv_smooth,
        )

    def _ipopt_options(self) -> dict[str, Any]:
        return {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.max_iter": self.max_iterations,
            "ipopt.tol": self.tolerance,
        }

    def _worst_violation(self, values: dict[str, float]) -> str | None:
        """The limit exceeded most (relatively), if any is exceeded beyond the tolerance."""
        worst, name = FEASIBILITY_TOLERANCE, None
        for key, limit in self.limits.active().items():
            excess = values[key] / limit - 1.0
            if excess > worst:
                worst, name = excess, key
        return name

    def _raise_infeasible(
        self, key: str, theta: ca.MX, square: ca.MX, lower: np.ndarray, upper: np.ndarray, start: np.ndarray
    ) -> None:
        """Find the least value of the violated metric within the bounds alone, and say it."""
        limit = self.limits.active()[key]
        level = ca.MX.sym("level")  # epigraph: least level with every squared value below it
        solver = ca.nlpsol(
            "least_" + key, "ipopt",
            {"x": ca.vertcat(theta, level), "f": level, "g": ca.vec(square) / limit**2 - level},
            self._ipopt_options(),
        )  # fmt: skip
        level0 = float(ca.Function("level0", [theta], [ca.mmax(square)])(start)) / limit**2
        sol = solver(x0=np.append(start, level0), lbx=np.append(lower, 0.0), ubx=np.append(upper, np.inf), ubg=0)
        x_best = np.asarray(sol["x"], dtype=float).ravel()
        best = math.sqrt(max(float(x_best[-1]), 0.0)) * limit
        unit = CONSTRAINT_UNITS[key]
        at = ", ".join(f"{v.name} = {x_best[i] * v.scale:.4g} {v.unit}" for i, v in enumerate(self.design_variables))
        if best > limit * (1 + FEASIBILITY_TOLERANCE):
            message = (
                f"no damper within the bounds meets {key} <= {limit:.4g} {unit}: the best reachable is "
                f"{best:.4g} {unit} (at {at})"
            )
        else:
            others = ", ".join(k for k in self.limits.active() if k != key)
            message = (
                f"the limits cannot be met together: {key} <= {limit:.4g} {unit} is reachable alone "
                f"(best {best:.4g} {unit} at {at}) but not together with {others}"
            )
        raise InfeasibleDesignError(message, key=key, best=best)


def _squared_metrics(metrics: Metrics, static_load: float) -> dict[str, ca.MX]:
    """Heat [W] and the squares of the ride metrics (the peak travel as a row of squares)."""
    return {
        "heat": metrics.heat,
        "weighted_acceleration_rms": metrics.aw_ms,
        "tyre_load_ratio": metrics.ft_ms / static_load**2,
        "travel_rms": metrics.dz_ms,
        "travel_peak": metrics.dz**2,
    }


def _values(evaluate: ca.Function, theta: np.ndarray) -> dict[str, float]:
    """Heat [W] and every ride metric in its unit at ``theta``, from ``evaluate``'s squares."""
    out = [float(v) for v in evaluate(theta)]
    values = {"heat": out[0]}
    for key, square in zip(CONSTRAINT_UNITS, out[1:]):
        values[key] = math.sqrt(max(square, 0.0))
    return values
