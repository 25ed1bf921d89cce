"""The values of a model's parameters for one run, each checked against its declared bounds.

Values come, in this order of precedence, from a scenario's overrides (Python's
``Scenario(parameters=...)``, the command line's ``--set NAME=VALUE``), the parameter set (its
``[values]`` and ``[damper]`` after degradation, its ``[effects.NAME]`` tables) and the effects'
declared defaults. Every value, wherever it came from, must lie inside the ``lower``/``upper``
bounds its :class:`~shockheat.model.Quantity` declares; a value outside them is refused with its
name, value, bounds, unit and origin (file and key, or the override) before anything runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ..errors import ParameterError
from ..model.quantities import Quantity
from .parameter_set import ParameterSet

__all__ = ["check_parameter_bounds", "model_parameter_values"]

#: The key of a parameter file that sets each base-model parameter other than a ``[values]``
#: entry of the same name (``k_rebound``/``k_compression`` map to k2/k3 by the set's choice).
_FILE_KEYS = {"sigma_dz": "damper.sigma_dz", "v_scale": "damper.velocity_unit"}

#: Where a value came from: (source, key, description), source being a file or None.
Origin = tuple[str | None, str, str]


def _set_origins(pset: ParameterSet, names: Sequence[str]) -> dict[str, Origin]:
    source = pset.path or None
    what = f"parameter set {pset.name!r}" + (f" at {pset.mileage_km:g} km" if pset.mileage_km else "")
    rebound, compression = ("k2", "k3") if pset.rebound_coefficient == "k2" else ("k3", "k2")
    file_key = {"k_rebound": f"values.{rebound}", "k_compression": f"values.{compression}", **_FILE_KEYS}
    return {n: (source, file_key.get(n, f"values.{n}"), what) for n in names}


def model_parameter_values(
    parameters: Sequence[Quantity],
    pset: ParameterSet,
    overrides: Mapping[str, float],
    scenario_values: Mapping[str, float] | None = None,
) -> dict[str, float]:
    """Values [SI] of ``parameters`` (a model's, in order) for the set ``pset`` (at its mileage)
    and the ``overrides`` by name, every one checked by :func:`check_parameter_bounds`.

    ``scenario_values`` are values a scenario sets from its own settings (e.g. ``vehicle_speed``
    from its speed, for an effect that reads it): applied over the set's, under the overrides,
    for the names the model has.

    An override naming no parameter of the model, or that is not a finite number, is a
    :class:`~shockheat.errors.ParameterError` naming it.
    """
    names = [q.name for q in parameters]
    values = {q.name: q.default for q in parameters}
    origins: dict[str, Origin] = {q.name: (None, q.name, "its declared default") for q in parameters}
    base = pset.model_values()
    values.update(base)
    origins.update(_set_origins(pset, list(base)))
    for effect, table in pset.effects.items():
        values.update(table)
        origins.update({n: (pset.path or None, f"effects.{effect}.{n}", f"parameter set {pset.name!r}") for n in table})
    for name, value in (scenario_values or {}).items():
        if name in values:
            values[name] = value
            origins[name] = (None, name, "the scenario's own settings")
    unknown = sorted(set(overrides) - set(names))
    if unknown:
        raise ParameterError(f"unknown parameters {unknown}; this model has {names}", key=unknown[0])
    for name, value in overrides.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ParameterError(f"parameter {name} must be a finite number, got {value!r}", key=name)
        values[name] = float(value)
        origins[name] = (None, name, "a parameter override (Scenario.parameters, --set)")
    check_parameter_bounds(parameters, values, origins)
    return {n: values[n] for n in names}


def check_parameter_bounds(
    parameters: Sequence[Quantity], values: Mapping[str, float], origins: Mapping[str, Origin] | None = None
) -> None:
    """Refuse any value of ``values`` outside the bounds of its quantity in ``parameters``.

    The :class:`~shockheat.errors.ParameterError` names the parameter, its value, bounds and
    unit, what it means, and where it came from (``origins``: source file, key, description).
    """
    for q in parameters:
        value = values.get(q.name)
        if value is None or q.lower <= value <= q.upper:
            continue
        source, key, what = (origins or {}).get(q.name, (None, q.name, "a value"))
        side = "below its lower" if value < q.lower else "above its upper"
        raise ParameterError(
            f"parameter {q.name} = {value:.6g} {q.unit} is {side} bound: it must lie in "
            f"[{q.lower:.6g}, {q.upper:.6g}] {q.unit} ({q.description}); set by {what}"
            + (f", key {key}" if key != q.name else ""),
            source=source, key=key,
        )  # fmt: skip
