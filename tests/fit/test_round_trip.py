"""The round trip: records simulated with known parameters plus the observables' sensor noise
(a1 0.15 m/s², a2 0.03 m/s², dz 0.1 mm, F_sh 4 N), fitted back from a start 10-20 % off. The
true values must lie inside the reported 95 % intervals in at least 90 % of the (parameter, seed)
pairs (an interval that is right covers 95 %; 90 % leaves room for the chance of a few misses
among 32 and 24 pairs), and the fit must bring the residual down to the noise: NRMSE after
below NRMSE before on every channel."""

from __future__ import annotations

import numpy as np
from records import dyno_record, vehicle_record
from shockheat.fit import FitProblem, estimate
from shockheat.simulation import Scenario

NOMINAL = dict(zip(Scenario().model().parameter_names, Scenario().parameter_vector().tolist()))
#: sigma_dz [m] of the truth, held by the fit as given (the rule for a measured dz is tested apart).
SIGMA_DZ = 0.0094


def _coverage(kind: str, free: list[str], seeds: range) -> float:
    truth = {"sigma_dz": SIGMA_DZ, **{n: NOMINAL[n] for n in free}}
    inside = []
    for seed in seeds:
        record = vehicle_record(truth, seed) if kind == "vehicle" else dyno_record(truth, seed)
        rng = np.random.default_rng(100 + seed)
        start = {n: NOMINAL[n] * (1 + rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 0.2)) for n in free}
        result = estimate(FitProblem([record], free=free, fixed={**start, "sigma_dz": SIGMA_DZ}))
        assert result.success and not result.unidentifiable
        for name in free:
            interval = result.ci95[name]
            assert interval is not None
            inside.append(interval[0] <= truth[name] <= interval[1])
        assert all(result.nrmse_after[c] < result.nrmse_before[c] for c in result.nrmse_before)
    coverage = float(np.mean(inside))
    print(f"{kind}: {sum(inside)} of {len(inside)} (parameter, seed) pairs inside the 95 % interval ({coverage:.0%})")
    return coverage


def test_vehicle_round_trip_covers_the_truth():
    """Quarter car, 20 s at 100 Hz on ISO 8608 class C at 15 m/s, 8 seeds of road and noise."""
    assert _coverage("vehicle", ["m2", "k_rebound", "k_compression", "c3"], range(8)) >= 0.9


def test_dyno_round_trip_covers_the_truth():
    """Damper dyno, 10 s at 500 Hz of four sines, 8 seeds of phases and noise."""
    assert _coverage("damper_dyno", ["k_rebound", "k_compression", "k6"], range(8)) >= 0.9
