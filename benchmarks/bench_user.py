"""The speed a user feels, each figure beside its target, in one run.

1. Python overhead per ``simulate()`` call of the paper scenario (10.24 s of the 400-harmonic
   good-asphalt road, outputs every 0.01 s) for a model already loaded: the wall time of the call
   minus the core's own integration time (``stats["wall_time_s"]``, the baseline measured in the
   same call). Target <= 1 ms. Also with new parameter values every call (a fit), which must solve
   the rest point again.
2. ``read_measurement`` of 10^6 rows x 8 channels (written by ``write_measurement``), against a bare
   ``numpy.loadtxt`` of the same file. Target <= 3 s.
3. A 1-hour drive with ``damper_temperature`` (consistent set, 10 m/s), end to end: RK4 (target
   <= 1 s) and CVODES (target <= 5 s; the default ``multistep="auto"`` takes Adams here, and BDF,
   the family of earlier versions, is run beside it as the baseline); "cold" builds the road
   tables (a new road object), "warm" reuses them; the core's own time beside it. The synthesis
   of the hour's segment tables alone (the core's ``sample_harmonics``) is printed first.

    python benchmarks/bench_user.py [--quick]

``--quick`` shortens the measurement file and the drive tenfold (a smoke run; targets not judged).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from shockheat import Scenario, simulate
from shockheat.io import read_measurement, write_measurement
from shockheat.road import polyharmonic_good_asphalt

PAPER = dict(vehicle="zastava1100-paper", speed=10.0, duration=10.24, parameters={"sigma_dz": 0.005})


def verdict(value: float, target: float) -> str:
    return f"{'meets' if value <= target else 'MISSES'} target <= {target:g}"


def overhead_per_call(method: str, calls: int, vary_parameters: bool) -> tuple[float, float, float, float]:
    """Median wall time per call, median core time, median and least overhead [s] over ``calls``
    calls (the least: the Python work itself, without the scheduling noise of a busy machine)."""
    simulate(Scenario(method=method, **PAPER))  # loads the model, builds the road table
    walls, cores = [], []
    for i in range(calls):
        parameters = dict(PAPER["parameters"])
        if vary_parameters:  # as a fit does: a new spring stiffness every call
            parameters["c1"] = 8000.0 * (1.0 + 1e-3 * i)
        scenario = Scenario(method=method, **{**PAPER, "parameters": parameters})
        start = time.perf_counter()
        result = simulate(scenario)
        walls.append(time.perf_counter() - start)
        cores.append(float(result.stats["wall_time_s"]))
    overheads = [w - c for w, c in zip(walls, cores)]
    return statistics.median(walls), statistics.median(cores), statistics.median(overheads), min(overheads)


def reader(rows: int) -> tuple[float, float]:
    """Seconds to read ``rows`` x 8 channels with read_measurement and with numpy.loadtxt."""
    rng = np.random.default_rng(0)
    t = np.arange(rows) * 1e-3
    names = ["zr", "z1", "z2", "F_sh", "F_t", "a1", "a2", "P"]
    units = {"zr": "m", "z1": "m", "z2": "m", "F_sh": "N", "F_t": "N", "a1": "m/s^2", "a2": "m/s^2", "P": "W"}
    channels = {n: rng.normal(0.0, 1.0, rows) for n in names}
    metadata = {"speed_m_s": 10.0, "mileage_km": 0.0, "vehicle": "bench", "kind": "vehicle", "description": "bench"}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.csv"
        write_measurement(path, t, channels, units, metadata)
        start = time.perf_counter()
        m = read_measurement(path)
        t_read = time.perf_counter() - start
        assert m.t.size == rows
        start = time.perf_counter()
        np.loadtxt(path, delimiter=",", skiprows=1)
        t_loadtxt = time.perf_counter() - start
    return t_read, t_loadtxt


def long_drive(method: str, duration: float, multistep: str = "auto") -> dict[str, float]:
    """End-to-end seconds of a thermal drive, cold (new road) and warm (its tables cached)."""
    road = polyharmonic_good_asphalt(seed=11)  # a new object: its tables are not cached yet
    scenario = Scenario(vehicle="zastava1100-consistent", speed=10.0, duration=duration, road=road, method=method,
                        effects=("damper_temperature",), parameters={"sigma_dz": 0.005},
                        max_steps=20_000_000, multistep=multistep)  # fmt: skip
    simulate(Scenario(vehicle="zastava1100-consistent", effects=("damper_temperature",), duration=0.1))  # load
    figures = {}
    for run in ("cold", "warm"):
        start = time.perf_counter()
        result = simulate(scenario)
        figures[run] = time.perf_counter() - start
        figures[f"{run}_core"] = float(result.stats["wall_time_s"])
        figures["steps"] = float(result.stats["steps"])
    figures["T_rise_K"] = float(result["T_sh"][-1] - result["T_sh"][0])
    figures["heat_W"] = result.mean_heat_flux
    return figures


def road_synthesis(duration: float) -> float:
    """Seconds to build the road tables of a ``duration`` [s] drive's 100 s segments at 10 m/s
    and 1 ms, through Road.time_table (no cache)."""
    road = polyharmonic_good_asphalt(seed=12)
    start = time.perf_counter()
    for t0 in np.arange(0.0, duration, 100.0):
        road.time_table(10.0, min(t0 + 100.0, duration), dt=1e-3, t0=float(t0))
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a tenth of the rows and of the drive")
    quick = parser.parse_args(argv).quick
    scale = 0.1 if quick else 1.0

    print("1. Python overhead per simulate() call, paper scenario, model loaded (medians of 30 calls)")
    print(f"   {'path':<34}{'call [ms]':>10}{'core [ms]':>10}{'overhead [ms]':>15}{'least':>7}  target")
    for method in ("rk4", "cvodes"):
        for vary in (False, True):
            wall, core, overhead, least = overhead_per_call(method, 30, vary)
            what = f"{method}, {'new parameters each call' if vary else 'same scenario'}"
            judged = verdict(overhead * 1e3, 1.0) if not vary else "(information: rest point solved anew)"
            print(f"   {what:<34}{wall * 1e3:>10.2f}{core * 1e3:>10.2f}{overhead * 1e3:>15.2f}{least * 1e3:>7.2f}  "
                  f"{judged}")  # fmt: skip
            if not vary:
                print(f"   {'':<34}(core + overhead) / core = {(core + overhead) / core:.2f}")

    rows = int(1_000_000 * scale)
    t_read, t_loadtxt = reader(rows)
    print(f"\n2. read_measurement, {rows:,} rows x 8 channels")
    print(f"   {t_read:.2f} s ({rows / t_read:,.0f} rows/s), numpy.loadtxt {t_loadtxt:.2f} s "
          f"(read / loadtxt = {t_read / t_loadtxt:.2f}); {verdict(t_read / scale, 3.0)}")  # fmt: skip

    duration = 3600.0 * scale
    print(f"\n3. {duration:g} s drive with damper_temperature, consistent set, 10 m/s, end to end")
    print(
        f"   road tables of the drive (400 harmonics at {duration * 1e3:,.0f} nodes): {road_synthesis(duration):.2f} s"
    )
    drives = {}
    for method, multistep, target in (("rk4", "auto", 1.0), ("cvodes", "auto", 5.0), ("cvodes", "bdf", 5.0)):
        f = drives[method, multistep] = long_drive(method, duration, multistep)
        label = method if method == "rk4" else f"{method}, {multistep}"
        print(f"   {label:<14} cold {f['cold']:7.2f} s (core {f['cold_core']:.2f} s)   warm {f['warm']:7.2f} s "
              f"(core {f['warm_core']:.2f} s, end to end / core = {f['warm'] / f['warm_core']:.2f})   "
              f"T_sh rise {f['T_rise_K']:.2f} K;  cold {verdict(f['cold'] / scale, target)}, "
              f"warm {verdict(f['warm'] / scale, target)}")  # fmt: skip
        print(f"   {'':<14} {f['steps'] / duration:,.0f} steps per simulated second, "
              f"{1e6 * f['warm_core'] / f['steps']:.2f} us of core per step, mean heat flux {f['heat_W']:.7g} W")  # fmt: skip
    auto, bdf = drives["cvodes", "auto"], drives["cvodes", "bdf"]
    print(f"   CVODES auto / BDF: warm end to end {auto['warm'] / bdf['warm']:.2f}, core {auto['warm_core'] / bdf['warm_core']:.2f}, "
          f"heat differs by {abs(auto['heat_W'] / bdf['heat_W'] - 1):.1e} (relative)")  # fmt: skip
    if quick:
        print("\n(--quick: figures of a tenth of the work, scaled up for the verdicts; rerun without it)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
