#!/usr/bin/env python3
"""Toy model generator for the C++ core: the contract of ``cpp/README.md``, no physics of the paper.

It writes the same layout as the real generator (``python/shockheat/codegen/generate_builtin.py``)::

    OUT/{m}.c, OUT/{m}.h        CasADi code of the seven functions + ``{m}_manifest()``, per model
    OUT/builtin_models.cpp      the symbol table compiled into ``shockheat._core``
    OUT/sources.cmake           ``set(SHOCKHEAT_BUILTIN_SOURCES {m}.c ...)`` (names relative to OUT)

Models (SI units):

``toy_oscillator``  mass ``m`` on spring ``k`` and damper ``c`` to the road; ``ng = 0``.
    x = [z (m), v (m/s), W (J)], W = damper work, dW/dt = c (v - zr_dot)^2.
    p = [m (kg), k (N/m), c (N s/m)].
    y = [F_d = c (v - zr_dot) (N), P = F_d (v - zr_dot) (W), dz = z - zr (m),
         E = m v^2 / 2 + k dz^2 / 2 (J)].

``toy_stop``  the same oscillator with a one-sided stop: when dz > gap a stiffness ``k_s`` and a
    damping ``c_s`` engage, a true discontinuity of the force (c_s dv jumps), ``ng = 1``,
    g = dz - gap. x = [z, v], p = [m, k, c, k_s, c_s, gap], y = [F_stop (N), dz (m)].

Usage: ``python toy_model_generator.py --out DIR [--table builtin|toy]``. With ``--table toy`` the
table file is ``toy_models.cpp`` and defines ``toy_symbols()`` / ``toy_model_names()`` instead, so
the toy models can be compiled into the extension beside the real ones (test fixtures).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib

import casadi as ca

FUNCTIONS = ("rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches")


def _functions(m: str, t: ca.SX, x: ca.SX, u: ca.SX, p: ca.SX, xdot, y, g) -> list[ca.Function]:
    xdot = ca.densify(ca.vertcat(*xdot))
    y = ca.densify(ca.vertcat(*y))
    g = ca.densify(ca.vertcat(*g)) if g else ca.SX(0, 1)
    exprs = {
        "rhs": xdot,
        "jac_x": ca.densify(ca.jacobian(xdot, x)),
        "jac_p": ca.densify(ca.jacobian(xdot, p)),
        "outputs": y,
        "out_jac_x": ca.densify(ca.jacobian(y, x)),
        "out_jac_p": ca.densify(ca.jacobian(y, p)),
        "switches": g,
    }
    names_in = ["t", "x", "u", "p"]
    return [
        ca.Function(f"{m}_{f}", [t, x, u, p], [exprs[f]], names_in, [f"{f}_out"]) for f in FUNCTIONS
    ]


def toy_oscillator() -> tuple[list[ca.Function], dict]:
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


def toy_stop() -> tuple[list[ca.Function], dict]:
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


MODELS = (toy_oscillator, toy_stop)


def _c_string(text: str) -> str:
    # JSON string escapes are valid C escapes for ASCII text (ensure_ascii in the manifest).
    return json.dumps(text)


def write_model(out: pathlib.Path, functions: list[ca.Function], manifest: dict) -> str:
    m = manifest["name"]
    cg = ca.CodeGenerator(
        f"{m}.c", {"with_header": True, "casadi_real": "double", "casadi_int": "long long int"}
    )
    for f in functions:
        cg.add(f)
    cg.generate(str(out) + "/")
    c_file, h_file = out / f"{m}.c", out / f"{m}.h"
    source = c_file.read_text()
    full = {
        "name": m,
        "hash": hashlib.sha256(source.encode()).hexdigest(),
        "casadi_version": ca.__version__,
        "states": manifest["states"],
        "inputs": [{"name": "zr", "unit": "m"}, {"name": "zr_dot", "unit": "m/s"}],
        "parameters": manifest["parameters"],
        "outputs": manifest["outputs"],
        "switches": manifest["switches"],
    }
    text = json.dumps(full, ensure_ascii=True, separators=(",", ":"))
    c_file.write_text(
        source
        + f"\nCASADI_SYMBOL_EXPORT const char* {m}_manifest(void) {{\n"
        + f"  return {_c_string(text)};\n}}\n"
    )
    h_file.write_text(
        h_file.read_text()
        + "#ifdef __cplusplus\nextern \"C\" {\n#endif\n"
        + f"const char* {m}_manifest(void);\n"
        + "#ifdef __cplusplus\n}\n#endif\n"
    )
    return m


def write_table(out: pathlib.Path, names: list[str], table: str) -> None:
    lines = [
        "// Generated by cpp/tests/toy_model_generator.py: do not edit.",
        '#include "shockheat/builtin_models.hpp"',
        "",
    ]
    lines += [f'#include "{m}.h"' for m in names]
    lines += ["", "namespace shockheat {", ""]
    lines += [f"const std::vector<BuiltinSymbol>& {table}_symbols() {{"]
    lines += ["  static const std::vector<BuiltinSymbol> table = {"]
    for m in names:
        for f in FUNCTIONS:
            for suffix in ("", "_work", "_sparsity_in", "_sparsity_out", "_n_in", "_n_out"):
                s = f"{m}_{f}{suffix}"
                lines.append(f'      {{"{s}", reinterpret_cast<void*>(&{s})}},')
        s = f"{m}_manifest"
        lines.append(f'      {{"{s}", reinterpret_cast<void*>(&{s})}},')
    lines += ["  };", "  return table;", "}", ""]
    lines += [f"const std::vector<std::string>& {table}_model_names() {{"]
    quoted = ", ".join(f'"{m}"' for m in names)
    lines += [f"  static const std::vector<std::string> names = {{{quoted}}};"]
    lines += ["  return names;", "}", "", "}  // namespace shockheat", ""]
    (out / f"{table}_models.cpp").write_text("\n".join(lines))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--table", default="builtin", choices=("builtin", "toy"))
    args = parser.parse_args()
    out: pathlib.Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    names = [write_model(out, *model()) for model in MODELS]
    write_table(out, names, args.table)
    sources = " ".join(f"{m}.c" for m in names)
    (out / "sources.cmake").write_text(f"set(SHOCKHEAT_BUILTIN_SOURCES {sources})\n")


if __name__ == "__main__":
    main()
