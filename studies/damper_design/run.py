#!/usr/bin/env python3
"""Damper design for least heat: writes figures/, tables/ and REPORT.md beside this script.

    python studies/damper_design/run.py           # the study (a few minutes on 2 cores)
    python studies/damper_design/run.py --quick   # a smoke run: one short drive (under a minute)

The computation is :func:`shockheat.optimize.study.run_design_study`, the report
:func:`shockheat.optimize.study_report.write_report`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    from shockheat.optimize.study import StudyConfig, run_design_study
    from shockheat.optimize.study_report import write_report

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one short drive, one limit")
    parser.add_argument("--out", default=str(HERE), help="output folder (default: beside this script)")
    args = parser.parse_args(argv)
    config = StudyConfig()
    if args.quick:
        config = StudyConfig(duration=0.64, speeds=(10.0,), mileages=(0.0,), comfort_factors=(1.2,))
    try:
        report = write_report(run_design_study(config), Path(args.out))
    except (ValueError, FileNotFoundError, RuntimeError) as err:
        print(f"run.py: error: {err}", file=sys.stderr)
        return 2
    print(f"wrote {report}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
