"""The package's layout rules: no import circle, small modules, nothing pointing outside the repository.

An import circle between subpackages (``model`` importing ``codegen`` that imports ``model``) ties
layers that must stay separable (the model must be usable without the code generator, the engine
without the study). Every import counts, also the ones deferred into functions: a deferred import
hides a circle from the interpreter, not from the design.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "shockheat"
#: A module longer than this has more than one purpose; split it.
MAX_MODULE_LINES = 400


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Absolute names of the shockheat modules ``path`` imports (TYPE_CHECKING blocks excluded)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = _module_name(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    type_checking: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            type_checking.update(id(n) for child in node.body for n in ast.walk(child))
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in type_checking:
            continue
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("shockheat"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("shockheat"):
                found.add(target)
                found.update(f"{target}.{a.name}" for a in node.names)
    return found


def _subpackage(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def _graph() -> dict[str, set[str]]:
    """Edges between the top-level parts of the package (``model``, ``codegen``, ``cli`` ...)."""
    known = {_subpackage(_module_name(p)) for p in PACKAGE.rglob("*.py")} - {None}
    edges: dict[str, set[str]] = {k: set() for k in known if k}
    for path in PACKAGE.rglob("*.py"):
        source = _subpackage(_module_name(path))
        if source is None:
            continue
        for target in _imports(path):
            sub = _subpackage(target)
            if sub in known and sub != source:
                edges[source].add(sub)  # type: ignore[arg-type]
    return edges


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(edges):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_the_import_checker_finds_a_planted_circle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_circle_between_the_parts_of_the_package() -> None:
    cycle = _cycle(_graph())
    assert cycle is None, "import circle: " + " -> ".join(cycle or [])


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_every_module_is_small(path: Path) -> None:
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_MODULE_LINES, f"{path.relative_to(ROOT)} has {lines} lines (> {MAX_MODULE_LINES}): split it"


#: Pointers that only make sense inside the team's own workspace, never in what users read.
#: Built from pieces so that this file does not itself hold the pointers it looks for.
_POINTERS = (re.escape("../" + "shared"), re.escape("DESIGN" + ".md"), "DESIGN" + " §", r"\bissue \d+", "seeds" + "/",
             r"[0-9a-f]{16}\.txt")  # fmt: skip
_INTERNAL = re.compile("|".join(_POINTERS))


def _user_facing_files() -> list[Path]:
    files = [ROOT / "README.md", ROOT / "cpp" / "README.md"]
    files += sorted(PACKAGE.rglob("*.py")) + sorted(PACKAGE.rglob("*.toml"))
    files += sorted((ROOT / "studies").rglob("*.md")) + sorted((ROOT / "studies").rglob("*.py"))
    files += sorted((ROOT / "cpp").rglob("*.hpp")) + sorted((ROOT / "cpp").rglob("*.cpp"))
    files += sorted((ROOT / "tests").rglob("*.py")) + sorted((ROOT / "benchmarks").rglob("*.py"))
    files += [ROOT / "Makefile", ROOT / "CMakeLists.txt", ROOT / "pyproject.toml"]
    return [f for f in files if f.is_file()]


def test_nothing_points_outside_the_repository() -> None:
    offenders = []
    for path in _user_facing_files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if _INTERNAL.search(line):
                offenders.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:100]}")
    assert not offenders, "internal pointers in user-facing files:\n" + "\n".join(offenders)


def test_the_pointer_checker_finds_planted_pointers() -> None:
    planted = ["see ../" + "shared/x", "DESIGN" + ".md §3", "DESIGN" + " §5", "fixes issue " + "12", "seeds" + "/a.txt"]
    assert all(_INTERNAL.search(line) for line in planted)
    assert not _INTERNAL.search("the design issue of a damper; the seed of the road")
