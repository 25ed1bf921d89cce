"""Generate the C sources of the built-in design kernels for the build of ``shockheat._core``.

Run by CMake by file path (the package is not installed yet)::

    python python/shockheat/optimize/generate_builtin_kernels.py --out BUILD/generated

Writes, for the design kernel ``{k}`` of every built-in model (:mod:`.design_kernel`; each
structural variant of the base model, whose damper's switch the design problems blend),
``{k}.c`` and ``{k}.h``; then ``builtin_kernels.cpp``, the table of their symbols
(``cpp/include/shockheat/builtin_kernels.hpp``), and ``kernel_sources.cmake``, which sets
``SHOCKHEAT_KERNEL_SOURCES`` to the C files (names relative to the output directory). A design
of a built-in model then needs no C compiler at all.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import casadi as ca  # noqa: E402

from shockheat.codegen.generate_builtin import SYMBOL_SUFFIXES, builtin_models, symbol_table_source  # noqa: E402
from shockheat.optimize.design_kernel import KERNEL_FUNCTIONS, DesignKernel  # noqa: E402
from shockheat.optimize.transcription import AugmentedModel  # noqa: E402


def builtin_kernels() -> list[DesignKernel]:
    """The design kernel of every built-in model, its switch blended (eq. 3's damper)."""
    return [DesignKernel(AugmentedModel(model, blend_switch=True)) for model in builtin_models()]


def registry_source(prefixes: list[str]) -> str:
    symbols = [f"{k}_{f}{suffix}" for k in prefixes for f in KERNEL_FUNCTIONS for suffix in SYMBOL_SUFFIXES]
    return symbol_table_source(
        "python/shockheat/optimize/generate_builtin_kernels.py",
        "shockheat/builtin_kernels.hpp",
        prefixes,
        symbols,
        ("builtin_kernel_symbols", "builtin_kernel_names"),
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    prefixes = []
    for kernel in builtin_kernels():
        generator = ca.CodeGenerator(f"{kernel.prefix}.c", {"with_header": True})
        for f in kernel.functions():
            generator.add(f)
        generator.generate(str(args.out) + os.sep)
        prefixes.append(kernel.prefix)
    (args.out / "builtin_kernels.cpp").write_text(registry_source(prefixes), encoding="ascii")
    names = " ".join(f"{k}.c" for k in prefixes)
    (args.out / "kernel_sources.cmake").write_text(f"set(SHOCKHEAT_KERNEL_SOURCES {names})\n", encoding="ascii")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
