"""Run-time compilation of a model into the cache of shared objects named by content hash.

A model with effects (or swapped elements) is not built into ``shockheat._core``: it is
generated, compiled once with the system C compiler and loaded by the core with ``dlopen``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..io.output import check_output_directory
from .c_writer import generate_source
from .contract import Model, content_hash, identifier


def cache_directory() -> Path:
    """Where run-time compiled models live: ``$SHOCKHEAT_CACHE`` or ``~/.cache/shockheat/models``."""
    root = (
        os.environ.get("SHOCKHEAT_CACHE")
        or Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "shockheat"
    )
    return Path(root) / "models"


def c_compiler() -> str:
    """The system C compiler: ``$CC``, else ``cc``, ``gcc`` or ``clang``, whichever is found."""
    for candidate in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if candidate and shutil.which(candidate):
            return candidate
    raise RuntimeError("no C compiler found (set CC, or install gcc) to compile a model with effects")


#: Flags of a run-time compiled model: without semantic interposition the compiler may inline
#: CasADi's helpers (``casadi_sq``, ``casadi_fmax``, ...) where they are called, rather than call
#: them through the procedure linkage table as a shared object otherwise must; -O3 without
#: fast-math keeps IEEE arithmetic in source order. An hour's thermal drive by RK4 gave the same
#: bits as with -O2 alone, some 10-20 % sooner, for the same compile time.
COMPILER_FLAGS = ("-O3", "-fPIC", "-shared", "-fno-semantic-interposition")


def compile_model(model: Model, cache_dir: str | Path | None = None) -> Path:
    """Compile the model into a shared object in the cache and return its path.

    The file is named by the model's content hash, so a cached object is reused exactly when the
    equations are the same; it is written to a temporary name and renamed, so concurrent
    processes never see a half-written file. A cache folder that cannot be written raises
    :class:`~shockheat.errors.OutputPathError` naming it (and ``SHOCKHEAT_CACHE`` when set)
    before anything is compiled.
    """
    directory = Path(cache_dir) if cache_dir is not None else cache_directory()
    m = identifier(model)
    target = directory / f"{m}-{content_hash(model)[:16]}.so"
    if target.exists():
        return target
    option = "SHOCKHEAT_CACHE" if cache_dir is None and os.environ.get("SHOCKHEAT_CACHE") else "model cache"
    check_output_directory(directory, option)
    directory.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=directory, prefix=".build-") as tmp:
        c_file = Path(tmp) / f"{m}.c"
        c_file.write_text(generate_source(model), encoding="ascii")
        so_tmp = Path(tmp) / "model.so"
        command = [c_compiler(), *COMPILER_FLAGS, "-o", str(so_tmp), str(c_file), "-lm"]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"compiling {c_file.name} failed ({' '.join(command)}):\n{done.stderr[-4000:]}")
        os.replace(so_tmp, target)
    return target
