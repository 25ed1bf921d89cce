"""The time of ``diagnose`` on a vehicle record with the whole library of effects, beside its target.

A 60 s, 200 Hz vehicle record (ISO 8608 class C road at 15 m/s, base parameters offset, the
sensors' noise) hiding ``tyre_damping``, diagnosed against every registered effect that applies
to a vehicle. Target <= 120 s on the development machine (2 cores, shared). Reports the split:
baseline fit, failure location, screen (score tests), refits.

    python benchmarks/bench_diagnose.py [--quick] [--effect NAME]

``--quick`` diagnoses 15 s instead of 60 s (a smoke run; the target is not judged).
"""

from __future__ import annotations

import argparse
import time

from shockheat.diagnosis import diagnose, synthesize

TARGET_S = 120.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 15 s record (the target is not judged)")
    parser.add_argument("--effect", default="tyre_damping", help="the effect the record hides")
    args = parser.parse_args(argv)
    duration = 15.0 if args.quick else 60.0
    record = synthesize([args.effect], "vehicle", seed=1, duration=duration, rate=200.0)
    tic = time.perf_counter()
    result = diagnose([record])
    elapsed = time.perf_counter() - tic
    print(f"diagnose of a {duration:g} s, 200 Hz vehicle record hiding {args.effect}: {elapsed:.1f} s", end="")
    print("" if args.quick else f" ({'meets' if elapsed <= TARGET_S else 'MISSES'} target <= {TARGET_S:g} s)")
    for step, seconds in result.timings.items():
        print(f"  {step:<13} {seconds:6.1f} s")
    candidates = sum(1 for c in result.candidates if c.round == 1)
    refits = sum(1 for c in result.candidates if c.refitted)
    print(
        f"  {candidates} candidates screened in round 1, {refits} refits in all; verdict: {result.verdict['finding']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
