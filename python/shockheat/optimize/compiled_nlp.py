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
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca

from ..codegen import cache_directory
from .c_units import ARITHMETIC_FLAGS, GLUE_FLAGS, LINK_FLAGS, LibraryBuildError, cached_library

__all__ = ["COMPILER_FLAGS", "CompilationWarning", "CompiledNlp", "LazyHessian", "nlp_cache_directory", "solver"]

#: Flags of the C compiler, by translation unit (:mod:`.c_units`). Measured on the 10.24 s standard
#: problem (5120 RK4 steps, exact Hessian; processor time of the compiler): all in one file at -O2
#: 2.9 s, at -O1 2.0 s, at -O0 0.6 s but an IPOPT iteration three times slower; the arithmetic at
#: -O1 and the MX glue at -O0 1.0-1.5 s; the arithmetic at -Og, apart from the glue, 1.0-1.2 s,
#: an iteration as fast as at -O2.
COMPILER_FLAGS = (*ARITHMETIC_FLAGS, *GLUE_FLAGS, *LINK_FLAGS)
#: Options of ``casadi.nlpsol`` that change the functions generated (the others only steer IPOPT):
#: the Hessian's kind, and the functions given in place of CasADi's derivatives.
_CODE_OPTIONS = ("ipopt.hessian_approximation", "hess_lag", "grad_f", "jac_g")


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


@dataclass(frozen=True)
class LazyHessian:
    """IPOPT's ``hess_lag`` in place of CasADi's Hessian of the Lagrangian, built on demand
    (``build``; ``None``: CasADi's after all); ``tag`` names what it is made of beyond the NLP's
    own graph, for the name of the compiled library, so that a library found in the cache needs
    no Hessian built."""

    build: Callable[[], ca.Function | None]
    tag: str


def solver(
    name: str,
    problem: Mapping[str, ca.MX],
    options: Mapping[str, Any],
    functions: Sequence[ca.Function] = (),
    compile_c: bool = True,
    hessian: LazyHessian | None = None,
) -> CompiledNlp:
    """``casadi.nlpsol(name, "ipopt", problem, options)`` and ``functions`` (same inputs as any
    CasADi function), compiled to C when ``compile_c`` (from the cache when built before), with
    the Hessian ``hessian`` where given."""
    if not compile_c:
        plain = ca.nlpsol(name, "ipopt", dict(problem), {**options, **_hessian_option(hessian)})
        return CompiledNlp(plain, _by_name(functions), False)
    library = _cached_library(name, problem, options, functions, hessian)
    if library is None:
        return solver(name, problem, options, functions, compile_c=False, hessian=hessian)
    loaded = ca.nlpsol(name, "ipopt", str(library), dict(options))
    return CompiledNlp(loaded, {f.name(): ca.external(f.name(), str(library)) for f in functions}, True)


def _hessian_option(hessian: LazyHessian | None) -> dict[str, ca.Function]:
    built = hessian.build() if hessian is not None else None
    return {} if built is None else {"hess_lag": built}


def _by_name(functions: Sequence[ca.Function]) -> dict[str, ca.Function]:
    return {f.name(): f for f in functions}


def _key(
    problem: Mapping[str, ca.MX],
    options: Mapping[str, Any],
    functions: Sequence[ca.Function],
    hessian: LazyHessian | None,
) -> str:
    """A hash of everything the generated code depends on: the expression graphs, the options
    that change the code, the Hessian's tag, CasADi's version and the compiler's flags."""
    inputs = [problem[k] for k in ("x", "p") if k in problem]
    outputs = [problem[k] for k in ("f", "g") if k in problem]
    digest = hashlib.sha256()
    digest.update(ca.Function("nlp_key", inputs, outputs).serialize().encode())
    for f in functions:
        digest.update(f.serialize().encode())
    for option in _CODE_OPTIONS:
        value = options.get(option)
        digest.update(
            f"{option}=".encode() + (value.serialize() if isinstance(value, ca.Function) else str(value)).encode()
        )
    digest.update("\n".join([str(getattr(ca, "__version__", "")), *COMPILER_FLAGS]).encode())
    return digest.hexdigest()[:24]


def _cached_library(
    name: str,
    problem: Mapping[str, ca.MX],
    options: Mapping[str, Any],
    functions: Sequence[ca.Function],
    hessian: LazyHessian | None,
) -> Path | None:
    """The compiled library of the NLP in the cache, built when missing; ``None`` where it
    cannot be built (no compiler, the cache folder not writable, the compiler failed)."""
    target = nlp_cache_directory() / f"{name}-{_key(problem, options, functions, hessian)}.so"

    def generated() -> list[ca.Function]:
        plain = ca.nlpsol(name, "ipopt", dict(problem), {**options, **_hessian_option(hessian)})
        return [plain.oracle(), *(plain.get_function(f) for f in plain.get_function()), *functions]

    try:
        return cached_library(target, name, generated)
    except LibraryBuildError as err:
        _warn(str(err))
        return None


def _warn(reason: str) -> None:
    warnings.warn(f"the design NLP runs uncompiled, several times slower: {reason}", CompilationWarning, stacklevel=4)
