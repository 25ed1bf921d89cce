"""Inside a subpackage no module imports one that imports it back (deferred imports count too).

``tests/unit/test_layout.py`` checks the edges between the parts of the package; this checks the
modules within each part, e.g. that the study's output modules (tables, figures, report) read
:class:`~shockheat.reproduction.StudyResults` from its own module and do not import the study.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "python" / "shockheat"
SUBPACKAGES = sorted(p.parent.name for p in PACKAGE.glob("*/__init__.py"))


def _edges(subpackage: str) -> dict[str, set[str]]:
    modules = {p.stem for p in (PACKAGE / subpackage).glob("*.py")} - {"__init__"}
    edges: dict[str, set[str]] = {}
    for name in modules:
        tree = ast.parse((PACKAGE / subpackage / f"{name}.py").read_text(encoding="utf-8"))
        edges[name] = {
            node.module.split(".")[0]
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module
        } & modules
    return edges


def _circular(edges: dict[str, set[str]]) -> list[str]:
    def reaches(start: str, target: str, seen: set[str]) -> bool:
        return any(d == target or (d not in seen and reaches(d, target, seen | {d})) for d in edges[start])

    return sorted(m for m in edges if reaches(m, m, {m}))


def test_the_checker_finds_a_planted_circle():
    assert _circular({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == ["a", "b"]


@pytest.mark.parametrize("subpackage", SUBPACKAGES)
def test_no_module_imports_one_that_imports_it_back(subpackage):
    assert _circular(_edges(subpackage)) == []
