"""The ``[effects.NAME]`` tables of a parameter file: effect parameter values, checked by name.

A table adds the registered effect ``NAME`` to the vehicle's model and sets the values of its
parameters (SI, the units of the effect's :class:`~shockheat.model.Quantity` declarations); keys
left out keep the effect's defaults. An unknown effect name or parameter key is refused with the
nearest valid one.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from ..errors import InputError, ParameterError
from ..model.effects import effect_class


def check_effect_tables(tables: Any, source: str | None = None) -> Mapping[str, Mapping[str, float]]:
    """The ``[effects]`` tables as a read-only mapping name -> {parameter: value [SI]}.

    Raises :class:`~shockheat.errors.ParameterError` naming ``source`` (the file) and the key
    (``effects.NAME`` or ``effects.NAME.KEY``) for an unknown effect, an unknown parameter or a
    value that is not a finite number.
    """
    if not isinstance(tables, Mapping):
        raise ParameterError("[effects] must be a table of [effects.NAME] tables", source=source, key="effects")
    checked: dict[str, Mapping[str, float]] = {}
    for name, table in tables.items():
        key = f"effects.{name}"
        try:
            cls = effect_class(str(name), source=source, key=key)
        except InputError as err:
            raise ParameterError(err.reason, source=source, key=key) from None
        if not isinstance(table, Mapping):
            raise ParameterError(f"[{key}] must be a table of parameter values", source=source, key=key)
        known = [q.name for q in cls.parameters]
        values: dict[str, float] = {}
        for param, value in table.items():
            if param not in known:
                nearest = difflib.get_close_matches(str(param), known, n=1)
                hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
                raise ParameterError(
                    f"effect {name!r} has no parameter {param!r}{hint}; its parameters: {', '.join(known)}",
                    source=source, key=f"{key}.{param}",
                )  # fmt: skip
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ParameterError(f"{key}.{param} must be a finite number, got {value!r}", source=source,
                                     key=f"{key}.{param}")  # fmt: skip
            values[str(param)] = float(value)
        checked[str(name)] = MappingProxyType(values)
    return MappingProxyType(checked)
