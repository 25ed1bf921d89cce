#!/usr/bin/env python3
"""Toy models for the tests of the C++ core: the contract of ``cpp/README.md``, no physics of the paper.

The toy models are test fixtures, never part of the product extension: the tests generate their C
code here, compile it into one shared object with the system C compiler (the flags of the run-time
path of models with effects) and load each model with ``shockheat._core.load_model(path, name)``.

Models (SI units):

``toy_oscillator``  mass ``m`` on spring ``k`` and damper ``c`` to the road; ``ng = 0``.
    x = [z (m), v (m/s), W (J)], W = damper work, dW/dt = c (v - zr_dot)^2.
    p = [m (kg), k (N/m), c (N s/m)].
    y = [F_d = c (v - zr_dot) (N), P = F_d (v - zr_dot) (W), dz = z - zr (m),
         E = m v^2 / 2 + k dz^2 / 2 (J)].

``toy_stop``  the same oscillator with a one-sided stop: when dz > gap a stiffness ``k_s`` and a
    damping ``c_s`` engage, a true discontinuity of the force (c_s dv jumps), ``ng = 1``,
    g = dz - gap. x = [z, v], p = [m, k, c, k_s, c_s, gap], y = [F_stop (N), dz (m)].

``toy_clock``  the explicit time argument alone: ds/dt = a t, no road, ``ng = 0``.
    x = [s (m)], p = [a (m/s^2)], y = [s_dot = a t (m/s)]; s(t) = s(t0) + a (t^2 - t0^2) / 2.

Usage: ``python toy_model_generator.py --out DIR`` writes ``DIR/{m}.c``, ``DIR/{m}.h`` per model and
``DIR/libtoy_models.so``, and prints the library's path.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
from typing import Any

import casadi as ca

Manifest = dict[str, Any]  # the manifest of cpp/README.md, before the generator adds hash and inputs

STEP_FUNCTIONS = ("rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches")


def _functions(
    m: str, t: ca.SX, x: ca.SX, u: ca.SX, p: ca.SX, xdot: list[ca.SX], y: list[ca.SX], g: list[ca.SX]
) -> list[ca.Function]:
    """``{m}_derived(p) -> d`` and the seven step functions of ``(t, x, u, p, d)``, the
    parameter-only subexpressions taken out by CasADi's ``extract_parametric`` (as the product's
    generator does: e.g. ``k / m`` of the oscillator becomes a derived parameter)."""
    f_x = ca.densify(ca.vertcat(*xdot))
    f_y = ca.densify(ca.vertcat(*y))
    f_g = ca.densify(ca.vertcat(*g)) if g else ca.SX(0, 1)
    exprs: dict[str, ca.SX] = {
        "rhs": f_x,
        "jac_x": ca.densify(ca.jacobian(f_x, x)),
        "jac_p": ca.densify(ca.jacobian(f_x, p)),
        "outputs": f_y,
        "out_jac_x": ca.densify(ca.jacobian(f_y, x)),
        "out_jac_p": ca.densify(ca.jacobian(f_y, p)),
        "switches": f_g,
    }
    reduced, symbols, parametric = ca.extract_parametric([exprs[f] for f in STEP_FUNCTIONS], p, {"prefix": "d_"})
    d = ca.veccat(*symbols) if symbols else ca.SX(0, 1)
    derived = ca.densify(ca.veccat(*parametric)) if parametric else ca.SX(0, 1)
    names_in = ["t", "x", "u", "p", "d"]
    return [ca.Function(f"{m}_derived", [p], [derived], ["p"], ["d"])] + [
        ca.Function(f"{m}_{f}", [t, x, u, p, d], [ca.densify(e)], names_in, [f"{f}_out"])
        for f, e in zip(STEP_FUNCTIONS, reduced)
    ]


def toy_oscillator() -> tuple[list[ca.Function], Manifest]:
    m = "toy_oscillator"
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", 3), ca.SX.sym("u", 2), ca.SX.sym("p", 3)
    mass, k, c = p[0], p[1], p[2]
    dz, dv = x[0] - u[0], x[1] - u[1]
    f_d = c * dv
    xdot = [x[1], (-k * dz - f_d) / mass, f_d * dv]
    y = [f_d, f_d * dv, dz, 0.5 * mass * x[1] ** 2 + 0.5 * k * dz**2]
    manifest = {
        "name": m,
        "states": [
            {"name": "z", "unit": "m", "description": "mass displacement"},
            {"name": "v", "unit": "m/s", "description": "mass velocity"},
            {"name": "W", "unit": "J", "description": "damper work"},
        ],
        "parameters": [
            {"name": "m", "unit": "kg", "default": 250.0},
            {"name": "k", "unit": "N/m", "default": 20000.0},
            {"name": "c", "unit": "N*s/m", "default": 1500.0},
        ],
        "outputs": [
            {"name": "F_d", "unit": "N"},
            {"name": "P", "unit": "W"},
            {"name": "dz", "unit": "m"},
            {"name": "E", "unit": "J"},
        ],
        "switches": [],
    }
    return _functions(m, t, x, u, p, xdot, y, []), manifest


def toy_stop() -> tuple[list[ca.Function], Manifest]:
    m = "toy_stop"
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("u", 2), ca.SX.sym("p", 6)
    mass, k, c, k_s, c_s, gap = (p[i] for i in range(6))
    dz, dv = x[0] - u[0], x[1] - u[1]
    g = dz - gap
    f_stop = ca.if_else(g > 0, k_s * g + c_s * dv, 0)
    xdot = [x[1], (-k * dz - c * dv - f_stop) / mass]
    manifest = {
        "name": m,
        "states": [
            {"name": "z", "unit": "m", "description": "mass displacement"},
            {"name": "v", "unit": "m/s", "description": "mass velocity"},
        ],
        "parameters": [
            {"name": "m", "unit": "kg", "default": 250.0},
            {"name": "k", "unit": "N/m", "default": 20000.0},
            {"name": "c", "unit": "N*s/m", "default": 500.0},
            {"name": "k_s", "unit": "N/m", "default": 200000.0},
            {"name": "c_s", "unit": "N*s/m", "default": 3000.0},
            {"name": "gap", "unit": "m", "default": 0.01},
        ],
        "outputs": [{"name": "F_stop", "unit": "N"}, {"name": "dz", "unit": "m"}],
        "switches": [{"name": "stop_contact", "description": "dz - gap: stop engaged when > 0"}],
    }
    return _functions(m, t, x, u, p, xdot, [f_stop, dz], [g]), manifest


def toy_clock() -> tuple[list[ca.Function], Manifest]:
    m = "toy_clock"
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", 1), ca.SX.sym("u", 2), ca.SX.sym("p", 1)
    manifest = {
        "name": m,
        "states": [{"name": "s", "unit": "m", "description": "position under the uniform acceleration"}],
        "parameters": [{"name": "a", "unit": "m/s^2", "default": 1.0}],
        "outputs": [{"name": "s_dot", "unit": "m/s"}],
        "switches": [],
    }
    return _functions(m, t, x, u, p, [p[0] * t], [p[0] * t], []), manifest


MODELS = (toy_oscillator, toy_stop, toy_clock)


def _c_string(text: str) -> str:
    # JSON string escapes are valid C escapes for ASCII text (ensure_ascii in the manifest).
    return json.dumps(text)


def write_model(out: pathlib.Path, functions: list[ca.Function], manifest: Manifest) -> str:
    m: str = manifest["name"]
    cg = ca.CodeGenerator(f"{m}.c", {"with_header": True, "casadi_real": "double", "casadi_int": "long long int"})
    for f in functions:
        cg.add(f)
    cg.generate(str(out) + "/")
    c_file, h_file = out / f"{m}.c", out / f"{m}.h"
    source = c_file.read_text()
    full = {
        "name": m,
        "hash": hashlib.sha256(source.encode()).hexdigest(),
        "casadi_version": str(ca.CasadiMeta.version()),
        "states": manifest["states"],
        "inputs": [{"name": "zr", "unit": "m"}, {"name": "zr_dot", "unit": "m/s"}],
        "parameters": manifest["parameters"],
        "outputs": manifest["outputs"],
        "switches": manifest["switches"],
    }
    text = json.dumps(full, ensure_ascii=True, separators=(",", ":"))
    c_file.write_text(
        source + f"\nCASADI_SYMBOL_EXPORT const char* {m}_manifest(void) {{\n" + f"  return {_c_string(text)};\n}}\n"
    )
    h_file.write_text(
        h_file.read_text()
        + '#ifdef __cplusplus\nextern "C" {\n#endif\n'
        + f"const char* {m}_manifest(void);\n"
        + "#ifdef __cplusplus\n}\n#endif\n"
    )
    return m


def c_compiler() -> str:
    """The system C compiler: ``$CC``, else ``cc``, ``gcc`` or ``clang``, whichever is found."""
    for candidate in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if candidate and shutil.which(candidate):
            return candidate
    raise RuntimeError("no C compiler found (set CC, or install gcc) to compile the toy models")


def build_library(out: pathlib.Path) -> pathlib.Path:
    """Generate every toy model's C code into ``out`` and compile it into ``out/libtoy_models.so``
    (``-O2 -fPIC -shared``, as for a run-time model); returns the library's path."""
    out.mkdir(parents=True, exist_ok=True)
    sources = [out / f"{write_model(out, *model())}.c" for model in MODELS]
    library = out / "libtoy_models.so"
    command = [c_compiler(), "-O2", "-fPIC", "-shared", "-o", str(library), *map(str, sources), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"compiling the toy models failed ({' '.join(command)}):\n{done.stderr[-4000:]}")
    return library


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("--out", required=True, type=pathlib.Path)
    print(build_library(parser.parse_args().out))


if __name__ == "__main__":
    main()
