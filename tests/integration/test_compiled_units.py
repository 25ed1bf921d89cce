"""The generated C of a rollout split into translation units, compiled side by side, linked.

The expected values are those of the same CasADi functions run uncompiled in CasADi's virtual
machine (an independent evaluation of the same graph).
"""

from __future__ import annotations

import ctypes
import os
import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from shockheat.codegen import c_compiler
from shockheat.optimize.c_units import ARITHMETIC_FLAGS, GLUE_FLAGS, build_library, split_source


def rollout_functions() -> list[ca.Function]:
    """A damped oscillator stepped by explicit Euler, rolled out by ``mapaccum``, and its
    Jacobian and Hessian: SX arithmetic inside MX towers of loops, as in the design NLP."""
    x = ca.SX.sym("x", 3)
    u = ca.SX.sym("u")
    step = ca.Function("step", [x, u], [x + 0.01 * ca.vertcat(x[1], -x[2] * x[0] - 0.3 * x[1] + u, 0)])
    rollout = step.mapaccum("rollout", 200, 1, {"base": 8})
    x0 = ca.MX.sym("x0", 3)
    road = ca.MX.sym("road", 1, 200)
    final = rollout(x0, road)[:, -1]
    energy = ca.sumsqr(final[:2])
    return [
        ca.Function("energy", [x0, road], [energy]),
        ca.Function("energy_jac", [x0, road], [ca.jacobian(energy, x0)]),
        ca.Function("energy_hess", [x0, road], [ca.hessian(energy, x0)[0]]),
    ]


def test_the_split_units_compute_what_the_virtual_machine_computes(tmp_path: Path) -> None:
    functions = rollout_functions()
    generator = ca.CodeGenerator("rollout.c")
    for f in functions:
        generator.add(f)
    source = Path(generator.generate(str(tmp_path) + os.sep)).read_text(encoding="utf-8")
    units = split_source(source, "rollout", arithmetic_units=2, glue_units=2)
    assert [u.flags for u in units] == [ARITHMETIC_FLAGS] * 2 + [GLUE_FLAGS] * 2
    assert all("casadi_real a0" in u.source for u in units[:2])
    assert not any("casadi_real a0" in u.source for u in units[2:])
    library = tmp_path / "rollout.so"
    assert build_library(c_compiler(), units, tmp_path, library) is None

    rng = np.random.default_rng(3)
    x0, road = np.array([0.1, -0.2, 4.0]), rng.normal(size=(1, 200))
    for f in functions:
        compiled = ca.external(f.name(), str(library))
        np.testing.assert_allclose(np.array(compiled(x0, road)), np.array(f(x0, road)), rtol=1e-12, atol=1e-15)
    # only CasADi's entry points are exported: a function called across units stays hidden
    crossing = re.search(r"^int casadi_(f\d+)\(.*\{$", units[0].source, re.M)
    assert crossing is not None and f"int casadi_{crossing.group(1)}(" in units[2].source
    loaded = ctypes.CDLL(str(library))
    assert hasattr(loaded, "energy_hess")
    with pytest.raises(AttributeError):
        getattr(loaded, f"rollout_{crossing.group(1)}")


def test_a_compiler_error_is_reported_not_raised(tmp_path: Path) -> None:
    units = split_source("int broken(void) { return }\n", "broken")
    assert len(units) == 1  # not laid out as CasADi lays it out: compiled as it is
    failure = build_library(c_compiler(), units, tmp_path, tmp_path / "broken.so")
    assert failure is not None and "failed" in failure
    assert not (tmp_path / "broken.so").exists()
