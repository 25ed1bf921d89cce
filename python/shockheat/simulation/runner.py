"""Running scenarios on the C++ core, those of one model as one threaded batch.

>>> from shockheat import Scenario, simulate
>>> result = simulate(Scenario(vehicle="zastava1100-paper", speed=10.0, duration=10.24))
>>> result.mean_heat_flux          # W, eq. 9            # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..codegen import content_hash
from ..engine import CoreRequest, load_core_model, run
from ..errors import ParameterError
from ..model import QuarterCar
from ..road import RoadTable
from .result import SimulationResult
from .scenario import Scenario

#: Relative change of sigma_dz between iterations at which the iteration stops.
SIGMA_DZ_TOLERANCE = 1e-3
SIGMA_DZ_MAX_ITERATIONS = 30
#: sigma_dz [m] to start the iteration from, and to keep where dz does not move.
SIGMA_DZ_START = 0.01


def simulate(scenario: Scenario, sensitivities: Sequence[str] = ()) -> SimulationResult:
    """Simulate one scenario (see :func:`simulate_many`)."""
    return simulate_many([scenario], sensitivities=sensitivities)[0]


def simulate_many(
    scenarios: Sequence[Scenario],
    threads: int = 2,
    sensitivities: Sequence[str] = (),
    progress: Callable[[int, int], None] | None = None,
) -> list[SimulationResult]:
    """Simulate scenarios on the C++ core, those of one model as one threaded batch.

    Every run starts at rest at the rest point ``x0(p)`` of its parameters
    (:meth:`~shockheat.model.QuarterCar.rest_point`), standing on the road where it starts.

    ``sensitivities``: parameter names for forward sensitivities of every output channel
    (CVODES). They are total derivatives: they start from ``dx0/dp`` of the rest point, so they
    include how the start moves with the parameter. Where the parameter set asks for
    ``sigma_dz = "iterate"``, each scenario is re-run with sigma_dz set to the standard deviation
    of its dz until it changes by less than :data:`SIGMA_DZ_TOLERANCE` relatively; the
    sensitivities then hold sigma_dz at its converged value (the dependence of the converged
    sigma_dz on the parameters is not included). ``progress(done, total)`` is called after each
    batch.
    """
    if isinstance(scenarios, Scenario):
        raise TypeError("simulate_many takes a sequence of scenarios; use simulate() for one")
    scenarios = list(scenarios)
    if not scenarios:
        return []
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be an integer >= 1, got {threads!r}")
    jobs = [_Job.prepare(s, sensitivities) for s in scenarios]
    results: list[SimulationResult | None] = [None] * len(jobs)
    for _ in range(SIGMA_DZ_MAX_ITERATIONS + 1):
        pending = [i for i, job in enumerate(jobs) if results[i] is None]
        if not pending:
            break
        by_model: dict[str, list[int]] = {}
        for i in pending:
            by_model.setdefault(content_hash(jobs[i].model), []).append(i)
        for indices in by_model.values():
            handle = load_core_model(jobs[indices[0]].model)
            outs = run(handle, [jobs[i].request() for i in indices], threads)
            for i, out in zip(indices, outs):
                results[i] = jobs[i].finish(out)
        if progress is not None:
            progress(sum(r is not None for r in results), len(results))
    done = [r for r in results if r is not None]
    if len(done) != len(results):  # pragma: no cover - the iteration contracts quickly
        raise RuntimeError(f"sigma_dz did not converge in {SIGMA_DZ_MAX_ITERATIONS} iterations")
    return done


@dataclass
class _Job:
    scenario: Scenario
    model: QuarterCar
    p: np.ndarray
    road: RoadTable
    t_out: np.ndarray
    sens_indices: list[int]
    iterate_sigma: bool
    iterations: int = 0

    @classmethod
    def prepare(cls, scenario: Scenario, sensitivities: Sequence[str]) -> _Job:
        model = scenario.model()
        p = scenario.parameter_vector(model)
        names = model.parameter_names
        unknown = [s for s in sensitivities if s not in names]
        if unknown:
            raise ParameterError(f"no parameters {unknown} for sensitivities; this model has {names}", key=unknown[0])
        iterate = (
            scenario.parameter_set().sigma_dz == "iterate" and "sigma_dz" not in scenario.parameters
            and "sigma_dz" in names  # a damper without a position factor has none
        )  # fmt: skip
        if iterate:
            p[names.index("sigma_dz")] = SIGMA_DZ_START
        return cls(scenario, model, p, scenario.road_table(), scenario.output_times(),
                   [names.index(s) for s in sensitivities], iterate)  # fmt: skip

    def request(self) -> CoreRequest:
        x0 = self.model.rest_point(self.p)
        sx0 = self.model.rest_point_sensitivity(self.p, x0)[:, self.sens_indices] if self.sens_indices else None
        x0[0] += self.road.zr[0]  # the car stands, at rest, on the road where it starts (independent of p)
        x0[1] += self.road.zr[0]
        s = self.scenario
        return CoreRequest(
            p=self.p, x0=x0, t_out=self.t_out, road_t0=self.road.t0, road_dt=self.road.dt,
            road_zr=self.road.zr, road_zr_dot=self.road.zr_dot, method=s.method, rtol=s.rtol, atol=s.atol,
            fixed_step=s.fixed_step, max_steps=s.max_steps, sens_params=self.sens_indices, sx0=sx0,
        )  # fmt: skip

    def finish(self, out: dict[str, Any]) -> SimulationResult | None:
        names = self.model.output_names
        y = np.asarray(out["y"])
        channels = {n: y[:, j].copy() for j, n in enumerate(names)}
        names_p = self.model.parameter_names
        sigma_used = float(self.p[names_p.index("sigma_dz")]) if "sigma_dz" in names_p else None
        if self.iterate_sigma and sigma_used is not None:
            sigma_new = float(np.std(channels["dz"]))
            self.iterations += 1
            if sigma_new > 1e-9 and abs(sigma_new - sigma_used) > SIGMA_DZ_TOLERANCE * sigma_new:
                self.p[names_p.index("sigma_dz")] = sigma_new
                return None
        sens = {}
        if self.sens_indices:
            S = np.asarray(out["sens"])
            sens = {n: S[:, j, :].copy() for j, n in enumerate(names)}
        units = {q.name: q.unit for q in self.model.outputs}
        return SimulationResult(
            scenario=self.scenario, t=np.asarray(out["t"]).copy(), channels=channels, units=units,
            parameters=dict(zip(self.model.parameter_names, self.p.tolist())), sigma_dz=sigma_used,
            stats=dict(out.get("stats", {}), sigma_dz_iterations=self.iterations),
            sensitivities=sens,
            sensitivity_parameters=tuple(self.model.parameter_names[i] for i in self.sens_indices),
        )  # fmt: skip


def with_label(scenario: Scenario, label: str) -> Scenario:
    """A copy of ``scenario`` carrying ``label`` (used in plots and tables)."""
    return replace(scenario, label=label)


def core_request(scenario: Scenario) -> tuple[QuarterCar, CoreRequest]:
    """The model and the core request of ``scenario`` as :func:`simulate` would first send it
    (``sigma_dz`` at its starting value when it is iterated): for benchmarks and low-level use."""
    job = _Job.prepare(scenario, ())
    return job.model, job.request()
