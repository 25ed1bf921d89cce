"""C source and header of a model: the eight contract functions and the manifest.

Parameters are run-time inputs of every generated function: changing a value never recompiles.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import casadi as ca

from ..model import QuarterCar
from .contract import contract_functions, identifier, manifest_json

CODEGEN_OPTIONS: dict[str, Any] = {"casadi_real": "double", "casadi_int": "long long int", "with_header": False}


def _c_string_literal(text: str) -> str:
    chunks = [text[i : i + 200] for i in range(0, len(text), 200)] or [""]
    escaped = (c.replace("\\", "\\\\").replace('"', '\\"') for c in chunks)
    return "\n  ".join(f'"{c}"' for c in escaped)


def manifest_source(model: QuarterCar) -> str:
    """C definition of ``{m}_manifest()``, returning the model's manifest JSON (ASCII)."""
    m = identifier(model)
    return (
        f"\n/* The manifest of this model (cpp/README.md). */\n"
        f"CASADI_SYMBOL_EXPORT const char* {m}_manifest(void) {{\n"
        f"  return {_c_string_literal(manifest_json(model))};\n}}\n"
    )


def _code_generator(model: QuarterCar, with_header: bool) -> ca.CodeGenerator:
    options: dict[str, Any] = dict(CODEGEN_OPTIONS, with_header=with_header)
    m = identifier(model)
    cg = ca.CodeGenerator(f"{m}.c", options)
    for f in contract_functions(model, m).values():
        cg.add(f)
    return cg


def generate_source(model: QuarterCar) -> str:
    """The model's complete C source: the eight functions and the manifest."""
    source: str = _code_generator(model, with_header=False).dump()
    return source + manifest_source(model)


def write_sources(model: QuarterCar, directory: str | Path) -> tuple[Path, Path]:
    """Write ``{m}.c`` and its header ``{m}.h`` into ``directory``; return both paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    _code_generator(model, with_header=True).generate(str(directory) + os.sep)
    m = identifier(model)
    c_file, h_file = directory / f"{m}.c", directory / f"{m}.h"
    with c_file.open("a", encoding="ascii") as f:
        f.write(manifest_source(model))
    with h_file.open("a", encoding="ascii") as f:
        f.write(f"\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n"
                f"const char* {m}_manifest(void);\n"
                f"#ifdef __cplusplus\n}}\n#endif\n")  # fmt: skip
    return c_file, h_file
