"""Speed of damper design by IPOPT against SciPy's SLSQP over simulations, in this one run.

The standard problem: the consistent Zastava set on an ISO 8608 class B road (seed 1) at 10 m/s,
10.24 s, rebound and compression slopes as decisions: least mean heat flux at no loss of comfort
(Wk-weighted RMS body acceleration no more than the vehicle's own damper gives on that record) and
the RMS dynamic tyre load <= 0.1 of the static load; and the piecewise-linear characteristic
(4 rebound + 4 compression slopes) under the same limits.

- IPOPT (exact Hessian by second-order forward sensitivities of the RK4 rollout for 2 decisions,
  limited-memory for 8): solve time and iterations, and how they grow with the record length, on
  both engines of :class:`~shockheat.optimize.DamperDesign`. The kernel engine (the default): the
  core rolls out the design kernel, built into the extension for the paper's vehicles and
  compiled once per model structure into the cache for others (the piecewise damper's: in its
  first cold solve here); the casadi engine: the NLP as CasADi expressions, compiled to C once
  per problem shape. ``cold``: the first solve of a problem in this process, from an empty NLP
  cache made for it (the run-time compiled vehicle models and kernels shared); ``warm``: a new
  design of the same problem (the casadi engine's compiled library found in the cache).
- Baseline 1, what an engineer does without shockheat: ``scipy.optimize.minimize(method="SLSQP")``
  with finite-difference gradients over their own model in NumPy (``tests/oracle_numpy.py``, the
  independent transcription of the paper's equations that ``bench_fit.py`` uses; the piecewise
  damper's force as a NumPy function here) integrated by ``scipy.integrate.solve_ivp`` (RK45, rtol
  1e-6, atol 1e-9) on the harmonic road itself, the Wk weighting of
  :func:`shockheat.analysis.comfort.weighted_rms` applied to the body acceleration sampled at
  1 ms.
- Baseline 2: the same SLSQP over the C++ core's simulations (CVODES, the real switch, sigma_dz
  fixed at the warm start's value), the fastest simulator we have.

Each baseline starts where IPOPT does and runs until its best feasible heat comes within
:data:`SAME_OBJECTIVE` of IPOPT's optimum evaluated by the baseline's own simulator, or until
its budget (:data:`BUDGET_FACTOR` times IPOPT's slowest cold time, at least :data:`MIN_BUDGET`) is spent;
the time ratio baseline / IPOPT is printed, as a lower bound ("more than") when the budget ran
out, in wall time and in processor time (this process's and the C compiler's: on a machine shared
with other jobs the wall time grows with their load, the processor time stays what the work costs).
The IPOPT optimum is re-simulated on a record four times longer at the end.

    python benchmarks/bench_optimize.py
"""

from __future__ import annotations

import dataclasses
import math
import os
import resource
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize
from shockheat import Scenario, simulate
from shockheat.analysis.comfort import ride_metrics, weighted_rms
from shockheat.optimize import DamperDesign, DesignLimits, DesignResult, verify_design
from shockheat.optimize.solver_options import ENGINES, JIT_STEPS
from shockheat.road import HarmonicRoad

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from oracle_numpy import PaperQuarterCar, harmonic_road, oracle_parameters  # noqa: E402

TYRE_LOAD_LIMIT = 0.1
SPEED = 10.0  # m/s
#: Relative distance to IPOPT's objective at which SLSQP counts as arrived.
SAME_OBJECTIVE = 1e-3
FD_STEP = 1e-3  # finite-difference step of SLSQP, in units of the variables' scale (1 N*s/m)
#: The targets this benchmark reports against: the standard problem within 60 s on this machine,
#: and at least 20 times faster than SLSQP with finite differences to the same objective.
TARGET_SECONDS = 60.0
TARGET_RATIO = 20.0
#: A baseline's wall-time budget as a multiple of IPOPT's cold time (so that a baseline stopped by
#: it shows a ratio of more than this), and the least budget [s].
BUDGET_FACTOR = 30.0
MIN_BUDGET = 60.0

Metrics = Callable[[dict[str, float]], dict[str, float]]


def scenario(duration: float) -> Scenario:
    road = HarmonicRoad.iso8608("B", seed=1)
    return Scenario(vehicle="zastava1100-consistent", speed=SPEED, road=road, duration=duration)


def on_core(drive: Scenario) -> Metrics:
    """Heat [W] and ride metrics of the real model (C++ core, CVODES) for parameter values [SI]."""

    def metrics(values: dict[str, float]) -> dict[str, float]:
        result = simulate(dataclasses.replace(drive, output_step=1e-3, parameters=values))
        return {"heat": result.mean_heat_flux, **dataclasses.asdict(ride_metrics(result))}

    return metrics


class PiecewiseQuarterCar(PaperQuarterCar):
    """The NumPy quarter car with a piecewise-linear damper: ``F_sh = B(dv; rebound) -
    B(-dv; compression)``, ``B(s; c) = Σ c_i (ramp(s - e_i) - ramp(s - e_{i+1}))`` over the edges
    ``0, knots..`` (the last segment open), slopes in N*s/m by name in ``p``."""

    def __init__(self, p: dict[str, float], road: Callable[[float], tuple[float, float]], tyre: str,
                 knots: tuple[float, ...], rebound: list[str], compression: list[str]) -> None:  # fmt: skip
        self.edges, self.rebound, self.compression = (0.0, *knots), rebound, compression
        super().__init__(p, road, tyre)

    def _branch(self, speed: Any, names: list[str]) -> Any:
        widths = [b - a for a, b in zip(self.edges, self.edges[1:])] + [math.inf]
        if np.ndim(speed) == 0:  # the integrator's calls: plain floats are several times faster
            s = float(speed)
            return sum(self.p[n] * min(max(s - e, 0.0), w) for n, e, w in zip(names, self.edges, widths))
        return sum(self.p[n] * np.clip(speed - e, 0.0, w) for n, e, w in zip(names, self.edges, widths))

    def _forces(self, z1: float, z2: float, v1: float, v2: float, zr: float) -> tuple[float, float, float, float]:
        F_s, _, F_t, dv = super()._forces(z1, z2, v1, v2, zr)
        return F_s, self._branch(dv, self.rebound) - self._branch(-dv, self.compression), F_t, dv


def on_numpy(problem: DamperDesign) -> Metrics:
    """Heat [W] and ride metrics of the engineer's own NumPy model (solve_ivp, RK45) for the
    design variables' values [SI], sigma_dz fixed at the warm start's value."""
    drive = problem.scenario
    toml = resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml"
    sigma_dz = simulate(drive).sigma_dz  # None for the piecewise damper: it has no position factor
    base, tyre = oracle_parameters(str(toml), 0.0, sigma_dz if sigma_dz is not None else 1.0)
    road = drive.road
    assert isinstance(road, HarmonicRoad)
    zr = harmonic_road(road.amplitudes, 2 * np.pi * road.spatial_frequencies * drive.speed, road.phases)
    t = np.arange(round(drive.duration / 1e-3) + 1) * 1e-3
    damper = drive.parameter_set().piecewise_damper

    def metrics(values: dict[str, float]) -> dict[str, float]:
        p = {**base, **{k: v / base["v_scale"] for k, v in values.items()}}
        if damper is None:
            car = PaperQuarterCar(p, zr, tyre)
        else:
            rebound = [n for n in values if n.startswith("c_rebound")]
            compression = [n for n in values if n.startswith("c_compression")]
            car = PiecewiseQuarterCar(p, zr, tyre, damper.knots_m_s, rebound, compression)
        sol = solve_ivp(car, (0.0, drive.duration), car.rest_point(zr(0.0)[0]), method="RK45", t_eval=t,
                        rtol=1e-6, atol=1e-9)  # fmt: skip
        x = sol.y
        road_samples: Any = np.array([zr(s)[0] for s in t])  # the oracle's forces take arrays too
        F_s, F_sh, F_t, _ = car._forces(x[0], x[1], x[2], x[3], road_samples)
        dz = x[1] - x[0]

        def rms(y: Any) -> float:
            return math.sqrt(float(np.trapezoid(y**2, t)) / drive.duration)

        return {
            "heat": float(x[4, -1] - x[4, 0]) / drive.duration,
            "weighted_acceleration_rms": weighted_rms(t, np.asarray((-F_s - F_sh) / p["m2"], dtype=float)),
            "tyre_load_ratio": rms(F_t) / ((p["m1"] + p["m2"]) * p["g"]),
            "travel_rms": rms(dz),
            "travel_peak": float(np.max(np.abs(dz))),
        }

    return metrics


def limits_for(base: Scenario) -> DesignLimits:
    """No loss of comfort against the vehicle's damper on this record (the core's value)."""
    today = ride_metrics(simulate(dataclasses.replace(base, output_step=1e-3)))
    return DesignLimits(weighted_acceleration_rms=today.weighted_acceleration_rms, tyre_load_ratio=TYRE_LOAD_LIMIT)


@dataclass(frozen=True)
class Elapsed:
    """Wall time [s] and processor time [s] (this process's and its children's: the C compiler)."""

    wall: float
    cpu: float

    def __truediv__(self, other: Elapsed) -> Elapsed:
        return Elapsed(self.wall / other.wall, self.cpu / other.cpu)

    def __str__(self) -> str:
        return f"{self.wall:.2f} s ({self.cpu:.2f} s processor)"


class Stopwatch:
    """Wall and processor time since it was made: on a machine shared with other jobs the
    processor time stays what the work costs while the wall time grows with the load."""

    def __init__(self) -> None:
        self.wall, self.cpu = time.perf_counter(), self._cpu()

    @staticmethod
    def _cpu() -> float:
        children = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.process_time() + children.ru_utime + children.ru_stime

    def elapsed(self) -> Elapsed:
        return Elapsed(time.perf_counter() - self.wall, self._cpu() - self.cpu)


def timed_solve(problem: DamperDesign) -> tuple[DesignResult, Elapsed]:
    watch = Stopwatch()
    result = problem.solve()
    return result, watch.elapsed()


def cold_and_warm(problem: DamperDesign, root: Path) -> tuple[DesignResult, Elapsed, Elapsed]:
    """The design solved cold (an empty NLP cache of its own; the run-time compiled vehicle models
    and kernels shared) and warm (a new design of the same problem: on the casadi engine the
    compiled library from that cache)."""
    cache = Path(tempfile.mkdtemp(prefix="cache-", dir=root))
    (cache / "models").symlink_to(root / "models", target_is_directory=True)
    os.environ["SHOCKHEAT_CACHE"] = str(cache)
    result, cold = timed_solve(problem)
    _, warm = timed_solve(dataclasses.replace(problem))
    return result, cold, warm


def ipopt_growth(root: Path) -> None:
    print("IPOPT, exact Hessian, RK4 2 ms, switch smoothed over 5 mm/s; cold: the first solve (the casadi "
          "engine compiled from 2500 steps, into an empty cache), warm: a new design of the same problem; "
          "wall [processor] s")  # fmt: skip
    print(f"{'engine':>7} {'record [s]':>10} {'steps':>6} {'compiled':>8} {'iterations':>10} {'IPOPT':>13} "
          f"{'cold':>13} {'warm':>13} {'heat [W]':>17}")  # fmt: skip
    for engine in ENGINES:
        for duration in (2.56, 5.12, 10.24):
            limits = limits_for(scenario(duration))
            problem = DamperDesign(scenario(duration), limits=limits, engine=engine)
            warm, cold_time, warm_time = cold_and_warm(problem, root)
            steps = round(duration / problem.step)
            compiled = engine == "casadi" and steps >= JIT_STEPS
            cells = [f"{t.wall:5.2f} [{t.cpu:5.2f}]" for t in (cold_time, warm_time)]
            print(f"{engine:>7} {duration:10.2f} {steps:6d} {str(compiled):>8} {warm.iterations:10d} "
                  f"{warm.solve_time:13.2f} {cells[0]:>13} {cells[1]:>13} "
                  f"{warm.initial_objective:7.4f} -> {warm.objective:7.4f}")  # fmt: skip


class _Stop(Exception):
    pass


def slsqp_baseline(label: str, design: DesignResult, problem: DamperDesign, metrics: Metrics,
                   limits: DesignLimits, ipopt_times: dict[str, Elapsed]) -> None:  # fmt: skip
    """SLSQP with finite differences over ``metrics`` from IPOPT's start, against IPOPT's optimum
    evaluated by ``metrics``: the time to reach its heat (within :data:`SAME_OBJECTIVE`), or the
    best feasible heat when the budget (wall time) ran out or SLSQP stopped."""
    variables = problem.design_variables
    target = metrics(dict(design.values))
    slowest = max(t.wall for kind, t in ipopt_times.items() if kind.endswith("cold"))
    budget = max(BUDGET_FACTOR * slowest, MIN_BUDGET)
    cache: dict[tuple[float, ...], dict[str, float]] = {}
    best, reached = math.inf, None
    watch = Stopwatch()

    def evaluate(x: np.ndarray) -> dict[str, float]:
        nonlocal best, reached
        key = tuple(float(v) for v in x)
        if key not in cache:
            if watch.elapsed().wall > budget:
                raise _Stop
            cache[key] = m = metrics({var.name: key[i] * var.scale for i, var in enumerate(variables)})
            if all(m[k] <= limit * (1 + 1e-6) for k, limit in limits.active().items()):
                best = min(best, m["heat"])
                if best <= target["heat"] * (1 + SAME_OBJECTIVE):
                    reached = watch.elapsed()
                    raise _Stop
        return cache[key]

    constraints = [
        {"type": "ineq", "fun": lambda x, k=k, limit=limit: 1.0 - evaluate(x)[k] / limit}
        for k, limit in limits.active().items()
    ]
    x0 = np.array([design.initial_values[v.name] / v.scale for v in variables])
    # the heat scaled by its value at the start (what the engineer has; not IPOPT's optimum)
    outcome, stopped = "stopped by itself", True
    try:
        scale = evaluate(x0)["heat"]
        sol = minimize(
            lambda x: evaluate(x)["heat"] / scale, x0, method="SLSQP",
            bounds=[(v.lower / v.scale, v.upper / v.scale) for v in variables], constraints=constraints,
            # forward differences of FD_STEP * scale (1 N*s/m): well above the noise of adaptive
            # integration at rtol 1e-6 (SciPy's default, 1.5e-8 of a unit, differences that noise)
            options={"maxiter": 200, "ftol": 1e-9, "eps": FD_STEP},
        )  # fmt: skip
        outcome = f"stopped by itself ({sol.message})"
    except _Stop:
        outcome, stopped = ("reached IPOPT's heat" if reached is not None else "budget spent"), False
    elapsed = watch.elapsed()
    print(f"  SLSQP + finite differences over {label}: {outcome} after {reached or elapsed}, {len(cache)} "
          f"simulations ({elapsed.wall / max(len(cache), 1):.3f} s each); IPOPT's optimum there: heat "
          f"{target['heat']:.5g} W; SLSQP's best feasible {best:.5g} W ({best / target['heat'] - 1:+.3%})")  # fmt: skip
    for kind, ipopt_time in ipopt_times.items():
        if reached is not None:
            ratio = reached / ipopt_time
            verdict = "met" if min(ratio.wall, ratio.cpu) >= TARGET_RATIO else "MISSED"
            print(f"    time to IPOPT's heat, SLSQP / IPOPT ({kind}, {ipopt_time}) = {ratio.wall:.1f}x wall, "
                  f"{ratio.cpu:.1f}x processor; target >= {TARGET_RATIO:g}x: {verdict}")  # fmt: skip
        elif stopped:
            ratio = elapsed / ipopt_time
            print(f"    SLSQP / IPOPT ({kind}, {ipopt_time}): SLSQP converged short of IPOPT's heat after "
                  f"{ratio.wall:.1f}x IPOPT's time and never reaches it; target >= {TARGET_RATIO:g}x: met")  # fmt: skip
        else:
            ratio = elapsed / ipopt_time
            verdict = "met" if min(ratio.wall, ratio.cpu) >= TARGET_RATIO else "not shown"
            print(f"    SLSQP / IPOPT ({kind}, {ipopt_time}): more than {ratio.wall:.1f}x wall, {ratio.cpu:.1f}x "
                  f"processor (IPOPT's heat not reached within the budget); target >= {TARGET_RATIO:g}x: "
                  f"{verdict}")  # fmt: skip


def compare(name: str, problem: DamperDesign, extra_core: dict[str, float], limits: DesignLimits,
            root: Path) -> DesignResult:  # fmt: skip
    """IPOPT cold and warm on ``problem`` on both engines, then both SLSQP baselines against each."""
    times: dict[str, Elapsed] = {}
    for engine in ENGINES:
        solved, cold, warm = cold_and_warm(dataclasses.replace(problem, engine=engine), root)
        if engine == ENGINES[0]:
            design = solved
            print(f"\n{name}, IPOPT (Hessian: {problem.hessian_method()}):\n" + design.summary())
        print(f"  {engine} engine: solved in {cold} cold, {warm} warm (best local solve {solved.iterations} "
              f"iterations, {solved.solve_time:.2f} s; heat {solved.objective:.6g} W)")  # fmt: skip
        verdict = "met" if cold.wall <= TARGET_SECONDS else "MISSED"
        print(f"    cold solve {cold.wall:.2f} s: target <= {TARGET_SECONDS:g} s {verdict}")
        times |= {f"{engine} cold": cold, f"{engine} warm": warm}
    slsqp_baseline("the NumPy model (solve_ivp)", design, problem, on_numpy(problem), limits, times)
    core = on_core(problem.scenario)
    slsqp_baseline("the C++ core", design, problem, lambda v: core({**extra_core, **v}), limits, times)
    return design


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="shockheat-bench-") as folder:
        root = Path(folder)  # cold means cold: no compiled NLP from earlier runs
        os.environ["SHOCKHEAT_CACHE"] = str(root)
        base = scenario(10.24)
        limits = limits_for(base)
        piecewise = DamperDesign.piecewise(base, limits=limits)
        simulate(piecewise.scenario)  # the piecewise model's run-time compilation, outside the timings
        ipopt_growth(root)
        standard = DamperDesign(base, limits=limits)
        sigma_dz = simulate(base).sigma_dz
        assert sigma_dz is not None  # the consistent set iterates it
        design = compare("standard problem (10.24 s record)", standard, {"sigma_dz": sigma_dz}, limits, root)
        compare("piecewise characteristic (8 slopes)", piecewise, {}, limits, root)

    check = verify_design(design, base, length_factor=4.0)
    for label, drive in (("design drive", check.design_drive), ("4x longer drive", check.longer_drive)):
        m = drive.metrics
        print(f"\ncore, {label} ({drive.duration:g} s): heat {drive.heat:.4g} W, "
              f"a_w {m['weighted_acceleration_rms']:.4g} m/s^2, tyre load {m['tyre_load_ratio']:.4g}, "
              f"travel rms {m['travel_rms'] * 1e3:.3g} mm; mean dz per quarter "
              f"{[round(q * 1e3, 3) for q in drive.mean_travel_by_quarter]} mm; "
              f"energy residual {drive.energy_residual:.2e} J of {drive.road_work:.4g} J")  # fmt: skip


if __name__ == "__main__":
    main()
