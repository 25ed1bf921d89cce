"""Running scenarios on the C++ core, segment by segment, those of one model as one threaded batch.

>>> from shockheat import Scenario, simulate
>>> result = simulate(Scenario(speed=10.0, duration=10.24))
>>> result.mean_heat_flux          # W, eq. 9            # doctest: +SKIP

A run is integrated in segments of :attr:`Scenario.segment_duration` (each starts from the state
the one before ended in, with the road table of its own time span), so that neither the road
table nor the outputs of a long drive are ever held at once when they are streamed
(:mod:`~shockheat.simulation.stream`). Where the parameter set asks for
``sigma_dz = "iterate"``, a run is a sequence of passes over the whole drive: sigma_dz is the
standard deviation of dz over the whole record, accumulated segment by segment (a running
standard deviation), and the drive is run again until it changes by less than
:data:`SIGMA_DZ_TOLERANCE` relatively.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from ..codegen import content_hash
from ..engine import CoreRequest, load_core_model, run_each
from ..model import QuarterCar
from .batch import BatchResult, SimulationFailure
from .pass_state import SIGMA_DZ_MAX_ITERATIONS, SIGMA_DZ_START, SIGMA_DZ_TOLERANCE, RunState
from .result import SimulationResult
from .scenario import Scenario

__all__ = [
    "SIGMA_DZ_MAX_ITERATIONS", "SIGMA_DZ_START", "SIGMA_DZ_TOLERANCE", "core_request", "run_states", "simulate",
    "simulate_many", "with_label",
]  # fmt: skip

#: ``progress(simulated, total)``: simulated time done and to do [s], summed over the scenarios.
ProgressCallback = Callable[[float, float], None]


def simulate(scenario: Scenario, sensitivities: Sequence[str] = ()) -> SimulationResult:
    """Simulate one scenario (see :func:`simulate_many`); a failure raises its exception, the
    message starting with the scenario's label (or a description of the scenario)."""
    outcome = simulate_many([scenario], threads=1, sensitivities=sensitivities)[0]
    if isinstance(outcome, SimulationFailure):
        outcome.reraise()
    return outcome


def simulate_many(
    scenarios: Sequence[Scenario],
    threads: int = 2,
    sensitivities: Sequence[str] = (),
    progress: ProgressCallback | None = None,
) -> BatchResult:
    """Simulate scenarios on the C++ core, those of one model as one threaded batch.

    Every run starts at rest at the rest point ``x0(p)`` of its parameters
    (:meth:`~shockheat.model.QuarterCar.rest_point`), standing on the road where it starts.
    Returns a :class:`~shockheat.simulation.BatchResult` in the order of ``scenarios``: a
    scenario whose integration fails or whose sigma_dz iteration does not converge is a
    :class:`~shockheat.simulation.SimulationFailure` in its place (label, cause, time reached,
    flag) and the others run on. A scenario the user got wrong (an unknown parameter, say)
    raises its :class:`~shockheat.errors.InputError` before anything runs.

    ``sensitivities``: parameter names for forward sensitivities of every output channel
    (CVODES). They are total derivatives: they start from ``dx0/dp`` of the rest point, so they
    include how the start moves with the parameter; a run with sensitivities is integrated in
    one segment. Where sigma_dz is iterated, the sensitivities hold it at its converged value
    (the dependence of the converged sigma_dz on the parameters is not included).
    ``progress(simulated, total)`` [s] is called after every segment (see
    :class:`~shockheat.simulation.ProgressBar`).
    """
    if isinstance(scenarios, Scenario):
        raise TypeError("simulate_many takes a sequence of scenarios; use simulate() for one")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be an integer >= 1, got {threads!r}")
    states = [RunState.prepare(i, s, sensitivities, sink=None) for i, s in enumerate(scenarios)]
    run_states(states, threads, progress)
    return BatchResult([state.outcome() for state in states])


def run_states(states: Sequence[RunState], threads: int, progress: ProgressCallback | None = None) -> None:
    """Drive the runs to their end: pass after pass, segment k of every unfinished run as one
    batch per model, until each has converged or failed."""
    handles: dict[str, object] = {}
    models: dict[str, QuarterCar] = {}
    for state in states:
        key = content_hash(state.model)
        models.setdefault(key, state.model)
        state.model_key = key
    done_time = 0.0
    while True:
        active = [s for s in states if not s.finished]
        if not active:
            return
        for s in active:
            s.start_pass()
        while True:
            stepping = [s for s in active if not s.finished and not s.pass_complete]
            if not stepping:
                break
            by_model: dict[str, list[RunState]] = {}
            for s in stepping:
                by_model.setdefault(s.model_key, []).append(s)
            for key, group in by_model.items():
                if key not in handles:
                    handles[key] = load_core_model(models[key])
                requests: list[CoreRequest] = []
                members: list[RunState] = []
                for s in group:
                    try:
                        requests.append(s.next_request())
                        members.append(s)
                    except Exception as err:  # noqa: BLE001 - a segment that cannot start is this run's failure
                        s.fail(err)
                for s, out in zip(members, run_each(handles[key], requests, threads)):
                    if isinstance(out, Exception):
                        s.fail(out)
                    else:
                        done_time += s.absorb(out)
            if progress is not None:
                progress(done_time, done_time + sum(s.remaining_time() for s in states if not s.finished))
        for s in active:
            if not s.finished:
                s.end_pass()


def with_label(scenario: Scenario, label: str) -> Scenario:
    """A copy of ``scenario`` carrying ``label`` (used in plots, tables and messages)."""
    return replace(scenario, label=label)


def core_request(scenario: Scenario) -> tuple[QuarterCar, CoreRequest]:
    """The model and the core request of the first segment of ``scenario`` as :func:`simulate`
    would first send it (``sigma_dz`` at its starting value when it is iterated): for
    benchmarks and low-level use."""
    state = RunState.prepare(0, scenario, (), sink=None)
    state.start_pass()
    return state.model, state.next_request()
