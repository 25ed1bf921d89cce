"""The design NLP compiled to C: one library per problem shape, kept in the cache and reused for
every record of that length; where it cannot be built, the same NLP runs uncompiled.

The casadi engine (`engine="casadi"`) on the reduced problem of ``test_optimize.py`` (1.28 s, 640
RK4 steps: compiled only when asked).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from shockheat import Scenario
from shockheat.optimize import DamperDesign, DesignLimits, DesignResult
from shockheat.optimize.compiled_nlp import CompilationWarning
from shockheat.road import road_from_name

DURATION = 1.28
LIMITS = DesignLimits(weighted_acceleration_rms=0.36, tyre_load_ratio=0.1)


def drive(seed: int) -> Scenario:
    road = road_from_name("iso-B", 10.0, DURATION, seed=seed)
    return Scenario(vehicle="zastava1100-consistent", speed=10.0, road=road, duration=DURATION)


def assert_same_design(result: DesignResult, reference: DesignResult) -> None:
    # the same functions in another arithmetic order: the same optimum to IPOPT's tolerance
    assert result.converged, result.status
    assert result.objective == pytest.approx(reference.objective, rel=1e-6)
    for name, value in reference.values.items():
        assert result.values[name] == pytest.approx(value, rel=1e-4), name


def libraries(cache: Path) -> list[Path]:
    return sorted((cache / "nlp").glob("damper_design-*.so"))


def test_one_compiled_library_serves_every_record_of_one_length(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(tmp_path))
    DamperDesign(drive(1), limits=LIMITS, engine="casadi", jit=True).solve()
    built = libraries(tmp_path)
    assert len(built) == 1
    # another road and other limits, same length and decisions: the library found, nothing built
    # (0.49 m/s^2: between the least reachable on this record, 0.473, and its vehicle's, 0.502)
    limits = dataclasses.replace(LIMITS, weighted_acceleration_rms=0.49)
    compiled = DamperDesign(drive(2), limits=limits, engine="casadi", jit=True).solve()
    assert libraries(tmp_path) == built
    # the reference: the same NLP run by CasADi's virtual machine, no compiled code at all
    reference = DamperDesign(drive(2), limits=limits, engine="casadi", jit=False).solve()
    assert_same_design(compiled, reference)
    assert compiled.initial_objective == pytest.approx(reference.initial_objective, rel=1e-12)


def test_a_cache_that_cannot_be_written_leaves_the_nlp_uncompiled(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder", encoding="utf-8")
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(blocked))
    with pytest.warns(CompilationWarning, match="runs uncompiled.*the cache folder"):
        result = DamperDesign(drive(1), limits=LIMITS, engine="casadi", jit=True).solve()
    assert blocked.read_text(encoding="utf-8") == "not a folder"
    assert_same_design(result, DamperDesign(drive(1), limits=LIMITS, engine="casadi", jit=False).solve())
