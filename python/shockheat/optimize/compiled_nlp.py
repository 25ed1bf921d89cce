"""IPOPT solvers whose functions are compiled to C once per problem and kept in a cache.

An IPOPT iteration on the design NLP is a handful of sweeps through a rollout of thousands of RK4
steps (:mod:`.transcription`); compiled, a sweep runs several times faster than in CasADi's
virtual machine, but compiling the NLP's functions (objective, constraints, their derivatives,
the Hessian of the Lagrangian) costs seconds. The record's data (road, initial state, scales,
limits) are parameters of the NLP, not constants of its code, so one compiled library serves
every problem of one shape (the vehicle's other parameters, the decisions, the record's length,
step and smoothing are in the code): :func:`solver` names it by a hash of the problem's
expression graph and reuses it from the cache folder (beside the run-time compiled models of
:func:`shockheat.codegen.cache_directory`), within a process and across processes.

Where no C compiler is found, or the cache folder cannot be written, or compiling fails, the
same functions run uncompiled in CasADi's virtual machine, with a :class:`CompilationWarning`
saying why.
"""

from __future__ import annotations

import hashlib
import os
import re
import subprocess
import tempfile
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca

from ..codegen import c_compiler, cache_directory

__all__ = ["COMPILER_FLAGS", "CompilationWarning", "CompiledNlp", "nlp_cache_directory", "solver"]

#: Flags of the C compiler. Measured on the 10.24 s standard problem (5120 RK4 steps, exact
#: Hessian; processor time of the compiler): all at -O2 2.9 s, all at -O1 2.0 s, all at -O0 0.6 s
#: but an IPOPT iteration three times slower; -O1 with the MX glue at -O0
#: (:func:`_optimise_arithmetic_only`) 1.0-1.2 s, an iteration as fast as at -O2.
COMPILER_FLAGS = ("-O1", "-fPIC", "-shared")
#: The first line of the body of a function CasADi generates from an SX graph (the arithmetic:
#: the RK4 step and its derivatives); MX functions (the loops over the steps, copies) start otherwise.
_ARITHMETIC_BODY = re.compile(r"\)\s*\{\n  casadi_real a\d")
_FUNCTION = re.compile(r"^(?:static int casadi_f\d+|CASADI_SYMBOL_EXPORT int \w+)\(const casadi_real\*\* arg", re.M)
#: Options of ``casadi.nlpsol`` that change the functions generated (the others only steer IPOPT).
_CODE_OPTIONS = ("ipopt.hessian_approximation",)


class CompilationWarning(RuntimeWarning):
    """The NLP's functions could not be compiled to C: they run uncompiled, several times slower."""


@dataclass(frozen=True)
class CompiledNlp:
    """An IPOPT solver and companion functions of one NLP; ``compiled``: whether they run as C."""

    solver: ca.Function
    functions: dict[str, ca.Function]
    compiled: bool


def nlp_cache_directory() -> Path:
    """Where compiled NLP libraries live: ``nlp/`` beside the run-time compiled models."""
    return cache_directory().parent / "nlp"


def solver(
    name: str,
    problem: Mapping[str, ca.MX],
    options: Mapping[str, Any],
    functions: Sequence[ca.Function] = (),
    compile_c: bool = True,
) -> CompiledNlp:
    """``casadi.nlpsol(name, "ipopt", problem, options)`` and ``functions`` (same inputs as any
    CasADi function), compiled to C when ``compile_c`` (from the cache when built before)."""
    if not compile_c:
        return CompiledNlp(ca.nlpsol(name, "ipopt", dict(problem), dict(options)), _by_name(functions), False)
    library = _cached_library(name, problem, options, functions)
    if library is None:
        return solver(name, problem, options, functions, compile_c=False)
    loaded = ca.nlpsol(name, "ipopt", str(library), dict(options))
    return CompiledNlp(loaded, {f.name(): ca.external(f.name(), str(library)) for f in functions}, True)


def _by_name(functions: Sequence[ca.Function]) -> dict[str, ca.Function]:
    return {f.name(): f for f in functions}


def _key(problem: Mapping[str, ca.MX], options: Mapping[str, Any], functions: Sequence[ca.Function]) -> str:
    """A hash of everything the generated code depends on: the expression graphs, the options
    that change the code, CasADi's version and the compiler's flags."""
    inputs = [problem[k] for k in ("x", "p") if k in problem]
    outputs = [problem[k] for k in ("f", "g") if k in problem]
    digest = hashlib.sha256()
    digest.update(ca.Function("nlp_key", inputs, outputs).serialize().encode())
    for f in functions:
        digest.update(f.serialize().encode())
    settings = [str(getattr(ca, "__version__", "")), *COMPILER_FLAGS, *(f"{k}={options.get(k)}" for k in _CODE_OPTIONS)]
    digest.update("\n".join(settings).encode())
    return digest.hexdigest()[:24]


def _cached_library(
    name: str, problem: Mapping[str, ca.MX], options: Mapping[str, Any], functions: Sequence[ca.Function]
) -> Path | None:
    """The compiled library of the NLP in the cache, built when missing; ``None`` where it
    cannot be built (no compiler, the cache folder not writable, the compiler failed)."""
    directory = nlp_cache_directory()
    target = directory / f"{name}-{_key(problem, options, functions)}.so"
    if target.exists():
        return target
    try:
        compiler = c_compiler()
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=directory, prefix=".build-") as tmp:
            plain = ca.nlpsol(name, "ipopt", dict(problem), dict(options))
            generator = ca.CodeGenerator(f"{name}.c")
            generator.add(plain.oracle())
            for internal in plain.get_function():
                generator.add(plain.get_function(internal))
            for f in functions:
                generator.add(f)
            source = generator.generate(tmp + os.sep)
            Path(source).write_text(_optimise_arithmetic_only(Path(source).read_text()))
            built = Path(tmp) / "nlp.so"
            command = [compiler, *COMPILER_FLAGS, "-o", str(built), source, "-lm"]
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                _warn(f"{' '.join(command[:-3])} failed: {done.stderr[-2000:]}")
                return None
            os.replace(built, target)  # atomic: a concurrent process sees the whole file or none
    except (OSError, RuntimeError) as err:
        _warn(f"{err} (the cache folder {directory}: SHOCKHEAT_CACHE or ~/.cache/shockheat/nlp)")
        return None
    return target


def _warn(reason: str) -> None:
    warnings.warn(f"the design NLP runs uncompiled, several times slower: {reason}", CompilationWarning, stacklevel=4)


def _optimise_arithmetic_only(source: str) -> str:
    """The generated C with every function but the arithmetic ones marked for no optimisation
    (GCC's ``optimize`` pragma; other compilers ignore it and optimise all).

    Most of the code is MX glue, the towers of loops over the rollout's steps and their
    derivatives, which moves data and costs little at run time but most of the compile time:
    measured on the standard problem, compiling it unoptimised takes a third off the compile
    time and nothing measurable off an IPOPT iteration.
    """
    pieces, last = [], 0
    starts = [m.start() for m in _FUNCTION.finditer(source)]
    for start, end in zip(starts, [*starts[1:], len(source)]):
        chunk = source[start:end]
        close = chunk.find("\n}\n")
        pieces.append(source[last:start])
        if close < 0 or _ARITHMETIC_BODY.match(chunk, chunk.index(")")):
            pieces.append(chunk)
        else:
            body = chunk[: close + 3]
            pieces.append(f'#pragma GCC push_options\n#pragma GCC optimize ("O0")\n{body}#pragma GCC pop_options\n')
            pieces.append(chunk[close + 3 :])
        last = end
    pieces.append(source[last:])
    return "".join(pieces)
