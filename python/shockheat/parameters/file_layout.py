"""The layout of a parameter TOML file: which tables and keys exist, checked before any is read.

A misspelt table or key is never ignored: ``[modle]`` or ``velocty_unit`` would otherwise leave
the default in place and change the result silently (a velocity unit of cm/s instead of m/s
scales the damper's linear term by 100). Every unknown name is refused with the nearest valid one
(:func:`difflib.get_close_matches`), the file, the dotted key and, where it can be found, the line.

=================  ====================================================================
table              keys
=================  ====================================================================
(top level)        ``name``, ``description``, ``source`` (strings)
``[model]``        ``tyre_reference``, ``damper_shape``, ``damper`` (the damper law)
``[damper]``       ``rebound_coefficient``, ``velocity_unit``, ``sigma_dz``, ``degradation``; with
                   ``[model] damper = "piecewise_linear"`` the keys of
                   :mod:`~shockheat.parameters.damper_tables` (checked there)
``[values]``       :data:`FILE_VALUES` (all required)
``[degradation]``  ``spring``, ``damper``, ``tyre``, ``reference_km``
``[effects.NAME]`` the parameters of the registered effect ``NAME``
                   (:mod:`~shockheat.parameters.effect_tables`)
=================  ====================================================================
"""

from __future__ import annotations

import dataclasses
import difflib
import re
from collections.abc import Iterable, Mapping
from typing import Any

from ..errors import ParameterError
from .damper_tables import DAMPER_LAWS
from .degradation import DegradationFactors

__all__ = ["FILE_VALUES", "TABLE_KEYS", "TOP_LEVEL_KEYS", "check_file_layout", "line_of_key"]

#: Keys a parameter file gives under [values] (SI; damper k's per damper velocity unit).
FILE_VALUES = ("m1", "m2", "c1", "c2", "k1", "k2", "k3", "k4", "k5", "k6", "c3", "c4", "c5", "g")
#: String keys at the top level of a parameter file.
TOP_LEVEL_KEYS = ("name", "description", "source")
#: The keys of every table but [effects] (whose keys are the registered effects' names).
TABLE_KEYS: Mapping[str, tuple[str, ...]] = {
    "model": ("tyre_reference", "damper_shape", "damper"),
    "damper": ("rebound_coefficient", "velocity_unit", "sigma_dz", "degradation"),
    "values": FILE_VALUES,
    "degradation": tuple(f.name for f in dataclasses.fields(DegradationFactors)),
}


def _nearest(name: str, known: Iterable[str]) -> str:
    match = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean {match[0]!r}?)" if match else ""


def line_of_key(text: str, table: str | None, key: str | None) -> int | None:
    """The 1-based line of ``[table]`` (``key`` None) or of ``key = ...`` inside ``[table]``
    (``table`` None: the top level) in the TOML ``text``; None where it is not written that way
    (a dotted key, an inline table)."""
    current: str | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        header = re.match(r"^\[\s*([^\[\]]+?)\s*\]", line)
        if header:
            current = header.group(1).replace(" ", "").replace('"', "")
            if key is None and current == table:
                return number
            continue
        if key is not None and current == table and re.match(rf"^[\"']?{re.escape(key)}[\"']?\s*=", line):
            return number
    return None


def _refuse(message: str, source: str | None, text: str, table: str | None, key: str | None) -> ParameterError:
    dotted = ".".join(part for part in (table, key) if part)
    line = line_of_key(text, table, key) if text else None
    return ParameterError(message, source=source, line=line, key=dotted)


def check_file_layout(data: Mapping[str, Any], source: str | None = None, text: str = "") -> None:
    """Refuse unknown tables and keys, tables that are not tables, a missing ``[values]`` and
    missing or non-string top-level strings, as :class:`~shockheat.errors.ParameterError`
    naming ``source`` (the file), the dotted key and the line found in ``text``.

    The values themselves (numbers, choices) and the ``[effects.NAME]`` tables are checked by
    :class:`~shockheat.parameters.ParameterSet` and
    :func:`~shockheat.parameters.effect_tables.check_effect_tables`.
    """
    tables = (*TABLE_KEYS, "effects")
    model = data.get("model")
    law = model.get("damper", DAMPER_LAWS[0]) if isinstance(model, Mapping) else DAMPER_LAWS[0]
    if law not in DAMPER_LAWS:  # before [damper], whose keys depend on the law
        raise _refuse(f"model.damper must be one of {list(DAMPER_LAWS)}, got {law!r}{_nearest(str(law), DAMPER_LAWS)}",
                      source, text, "model", "damper")  # fmt: skip
    for name, value in data.items():
        if name in TOP_LEVEL_KEYS:
            if not isinstance(value, str):
                raise _refuse(f"{name} must be a string, got {value!r}", source, text, None, name)
            continue
        if name not in tables:
            known = [*TOP_LEVEL_KEYS, *tables]
            kind = "table" if isinstance(value, Mapping) else "top-level key"
            raise _refuse(
                f"unknown {kind} {name!r}{_nearest(name, known)}; a parameter file has the keys "
                f"{', '.join(TOP_LEVEL_KEYS)} and the tables {', '.join(f'[{t}]' for t in tables)}",
                source, text, name if kind == "table" else None, None if kind == "table" else name,
            )  # fmt: skip
        if not isinstance(value, Mapping):
            raise _refuse(f"{name} must be a table [{name}], got {value!r}", source, text, None, name)
        if name == "effects" or (name == "damper" and law != DAMPER_LAWS[0]):
            continue
        known_keys = TABLE_KEYS[name]
        for key in value:
            if key not in known_keys:
                raise _refuse(
                    f"unknown key {key!r} under [{name}]{_nearest(str(key), known_keys)}; "
                    f"[{name}] has the keys {', '.join(known_keys)}",
                    source, text, name, str(key),
                )  # fmt: skip
    if "values" not in data:
        raise ParameterError(
            f"has no [values] table; a parameter file gives {', '.join(FILE_VALUES)} under [values]",
            source=source, key="values",
        )  # fmt: skip
