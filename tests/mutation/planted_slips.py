"""Re-plant four one-line slips, one at a time, in a copy of the package and check that each one
fails at least one test.

The slips are the ones a review once found surviving the whole suite: the damper velocity divided
by the unit instead of multiplied; ξ2 lost on ``k_compression`` and ``k4``; ξ3 lost on ``c4`` and
``c5``; the cooling sign of the damper's thermal balance flipped. Each is located by searching
the copied sources for its code pattern (exactly one file must hold it), so the script keeps
working when modules move. Run by ``make mutate``; exits non-zero if a slip survives or a
pattern is no longer found.

    .venv/bin/python tests/mutation/planted_slips.py
"""

from __future__ import annotations

import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sandbox import files_containing, make_copy, run_tests  # noqa: E402

#: The tests that pin the physics these slips break (fast: ~1 minute together).
RELEVANT_TESTS = [
    "tests/unit/test_degradation_mapping.py",
    "tests/integration/test_velocity_units.py",
    "tests/integration/test_effect_physics.py",
    "tests/integration/test_study_findings.py",
    "tests/integration/test_paths.py",
]


@dataclass(frozen=True)
class Slip:
    name: str
    replacements: tuple[tuple[str, str], ...]  # (exact code, its slipped form)


SLIPS = (
    Slip("damper velocity divided by the unit", (("velocity_scale * dv", "dv / velocity_scale"),)),
    Slip("xi2 not applied to k_compression and k4",
         (('v[compression] * velocity_factor_scale', 'v[compression]'),
          ('v["k4"] * velocity_factor_scale', 'v["k4"]'))),
    Slip("xi3 not applied to c4 and c5", (('v["c4"] * xi["tyre"]', 'v["c4"]'), ('v["c5"] * xi["tyre"]', 'v["c5"]'))),
    Slip("cooling sign of the damper temperature flipped", (("(power - cooling)", "(power + cooling)"),)),
)  # fmt: skip


def plant(root: Path, slip: Slip) -> list[Path]:
    """Apply ``slip`` to the copy under ``root``; the files changed."""
    changed = []
    for code, slipped in slip.replacements:
        files = files_containing(root / "shockheat", code)
        if len(files) != 1:
            raise RuntimeError(f"{slip.name}: {code!r} found in {len(files)} files, expected exactly one")
        text = files[0].read_text(encoding="utf-8")
        if text.count(code) != 1:
            raise RuntimeError(f"{slip.name}: {code!r} occurs {text.count(code)} times in {files[0].name}")
        files[0].write_text(text.replace(code, slipped), encoding="utf-8")
        changed.append(files[0])
    return changed


def main() -> int:
    survivors = 0
    for slip in SLIPS:
        with tempfile.TemporaryDirectory(prefix="shockheat-slip-") as tmp:
            root = make_copy(Path(tmp))
            changed = plant(root, slip)
            proc = run_tests(root, RELEVANT_TESTS, extra=("-x", "--tb=no", "-rf"))
            failed = re.findall(r"^FAILED (\S+)", proc.stdout, flags=re.M)
            where = ", ".join(sorted({p.relative_to(root).as_posix() for p in changed}))
            if proc.returncode == 1 and failed:
                print(f"killed   {slip.name} [{where}]: first failing test {failed[0]}")
            elif proc.returncode == 0:
                survivors += 1
                print(f"SURVIVED {slip.name} [{where}]: every relevant test passed")
            else:
                survivors += 1
                print(
                    f"ERROR    {slip.name} [{where}]: pytest exit {proc.returncode}\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}"
                )
    print(f"{len(SLIPS) - survivors} of {len(SLIPS)} planted slips fail at least one test")
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())
