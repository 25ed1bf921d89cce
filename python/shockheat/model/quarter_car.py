"""The nonlinear quarter car (paper eqs. 2-7) assembled from its elements and effects.

:class:`QuarterCar` is the single source of truth for the equations: :meth:`QuarterCar.symbolic`
gives them as a :class:`~shockheat.model.symbolic.SymbolicModel`, from which code generation
(``shockheat.codegen``), optimisation and estimation derive their functions.

States ``x`` [SI]: ``z1, z2`` [m] unsprung and sprung displacement from static equilibrium,
``v1, v2`` [m/s], the quadratures ``A`` [J] damper work (eq. 7), ``W_road`` [J] work done by the
road on the car through the tyre, ``A_other`` [J] energy dissipated outside the damper; then the
states of the effects. Inputs ``u = (zr [m], zr_dot [m/s], *command inputs)``: the road, then the
command signals the effects declare (e.g. ``I_valve [A]``), each also an output channel. Energy
balance, exact for the equations: ``W_road = A + A_other + E - E(0)`` with ``E`` the stored
mechanical energy.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import casadi as ca
import numpy as np

from .effects import Effect, ModelContext
from .effects.base import canonical_order
from .elements import CubicSpring, CubicTyre, DemicBelingardiDamper, Element, ElementContext
from .named import NamedModel
from .quantities import Quantity
from .rest_point import RestPointFunctions
from .symbolic import SymbolicModel

# Bounds: the unsprung mass of a road vehicle's wheel is 15-60 kg (cars) to a few hundred kg
# (a truck's twin wheels and half axle); the sprung mass on one wheel 50-500 kg (cars) to several
# tonnes (a quarter of a 20 t truck). g from 0 (gravity off) to 20 m/s^2 (twice the Earth's).
MASSES: tuple[Quantity, ...] = (
    Quantity("m1", "kg", "unsprung mass of the quarter car", 27.5, 1.0, 500.0),
    Quantity("m2", "kg", "sprung mass of the quarter car", 250.0, 10.0, 5000.0),
)
GRAVITY = Quantity("g", "m/s^2", "gravitational acceleration (static tyre load)", 9.80665, 0.0, 20.0)

#: The parameters of the paper's model, in manifest order: masses, spring, damper, tyre, g.
BASE_PARAMETERS: tuple[Quantity, ...] = (
    MASSES + CubicSpring.parameters + DemicBelingardiDamper.parameters + CubicTyre.parameters + (GRAVITY,)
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

#: How many rest points a model remembers (:meth:`QuarterCar.rest_point`).
_REMEMBERED_REST_POINTS = 8

_BASE_OUTPUT_UNITS = {
    "z1": "m", "z2": "m", "v1": "m/s", "v2": "m/s", "a1": "m/s^2", "a2": "m/s^2",
    "dz": "m", "dv": "m/s", "zr": "m", "zr_dot": "m/s", "D": "m",
    "F_s": "N", "F_sh": "N", "F_t": "N", "P": "W", "A": "J", "W_road": "J", "A_other": "J", "E": "J",
}  # fmt: skip


class QuarterCar(NamedModel):
    """Nonlinear two-mass quarter car with the paper's elements and optional effects.

    Parameters
    ----------
    tyre_reference:
        ``"equilibrium"`` (eq. 4 literally) or ``"free_radius"``; see
        :func:`shockheat.model.elements.tyre_force`. Ignored when ``tyre`` is given.
    damper_shape:
        ``"tanh"`` (eq. 3) or ``"maclaurin3"``. Ignored when ``damper`` is given.
    effects:
        :class:`~shockheat.model.effects.Effect` instances, applied stage by stage
        (:data:`~shockheat.model.effects.base.STAGES`), in the given order within a stage.
    spring, damper, tyre:
        :class:`~shockheat.model.elements.Element` instances replacing the paper's
        :class:`CubicSpring`, :class:`DemicBelingardiDamper` and :class:`CubicTyre`.

    Structural choices (these) change the equations and so the generated code; numeric choices
    (parameter values, the damper's velocity unit, which coefficient is rebound) are run-time
    parameters and never recompile.
    """

    driving_inputs = INPUTS

    def __init__(
        self,
        tyre_reference: str = "equilibrium",
        damper_shape: str = "tanh",
        effects: Sequence[Effect] = (),
        *,
        spring: Element | None = None,
        damper: Element | None = None,
        tyre: Element | None = None,
    ) -> None:
        self.spring: Element = spring if spring is not None else CubicSpring()
        self.damper: Element = damper if damper is not None else DemicBelingardiDamper(damper_shape)
        self.tyre: Element = tyre if tyre is not None else CubicTyre(tyre_reference)
        self.tyre_reference = getattr(self.tyre, "reference", tyre_reference)
        self.damper_shape = getattr(self.damper, "shape", damper_shape)
        self.effects: tuple[Effect, ...] = canonical_order(effects)
        names = [q.name for q in (*self.parameters, *self.states, *self.inputs)]
        duplicates = sorted({n for n in names if names.count(n) > 1}) if len(set(names)) < len(names) else []
        if duplicates:
            raise ValueError(f"effects or elements declare names twice or clash with the base model: {duplicates}")

    # ----------------------------------------------------------------- description
    @property
    def elements(self) -> tuple[Element, Element, Element]:
        """The spring, damper and tyre, in this order."""
        return (self.spring, self.damper, self.tyre)

    @cached_property
    def parameters(self) -> tuple[Quantity, ...]:
        """Masses, the elements' parameters, g, then the effects' parameters (manifest order)."""
        elements = tuple(q for e in self.elements for q in e.parameters)
        return MASSES + elements + (GRAVITY,) + tuple(q for e in self.effects for q in e.parameters)

    @cached_property
    def states(self) -> tuple[Quantity, ...]:
        return BASE_STATES + tuple(q for e in self.effects for q in e.states)

    def key(self) -> str:
        """What distinguishes this model's structure: elements and effects."""
        return "; ".join([e.key() for e in self.elements] + [e.key() for e in self.effects])

    # ------------------------------------------------------------------- equations
    def symbolic(self) -> SymbolicModel:
        """The model's equations as CasADi SX (built once, then cached)."""
        return self._symbolic

    @cached_property
    def _symbolic(self) -> SymbolicModel:
        symbols = self._declare_symbols()
        t, x, u, p, xs, ps = symbols.t, symbols.x, symbols.u, symbols.p, symbols.states, symbols.parameters
        zr, zr_dot = u[0], u[1]

        dz = xs["z2"] - xs["z1"]
        dv = xs["v2"] - xs["v1"]
        D = xs["z1"] - zr
        D_dot = xs["v1"] - zr_dot
        element_ctx = ElementContext(
            kinematics={"dz": dz, "dv": dv, "D": D, "D_dot": D_dot}, p=ps,
            static_load=(ps["m1"] + ps["m2"]) * ps["g"],
        )  # fmt: skip
        forces = {"F_s": self.spring.force(element_ctx), "F_sh": self.damper.force(element_ctx),
                  "F_t": self.tyre.force(element_ctx)}  # fmt: skip
        ctx = ModelContext(
            t=t, x=xs, p=ps, forces=forces,
            kinematics={"dz": dz, "dv": dv, "D": D, "D_dot": D_dot, "zr": zr, "zr_dot": zr_dot,
                        "v1": xs["v1"], "v2": xs["v2"]},
            inputs={q.name: u[len(INPUTS) + i] for i, q in enumerate(self.command_inputs)},
            elements={"spring": self.spring, "damper": self.damper, "tyre": self.tyre}, element_context=element_ctx,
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
        rhs = ca.vertcat(*[derivatives[q.name] for q in self.states])

        energy = (
            ps["m1"] * xs["v1"] ** 2 / 2 + ps["m2"] * xs["v2"] ** 2 / 2
            + sum((e.energy(element_ctx) for e in self.elements), ca.SX(0))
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
        for q in self.command_inputs:
            values[q.name], units[q.name] = ctx.inputs[q.name], q.unit
        for name, (expr, unit) in ctx.outputs.items():
            if name in values:
                raise ValueError(f"effect output {name!r} clashes with an existing output")
            values[name], units[name] = expr, unit
        return SymbolicModel(
            t=t, x=x, u=u, p=p, rhs=rhs, y=ca.vertcat(*values.values()), g=ca.SX(0, 1),
            states=self.states, inputs=self.inputs, parameters=self.parameters,
            outputs=tuple(Quantity(name, unit) for name, unit in units.items()),
            initial_state=self._initial_state(ps),
        )  # fmt: skip

    def _initial_state(self, ps: dict[str, ca.SX]) -> ca.SX:
        initial = {q.name: ca.SX(q.default) for q in BASE_STATES}
        for effect in self.effects:
            given = effect.initial_state(ps)
            unknown = sorted(set(given) - {q.name for q in effect.states})
            if unknown:
                raise ValueError(f"effect {effect.name!r} gives initial values of states it does not own: {unknown}")
            initial.update({q.name: given.get(q.name, ca.SX(q.default)) for q in effect.states})
        return ca.vertcat(*[initial[q.name] for q in self.states])

    # ---------------------------------------------------------------- statics
    @cached_property
    def _rest_point(self) -> RestPointFunctions:
        return RestPointFunctions.of(self.symbolic())

    def initial_state(self, p: np.ndarray | None = None) -> np.ndarray:
        """The initial-state expression at ``p`` (default: the defaults), positions at 0 [SI]."""
        p = self.default_parameters() if p is None else np.asarray(p, dtype=float)
        return np.asarray(self._rest_point.state(np.zeros(2), p), dtype=float).ravel()

    def rest_point(self, p: np.ndarray, tol: float = 1e-12, max_iterations: int = 50) -> np.ndarray:
        """Rest state x0(p) on a flat road [SI]: positions where the accelerations vanish
        (Newton from 0), velocities and quadratures 0, effect states at their initial expression.

        The last few rest points are remembered by ``(p, tol, max_iterations)``: a run repeated
        with the same parameters does not solve again (a fresh copy is returned each time)."""
        p = np.asarray(p, dtype=float)
        key = (p.tobytes(), float(tol), int(max_iterations))
        x0 = self._rest_points.get(key)
        if x0 is None:
            rest = self._rest_point
            q = rest.solve(p, tol, max_iterations)
            x0 = np.asarray(rest.state(q, p), dtype=float).ravel()
            if len(self._rest_points) >= _REMEMBERED_REST_POINTS:
                self._rest_points.pop(next(iter(self._rest_points)))
            self._rest_points[key] = x0
        return x0.copy()

    @cached_property
    def _rest_points(self) -> dict[tuple[bytes, float, int], np.ndarray]:
        return {}

    def fastest_rate(self, p: np.ndarray, x0: np.ndarray | None = None) -> float:
        """The rate [1/s] of the fastest mode of the linearisation at the rest point ``x0`` of ``p``
        (computed when not given): the largest magnitude of the eigenvalues of ``df/dx``. Cached
        with the rest point, by ``p``."""
        p = np.asarray(p, dtype=float)
        key = p.tobytes()
        rate = self._fastest_rates.get(key)
        if rate is None:
            x0 = self.rest_point(p) if x0 is None else np.asarray(x0, dtype=float)
            rate = self._rest_point.fastest_rate(x0, p)
            if len(self._fastest_rates) >= _REMEMBERED_REST_POINTS:
                self._fastest_rates.pop(next(iter(self._fastest_rates)))
            self._fastest_rates[key] = rate
        return rate

    @cached_property
    def _fastest_rates(self) -> dict[bytes, float]:
        return {}

    def rest_point_sensitivity(self, p: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        """``dx0/dp`` (nx × np) at the rest point ``x0`` of ``p`` (computed when not given), by the
        implicit-function theorem on the rest-point equations, through the effect states' initial
        expressions (see :mod:`shockheat.model.rest_point`)."""
        p = np.asarray(p, dtype=float)
        x0 = self.rest_point(p) if x0 is None else np.asarray(x0, dtype=float)
        return np.asarray(self._rest_point.sensitivity(x0[:2], p), dtype=float)

    def __repr__(self) -> str:
        effects = ", ".join(e.name for e in self.effects) or "none"
        return f"QuarterCar(spring={self.spring!r}, damper={self.damper!r}, tyre={self.tyre!r}, effects: {effects})"
