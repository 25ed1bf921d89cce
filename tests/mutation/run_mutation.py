"""Mutation testing of the physics layer with cosmic-ray, on a disposable copy of the package.

The modules under test are every Python file of ``shockheat/model/`` and ``shockheat/parameters/``
(the build-time generator ``_generate_builtin.py`` and ``__init__`` files excepted) and the file
that defines ``steady_temperature_rise`` (the thermal helpers of eqs. 9-10), found by searching
the copy, so no file path of today's layout is written here. For each module a cosmic-ray session
mutates the copy in place and runs :data:`MUTATION_TESTS` against it (``PYTHONPATH`` points at
the copy, the installed compiled core is linked in; see ``sandbox.py``). A mutant is *killed*
when a test fails or the run exceeds the timeout.

The engine warns and recompiles when a built-in model's equations differ from the source tree's,
as every mutant of the equations does: that warning is ignored by message, so only real
assertions kill mutants. Mutants of bitwise, shift, floor-division and modulo operators are not
generated (float arithmetic; they cost time and mirror no slip a person makes here).

``--sample N`` runs N mutants per module drawn with a fixed seed (the rest are marked skipped);
``--sample 0`` runs them all. Prints the kill rate per module and every surviving mutant's diff.

    .venv/bin/python tests/mutation/run_mutation.py --sample 20
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sandbox import REPO, STALE_BUILTIN_WARNING, files_containing, make_copy  # noqa: E402

#: Fast tests that pin the physics layer, cheapest first (pytest stops at the first failure).
MUTATION_TESTS = [
    "tests/unit/test_degradation_mapping.py",
    "tests/unit/test_parameters.py",
    "tests/unit/test_parameter_bounds.py",
    "tests/unit/test_model.py",
    "tests/unit/test_effect_equations.py",
    "tests/unit/test_tyre_statics.py",
    "tests/unit/test_quantities.py",
    "tests/unit/test_model_identity.py",
    "tests/unit/test_model_defaults.py",
    "tests/unit/test_thermal_correlations.py",
    "tests/unit/test_thermal.py",
    "tests/integration/test_velocity_units.py",
    "tests/integration/test_effect_physics.py",
    "tests/integration/test_study_findings.py",
    "tests/integration/test_physics.py::test_rest_stays_at_rest_on_a_flat_road",
    "tests/integration/test_physics.py::test_linear_limit_matches_analytic_transfer_function",
    "tests/integration/test_physics.py::test_energy_balance_road_work_equals_damper_work_plus_stored_energy",
]
EXCLUDED_OPERATORS = [
    r"core/ReplaceBinaryOperator_.*_(FloorDiv|Mod|RShift|LShift|BitOr|BitAnd|BitXor)$",
    r"core/ReplaceBinaryOperator_(FloorDiv|Mod|RShift|LShift|BitOr|BitAnd|BitXor)_.*",
]
NOT_PHYSICS = {"__init__.py", "_generate_builtin.py"}


def modules_under_test(package: Path) -> list[Path]:
    found = [p for folder in ("model", "parameters") for p in sorted((package / folder).rglob("*.py"))]
    found += files_containing(package, "def steady_temperature_rise")
    return [p for p in dict.fromkeys(found) if p.name not in NOT_PHYSICS]


def test_command(timeout_tests: list[str]) -> str:
    tests = " ".join(f"'{t}'" for t in timeout_tests)
    return (f"{sys.executable} -m pytest -x -q --tb=no -p no:cacheprovider -W '{STALE_BUILTIN_WARNING}' "
            f"-o addopts='' {tests}")  # fmt: skip


def write_config(path: Path, module: Path, timeout: float) -> None:
    excluded = ", ".join(repr(e).replace("\\\\", "\\\\") for e in EXCLUDED_OPERATORS)
    path.write_text(
        "[cosmic-ray]\n"
        f"module-path = {str(module)!r}\n"
        f"timeout = {timeout}\n"
        "excluded-modules = []\n"
        f"test-command = {test_command(MUTATION_TESTS)!r}\n"
        '[cosmic-ray.distributor]\nname = "local"\n'
        "[cosmic-ray.filters.operators-filter]\n"
        f"exclude-operators = [{excluded}]\n",
        encoding="utf-8",
    )


def sample_work(session: Path, n: int, seed: int) -> None:
    """Mark all but ``n`` pending mutants (a seeded draw) as skipped."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(session), WorkDB.Mode.open) as db:
        pending = sorted(db.pending_work_items, key=lambda item: item.job_id)
        keep = set(random.Random(seed).sample(range(len(pending)), min(n, len(pending))))
        for i, item in enumerate(pending):
            if i not in keep:
                db.set_result(item.job_id, WorkResult(output="not sampled", worker_outcome=WorkerOutcome.SKIPPED))


def report(session: Path, label: str) -> tuple[int, int, list[str]]:
    """Killed, survived and the survivors' diffs of one session."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome

    killed, survivors = 0, []
    with use_db(str(session), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if result.test_outcome == TestOutcome.SURVIVED:
                m = item.mutations[0]
                survivors.append(f"{label}:{m.start_pos[0]} {m.operator_name} #{m.occurrence}\n{result.diff or ''}")
            elif result.test_outcome in (TestOutcome.KILLED, TestOutcome.INCOMPETENT):
                killed += 1
    return killed, len(survivors), survivors


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", type=int, default=20, help="mutants per module (0: all)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--modules", default="", help="comma-separated substrings of module paths to run")
    parser.add_argument("--workdir", type=Path, default=REPO / "build" / "mutation")
    parser.add_argument("--timeout", type=float, default=0.0, help="per mutant [s] (default: 4 x the baseline)")
    args = parser.parse_args(argv)

    root = make_copy(args.workdir / "src")
    package = root / "shockheat"
    env = dict(os.environ, PYTHONPATH=str(root), SHOCKHEAT_CACHE=str(args.workdir / "model-cache"))
    cosmic_ray = [sys.executable, "-m", "cosmic_ray.cli"]

    start = time.perf_counter()
    baseline = subprocess.run(
        test_command(MUTATION_TESTS), shell=True, cwd=REPO, env=env, capture_output=True, text=True
    )
    elapsed = time.perf_counter() - start
    if baseline.returncode != 0:
        print(f"baseline: the mutation tests fail on the unmutated copy\n{baseline.stdout[-3000:]}")
        return 2
    timeout = args.timeout or max(60.0, 4 * elapsed)
    print(f"baseline: {len(MUTATION_TESTS)} test groups pass in {elapsed:.0f} s; timeout per mutant {timeout:.0f} s")

    wanted = [s for s in args.modules.split(",") if s]
    totals = [0, 0]
    all_survivors: list[str] = []
    for module in modules_under_test(package):
        label = module.relative_to(root).as_posix()
        if wanted and not any(w in label for w in wanted):
            continue
        stem = label.replace("/", "_").removesuffix(".py")
        config, session = args.workdir / f"{stem}.toml", args.workdir / f"{stem}.sqlite"
        session.unlink(missing_ok=True)
        write_config(config, module, timeout)
        for step in (["init", str(config), str(session)], None, ["exec", str(config), str(session)]):
            if step is None:
                subprocess.run([sys.executable, "-m", "cosmic_ray.tools.filters.operators_filter", str(session),
                                str(config)], check=True, env=env, cwd=REPO)  # fmt: skip
                if args.sample:
                    sample_work(session, args.sample, args.seed)
                continue
            subprocess.run([*cosmic_ray, *step], check=True, env=env, cwd=REPO)
        killed, survived, survivors = report(session, label)
        totals[0] += killed
        totals[1] += survived
        all_survivors += survivors
        rate = killed / (killed + survived) if killed + survived else float("nan")
        print(f"{label}: {killed} killed, {survived} survived ({rate:.0%})", flush=True)
    n = totals[0] + totals[1]
    print(f"total: {totals[0]} of {n} mutants killed ({totals[0] / n:.0%})" if n else "total: no mutants run")
    for text in all_survivors:
        print(f"\nSURVIVED {text}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
