"""The package layout keeps its promises: no import circles inside a subpackage, small modules."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "python" / "shockheat"
SUBPACKAGES = ("road", "io", "analysis", "reproduction")


def _relative_imports(subpackage: str) -> dict[str, set[str]]:
    graph = {}
    for path in (PACKAGE / subpackage).glob("*.py"):
        if path.stem == "__init__":
            continue
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                deps.add(node.module.split(".")[0])
        graph[path.stem] = deps
    return graph


@pytest.mark.parametrize("subpackage", SUBPACKAGES)
def test_no_module_imports_one_that_imports_it_back(subpackage):
    graph = _relative_imports(subpackage)

    def reaches(start, target, seen):
        for dep in graph.get(start, ()):
            if dep == target or (dep not in seen and reaches(dep, target, seen | {dep})):
                return True
        return False

    circular = sorted(m for m in graph if reaches(m, m, {m}))
    assert circular == [], f"{subpackage}: import circle through {circular}"


@pytest.mark.parametrize("subpackage", SUBPACKAGES)
def test_modules_stay_small(subpackage):
    sizes = {p.name: len(p.read_text(encoding="utf-8").splitlines()) for p in (PACKAGE / subpackage).glob("*.py")}
    assert max(sizes.values()) <= 400, sizes
