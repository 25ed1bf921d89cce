"""Fixtures of the report tests: the compare tests' synthetic drives on the path, and a
headless Chromium (installed by ``make browser-deps`` when missing)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPOSITORY / "tests" / "compare"))  # synthetic drives of the compare tests

#: Screenshots the browser tests took (printed at the end of the run).
SCREENSHOTS: list[Path] = []

#: The names Debian and others give the browser, in the order they are tried.
BROWSERS = ("chromium-headless-shell", "chromium", "chromium-browser")


def _find_browser() -> str | None:
    for name in BROWSERS:
        if path := shutil.which(name):
            return path
    return None


@pytest.fixture(scope="session")
def chromium() -> str:
    """The path of a headless Chromium, installed with ``make browser-deps`` (apt-get, sudo when
    not root) when none is on the PATH. Where apt-get itself is missing the test is skipped with
    a loud reason (on CI, ``CI`` set, it fails instead); a failed install fails."""
    found = _find_browser()
    if found is not None:
        return found
    if shutil.which("apt-get") is None:
        reason = (
            "NO HEADLESS CHROMIUM and no apt-get to install it: the browser test of the HTML reports did not "
            f"run. Put one of {', '.join(BROWSERS)} on the PATH"
        )
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    make = shutil.which("make") or "make"
    run = subprocess.run([make, "--no-print-directory", "-C", str(REPOSITORY), "browser-deps"],
                         capture_output=True, text=True, check=False)  # fmt: skip
    found = _find_browser()
    if found is None:
        pytest.fail(f"make browser-deps did not install a headless Chromium (status {run.returncode}): "
                    f"{(run.stdout + run.stderr)[-2000:]}")  # fmt: skip
    return found


@pytest.fixture
def screenshot_path(tmp_path: Path) -> Callable[[str], Path]:
    """A path in the test's temporary folder for a screenshot named ``name``; printed at the end."""

    def path(name: str) -> Path:
        SCREENSHOTS.append(tmp_path / name)
        return SCREENSHOTS[-1]

    return path


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """Where the browser tests left their screenshots."""
    taken = [p for p in SCREENSHOTS if p.is_file()]
    if taken:
        terminalreporter.write_sep("-", "screenshots of the HTML reports in headless Chromium")
        for path in taken:
            terminalreporter.write_line(str(path))
