"""The damper alone on a dynamometer: stroke in, force out.

:class:`DamperDyno` is the second model of the package, built on the same element and effect
mechanism as :class:`~shockheat.model.QuarterCar`: the damper element (the Demić–Belingardi law,
eq. 3, or any :class:`~shockheat.model.elements.Element`) and every effect that acts on the
damper force. Its inputs ``u = (dz [m], dv [m/s], *command inputs)`` are the measured stroke and
stroke velocity, which fill the kinematics ``dz`` and ``dv`` an element or effect reads, then the
command signals the effects declare (e.g. a valve current ``I_valve [A]``). There is no tyre, no
spring and no mass: an effect that reads the tyre deflection, the road or the masses' velocities,
or that changes the spring or tyre force, does not apply and is refused by name.

States ``x``: the damper work ``A`` [J] (the quadrature of eq. 7, ``dA/dt = F_sh dv``: a dyno
model without effect states still has something to integrate), then the effects' states (e.g.
``T_sh``). Outputs: ``dz``, ``dv``, ``F_sh``, ``P``, ``A``, the effects' states, the command
inputs and the effects' outputs.

The model fulfils the generated-code contract (``cpp/README.md``): the core's input table carries
its two driving inputs, ``dz`` in the ``zr`` column and ``dv`` in the ``zr_dot`` column, and the
command inputs in the command columns. The core's Hermite interpolation makes ``u[1]`` the exact
derivative of ``u[0]`` between the table nodes, which is what a stroke and its velocity are.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import casadi as ca
import numpy as np

from .effects import Effect, ModelContext
from .effects.base import canonical_order
from .elements import DemicBelingardiDamper, Element, ElementContext
from .named import NamedModel
from .quantities import Quantity
from .symbolic import SymbolicModel

__all__ = ["DYNO_INPUTS", "DamperDyno", "DynoEffectError"]

DYNO_INPUTS: tuple[Quantity, ...] = (
    Quantity("dz", "m", "damper stroke (extension positive), the dyno's displacement input"),
    Quantity("dv", "m/s", "damper stroke velocity, the time derivative of dz"),
)
DYNO_STATES: tuple[Quantity, ...] = (Quantity("A", "J", "mechanical work of the damper force, eq. 7"),)


class DynoEffectError(ValueError):
    """An effect that acts on something a damper dyno does not have (tyre, spring, masses)."""


class DamperDyno(NamedModel):
    """The damper element plus its effects, driven by a measured stroke ``dz(t)``, ``dv(t)``.

    Parameters
    ----------
    damper:
        the damper element (default the paper's :class:`DemicBelingardiDamper`, eq. 3).
    effects:
        effect instances acting on the damper force, applied stage by stage
        (:data:`~shockheat.model.effects.base.STAGES`), in the given order within a stage.
    damper_shape:
        ``"tanh"`` or ``"maclaurin3"`` when ``damper`` is not given.
    """

    driving_inputs = DYNO_INPUTS
    tyre_reference = "none"

    def __init__(
        self, damper: Element | None = None, effects: Sequence[Effect] = (), *, damper_shape: str = "tanh"
    ) -> None:
        self.damper: Element = damper if damper is not None else DemicBelingardiDamper(damper_shape)
        self.damper_shape: str = getattr(self.damper, "shape", damper_shape)
        self.effects: tuple[Effect, ...] = canonical_order(effects)
        self._symbolic  # noqa: B018 - build now, so an effect that does not apply fails here, by name

    @property
    def elements(self) -> tuple[Element]:
        return (self.damper,)

    @cached_property
    def parameters(self) -> tuple[Quantity, ...]:
        return tuple(self.damper.parameters) + tuple(q for e in self.effects for q in e.parameters)

    @cached_property
    def states(self) -> tuple[Quantity, ...]:
        return DYNO_STATES + tuple(q for e in self.effects for q in e.states)

    def key(self) -> str:
        return "dyno; " + "; ".join([self.damper.key()] + [e.key() for e in self.effects])

    def symbolic(self) -> SymbolicModel:
        """The dyno's equations as CasADi SX (built once)."""
        return self._symbolic

    @cached_property
    def _symbolic(self) -> SymbolicModel:
        symbols = self._declare_symbols()
        t, x, u, p, xs, ps = symbols.t, symbols.x, symbols.u, symbols.p, symbols.states, symbols.parameters
        kinematics = {"dz": u[0], "dv": u[1]}
        element_ctx = ElementContext(kinematics=kinematics, p=ps, static_load=ca.SX(0))
        try:
            damper_force = self.damper.force(element_ctx)
        except KeyError as err:
            raise DynoEffectError(f"the damper element {self.damper!r} reads {err}, which a dyno has not") from None
        commands = {q.name: u[len(DYNO_INPUTS) + i] for i, q in enumerate(self.command_inputs)}
        ctx = ModelContext(t=t, x=xs, p=ps, kinematics=dict(kinematics), forces={"F_sh": damper_force}, inputs=commands)
        for effect in self.effects:
            _apply_on_dyno(effect, ctx)
        F_sh = ctx.forces["F_sh"]
        power = F_sh * u[1]
        derivatives = {"A": power}
        for effect in self.effects:
            try:
                derivatives.update(effect.state_equations(ctx))
            except KeyError as err:
                raise DynoEffectError(
                    f"effect {effect.name!r}'s state equations read {err}, which a damper dyno does not have"
                ) from None
        rhs = ca.vertcat(*[derivatives[q.name] for q in self.states])
        values: dict[str, tuple[ca.SX, str]] = {
            "dz": (u[0], "m"), "dv": (u[1], "m/s"), "F_sh": (F_sh, "N"), "P": (power, "W"), "A": (xs["A"], "J"),
        }  # fmt: skip
        for q in self.states[len(DYNO_STATES) :]:
            values[q.name] = (xs[q.name], q.unit)
        for q in self.command_inputs:
            values[q.name] = (commands[q.name], q.unit)
        for name, pair in ctx.outputs.items():
            if name in values:
                raise ValueError(f"effect output {name!r} clashes with an existing output")
            values[name] = pair
        initial = {q.name: ca.SX(q.default) for q in DYNO_STATES}
        for effect in self.effects:
            initial.update(effect.initial_state(ps))
        return SymbolicModel(
            t=t, x=x, u=u, p=p, rhs=rhs, y=ca.vertcat(*[v[0] for v in values.values()]), g=ca.SX(0, 1),
            states=self.states, inputs=self.inputs, parameters=self.parameters,
            outputs=tuple(Quantity(name, v[1]) for name, v in values.items()),
            initial_state=ca.vertcat(*[initial[q.name] for q in self.states]),
        )  # fmt: skip

    def initial_state(self, p: np.ndarray) -> np.ndarray:
        """The state at the start of a dyno run [SI]: ``A = 0``, effect states at their initial
        expression of ``p`` (e.g. ``T_sh = T_amb``)."""
        s = self.symbolic()
        f = ca.Function("x0", [s.p], [s.initial_state])
        return np.asarray(f(np.asarray(p, dtype=float)), dtype=float).ravel()

    def initial_state_sensitivity(self, p: np.ndarray) -> np.ndarray:
        """``dx0/dp`` (nx × np) of :meth:`initial_state`."""
        s = self.symbolic()
        f = ca.Function("dx0", [s.p], [ca.jacobian(s.initial_state, s.p)])
        return np.asarray(f(np.asarray(p, dtype=float)), dtype=float)

    def __repr__(self) -> str:
        effects = ", ".join(e.name for e in self.effects) or "none"
        return f"DamperDyno(damper={self.damper!r}, effects: {effects})"


def _apply_on_dyno(effect: Effect, ctx: ModelContext) -> None:
    """Let ``effect`` change the damper force; refuse it, by name, if it needs what a dyno lacks."""
    forces_before = set(ctx.forces)
    try:
        effect.modify_forces(ctx)
    except KeyError as err:
        raise DynoEffectError(
            f"effect {effect.name!r} reads {err}, which a damper dyno does not have (it has the stroke dz, "
            "dv and the damper force F_sh only): it acts on the tyre, the spring or the masses and does not "
            "apply to a damper test"
        ) from None
    added = set(ctx.forces) - forces_before
    if added or ctx.other_dissipation or ctx.stored_energy:
        raise DynoEffectError(
            f"effect {effect.name!r} acts outside the damper (forces {sorted(added)} or energy elsewhere) and "
            "does not apply to a damper test"
        )
