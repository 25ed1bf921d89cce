"""The functions of the generated-code contract (``cpp/README.md``), derived from the model's
:meth:`~shockheat.model.QuarterCar.symbolic`, and the model's identity: content hash,
C identifier and manifest.

``derived(p)`` returns the derived parameters ``d`` (nd): every subexpression of the seven
other functions that depends on the parameters alone (e.g. the static tyre compression δ0, twelve
Newton steps on p), found by CasADi's ``extract_parametric``. The core evaluates it once per run,
as AMICI and acados treat fixed parameters. The seven others are of ``(t, x, u, p, d)`` and
return one dense matrix each: ``rhs`` (nx), ``jac_x`` (nx × nx), ``jac_p`` (nx × np),
``outputs`` (ny), ``out_jac_x`` (ny × nx), ``out_jac_p`` (ny × np), ``switches`` (ng). The
Jacobians in p are those of the full expressions in p, taken before the extraction, so their
parameter-only parts (e.g. dδ0/dp) are derived parameters too and the sensitivities stay the
total derivatives.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

import casadi as ca

from ..model import QuarterCar
from ..model.damper_dyno import DamperDyno
from ..model.elements import CubicSpring, CubicTyre, DemicBelingardiDamper

#: The CasADi version the code is generated with (part of the model's identity).
CASADI_VERSION: str = getattr(ca, "__version__", "unknown")

#: The models code generation accepts: the quarter car and the damper on a dyno.
Model = QuarterCar | DamperDyno

#: The functions of ``(t, x, u, p, d)``, in the order of the contract.
STEP_FUNCTION_NAMES = ("rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches")
#: Names of all generated functions: ``derived(p)`` (once per run), then the seven of every step.
FUNCTION_NAMES = ("derived", *STEP_FUNCTION_NAMES)


def full_expressions(model: Model) -> dict[str, ca.SX]:
    """The seven step functions' expressions in ``(t, x, u, p)``, before the derived parameters
    are taken out (the reference the generated code must equal)."""
    s = model.symbolic()
    return {
        "rhs": s.rhs,
        "jac_x": ca.jacobian(s.rhs, s.x),
        "jac_p": ca.jacobian(s.rhs, s.p),
        "outputs": s.y,
        "out_jac_x": ca.jacobian(s.y, s.x),
        "out_jac_p": ca.jacobian(s.y, s.p),
        "switches": s.g,
    }


def contract_functions(model: Model, prefix: str | None = None) -> dict[str, ca.Function]:
    """The eight CasADi functions of the contract, named ``{prefix}_{f}`` (default: plain ``f``):
    ``derived(p) -> d`` and the seven of ``(t, x, u, p, d)``."""
    cached: dict[str, ca.Function] | None = getattr(model, "_contract_functions", {}).get(prefix)
    if cached is not None:
        return cached
    s = model.symbolic()
    full = full_expressions(model)
    reduced, symbols, parametric = ca.extract_parametric(
        [ca.densify(full[name]) for name in STEP_FUNCTION_NAMES], s.p, {"prefix": "d_"}
    )
    d = ca.veccat(*symbols) if symbols else ca.SX(0, 1)
    derived = ca.veccat(*parametric) if parametric else ca.SX(0, 1)

    def named(name: str) -> str:
        return f"{prefix}_{name}" if prefix else name

    out = {"derived": ca.Function(named("derived"), [s.p], [ca.densify(derived)], ["p"], ["d"])}
    args, arg_names = [s.t, s.x, s.u, s.p, d], ["t", "x", "u", "p", "d"]
    for name, expr in zip(STEP_FUNCTION_NAMES, reduced):
        out[name] = ca.Function(named(name), args, [ca.densify(expr)], arg_names, [name])
    memo = getattr(model, "_contract_functions", {})
    memo[prefix] = out
    model._contract_functions = memo  # type: ignore[union-attr]  # memo on the immutable model
    return out


def content_hash(model: Model) -> str:
    """SHA-256 of the model's equations (the serialised contract functions) and CasADi version,
    and of its command inputs' declarations when it has any: their manifest defaults are what the
    core runs a request without command columns with, so a cached library never states stale ones."""
    cached: str | None = getattr(model, "_content_hash", None)
    if cached is None:
        digest = hashlib.sha256(CASADI_VERSION.encode())
        for f in contract_functions(model).values():
            digest.update(f.serialize().encode())
        if model.command_inputs:
            digest.update(json.dumps([q.as_dict() for q in model.command_inputs], sort_keys=True).encode())
        cached = digest.hexdigest()
        model._content_hash = cached  # type: ignore[union-attr]  # memo on the immutable model
    return cached


def is_base_structure(model: Model) -> bool:
    """Whether ``model`` is one of the paper's structural variants (no effects, the paper's elements)."""
    return (
        isinstance(model, QuarterCar)
        and not model.effects
        and type(model.spring) is CubicSpring
        and type(model.damper) is DemicBelingardiDamper
        and type(model.tyre) is CubicTyre
    )


def identifier(model: Model) -> str:
    """C identifier of the model: ``qc_{tyre}_{shape}`` for a base variant, else ``qc_{hash}``
    (``dyno_{hash}`` for a :class:`~shockheat.model.damper_dyno.DamperDyno`)."""
    if is_base_structure(model):
        return f"qc_{model.tyre_reference}_{model.damper_shape}"
    prefix = "qc" if isinstance(model, QuarterCar) else "dyno"
    return f"{prefix}_{content_hash(model)[:16]}"


def manifest(model: Model) -> dict[str, Any]:
    """The manifest that travels with the compiled model (``cpp/README.md``)."""
    return {
        "name": identifier(model),
        "hash": content_hash(model),
        "casadi_version": CASADI_VERSION,
        "tyre_reference": model.tyre_reference,
        "damper_shape": model.damper_shape,
        "elements": [e.key() for e in model.elements],
        "effects": [e.key() for e in model.effects],
        "states": [q.as_dict() for q in model.states],
        "nu": len(model.inputs),
        "inputs": [q.as_dict() for q in model.inputs],
        "parameters": [q.as_dict() for q in model.parameters],
        "outputs": [q.as_dict() for q in model.outputs],
        "switches": [],
        "derived": int(contract_functions(model)["derived"].size1_out(0)),
    }


def manifest_json(model: Model) -> str:
    """:func:`manifest` as canonical JSON (sorted keys)."""
    return json.dumps(manifest(model), sort_keys=True)
