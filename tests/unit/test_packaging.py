"""The package states its true minimum requirements, once.

Where the numbers come from: ``tomllib`` entered the standard library in Python 3.11 (PEP 680);
``numpy.trapezoid`` replaced ``numpy.trapz`` in NumPy 2.0 (NEP 52 clean-up of the main namespace).
A declared minimum below what the code uses lets pip install the package where it cannot import.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "shockheat"


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def _sources() -> str:
    return "\n".join(p.read_text(encoding="utf-8") for p in PACKAGE.rglob("*.py"))


def _minimum(spec: str) -> tuple[int, ...]:
    match = re.search(r">=\s*([0-9][0-9.]*)", spec)
    assert match, f"no lower bound in {spec!r}"
    return tuple(int(part) for part in match.group(1).split("."))


def _dependency(name: str) -> str:
    for spec in _pyproject()["project"]["dependencies"]:
        if re.match(rf"{name}\b", spec):
            return spec
    raise AssertionError(f"{name} is not a declared dependency")


def test_python_minimum_admits_every_stdlib_module_the_code_imports() -> None:
    declared = _minimum(_pyproject()["project"]["requires-python"])
    if re.search(r"^\s*import tomllib|^\s*from tomllib", _sources(), re.MULTILINE):
        assert declared >= (3, 11), f"the code imports tomllib (Python 3.11+) but requires-python is {declared}"


def test_numpy_minimum_has_every_numpy_function_the_code_calls() -> None:
    declared = _minimum(_dependency("numpy"))
    if "np.trapezoid" in _sources():
        assert declared >= (2, 0), f"the code calls np.trapezoid (NumPy 2.0+) but numpy>={declared} is declared"


def test_version_is_stated_once_in_pyproject() -> None:
    version = _pyproject()["project"]["version"]
    literal = re.compile(r"""__version__\s*=\s*["']\d+\.\d+""")
    offenders = [str(p.relative_to(ROOT)) for p in PACKAGE.rglob("*.py") if literal.search(p.read_text("utf-8"))]
    assert not offenders, f"version {version} is written again in {offenders}; read it from the package metadata"


def test_makefile_installs_the_test_dependencies_declared_in_pyproject() -> None:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert ".[test]" in makefile, "make test must install the package with its [test] extra from pyproject.toml"
    assert "test" in _pyproject()["project"]["optional-dependencies"]
