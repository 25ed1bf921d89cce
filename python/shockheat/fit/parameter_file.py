"""The fitted vehicle as a parameter set: ``DIR/fitted.toml``, which ``--vehicle`` reads as it is.

The set is the vehicle's own (its structural choices, degradation table and ``sigma_dz`` reading
kept) with the fitted values and the values held fixed (``--set``) written where the file
layout keeps them: a base-model parameter under ``[values]`` (``k_rebound`` and
``k_compression`` under the coefficient the set's ``rebound_coefficient`` names, in the set's
damper velocity unit, as the model reads them), a piecewise damper's slopes in its ``[damper]``
table, an effect's parameter in ``[effects.NAME]`` (every effect of the fitted model gets its
table, so that the set alone builds the same model). The values are those at 0 km, the mileage a
comparison runs at (``compare`` applies no degradation), so ``shockheat compare --vehicle
fitted.toml`` reproduces the fit's final prediction.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

from ..errors import InputError
from ..model import effect_by_name
from ..model.elements import slope_names
from ..parameters import FILE_VALUES, ParameterSet
from ..parameters.damper_tables import PiecewiseDamperTable
from .problem import HELD_PARAMETERS

__all__ = ["fitted_parameter_set"]


def fitted_parameter_set(
    base: ParameterSet, values: Mapping[str, float], effects: Sequence[str], *, name: str, description: str, source: str
) -> ParameterSet:
    """``base`` with the model parameter ``values`` [SI] by name, and an ``[effects.NAME]``
    table for each of ``effects`` (registered names, added to the set's own)."""
    rebound, compression = ("k2", "k3") if base.rebound_coefficient == "k2" else ("k3", "k2")
    file_key = {"k_rebound": rebound, "k_compression": compression}
    effect_tables = {e: dict(t) for e, t in base.effects.items()}
    for effect in effects:
        effect_tables.setdefault(effect, {})
    owner = {q.name: e for e in effect_tables for q in effect_by_name(e).parameters}
    file_values = dict(base.values)
    slopes = base.piecewise_damper.model_values() if base.piecewise_damper is not None else {}
    for key, value in values.items():
        if key in HELD_PARAMETERS:
            continue
        if key in owner:
            effect_tables[owner[key]][key] = float(value)
        elif key in slopes:
            slopes[key] = float(value)
        elif file_key.get(key, key) in FILE_VALUES and file_key.get(key, key) in file_values:
            file_values[file_key.get(key, key)] = float(value)
        else:
            raise InputError(f"parameter {key!r} has no place in a parameter file of {base.name!r}", key=key)
    piecewise = base.piecewise_damper
    if piecewise is not None:
        rebound_names, compression_names = slope_names(len(piecewise.knots_m_s) + 1)
        piecewise = PiecewiseDamperTable(
            piecewise.knots_m_s, tuple(slopes[n] for n in rebound_names), tuple(slopes[n] for n in compression_names)
        )
    return dataclasses.replace(
        base, name=name, description=description, source=source, values=file_values, effects=effect_tables,
        mileage_km=0.0, path="", piecewise_damper=piecewise,
    )  # fmt: skip
