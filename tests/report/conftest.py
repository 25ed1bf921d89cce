"""Fixtures of the report tests: the compare tests' synthetic drives on the path, and a
headless Chromium (installed by ``make browser-deps`` when missing)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPOSITORY / "tests" / "compare"))  # synthetic drives of the compare tests

#: The names Debian and others give the browser, in the order they are tried.
BROWSERS = ("chromium-headless-shell", "chromium", "chromium-browser")


def _find_browser() -> str | None:
    for name in BROWSERS:
        if path := shutil.which(name):
            return path
    return None


@pytest.fixture(scope="session")
def chromium() -> str:
    """The path of a headless Chromium; installed with ``make browser-deps`` (apt-get, sudo when
    not root) when none is on the PATH. Skips, loudly, only where apt-get itself is missing;
    on CI (``CI`` set) a missing browser fails instead."""
    found = _find_browser()
    if found is None and shutil.which("apt-get") and shutil.which("make"):
        subprocess.run(["make", "--no-print-directory", "-C", str(REPOSITORY), "browser-deps"], check=False)
        found = _find_browser()
    if found is None:
        reason = (
            "NO HEADLESS CHROMIUM: the browser test of the HTML reports did not run. Install one with "
            "'make browser-deps' (apt-get install chromium-headless-shell)"
        )
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    return found
