"""The C that CasADi generates for an NLP, split into translation units compiled side by side.

A generated file holds two kinds of functions. The arithmetic ones, generated from SX graphs (the
RK4 step and its derivatives), run once per step of the rollout and are worth optimising; the
rest, from MX graphs (the towers of loops over the steps, copies, the exported entry points),
move data, cost little at run time, but are most of the code. :func:`split_source` puts the
arithmetic, with CasADi's runtime helpers (the copies and clears the glue calls), into one unit
compiled at :data:`ARITHMETIC_FLAGS`, and the rest into :data:`GLUE_UNITS` more at
:data:`GLUE_FLAGS`; :func:`build_library` compiles the units in concurrent processes and links
them into one shared library. Functions called across units are given external linkage with
hidden visibility, so that only CasADi's exported entry points are seen outside the library.
:func:`cached_library` builds such a library of CasADi functions into a cache folder, once.
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from ..codegen import c_compiler

__all__ = [
    "ARITHMETIC_FLAGS",
    "LibraryBuildError",
    "ARITHMETIC_UNITS",
    "GLUE_FLAGS",
    "GLUE_UNITS",
    "LINK_FLAGS",
    "TranslationUnit",
    "build_library",
    "cached_library",
    "split_source",
]

#: Flags of every unit: position-independent, internal functions hidden; CasADi's exported entry
#: points are marked visible when ``GCC_HASCLASSVISIBILITY`` is defined.
COMMON_FLAGS = ("-fPIC", "-fvisibility=hidden", "-DGCC_HASCLASSVISIBILITY")
#: The arithmetic unit: -Og. Measured on the 10.24 s standard problem (5120 RK4 steps, exact
#: Hessian; processor time of GCC 12, least of five): 0.38 s at -Og, 0.54 s at -O1, and the glue
#: 0.59 s, against 1.17 s for the whole file at -O1 with the glue marked -O0; IPOPT's solve as fast
#: (0.73 s for 15 iterations in each; with the runtime helpers left in the glue at -O0, 0.85 s).
ARITHMETIC_FLAGS = ("-Og", *COMMON_FLAGS)
#: The glue units: -O0 (three quarters of the code, 0.6 s at -O0; optimising it gains nothing
#: measurable at run time).
GLUE_FLAGS = ("-O0", *COMMON_FLAGS)
#: Arithmetic units compiled side by side (with the exact Hessian by forward sensitivities the
#: arithmetic takes longest to compile: on the standard problem 0.5-0.7 s, the glue 0.4 s).
ARITHMETIC_UNITS = 2
#: Glue units compiled side by side with the arithmetic units. Measured on the standard problem on
#: two cores shared with other jobs (load 3-4): one glue unit 1.1-1.2 s of processor time, 1.8-1.9 s
#: wall; two 1.1-1.2 s and the same wall time; three 1.3 s and 2.2-2.3 s wall.
GLUE_UNITS = 1
LINK_FLAGS = ("-shared",)

#: The head of a function CasADi generates: an internal one (``static int casadi_f<n>``) or an
#: exported entry point.
_FUNCTION = re.compile(r"^(?:static int casadi_f\d+|CASADI_SYMBOL_EXPORT int \w+)\(const casadi_real\*\* arg", re.M)
#: The first line of the body of a function generated from an SX graph (its work variables).
_ARITHMETIC_BODY = re.compile(r"\)\s*\{\n  casadi_real a\d")
#: A definition of one of CasADi's runtime helpers (``casadi_sq``, ``casadi_fmax``, ...).
_HELPER = re.compile(r"^((?:casadi_real|casadi_int|void|int) casadi_\w+\([^)]*\)) \{", re.M)
#: A definition of an exported function in the preamble (CasADi's version queries).
_EXPORTED = re.compile(r"^(CASADI_SYMBOL_EXPORT (?:casadi_real|casadi_int|void|int) \w+\([^)]*\))\s*\{", re.M)
#: The comment before the block that defines ``CASADI_SYMBOL_EXPORT``: its place in the preamble
#: tells that the source is laid out as this module expects.
_EXPORT_MACRO = "/* Symbol visibility in DLLs */"


@dataclass(frozen=True)
class TranslationUnit:
    """One C file of a library and the flags it is compiled with."""

    name: str
    source: str
    flags: tuple[str, ...]


def split_source(
    source: str, name: str, arithmetic_units: int = ARITHMETIC_UNITS, glue_units: int = GLUE_UNITS
) -> list[TranslationUnit]:
    """The generated C ``source`` as ``arithmetic_units`` arithmetic units (``name_arith<i>.c``)
    and ``glue_units`` glue units (``name_glue<i>.c``), each kind balanced by size; the source
    alone, at :data:`ARITHMETIC_FLAGS`, if it has no arithmetic function or is not laid out as
    CasADi 3.6-3.8 lays it out."""
    starts = [m.start() for m in _FUNCTION.finditer(source)]
    macros_start = source.find(_EXPORT_MACRO)
    if not starts or macros_start < 0 or macros_start > starts[0]:
        return [TranslationUnit(f"{name}.c", source, ARITHMETIC_FLAGS)]
    preamble = source[: starts[0]]
    # every internal function gets external linkage (hidden) and a declaration in every unit
    arithmetic, glue, declarations = [], [], []
    for start, end in zip(starts, [*starts[1:], len(source)]):
        chunk = source[start:end]
        close = chunk.find("\n}\n")
        head = chunk[: chunk.index(")") + 1]
        if not chunk.startswith("static "):
            glue.append(chunk)
            continue
        chunk, head = chunk[len("static ") :], head[len("static ") :]
        declarations.append(f"{head};\n")
        if close >= 0 and _ARITHMETIC_BODY.match(chunk, len(head) - 1):
            arithmetic.append(chunk)
        else:
            glue.append(chunk)
    if not arithmetic:
        return [TranslationUnit(f"{name}.c", source, ARITHMETIC_FLAGS)]
    declared = "".join(declarations)
    # the runtime helpers (copies, clears: most of what the glue does) are defined, optimised, in
    # the first arithmetic unit; CasADi's exported version queries in the first glue unit
    helpers = _declared(preamble, _EXPORTED)
    no_definitions = _declared(_declared(preamble, _EXPORTED), _HELPER)
    units = [
        TranslationUnit(
            f"{name}_arith{i}.c", (helpers if i == 0 else no_definitions) + declared + part, ARITHMETIC_FLAGS
        )
        for i, part in enumerate(_balanced(arithmetic, arithmetic_units))
    ]
    glue_preamble = _declared(preamble, _HELPER)
    units += [
        TranslationUnit(
            f"{name}_glue{i}.c", (glue_preamble if i == 0 else no_definitions) + declared + part, GLUE_FLAGS
        )
        for i, part in enumerate(_balanced(glue, glue_units))
    ]
    return units


def _balanced(chunks: list[str], count: int) -> list[str]:
    """``chunks`` joined into at most ``count`` parts of about equal length (the largest first)."""
    parts: list[list[str]] = [[] for _ in range(max(1, min(count, len(chunks))))]
    sizes = [0] * len(parts)
    for chunk in sorted(chunks, key=len, reverse=True):
        i = sizes.index(min(sizes))
        parts[i].append(chunk)
        sizes[i] += len(chunk)
    return ["".join(part) for part in parts]


def _declared(preamble: str, definitions: re.Pattern[str]) -> str:
    """``preamble`` with each function it defines that ``definitions`` matches (its head, the
    first group) replaced by a declaration; the macros, the static tables and the rest kept."""
    pieces, last = [], 0
    for m in definitions.finditer(preamble):
        line_end = preamble.index("\n", m.start())
        one_line = preamble[m.start() : line_end].rstrip().endswith("}")
        pieces += [preamble[last : m.start()], f"{m.group(1)};\n"]
        last = line_end + 1 if one_line else preamble.index("\n}\n", m.start()) + 3
    return "".join(pieces) + preamble[last:]


def build_library(compiler: str, units: Sequence[TranslationUnit], folder: Path, target: Path) -> str | None:
    """Compile ``units`` in ``folder``, each in its own process at the same time, and link them
    into the shared library ``target``; ``None`` when built, else the compiler's complaint."""
    objects, jobs = [], []
    for unit in units:
        path = folder / unit.name
        path.write_text(unit.source, encoding="utf-8")
        obj = path.with_suffix(".o")
        objects.append(obj)
        command = [compiler, "-c", *unit.flags, "-o", str(obj), str(path)]
        jobs.append((command, subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)))
    failures = []
    for command, job in jobs:
        _, stderr = job.communicate()
        if job.returncode != 0:
            failures.append(f"{' '.join(command[:-3])} failed: {stderr[-2000:]}")
    if failures:
        return "\n".join(failures)
    command = [compiler, *LINK_FLAGS, "-o", str(target), *map(str, objects), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return f"{' '.join(command[:3])} failed: {done.stderr[-2000:]}"
    return None


class LibraryBuildError(RuntimeError):
    """A library could not be built into the cache: no C compiler, a cache folder that cannot be
    written, or the compiler's complaint (the message says which)."""


def cached_library(target: Path, name: str, functions: Callable[[], Sequence[ca.Function]]) -> Path:
    """``target`` (a shared library in a cache folder), built when missing from the C that CasADi
    generates for ``functions()`` (called only then) as ``{name}.c``, its units compiled side by side
    (:func:`split_source`, :func:`build_library`) in a temporary folder beside it and renamed into
    place, so that a concurrent process sees the whole file or none. Raises
    :class:`LibraryBuildError` where it cannot be built."""
    if target.exists():
        return target
    directory = target.parent
    try:
        compiler = c_compiler()
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=directory, prefix=".build-") as tmp:
            generator = ca.CodeGenerator(f"{name}.c")
            for f in functions():
                generator.add(f)
            source = Path(generator.generate(tmp + os.sep))
            built = Path(tmp) / "library.so"
            failure = build_library(compiler, split_source(source.read_text(), name), Path(tmp), built)
            if failure is not None:
                raise LibraryBuildError(failure)
            os.replace(built, target)
    except LibraryBuildError:
        raise
    except (OSError, RuntimeError) as err:
        raise LibraryBuildError(f"{err} (the cache folder {directory}: SHOCKHEAT_CACHE or ~/.cache/shockheat)") from err
    return target
