"""Speed of damper design by IPOPT against SciPy's SLSQP over simulations, in this one script.

The standard problem: the consistent Zastava set on an ISO 8608 class B road (seed 1) at 10 m/s,
10.24 s, rebound and compression slopes as decisions: least mean heat flux at no loss of comfort
(Wk-weighted RMS body acceleration no more than the vehicle's own damper gives on that record) and
the RMS dynamic tyre load <= 0.1 of the static load.

- IPOPT (exact Hessian by CasADi's AD through the RK4 rollout): solve time and iterations, and
  how they grow with the record length;
- baseline: ``scipy.optimize.minimize(method="SLSQP")`` over the C++ core's simulations
  (CVODES, the real switch, sigma_dz fixed at the warm start's value) with finite-difference
  gradients, from the same start; the time it takes to reach IPOPT's objective (both measured on
  the core), as a ratio;
- the IPOPT optimum re-simulated on a record four times longer: heat, comfort, drift of the
  mean suspension deflection (packing down), energy balance.

    python benchmarks/bench_optimize.py
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from scipy.optimize import minimize
from shockheat import Scenario, simulate
from shockheat.analysis.comfort import ride_metrics
from shockheat.optimize import DamperDesign, DesignLimits, DesignResult, verify_design
from shockheat.road import HarmonicRoad

TYRE_LOAD_LIMIT = 0.1
SCALE = 1000.0  # N*s/m per unit of the SLSQP variables
#: Relative distance to IPOPT's objective (on the core) at which SLSQP counts as arrived.
SAME_OBJECTIVE = 1e-3
FD_STEP = 1e-3  # finite-difference step of SLSQP, in units of SCALE
#: The targets this benchmark reports against: the standard problem within 60 s on this machine,
#: and at least 20 times faster than SLSQP with finite differences to the same objective.
TARGET_SECONDS = 60.0
TARGET_RATIO = 20.0


def scenario(duration: float) -> Scenario:
    road = HarmonicRoad.iso8608("B", seed=1)
    return Scenario(vehicle="zastava1100-consistent", speed=10.0, road=road, duration=duration)


def on_core(drive: Scenario, values: dict[str, float]) -> dict[str, float]:
    """Heat [W] and ride metrics of the real model (C++ core, CVODES) with these parameter values [SI]."""
    result = simulate(dataclasses.replace(drive, output_step=1e-3, parameters=values))
    return {"heat": result.mean_heat_flux, **dataclasses.asdict(ride_metrics(result))}


def limits_for(base: Scenario) -> DesignLimits:
    """No loss of comfort against the vehicle's damper on this record (the core's value)."""
    today = ride_metrics(simulate(dataclasses.replace(base, output_step=1e-3)))
    return DesignLimits(weighted_acceleration_rms=today.weighted_acceleration_rms, tyre_load_ratio=TYRE_LOAD_LIMIT)


def ipopt_growth() -> None:
    print("IPOPT, exact Hessian, RK4 2 ms, switch smoothed over 5 mm/s")
    print(
        f"{'record [s]':>10} {'steps':>6} {'a_w limit':>9} {'iterations':>10} {'last solve [s]':>14} {'total [s]':>9} {'heat [W]':>17}"
    )
    for duration in (2.56, 5.12, 10.24):
        limits = limits_for(scenario(duration))
        start = time.perf_counter()
        result = DamperDesign(scenario(duration), limits=limits).solve()
        total = time.perf_counter() - start
        steps = round(duration / 0.002)
        print(
            f"{duration:10.2f} {steps:6d} {limits.weighted_acceleration_rms:9.4f} {result.iterations:10d} "
            f"{result.solve_time:14.2f} {total:9.2f} {result.initial_objective:7.4f} -> {result.objective:7.4f}"
        )


def slsqp_baseline(
    design: DesignResult, problem: DamperDesign, fixed: dict[str, float], limits: DesignLimits, ipopt_time: float
) -> None:
    """SLSQP over core simulations (finite differences) from IPOPT's start, against IPOPT's optimum
    re-simulated on the core: the time to reach its heat (within :data:`SAME_OBJECTIVE`), or
    SLSQP's best feasible heat and its time."""
    drive, variables = problem.scenario, problem.design_variables
    target = on_core(drive, {**fixed, **design.values})
    print(
        f"  IPOPT's optimum on the core: heat {target['heat']:.5g} W, a_w {target['weighted_acceleration_rms']:.5g} m/s^2"
    )
    cache: dict[tuple[float, ...], dict[str, float]] = {}
    log: list[tuple[float, float, bool]] = []
    began = time.perf_counter()

    def metrics(x: np.ndarray) -> dict[str, float]:
        key = tuple(float(v) for v in x)
        if key not in cache:
            values = {var.name: key[i] * var.scale for i, var in enumerate(variables)}
            cache[key] = m = on_core(drive, {**fixed, **values})
            feasible = all(m[k] <= limit * (1 + 1e-6) for k, limit in limits.active().items())
            log.append((time.perf_counter() - began, m["heat"], feasible))
        return cache[key]

    constraints = [
        {"type": "ineq", "fun": lambda x, k=k, limit=limit: 1.0 - metrics(x)[k] / limit}
        for k, limit in limits.active().items()
    ]
    x0 = np.array([design.initial_values[v.name] / v.scale for v in variables])
    sol = minimize(
        lambda x: metrics(x)["heat"] / target["heat"],
        x0,
        method="SLSQP",
        bounds=[(v.lower / v.scale, v.upper / v.scale) for v in variables],
        constraints=constraints,
        # forward differences of FD_STEP * scale (1 N*s/m): well above the noise of CVODES at rtol
        # 1e-6 (SciPy's default, 1.5e-8 of a unit, differences that noise and stops at the start)
        options={"maxiter": 100, "ftol": 1e-9, "eps": FD_STEP},
    )
    slsqp_time = time.perf_counter() - began
    reached = [t for t, heat, ok in log if ok and heat <= target["heat"] * (1 + SAME_OBJECTIVE)]
    best = min((heat for _, heat, ok in log if ok), default=float("nan"))
    print(f"  SLSQP over core simulations (finite differences, {len(variables)} decisions): {sol.message} after "
          f"{sol.nit} iterations, {len(cache)} simulations ({1e3 * slsqp_time / max(len(cache), 1):.0f} ms each), "
          f"{slsqp_time:.2f} s; best feasible heat {best:.5g} W")  # fmt: skip
    if reached:
        ratio = reached[0] / ipopt_time
        verdict = "met" if ratio >= TARGET_RATIO else "MISSED"
        print(f"  reached IPOPT's heat (within {SAME_OBJECTIVE:g}) after {reached[0]:.2f} s: time SLSQP / IPOPT = "
              f"{ratio:.2f}; target >= {TARGET_RATIO:g}: {verdict}")  # fmt: skip
    else:
        print(f"  never reached IPOPT's heat {target['heat']:.5g} W within {SAME_OBJECTIVE:g} (best feasible "
              f"{best:.5g} W, {best / target['heat'] - 1:+.2%}); it stopped after {slsqp_time / ipopt_time:.2f} "
              f"times IPOPT's time: no time ratio to the same objective exists, and the target >= "
              f"{TARGET_RATIO:g} is judged MISSED on wall time alone")  # fmt: skip


def piecewise_problem(base: Scenario, limits: DesignLimits) -> None:
    """The piecewise-linear characteristic (4 rebound + 4 compression slopes): IPOPT against SLSQP."""
    problem = DamperDesign.piecewise(base, limits=limits)
    start = time.perf_counter()
    design = problem.solve()
    ipopt_time = time.perf_counter() - start
    print(f"\npiecewise characteristic ({len(problem.design_variables)} slopes), IPOPT "
          f"(Hessian: {problem.hessian_method()}):\n" + design.summary())  # fmt: skip
    print(
        f"  solved in {ipopt_time:.2f} s (best local solve {design.iterations} iterations, {design.solve_time:.2f} s)"
    )
    slsqp_baseline(design, problem, {}, limits, ipopt_time)


def main() -> None:
    ipopt_growth()
    base = scenario(10.24)
    sigma = simulate(base).sigma_dz
    limits = limits_for(base)
    start = time.perf_counter()
    design = DamperDesign(base, limits=limits).solve()
    ipopt_time = time.perf_counter() - start
    print("\nstandard problem, IPOPT:\n" + design.summary())
    verdict = "met" if ipopt_time <= TARGET_SECONDS else "MISSED"
    print(f"  standard problem (10.24 s record) solved in {ipopt_time:.2f} s: target <= {TARGET_SECONDS:g} s {verdict}")

    slsqp_baseline(design, DamperDesign(base, limits=limits), {"sigma_dz": sigma}, limits, ipopt_time)
    piecewise_problem(base, limits)

    # ------------------------------------------------------------------ stationarity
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
