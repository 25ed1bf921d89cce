"""The interface of an effect: a physical term the paper's base model lacks.

An effect is a small object that, given the symbolic context of the quarter car, may

1. declare parameters (each with an ``off`` value for which the effect vanishes), states and
   command inputs (measured signals the model reads beside the road, e.g. a valve current
   ``I_valve [A]``: each input's ``default`` is the value a run without that signal uses, its
   ``lower``/``upper`` the range a given signal must keep to),
2. change the element forces ``F_s``, ``F_sh``, ``F_t`` (:meth:`Effect.modify_forces`),
3. give the time derivatives of its own states (:meth:`Effect.state_equations`), evaluated after
   every effect has had its say on the forces, so an effect may read the final damper power,
4. give the initial value of each of its states as an expression of the parameters
   (:meth:`Effect.initial_state`, e.g. a temperature starting at the ambient one),
5. add output channels and energy terms for the energy balance.

Every force an effect adds to ``F_sh`` is damper force: its power ``F_sh*dv`` is heat in the
damper. Power dissipated elsewhere (tyre damping) goes to ``ctx.other_dissipation``, energy an
effect stores to ``ctx.stored_energy``, so that the energy balance
``W_road = A + A_other + E - E(0)`` closes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import casadi as ca

from ..elements.base import Element, ElementContext
from ..quantities import Quantity

#: The stages of the chain of forces, in the order a model applies its effects (each effect's
#: :attr:`Effect.stage`), so that a model's equations do not hang on the order its effects are
#: listed in: the valve's law is reshaped (asymmetry, blow-off), hydraulic force is added (a
#: controlled valve), the whole hydraulic force fades as the oil heats; then forces act in
#: parallel with the valve (seal friction, gas, end stops), the mount in series transmits their
#: sum, forces are added in the tyre, and the contact's clip (lift-off) comes last.
STAGES = ("valve_law", "valve_added", "oil_fade", "parallel", "series", "tyre", "contact")


@dataclass
class ModelContext:
    """The symbolic quantities an effect sees and may change. All in SI.

    ``x`` and ``p`` map state and parameter names to symbols; ``forces`` holds ``F_s``, ``F_sh``,
    ``F_t`` [N] in the sign convention of eqs. 5-6; ``kinematics`` holds ``dz``, ``dv``, ``D``,
    ``D_dot``, ``zr``, ``zr_dot``, ``v1``, ``v2``; ``inputs`` maps the command inputs the
    effects declare (:attr:`Effect.inputs`) to their symbols, in the input's unit; ``outputs``
    maps added channel names to ``(expression, unit)``. ``elements`` maps the model's force
    elements by role (``spring``, ``damper``, ``tyre``) and ``element_context`` is what their laws
    read, for an effect that evaluates an element's law anew (the tyre's law without tension);
    both are empty where the model has no such elements (the damper dyno).
    """

    t: ca.SX
    x: dict[str, ca.SX]
    p: dict[str, ca.SX]
    kinematics: dict[str, ca.SX]
    forces: dict[str, ca.SX]
    inputs: dict[str, ca.SX] = field(default_factory=dict)
    outputs: dict[str, tuple[ca.SX, str]] = field(default_factory=dict)
    other_dissipation: list[ca.SX] = field(default_factory=list)
    stored_energy: list[ca.SX] = field(default_factory=list)
    elements: Mapping[str, Element] = field(default_factory=dict)
    element_context: ElementContext | None = None


class Effect:
    """Base class of an effect; subclasses set ``name``, ``parameters``, ``states`` and, when
    the effect reads a measured command signal, ``inputs`` (fed by a scenario's ``signals`` or
    by the auxiliary channel of that name of a measurement file). An effect that reads a state or
    an output of another effect (a friction that depends on the damper temperature ``T_sh``)
    names that effect in ``requires``: a model lists it before this one, and a diagnosis tests
    this effect only in a model that already has it. An effect that acts only once a state
    crosses a level set by one of its shape parameters (the free travel before an end stop) names
    those parameters in ``thresholds``: until the state reaches the level the effect has no
    first-order trace, whatever its switch, so a diagnosis screens it over a range of levels and
    fits the level with the switch. ``stage`` (one of :data:`STAGES`) places it in the chain of
    forces: a model applies its effects stage by stage, in the listed order within a stage.

    Register a subclass with :func:`~shockheat.model.effects.register_effect` (or the entry-point
    group ``shockheat.effects``) to make it available by name to scenarios and parameter files.
    """

    name: str = "effect"
    parameters: tuple[Quantity, ...] = ()
    states: tuple[Quantity, ...] = ()
    inputs: tuple[Quantity, ...] = ()
    requires: tuple[str, ...] = ()
    thresholds: tuple[str, ...] = ()
    stage: str = "parallel"

    def modify_forces(self, ctx: ModelContext) -> None:
        """Change ``ctx.forces`` in place (default: no change)."""

    def state_equations(self, ctx: ModelContext) -> dict[str, ca.SX]:
        """Time derivatives of this effect's states, by state name (default: none)."""
        return {}

    def initial_state(self, p: dict[str, ca.SX]) -> dict[str, ca.SX]:
        """Initial values of this effect's states as expressions of the parameters ``p``, by
        state name (default: each state's constant ``default``)."""
        return {q.name: ca.SX(q.default) for q in self.states}

    def key(self) -> str:
        """What distinguishes this effect's equations, for the model's content hash."""
        return self.name

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


def canonical_order(effects: Sequence[Effect]) -> tuple[Effect, ...]:
    """``effects`` stage by stage (:data:`STAGES`), in their given order within a stage; raises
    ``ValueError`` for an unknown stage, or for an effect listed before one it requires that a
    later stage puts after it."""
    for e in effects:
        if e.stage not in STAGES:
            raise ValueError(f"effect {e.name!r}: unknown stage {e.stage!r}; stages: {', '.join(STAGES)}")
    ordered = tuple(sorted(effects, key=lambda e: STAGES.index(e.stage)))
    for i, e in enumerate(ordered):
        later = {o.name for o in ordered[i + 1 :]}
        for name in e.requires:
            if name in later:
                raise ValueError(f"effect {e.name!r} (stage {e.stage}) requires {name!r}, which acts at a later stage")
    return ordered
