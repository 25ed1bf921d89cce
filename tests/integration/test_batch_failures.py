"""A batch survives one failed scenario: the failure says which and why, the rest is returned.

The diverging case is Table 1 read with dv in cm/s (the paper reproduction's reading
``literal/cm-s``): its damper then injects a hundred times more energy and the state blows up
within 3 s. The results of the other scenarios must be those of running them alone (the core is
deterministic, so to the last digit).
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat.engine import SolverError
from shockheat.parameters import load_parameter_set
from shockheat.simulation import (
    BatchError,
    BatchResult,
    Scenario,
    SigmaDzConvergenceError,
    SimulationFailure,
    SimulationResult,
    pass_state,
    simulate,
    simulate_many,
)

DIVERGING = load_parameter_set("zastava1100-paper").replace(velocity_unit="cm/s", sigma_dz=0.01)


def _batch() -> list[Scenario]:
    return [
        Scenario(duration=4.0, label="consistent 10 m/s"),
        Scenario(vehicle=DIVERGING, duration=4.0, method="rk4", label="literal, dv in cm/s"),
        Scenario(duration=4.0, speed=20.0, label="consistent 20 m/s"),
    ]


def test_one_diverging_scenario_does_not_lose_the_batch() -> None:
    scenarios = _batch()
    batch = simulate_many(scenarios, threads=2)
    assert isinstance(batch, BatchResult) and len(batch) == 3 and not batch.ok
    assert list(batch.failures) == [1]
    failure = batch.failures[1]
    assert isinstance(failure, SimulationFailure) and batch[1] is failure
    assert failure.label == "literal, dv in cm/s" and failure.index == 1
    assert failure.flag == "nonfinite" and 0.0 < failure.t < 4.0
    assert isinstance(failure.error, SolverError)
    assert str(failure).startswith("literal, dv in cm/s: RK4 failed at t = ")
    assert not failure.cause.startswith("request ")  # the batch's index prefix is taken off
    assert [r.scenario.label for r in batch.results] == ["consistent 10 m/s", "consistent 20 m/s"]
    for i in (0, 2):
        alone = simulate(scenarios[i])
        item = batch[i]
        assert isinstance(item, SimulationResult)
        np.testing.assert_array_equal(item["A"], alone["A"])
    with pytest.raises(BatchError, match=r"1 scenario\(s\) failed: literal, dv in cm/s: RK4 failed"):
        batch.raise_for_failures()


def test_single_scenario_raises_with_its_label() -> None:
    with pytest.raises(SolverError, match=r"^literal, dv in cm/s: RK4 failed at t = ") as err:
        simulate(_batch()[1])
    assert err.value.flag == "nonfinite" and 0.0 < err.value.t < 4.0


def test_sigma_dz_not_converging_is_that_scenarios_failure(monkeypatch: pytest.MonkeyPatch) -> None:
    # No iteration allowed after the first pass: the iterated sigma_dz (0.01 m to start, the
    # std of dz is a few mm) cannot have converged, while a fixed sigma_dz needs no iteration.
    monkeypatch.setattr(pass_state, "SIGMA_DZ_MAX_ITERATIONS", 0)
    scenarios = [Scenario(duration=2.0, label="iterated"),
                 Scenario(duration=2.0, parameters={"sigma_dz": 0.004}, label="fixed")]  # fmt: skip
    batch = simulate_many(scenarios)
    assert list(batch.failures) == [0]
    failure = batch.failures[0]
    assert failure.flag == "sigma_dz_not_converged" and isinstance(failure.error, SigmaDzConvergenceError)
    assert str(failure).startswith("iterated: sigma_dz did not converge in 0 iterations")
    assert isinstance(batch[1], SimulationResult) and batch[1].sigma_dz == 0.004
    with pytest.raises(SigmaDzConvergenceError, match=r"^iterated: sigma_dz did not converge"):
        simulate(scenarios[0])


def test_input_errors_still_raise_before_anything_runs() -> None:
    with pytest.raises(ValueError, match=r"unknown parameters \['no_such'\]"):
        simulate_many([Scenario(duration=1.0), Scenario(duration=1.0, parameters={"no_such": 1.0})])


def test_a_road_failing_in_a_later_segment_fails_that_run_alone() -> None:
    """Each segment's road table is built when the run reaches it: an error of a later segment's
    table is the failure of its run alone, and the other runs of the batch are those of running
    them alone."""
    from shockheat.errors import RoadProfileError
    from shockheat.road import FlatRoad

    class EndsAt30m(FlatRoad):  # at 10 m/s the road ends 3 s into the drive
        def sample(self, x0: float, dx: float, n_points: int) -> tuple[np.ndarray, np.ndarray]:
            if x0 + dx * (n_points - 1) > 30.0:
                raise RoadProfileError("the test road ends at 30 m", key="road")
            return super().sample(x0, dx, n_points)

    broken = Scenario(duration=4.0, segment_duration=1.0, road=EndsAt30m(), method="rk4", label="short road")
    fine = Scenario(duration=4.0, segment_duration=1.0, method="rk4", label="default road")
    batch = simulate_many([broken, fine], threads=1)
    failure, result = batch[0], batch[1]
    assert isinstance(failure, SimulationFailure) and "the test road ends at 30 m" in str(failure.error)
    assert isinstance(result, SimulationResult)
    alone = simulate(fine)
    assert np.array_equal(result["z2"], alone["z2"]) and np.array_equal(result["A"], alone["A"])
