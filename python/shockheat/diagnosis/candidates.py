"""The candidate effects of a diagnosis: the registered effects that apply to a kind of test, and
the parameters that switch each one on.

An effect's *switch parameters* are those with an ``off`` value (at which the effect vanishes and
the base model is recovered exactly); its other parameters shape the effect (a regularisation
width, a gap, an exponent) and are held at their defaults while the switches are tested and
fitted. A switch whose ``off`` lies on one of its bounds can only move one way from it: the
effect's score is one-sided (:attr:`Switch.direction`). The exception are an effect's
*thresholds* (:attr:`~shockheat.model.Effect.thresholds`, e.g. the free travel before an end
stop): the level at which the effect begins, which a diagnosis screens over a range and fits
with the switches (:func:`thresholds`).
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass
from functools import cache

from ..errors import InputError
from ..model import effect_by_name, registered_effects
from ..model.damper_dyno import DamperDyno, DynoEffectError
from ..model.effects import effect_class
from ..model.quantities import Quantity

__all__ = ["Switch", "Threshold", "applicable_effects", "requirements_met", "switches", "thresholds"]

#: The test kinds a diagnosis knows (those of :mod:`shockheat.compare.experiment`).
KINDS = ("vehicle", "damper_dyno")


@dataclass(frozen=True)
class Switch:
    """A parameter that switches an effect on: ``name``, its ``off`` value, its bounds and
    default [its unit], and ``direction``: +1 when ``off`` is the lower bound (the parameter can
    only grow from it), -1 when it is the upper bound, 0 when it is inside the bounds."""

    effect: str
    name: str
    unit: str
    off: float
    default: float
    lower: float
    upper: float

    @property
    def direction(self) -> int:
        if self.off <= self.lower:
            return 1
        if self.off >= self.upper:
            return -1
        return 0


def switches(effect: str) -> tuple[Switch, ...]:
    """The switch parameters of the registered effect ``effect`` (unknown name: InputError)."""
    instance = effect_by_name(effect)
    out = tuple(_switch(effect, q) for q in instance.parameters if q.off is not None)
    if not out:
        raise InputError(f"effect {effect!r} declares no parameter with an off value: it cannot be tested", key=effect)
    return out


def _switch(effect: str, q: Quantity) -> Switch:
    assert q.off is not None
    return Switch(effect, q.name, q.unit, float(q.off), float(q.default), float(q.lower), float(q.upper))


@dataclass(frozen=True)
class Threshold:
    """A shape parameter of ``effect`` that sets where the effect begins: ``name``, its unit,
    declared ``default`` and bounds [its unit]."""

    effect: str
    name: str
    unit: str
    default: float
    lower: float
    upper: float

    def levels(self, fractions: Sequence[float]) -> tuple[float, ...]:
        """The levels [its unit] ``fraction * default`` for each of ``fractions``, inside the
        bounds, without repeats, in the order given."""
        out = [min(max(f * self.default, self.lower), self.upper) for f in fractions]
        return tuple(dict.fromkeys(float(v) for v in out))


def thresholds(effect: str) -> tuple[Threshold, ...]:
    """The thresholds of the registered effect ``effect`` (its declared
    :attr:`~shockheat.model.Effect.thresholds`; none for most effects)."""
    declared = {q.name: q for q in effect_by_name(effect).parameters}
    out = []
    for name in effect_class(effect).thresholds:
        q = declared.get(name)
        if q is None or q.off is not None:
            raise InputError(f"effect {effect!r} declares threshold {name!r}, which is not one of its shape "
                             "parameters (a parameter without an off value)", key=name)  # fmt: skip
        out.append(Threshold(effect, q.name, q.unit, float(q.default), float(q.lower), float(q.upper)))
    return tuple(out)


def requirements_met(effect: str, present: Collection[str]) -> bool:
    """Whether every effect ``effect`` requires (:attr:`~shockheat.model.Effect.requires`) is in
    ``present``: an effect reading another's state is a candidate only beside it."""
    return all(name in present for name in effect_class(effect).requires)


@cache
def _applies_to_dyno(effect: str) -> bool:
    """Whether ``effect`` (with the effects it requires) acts on the damper force alone."""
    try:
        DamperDyno(effects=[effect_by_name(n) for n in (*effect_class(effect).requires, effect)])
    except DynoEffectError:
        return False
    return True


def applicable_effects(kind: str, channels: Collection[str] | None = None) -> tuple[str, ...]:
    """Registered effects (sorted by name) that a ``kind`` test can show: every effect for a
    vehicle; for a damper dyno those acting on the damper force alone. Effects without a switch
    parameter are left out (nothing to test), and, when the records' ``channels`` are given, so
    are effects driven by a command input (a valve current) the records do not hold: without its
    command such an effect acts at a constant default input, a copy of the effects without one
    that the data cannot tell from them."""
    if kind not in KINDS:
        raise InputError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}", key="kind")
    names = [n for n, cls in registered_effects().items() if any(q.off is not None for q in cls.parameters)]
    if kind == "damper_dyno":
        names = [n for n in names if _applies_to_dyno(n)]
    if channels is not None:
        names = [n for n in names if all(q.name in channels for q in getattr(effect_class(n), "inputs", ()))]
    return tuple(names)
