#!/usr/bin/env python3
"""Reproduce the paper: writes figures/, tables/ and REPORT.md beside this script.

The paper: M. Demić, Đ. Diligenski, M. Milovanović, Journal of Applied Engineering Science,
Vol. 11, No. 1, article 246.

    python studies/paper_reproduction/run.py            # the full study (a few minutes, 2 cores)
    python studies/paper_reproduction/run.py --quick    # a smoke run (seconds)

Every option of ``shockheat reproduce-paper`` is accepted; ``--out`` defaults to this folder.
Importable: ``run(argv)`` returns the :class:`shockheat.reproduction.StudyResults`.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run(argv: list[str] | None = None):
    from shockheat.cli import build_parser, study_config_from_args
    from shockheat.reproduction import run_study

    args = build_parser().parse_args(["reproduce-paper", "--out", str(HERE), *(argv or [])])
    return run_study(study_config_from_args(args), Path(args.out))


def main(argv: list[str] | None = None) -> int:
    try:
        run(sys.argv[1:] if argv is None else argv)
    except (ValueError, FileNotFoundError, RuntimeError) as err:
        print(f"run.py: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
