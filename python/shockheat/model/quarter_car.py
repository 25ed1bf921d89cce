"""The nonlinear quarter car (paper eqs. 2-6) assembled from its elements and effects.

:class:`QuarterCar` is the single source of truth for the equations: it produces the CasADi
functions of the generated-code contract (``cpp/README.md``): ``rhs``, ``jac_x``, ``jac_p``,
``outputs``, ``out_jac_x``, ``out_jac_p``, ``switches``, all of ``(t, x, u, p)``.

States ``x`` [SI]: ``z1, z2`` [m] unsprung and sprung displacement from static equilibrium,
``v1, v2`` [m/s], the quadratures ``A`` [J] damper work (eq. 7), ``W_road`` [J] work done by the
road on the car through the tyre, ``A_other`` [J] energy dissipated outside the damper; then the
states of the effects. Inputs ``u = (zr [m], zr_dot [m/s])``. Energy balance, exact for the
equations: ``W_road = A + A_other + E - E(0)`` with ``E`` the stored mechanical energy.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from . import elements
from .effects import Effect, ModelContext
from .quantities import Quantity

#: Names of the generated functions, in the order of the contract.
FUNCTION_NAMES = ("rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches")

BASE_PARAMETERS: tuple[Quantity, ...] = (
    Quantity("m1", "kg", "unsprung mass of the quarter car", 27.5, 1.0, 500.0),
    Quantity("m2", "kg", "sprung mass of the quarter car", 250.0, 10.0, 5000.0),
    Quantity("c1", "N/m", "linear spring stiffness (eq. 2)", 50000.0, 0.0, 1e6),
    Quantity("c2", "N/m^3", "cubic spring stiffness (eq. 2)", 10000.0, -1e9, 1e9),
    Quantity("k1", "N", "constant term of the damper's velocity factor (eq. 3)", 20.25),
    Quantity("k_rebound", "N/(velocity unit)", "linear damper coefficient for dv > 0 (eq. 3)", -9.51),
    Quantity("k_compression", "N/(velocity unit)", "linear damper coefficient for dv <= 0 (eq. 3)", 0.008),
    Quantity("k4", "N/(velocity unit)^2", "quadratic damper coefficient (eq. 3)", 0.02),
    Quantity("k5", "-", "constant term of the damper's position factor (eq. 3)", -2.091),
    Quantity("k6", "-", "tanh term of the damper's position factor (eq. 3)", 0.0015),
    Quantity("sigma_dz", "m", "standard deviation of dz scaling the tanh argument (eq. 3)", 0.01, 1e-6, 1.0),
    Quantity("v_scale", "-", "damper velocity units in 1 m/s (1, 100 for cm/s, 1000 for mm/s)", 1.0, 1e-6, 1e6),
    Quantity("c3", "N/m", "linear tyre stiffness (eq. 4)", 5000.0),
    Quantity("c4", "N/m^2", "quadratic tyre stiffness (eq. 4)", 500000.0),
    Quantity("c5", "N/m^3", "cubic tyre stiffness (eq. 4)", 500000.0),
    Quantity("g", "m/s^2", "gravitational acceleration (static tyre load)", 9.80665, 0.0, 20.0),
)

BASE_STATES: tuple[Quantity, ...] = (
    Quantity("z1", "m", "unsprung-mass displacement from static equilibrium"),
    Quantity("z2", "m", "sprung-mass displacement from static equilibrium"),
    Quantity("v1", "m/s", "unsprung-mass velocity"),
    Quantity("v2", "m/s", "sprung-mass velocity"),
    Quantity("A", "J", "mechanical work of the damper force, eq. 7"),
    Quantity("W_road", "J", "work done by the road on the car through the tyre"),
    Quantity("A_other", "J", "energy dissipated outside the damper (effects)"),
)

INPUTS: tuple[Quantity, ...] = (
    Quantity("zr", "m", "road displacement under the tyre"),
    Quantity("zr_dot", "m/s", "road vertical velocity under the tyre"),
)

_BASE_OUTPUT_UNITS = {
    "z1": "m", "z2": "m", "v1": "m/s", "v2": "m/s", "a1": "m/s^2", "a2": "m/s^2",
    "dz": "m", "dv": "m/s", "zr": "m", "zr_dot": "m/s", "D": "m",
    "F_s": "N", "F_sh": "N", "F_t": "N", "P": "W", "A": "J", "W_road": "J", "A_other": "J", "E": "J",
}  # fmt: skip


@dataclass(frozen=True)
class SymbolicModel:
    """The model's CasADi expressions: ``rhs(t, x, u, p)``, outputs ``y`` and switches ``g``.

    ``u = (zr [m], zr_dot [m/s])``; ``states``, ``inputs``, ``parameters``, ``outputs`` describe
    the entries of ``x``, ``u``, ``p`` and ``y`` in order, with units.
    """

    t: ca.SX
    x: ca.SX
    u: ca.SX
    p: ca.SX
    rhs: ca.SX
    y: ca.SX
    g: ca.SX
    states: tuple[Quantity, ...]
    inputs: tuple[Quantity, ...]
    parameters: tuple[Quantity, ...]
    outputs: tuple[Quantity, ...]

    @staticmethod
    def _index(quantities: tuple[Quantity, ...], name: str, what: str) -> int:
        for i, q in enumerate(quantities):
            if q.name == name:
                return i
        raise KeyError(f"no {what} {name!r}; {what}s: {[q.name for q in quantities]}")

    def state(self, name: str) -> ca.SX:
        """The state ``name`` as an entry of ``x``."""
        return self.x[self._index(self.states, name, "state")]

    def parameter(self, name: str) -> ca.SX:
        """The parameter ``name`` as an entry of ``p``."""
        return self.p[self._index(self.parameters, name, "parameter")]

    def output(self, name: str) -> ca.SX:
        """The output ``name`` as an expression of ``(t, x, u, p)``."""
        return self.y[self._index(self.outputs, name, "output")]


class QuarterCar:
    """Nonlinear two-mass quarter car with the paper's elements and optional effects.

    Parameters
    ----------
    tyre_reference:
        ``"equilibrium"`` (eq. 4 literally) or ``"free_radius"``; see
        :func:`shockheat.model.elements.tyre_force`.
    damper_shape:
        ``"tanh"`` (eq. 3) or ``"maclaurin3"``.
    effects:
        :class:`~shockheat.model.effects.Effect` instances, applied in order.

    Structural choices (these) change the equations and so the generated code; numeric choices
    (parameter values, the damper's velocity unit, which coefficient is rebound) are run-time
    parameters and never recompile.
    """

    def __init__(
        self,
        tyre_reference: str = "equilibrium",
        damper_shape: str = "tanh",
        effects: Sequence[Effect] = (),
    ) -> None:
        if tyre_reference not in elements.TYRE_REFERENCES:
            raise ValueError(f"unknown tyre_reference {tyre_reference!r}; choose one of {elements.TYRE_REFERENCES}")
        if damper_shape not in elements.DAMPER_SHAPES:
            raise ValueError(f"unknown damper_shape {damper_shape!r}; choose one of {elements.DAMPER_SHAPES}")
        self.tyre_reference = tyre_reference
        self.damper_shape = damper_shape
        self.effects: tuple[Effect, ...] = tuple(effects)
        names = [q.name for q in self.parameters] + [q.name for q in self.states]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"effects declare names twice or clash with the base model: {duplicates}")

    # ----------------------------------------------------------------- description
    @cached_property
    def parameters(self) -> tuple[Quantity, ...]:
        return BASE_PARAMETERS + tuple(q for e in self.effects for q in e.parameters)

    @cached_property
    def states(self) -> tuple[Quantity, ...]:
        return BASE_STATES + tuple(q for e in self.effects for q in e.states)

    inputs = INPUTS

    @property
    def parameter_names(self) -> list[str]:
        return [q.name for q in self.parameters]

    @property
    def state_names(self) -> list[str]:
        return [q.name for q in self.states]

    @property
    def outputs(self) -> tuple[Quantity, ...]:
        return tuple(Quantity(name, unit) for name, unit in self._symbolic["output_units"].items())

    @property
    def output_names(self) -> list[str]:
        return list(self._symbolic["output_units"])

    def default_parameters(self) -> np.ndarray:
        """Default parameter vector (paper Table 1 and the effects' defaults), SI."""
        return np.array([q.default for q in self.parameters], dtype=float)

    def initial_state(self) -> np.ndarray:
        """Initial state with every state at its default (rest at static equilibrium)."""
        return np.array([q.default for q in self.states], dtype=float)

    # ------------------------------------------------------------------- equations
    @cached_property
    def _symbolic(self) -> dict:
        t = ca.SX.sym("t")
        x = ca.SX.sym("x", len(self.states))
        u = ca.SX.sym("u", len(INPUTS))
        p = ca.SX.sym("p", len(self.parameters))
        xs = {q.name: x[i] for i, q in enumerate(self.states)}
        ps = {q.name: p[i] for i, q in enumerate(self.parameters)}
        zr, zr_dot = u[0], u[1]

        dz = xs["z2"] - xs["z1"]
        dv = xs["v2"] - xs["v1"]
        D = xs["z1"] - zr
        D_dot = xs["v1"] - zr_dot
        static_load = (ps["m1"] + ps["m2"]) * ps["g"]
        forces = {
            "F_s": elements.spring_force(dz, ps["c1"], ps["c2"]),
            "F_sh": elements.damper_force(
                dz, dv, ps["k1"], ps["k_rebound"], ps["k_compression"], ps["k4"], ps["k5"], ps["k6"],
                ps["sigma_dz"], ps["v_scale"], self.damper_shape,
            ),
            "F_t": elements.tyre_force(D, ps["c3"], ps["c4"], ps["c5"], self.tyre_reference, static_load),
        }  # fmt: skip
        ctx = ModelContext(
            t=t, x=xs, p=ps, forces=forces,
            kinematics={"dz": dz, "dv": dv, "D": D, "D_dot": D_dot, "zr": zr, "zr_dot": zr_dot,
                        "v1": xs["v1"], "v2": xs["v2"]},
        )  # fmt: skip
        for effect in self.effects:
            effect.modify_forces(ctx)
        F_s, F_sh, F_t = forces["F_s"], forces["F_sh"], forces["F_t"]
        a1 = (F_s + F_sh - F_t) / ps["m1"]  # eq. 5
        a2 = (-F_s - F_sh) / ps["m2"]  # eq. 6
        power = F_sh * dv  # eq. 8
        derivatives = {
            "z1": xs["v1"], "z2": xs["v2"], "v1": a1, "v2": a2,
            "A": power, "W_road": -F_t * zr_dot, "A_other": sum(ctx.other_dissipation, ca.SX(0)),
        }  # fmt: skip
        for effect in self.effects:
            derivatives.update(effect.state_equations(ctx))
        missing = [q.name for q in self.states if q.name not in derivatives]
        if missing:
            raise ValueError(f"no equation for the states {missing}")
        xdot = ca.vertcat(*[derivatives[q.name] for q in self.states])

        energy = (
            ps["m1"] * xs["v1"] ** 2 / 2 + ps["m2"] * xs["v2"] ** 2 / 2
            + elements.spring_energy(dz, ps["c1"], ps["c2"])
            + elements.tyre_energy(D, ps["c3"], ps["c4"], ps["c5"], self.tyre_reference, static_load)
            + sum(ctx.stored_energy, ca.SX(0))
        )  # fmt: skip
        values = {
            "z1": xs["z1"], "z2": xs["z2"], "v1": xs["v1"], "v2": xs["v2"], "a1": a1, "a2": a2,
            "dz": dz, "dv": dv, "zr": zr, "zr_dot": zr_dot, "D": D,
            "F_s": F_s, "F_sh": F_sh, "F_t": F_t, "P": power,
            "A": xs["A"], "W_road": xs["W_road"], "A_other": xs["A_other"], "E": energy,
        }  # fmt: skip
        units = dict(_BASE_OUTPUT_UNITS)
        for q in self.states[len(BASE_STATES) :]:
            values[q.name], units[q.name] = xs[q.name], q.unit
        for name, (expr, unit) in ctx.outputs.items():
            if name in values:
                raise ValueError(f"effect output {name!r} clashes with an existing output")
            values[name], units[name] = expr, unit
        y = ca.vertcat(*values.values())
        return {"t": t, "x": x, "u": u, "p": p, "xdot": xdot, "y": y, "g": ca.SX(0, 1), "output_units": units}

    def symbolic(self) -> SymbolicModel:
        """The model's CasADi expressions, from which every consumer derives its functions."""
        s = self._symbolic
        return SymbolicModel(
            t=s["t"], x=s["x"], u=s["u"], p=s["p"], rhs=s["xdot"], y=s["y"], g=s["g"],
            states=self.states, inputs=INPUTS, parameters=self.parameters, outputs=self.outputs,
        )  # fmt: skip

    def functions(self, prefix: str | None = None) -> dict[str, ca.Function]:
        """The seven CasADi functions of the contract, named ``{prefix}_{f}`` (default: plain ``f``)."""
        s = self._symbolic
        args = [s["t"], s["x"], s["u"], s["p"]]
        arg_names = ["t", "x", "u", "p"]
        exprs = {
            "rhs": s["xdot"],
            "jac_x": ca.densify(ca.jacobian(s["xdot"], s["x"])),
            "jac_p": ca.densify(ca.jacobian(s["xdot"], s["p"])),
            "outputs": s["y"],
            "out_jac_x": ca.densify(ca.jacobian(s["y"], s["x"])),
            "out_jac_p": ca.densify(ca.jacobian(s["y"], s["p"])),
            "switches": s["g"],
        }
        out = {}
        for name in FUNCTION_NAMES:
            full = f"{prefix}_{name}" if prefix else name
            out[name] = ca.Function(full, args, [ca.densify(exprs[name])], arg_names, [name])
        return out

    # ---------------------------------------------------------------- identity
    @cached_property
    def content_hash(self) -> str:
        """SHA-256 of the model's equations (serialised CasADi functions) and CasADi version."""
        digest = hashlib.sha256(ca.__version__.encode())
        for f in self.functions().values():
            digest.update(f.serialize().encode())
        return digest.hexdigest()

    @property
    def identifier(self) -> str:
        """C identifier of the model: ``qc_{tyre}_{shape}`` for a base model, else ``qc_{hash}``."""
        if not self.effects:
            return f"qc_{self.tyre_reference}_{self.damper_shape}"
        return f"qc_{self.content_hash[:16]}"

    def manifest(self) -> dict:
        """The manifest that travels with the compiled model (``cpp/README.md``)."""
        return {
            "name": self.identifier,
            "hash": self.content_hash,
            "casadi_version": ca.__version__,
            "tyre_reference": self.tyre_reference,
            "damper_shape": self.damper_shape,
            "effects": [e.key() for e in self.effects],
            "states": [q.as_dict() for q in self.states],
            "inputs": [q.as_dict() for q in INPUTS],
            "parameters": [q.as_dict() for q in self.parameters],
            "outputs": [q.as_dict() for q in self.outputs],
            "switches": [],
        }

    def manifest_json(self) -> str:
        return json.dumps(self.manifest(), sort_keys=True)

    # ---------------------------------------------------------------- statics
    def equilibrium(self, p: np.ndarray, tol: float = 1e-12, max_iterations: int = 50) -> np.ndarray:
        """Rest state on a flat road: positions where the accelerations vanish [SI].

        The paper's coordinates are measured from the static equilibrium, but a damper law with
        a force at zero velocity (Table 1: ``k1*k5 = -42.3 N``) or an effect with a preload moves
        the rest point. Newton's method on ``(a1, a2) = 0`` over ``(z1, z2)``, from zero.
        """
        s = self._symbolic
        x0 = self.initial_state()
        positions = ca.vertcat(s["x"][0], s["x"][1])
        accelerations = ca.substitute(ca.vertcat(s["xdot"][2], s["xdot"][3]), s["u"], ca.SX.zeros(2))
        residual = ca.Function("rest", [s["x"], s["p"], s["t"]], [accelerations, ca.jacobian(accelerations, positions)])
        x = x0.copy()
        for _ in range(max_iterations):
            r, J = residual(x, p, 0.0)
            step = np.linalg.solve(np.asarray(J, dtype=float), -np.asarray(r, dtype=float).ravel())
            x[:2] += step
            if np.max(np.abs(step)) < tol:
                return x
        raise RuntimeError(f"no static equilibrium found in {max_iterations} Newton steps (last step {step})")

    def __repr__(self) -> str:
        effects = ", ".join(e.name for e in self.effects) or "none"
        return f"QuarterCar(tyre_reference={self.tyre_reference!r}, damper_shape={self.damper_shape!r}, effects: {effects})"
