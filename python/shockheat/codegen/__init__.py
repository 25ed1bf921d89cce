"""CasADi model -> contract functions -> C source -> shared object.

The contract of the generated functions is ``cpp/README.md``. Two ways lead to the C++ core:
the paper's structural variants are generated at build time (:mod:`.generate_builtin`, run by
CMake) and compiled into ``shockheat._core``; any other model is generated at run time and
compiled once into a cache named by its content hash (:mod:`.cache`).
"""

from .c_writer import generate_source, manifest_source, write_sources
from .cache import c_compiler, cache_directory, compile_model
from .contract import (
    FUNCTION_NAMES,
    STEP_FUNCTION_NAMES,
    content_hash,
    contract_functions,
    full_expressions,
    identifier,
    is_base_structure,
    manifest,
    manifest_json,
)

__all__ = [
    "FUNCTION_NAMES", "STEP_FUNCTION_NAMES", "c_compiler", "cache_directory", "compile_model", "content_hash",
    "contract_functions", "full_expressions", "generate_source", "identifier", "is_base_structure", "manifest",
    "manifest_json", "manifest_source", "write_sources",
]  # fmt: skip
