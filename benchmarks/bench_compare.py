"""Speed of ``shockheat compare`` on a 60 s, 200 Hz vehicle file (target: at most 2 s).

The file: the model's own drive on an iso-C road at 15 m/s with the observables' sensor noise
on a1, a2, dz, F_sh and two auxiliary channels, written and read back as a measurement CSV. The
timed call is the whole comparison from the file (read, simulate, every locator view, the JSON);
the figures are timed apart (one PNG per view, rendering dominates). Best of three.

    python benchmarks/bench_compare.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "compare"))
from shockheat.compare import compare, write_json  # noqa: E402
from shockheat.compare.figures import write_figures  # noqa: E402
from synthetic import vehicle_measurement, with_channels, write  # noqa: E402

TARGET_S = 2.0


def best_time(fn, repeats=3):
    best, out = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def main() -> None:
    measurement, _ = vehicle_measurement(duration=60.0, rate=200.0, seed=0)
    rng = np.random.default_rng(0)
    n = measurement.t.size
    measurement = with_channels(measurement, I_valve=rng.standard_normal(n), Y=rng.standard_normal(n))
    with tempfile.TemporaryDirectory() as tmp:
        path = write(measurement, Path(tmp) / "drive.csv")
        compare(path)  # compile and cache the model once, outside the timing

        def run():
            c = compare(path)
            write_json(c, Path(tmp) / "report.json")
            return c

        elapsed, comparison = best_time(run)
        figures, _ = best_time(lambda: write_figures(comparison, Path(tmp) / "figures"), repeats=1)
    print(
        f"compare, 60 s at 200 Hz ({n} samples, {len(comparison.compared)} channels, 2 auxiliary): "
        f"{elapsed:.2f} s (target <= {TARGET_S:.0f} s) {'OK' if elapsed <= TARGET_S else 'SLOW'}"
    )
    print(f"figures (one PNG per view): {figures:.2f} s, not part of the target")


if __name__ == "__main__":
    main()
