"""The speed of ``shockheat fit`` against the way a user would fit without it, in one run.

A vehicle record of 60 s at 200 Hz (ISO 8608 class C at 15 m/s; a1, a2, dz, F_sh with the
observables' sensor noise) made by the model at the consistent set's values; ten parameters fitted
back from a start 10-20 % off (seeded), sigma_dz held.

1. **shockheat**: :class:`shockheat.fit.FitProblem` + :func:`shockheat.fit.estimate` (RK4 with
   the core's forward sensitivities, trust-region reflective). Target <= 30 s.
2. **Baseline**: ``scipy.optimize.least_squares`` (same method, bounds, scaling, start, weights
   and compared samples) with 2-point finite differences through ``scipy.integrate.solve_ivp``
   (RK45, rtol 1e-6, atol 1e-9) of the NumPy transcription of the same equations
   (``tests/oracle_numpy.py``), driven by the same road table (the cubic Hermite the core
   interpolates, evaluated in pure Python), with a relative difference step ``--diff-step``
   (default 1e-3, about the square root of the integrator's rtol: scipy's own default, 1.5e-8,
   differences the adaptive integrator's noise and the solver stalls at the start, as measured
   with ``--diff-step 0``). It runs until its cost comes within
   :data:`COST_MARGIN` of shockheat's final cost, or until ``--budget`` seconds; the ratio of the
   times is printed (a lower bound when the budget ran out). Target >= 30x.
3. **Where the time goes** with CVODES instead of RK4 (the levers measured): steps per simulated
   second and sensitivity right-hand sides of one run with the ten sensitivities, at the default
   and at loose tolerances.

    python benchmarks/bench_fit.py [--quick] [--budget SECONDS]

``--quick`` fits 10 s and gives the baseline 60 s (a smoke run; targets not judged).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares
from shockheat.compare.experiment import Experiment
from shockheat.compare.prediction import predict
from shockheat.fit import FitProblem, UnidentifiableWarning, estimate
from shockheat.io import Measurement
from shockheat.model.observables import OBSERVABLES
from shockheat.road import MeasuredExcitation, road_from_name
from shockheat.simulation import Scenario, simulate

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from oracle_numpy import PaperQuarterCar, oracle_parameters  # noqa: E402

FREE = ["m1", "m2", "c1", "c2", "k_rebound", "k_compression", "k6", "c3", "c4", "c5"]
CHANNELS = ("a1", "a2", "dz", "F_sh")
SIGMA_DZ = 0.0094  # m, held
SPEED = 15.0  # m/s
#: The baseline has reached shockheat's cost when within this many units of it (half the rise of
#: the cost one standard deviation away from the optimum is 0.5).
COST_MARGIN = 1.0


def record(duration: float, rate: float, truth: dict[str, float]) -> Measurement:
    """The noisy record, made by the model's own path (compare's predict) at ``truth``."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    road = road_from_name("iso-C", speed=SPEED, duration=duration + 1.0, seed=0)
    zr = np.asarray(road.time_table(SPEED, duration, 1 / rate).zr[: t.size], dtype=float)
    metadata = {"kind": "vehicle", "speed_m_s": SPEED}
    placeholder = {n: np.zeros_like(t) for n in CHANNELS}
    experiment = Experiment(
        "vehicle", t, {"zr": zr, **placeholder}, {}, ("zr",), CHANNELS, (), metadata, "bench", False
    )
    clean = predict(experiment, settle=0.0, parameters=truth).channels
    rng = np.random.default_rng(7)
    sigma = {o.name: o.sigma for o in OBSERVABLES}
    measured = {"zr": zr} | {n: clean[n] + sigma[n] * rng.standard_normal(t.size) for n in CHANNELS}
    return Measurement(None, t, measured, {n: {"zr": "m", "dz": "m", "F_sh": "N"}.get(n, "m/s^2") for n in measured},
                       metadata)  # fmt: skip


class _Reached(Exception):
    pass


class _Budget(Exception):
    pass


class OracleResidual:
    """The weighted residual of the NumPy oracle on the problem's compared samples."""

    def __init__(self, problem: FitProblem, budget: float, target: float) -> None:
        f = problem.files[0]
        self.problem, self.file = problem, f
        toml = resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml"
        self.base, self.tyre = oracle_parameters(str(toml), 0.0, SIGMA_DZ)
        exc = MeasuredExcitation(f.experiment.t - f.experiment.t[0], f.experiment.channels["zr"],
                                 cutoff_frequency=f.cutoff)  # fmt: skip
        table = exc.time_table(SPEED, float(f.experiment.t[-1] - f.experiment.t[0]), dt=1e-3)
        self.t0, self.dt, self.zr, self.zr_dot = table.t0, table.dt, table.zr.tolist(), table.zr_dot.tolist()
        self.t = f.experiment.t - f.experiment.t[0]
        self.budget, self.target, self.started = budget, target, time.perf_counter()
        self.evaluations, self.best, self.reached_at = 0, math.inf, None

    def road(self, s: float) -> tuple[float, float]:
        """The core's cubic Hermite between table nodes, in pure Python."""
        u = (s - self.t0) / self.dt
        i = min(max(int(u), 0), len(self.zr) - 2)
        x = u - i
        h = self.dt
        y0, y1, d0, d1 = self.zr[i], self.zr[i + 1], self.zr_dot[i], self.zr_dot[i + 1]
        x2, x3 = x * x, x * x * x
        z = (2 * x3 - 3 * x2 + 1) * y0 + (x3 - 2 * x2 + x) * h * d0 + (-2 * x3 + 3 * x2) * y1 + (x3 - x2) * h * d1
        zd = (
            (6 * x2 - 6 * x) * y0 + (3 * x2 - 4 * x + 1) * h * d0 + (-6 * x2 + 6 * x) * y1 + (3 * x2 - 2 * x) * h * d1
        ) / h
        return z, zd

    def __call__(self, theta: np.ndarray) -> np.ndarray:
        if time.perf_counter() - self.started > self.budget:
            raise _Budget
        p = {**self.base, **dict(zip(FREE, theta.tolist()))}
        car = PaperQuarterCar(p, self.road, self.tyre)
        x0 = car.rest_point(self.zr[0])
        sol = solve_ivp(car, (0.0, float(self.t[-1])), x0, method="RK45", t_eval=self.t, rtol=1e-6, atol=1e-9)
        x = sol.y
        F_s, F_sh, F_t, _ = car._forces(x[0], x[1], x[2], x[3], np.array([self.road(s)[0] for s in self.t]))
        modelled = {"a1": (F_s + F_sh - F_t) / p["m1"], "a2": (-F_s - F_sh) / p["m2"], "dz": x[1] - x[0], "F_sh": F_sh}
        keep = self.file.keep
        r = np.concatenate([(self.file.measured(c) - modelled[c][keep]) / self.file.noise[c].sigma for c in CHANNELS])
        self.evaluations += 1
        cost = 0.5 * float(r @ r)
        self.best = min(self.best, cost)
        if cost <= self.target:
            self.reached_at = time.perf_counter() - self.started
            raise _Reached
        return r


def baseline(problem: FitProblem, target: float, budget: float, diff_step: float) -> tuple[str, float, OracleResidual]:
    fun = OracleResidual(problem, budget, target)
    x0 = np.array([problem.start[n] for n in FREE])
    lower, upper = zip(*(problem.bounds[n] for n in FREE))
    try:
        least_squares(fun, x0, jac="2-point", bounds=(lower, upper), method="trf", x_scale=np.abs(x0),
                      ftol=1e-10, xtol=1e-10, gtol=1e-10, diff_step=diff_step or None)  # fmt: skip
        outcome = "stopped without reaching the cost"
    except _Reached:
        outcome = "reached the cost"
    except _Budget:
        outcome = "budget spent"
    return outcome, time.perf_counter() - fun.started, fun


def levers(duration: float, rate: float, m: Measurement) -> None:
    """Steps per simulated second and sensitivity work of one run with the ten sensitivities."""
    n = m.t.size
    step = 1.0 / rate
    zr = m.channels["zr"]
    road = MeasuredExcitation(step * np.arange(n + 2), np.concatenate([zr, zr[-1] + (zr[-1] - zr[-2]) * np.arange(1, 3)]),
                              cutoff_frequency=27.0)  # fmt: skip
    common = dict(speed=SPEED, road=road, duration=step * (n - 1), output_step=step, road_step=1e-3,
                  parameters={"sigma_dz": SIGMA_DZ}, max_steps=50_000_000)  # fmt: skip
    runs = [("RK4, 1 ms", dict(method="rk4", fixed_step=step / math.ceil(step / 1e-3)))]
    runs += [(f"CVODES rtol {r:g} atol {a:g}", dict(method="cvodes", rtol=r, atol=a)) for r, a in ((1e-6, 1e-9),
             (1e-4, 1e-6), (1e-3, 1e-6))]  # fmt: skip
    for label, options in runs:
        for sens in ((), FREE):
            start = time.perf_counter()
            result = simulate(Scenario(**common, **options), sensitivities=sens)
            wall = time.perf_counter() - start
            s = result.stats
            extra = f", {s['sens_rhs_evals'] / duration:,.0f} sensitivity rhs/s" if "sens_rhs_evals" in s else ""
            print(f"  {label:30s} {len(sens):2d} sensitivities: {wall:7.3f} s, {s['steps'] / duration:,.0f} steps "
                  f"per simulated second{extra}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--budget", type=float, default=900.0, help="wall time of the baseline [s]")
    parser.add_argument("--diff-step", type=float, default=1e-3, help="baseline's relative FD step (0: scipy's)")
    args = parser.parse_args()
    duration, rate = (10.0, 200.0) if args.quick else (60.0, 200.0)
    budget = 60.0 if args.quick else args.budget
    nominal = dict(zip(Scenario().model().parameter_names, Scenario().parameter_vector().tolist()))
    truth = {"sigma_dz": SIGMA_DZ}
    m = record(duration, rate, truth)
    rng = np.random.default_rng(3)
    start_values = {n: nominal[n] * (1 + rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 0.2)) for n in FREE}
    print(f"record: {duration:g} s at {rate:g} Hz, {', '.join(CHANNELS)}; {len(FREE)} free: {', '.join(FREE)}")
    started = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnidentifiableWarning)
        problem = FitProblem(
            [m], free=FREE, fixed={**start_values, "sigma_dz": SIGMA_DZ}, settle=min(5.0, duration / 4)
        )
        result = estimate(problem, max_evaluations=200)
    ours = time.perf_counter() - started
    print(f"shockheat fit: {ours:.2f} s ({result.evaluations[0]} residual, {result.evaluations[1]} Jacobian "
          f"evaluations), cost {result.cost_start:.6g} -> {result.cost:.6g} (n/2 = {problem.size / 2:g}); "
          f"unidentifiable: {', '.join(result.unidentifiable) or 'none'}"
          + ("" if args.quick else f"; target <= 30 s: {'meets' if ours <= 30 else 'MISSES'}"))  # fmt: skip
    target = result.cost + COST_MARGIN
    outcome, elapsed, fun = baseline(result.problem, target, budget, args.diff_step)  # the final weights
    ratio = elapsed / ours
    print(f"baseline least_squares + 2-point FD (relative step {args.diff_step or 'scipy default'}) through "
          f"solve_ivp (RK45) on the NumPy model: {outcome} after {elapsed:.1f} s, {fun.evaluations} simulations, "
          f"best cost {fun.best:.6g} (target {target:.6g})")  # fmt: skip
    if outcome == "reached the cost":
        verdict = "" if args.quick else f"; target >= 30x: {'meets' if ratio >= 30 else 'MISSES'}"
        print(f"ratio baseline / shockheat: {ratio:.1f}x{verdict}")
    else:
        print(f"ratio baseline / shockheat: more than {ratio:.1f}x (the baseline did not reach the cost)")
    print("where the time goes (one run of the record):")
    levers(duration, rate, m)


if __name__ == "__main__":
    main()
