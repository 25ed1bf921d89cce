"""A disposable copy of the package for mutation runs: the Python sources of ``python/shockheat``
with the installed compiled core (``_core*.so``) linked in, importable through ``PYTHONPATH``.

Sources are found by searching for code, never by a fixed file path, so the helpers survive a
reorganisation of the package's modules.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PACKAGE_SOURCE = REPO / "python" / "shockheat"
#: The message of the engine's warning that a built-in model was generated from other equations:
#: every mutant of the equations triggers it (and a run-time recompilation), so mutation runs
#: ignore it and let real assertions kill the mutant.
STALE_BUILTIN_WARNING = "ignore:the built-in model:RuntimeWarning"


def installed_core() -> Path:
    """The compiled core of the installed package (outside the source tree)."""
    spec = importlib.util.find_spec("shockheat._core")
    if spec is None or spec.origin is None:
        raise RuntimeError("shockheat._core is not installed: run 'make install' first")
    return Path(spec.origin)


def make_copy(destination: Path) -> Path:
    """Copy the package's Python sources to ``destination/shockheat`` and link the installed core;
    returns ``destination`` (the directory to put on ``PYTHONPATH``)."""
    target = destination / "shockheat"
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(PACKAGE_SOURCE, target, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    core = installed_core()
    (target / core.name).symlink_to(core)
    return destination


def files_containing(root: Path, snippet: str) -> list[Path]:
    """The ``*.py`` files under ``root`` whose text contains ``snippet``."""
    return sorted(p for p in root.rglob("*.py") if snippet in p.read_text(encoding="utf-8"))


def pytest_command(tests: list[str], extra: tuple[str, ...] = ()) -> list[str]:
    return [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-W", STALE_BUILTIN_WARNING,
            *extra, *tests]  # fmt: skip


def run_tests(
    copy_root: Path, tests: list[str], extra: tuple[str, ...] = (), timeout: float = 600.0
) -> subprocess.CompletedProcess[str]:
    """Run pytest on ``tests`` with ``copy_root`` first on the import path; the completed process."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(copy_root), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env.setdefault("HYPOTHESIS_PROFILE", "ci")
    return subprocess.run(pytest_command(tests, extra), cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=timeout)  # fmt: skip
