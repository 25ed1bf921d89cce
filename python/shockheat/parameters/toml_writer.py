"""A parameter set written as a TOML file in the layout of the shipped sets, read back as it is.

Used by ``shockheat optimize`` (``design.toml``) and ``shockheat fit`` (``fitted.toml``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path

from ..errors import InputError
from ..io.output import write_text_atomic
from .parameter_set import ParameterSet

__all__ = ["parameter_set_toml", "write_parameter_set"]


def _toml_value(value: float | str | list[float]) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # a JSON string is a TOML basic string
    if not math.isfinite(value):
        raise ValueError(f"cannot write the non-finite number {value!r} to TOML")
    return repr(float(value))


def parameter_set_toml(pset: ParameterSet) -> str:
    """A parameter set in the layout of the shipped sets (``parameters/sets/*.toml``), its
    ``[effects.NAME]`` tables included; :meth:`ParameterSet.from_file` reads it back as it is."""
    d = pset.degradation
    damper: Mapping[str, float | str | list[float]]
    if pset.piecewise_damper is not None:
        model: Mapping[str, float | str | list[float]] = {
            "damper": "piecewise_linear", "tyre_reference": pset.tyre_reference,
        }  # fmt: skip
        damper = pset.piecewise_damper.toml_entries()
    else:
        model = {"tyre_reference": pset.tyre_reference, "damper_shape": pset.damper_shape}
        damper = {
            "rebound_coefficient": pset.rebound_coefficient,
            "velocity_unit": pset.velocity_unit,
            "sigma_dz": pset.sigma_dz,
            "degradation": pset.damper_degradation,
        }
    sections: list[tuple[str, Mapping[str, float | str | list[float]]]] = [
        ("model", model),
        ("damper", damper),
        ("values", dict(pset.values)),
        ("degradation", {"reference_km": d.reference_km, "spring": d.spring, "damper": d.damper, "tyre": d.tyre}),
    ]
    sections += [(f"effects.{name}", dict(table)) for name, table in pset.effects.items()]
    lines = [f"name = {_toml_value(pset.name)}", f"description = {_toml_value(pset.description)}"]
    lines.append(f"source = {_toml_value(pset.source)}")
    for title, entries in sections:
        lines += ["", f"[{title}]"] + [f"{key} = {_toml_value(value)}" for key, value in entries.items()]
    return "\n".join(lines) + "\n"


def write_parameter_set(pset: ParameterSet, path: str | Path) -> Path:
    """Write ``pset`` as a parameter TOML at ``path`` (atomically; ``--vehicle PATH`` reads it)."""
    path = Path(path)
    if path.suffix != ".toml":
        raise InputError("a parameter set file must end in .toml", source=str(path))
    return write_text_atomic(path, parameter_set_toml(pset))
