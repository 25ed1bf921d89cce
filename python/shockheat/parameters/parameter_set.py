"""Parameter sets: TOML data resolved by name or path, turned into the model's parameter vector."""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputFileNotFoundError, ParameterError
from ..model.elements import DAMPER_SHAPES, DAMPER_VELOCITY_UNITS, TYRE_REFERENCES, Element
from .damper_tables import DAMPER_LAWS, PiecewiseDamperTable
from .degradation import DegradationFactors
from .effect_tables import check_effect_tables
from .file_layout import FILE_VALUES, check_file_layout, line_of_key

#: The [values] keys of the Demić–Belingardi damper, absent when the set has another damper.
DEMIC_BELINGARDI_VALUES = ("k1", "k2", "k3", "k4", "k5", "k6")
REBOUND_CHOICES = ("k2", "k3")
DAMPER_DEGRADATION_CHOICES = ("force", "all_coefficients")


@dataclass(frozen=True)
class ParameterSet:
    """A vehicle's quarter-car parameters and the readings of the paper's open choices.

    ``values`` holds the file's coefficients in SI (``k2``, ``k3`` as printed in Table 1);
    ``rebound_coefficient`` names which of them acts for ``dv > 0``; ``velocity_unit`` is the
    unit of dv the damper coefficients are read in; ``sigma_dz`` is a length [m] or
    ``"iterate"``; ``mileage_km`` the mileage the values are degraded to; ``effects`` maps the
    name of each effect the vehicle's model carries to its parameter values (SI), the file's
    ``[effects.NAME]`` tables (a table, even an empty one, adds that effect to the model);
    ``piecewise_damper``: the general damper replacing eq. 3 (``[model] damper =
    "piecewise_linear"``, see :mod:`shockheat.parameters.damper_tables`), ``None`` for eq. 3;
    ``path`` the file the set was read from (empty for a set built in Python), named in errors.
    """

    name: str
    values: Mapping[str, float]
    tyre_reference: str = "equilibrium"
    damper_shape: str = "tanh"
    rebound_coefficient: str = "k2"
    velocity_unit: str = "m/s"
    sigma_dz: float | str = "iterate"
    damper_degradation: str = "force"
    degradation: DegradationFactors = field(default_factory=DegradationFactors)
    mileage_km: float = 0.0
    description: str = ""
    source: str = ""
    effects: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    piecewise_damper: PiecewiseDamperTable | None = None
    path: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        where = f"parameter set {self.name!r}"
        object.__setattr__(self, "effects", check_effect_tables(self.effects))
        expected = self.value_keys()
        missing = [k for k in expected if k not in self.values]
        if missing:
            raise ParameterError(f"{where}: missing values {missing} under [values]", key=f"values.{missing[0]}")
        unknown = sorted(set(self.values) - set(expected))
        if unknown:
            raise ParameterError(f"{where}: unknown values {unknown}; known: {list(expected)}",
                                 key=f"values.{unknown[0]}")  # fmt: skip
        for key, value in self.values.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ParameterError(f"{where}: value {key} must be a finite number, got {value!r}",
                                     key=f"values.{key}")  # fmt: skip
        for key in ("m1", "m2"):
            if self.values[key] <= 0:
                raise ParameterError(f"{where}: mass {key} must be > 0 kg, got {self.values[key]!r}",
                                     key=f"values.{key}")  # fmt: skip
        if self.values["g"] < 0:
            raise ParameterError(f"{where}: g must be >= 0 m/s^2, got {self.values['g']!r}", key="values.g")
        _check_choice(where, "model.tyre_reference", self.tyre_reference, TYRE_REFERENCES)
        _check_choice(where, "model.damper_shape", self.damper_shape, DAMPER_SHAPES)
        _check_choice(where, "damper.rebound_coefficient", self.rebound_coefficient, REBOUND_CHOICES)
        _check_choice(where, "damper.velocity_unit", self.velocity_unit, tuple(DAMPER_VELOCITY_UNITS))
        _check_choice(where, "damper.degradation", self.damper_degradation, DAMPER_DEGRADATION_CHOICES)
        if isinstance(self.sigma_dz, str):
            if self.sigma_dz != "iterate":
                raise ParameterError(f"{where}: sigma_dz must be a length in m or 'iterate', got {self.sigma_dz!r}",
                                     key="damper.sigma_dz")  # fmt: skip
        elif (isinstance(self.sigma_dz, bool) or not isinstance(self.sigma_dz, (int, float))
              or not (math.isfinite(self.sigma_dz) and self.sigma_dz > 0)):  # fmt: skip
            raise ParameterError(f"{where}: sigma_dz must be > 0 m, got {self.sigma_dz!r}", key="damper.sigma_dz")
        if self.tyre_reference == "free_radius":
            c3, c4, c5 = (self.values[k] for k in ("c3", "c4", "c5"))
            if not (c3 > 0 and c4 >= 0 and c5 >= 0):
                raise ParameterError(f"{where}: the free-radius tyre needs c3 > 0, c4 >= 0, c5 >= 0, got "
                                     f"{c3!r}, {c4!r}, {c5!r}", key="values.c3")  # fmt: skip

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_file(cls, path: str | Path) -> ParameterSet:
        """Read a parameter TOML file (the layout of :mod:`~shockheat.parameters.file_layout`).

        Every mistake is a :class:`~shockheat.errors.ParameterError` naming the file, the dotted
        key and, where found, the line: an unknown table or key (with the nearest valid one), a
        missing value, a value of the wrong kind; a missing file is an
        :class:`~shockheat.errors.InputFileNotFoundError`.
        """
        path = Path(path)
        source = str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise InputFileNotFoundError("parameter file does not exist", source=source) from None
        except UnicodeDecodeError as err:
            raise ParameterError(f"is not UTF-8 text (byte {err.start + 1}); a parameter file is TOML",
                                 source=source) from None  # fmt: skip
        except OSError as err:
            raise ParameterError(f"cannot read the parameter file: {err.strerror}", source=source) from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise ParameterError(f"not valid TOML: {err}", source=source) from None
        check_file_layout(data, source, text)
        try:
            check_effect_tables(data.get("effects", {}))
            return cls._from_mapping(data, default_name=path.stem, path=source)
        except ParameterError as err:
            raise ParameterError(err.reason, source=source, line=_line_of(text, err.key), key=err.key) from None

    @classmethod
    def _from_mapping(cls, data: Mapping[str, Any], default_name: str, path: str = "") -> ParameterSet:
        model, damper = data.get("model", {}), data.get("damper", {})
        degradation = DegradationFactors(**data.get("degradation", {}))  # keys checked by the layout
        law = model.get("damper", DAMPER_LAWS[0])
        if law not in DAMPER_LAWS:
            raise ParameterError(f"model.damper must be one of {list(DAMPER_LAWS)}, got {law!r}", key="model.damper")
        piecewise = None
        if law == "piecewise_linear":
            damper, piecewise = {}, PiecewiseDamperTable.from_table(data.get("damper"))
        return cls(
            name=data.get("name", default_name),
            values={k: float(v) if isinstance(v, int) and not isinstance(v, bool) else v
                    for k, v in data["values"].items()},
            tyre_reference=model.get("tyre_reference", "equilibrium"),
            damper_shape=model.get("damper_shape", "tanh"),
            rebound_coefficient=damper.get("rebound_coefficient", "k2"),
            velocity_unit=damper.get("velocity_unit", "m/s"),
            sigma_dz=damper.get("sigma_dz", "iterate"),
            damper_degradation=damper.get("degradation", "force"),
            degradation=degradation,
            description=data.get("description", ""),
            source=data.get("source", ""),
            effects=data.get("effects", {}),
            piecewise_damper=piecewise,
            path=path,
        )  # fmt: skip

    # ---------------------------------------------------------------- deriving
    def replace(self, **changes: Any) -> ParameterSet:
        """A copy with fields (or, for names in :data:`FILE_VALUES`, values) replaced; an
        unknown name is a :class:`~shockheat.errors.ParameterError` naming the nearest one."""
        fields = [f.name for f in dataclasses.fields(self)]
        for key in changes:
            if key not in fields and key not in FILE_VALUES:
                nearest = difflib.get_close_matches(key, [*fields, *FILE_VALUES], n=1)
                hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
                raise ParameterError(f"a parameter set has no field or value {key!r}{hint}", key=key)
        values = dict(self.values)
        for key in [k for k in changes if k in FILE_VALUES]:
            values[key] = changes.pop(key)
        return dataclasses.replace(self, values=values, **changes)

    def at_mileage(self, mileage_km: float) -> ParameterSet:
        """The set after ``mileage_km`` [km] of service (eq. 11; degrades from this set's values);
        the set itself when it is at that mileage already (sets are immutable)."""
        if float(mileage_km) == self.mileage_km:
            return self
        return dataclasses.replace(self, mileage_km=float(mileage_km))

    def value_keys(self) -> tuple[str, ...]:
        """The keys this set's ``[values]`` holds (no ``k1``..``k6`` with a piecewise damper)."""
        if self.piecewise_damper is None:
            return FILE_VALUES
        return tuple(k for k in FILE_VALUES if k not in DEMIC_BELINGARDI_VALUES)

    def damper_element(self) -> Element | None:
        """The damper element of a set with another damper than eq. 3 (``None``: eq. 3)."""
        return None if self.piecewise_damper is None else self.piecewise_damper.element()

    def model_values(self) -> dict[str, float]:
        """Values of the base model's parameters (``shockheat.model.BASE_PARAMETERS``), SI.

        Applies the rebound choice, the damper's velocity unit, the degradation at
        :attr:`mileage_km`, and a fixed ``sigma_dz`` (an iterated one starts at 0.01 m).
        """
        xi = self.degradation.at(self.mileage_km)
        values = self._degraded_values(xi)
        overflown = sorted(k for k, value in values.items() if not math.isfinite(value))
        if overflown:
            raise ParameterError(
                f"{self.name}: at {self.mileage_km:g} km the degradation factors {xi} make {', '.join(overflown)} "
                "overflow (not a finite number); state factors of a physical size in [degradation]",
                key="degradation",
            )
        return values

    def _degraded_values(self, xi: Mapping[str, float]) -> dict[str, float]:
        """:meth:`model_values` before the check that every value is finite."""
        v = dict(self.values)
        if self.piecewise_damper is not None:
            common = {k: v[k] * xi[e] for k, e in (("c1", "spring"), ("c2", "spring"), ("c3", "tyre"), ("c4", "tyre"),
                                                     ("c5", "tyre"))}  # fmt: skip
            return {"m1": v["m1"], "m2": v["m2"], "g": v["g"], **common,
                    **self.piecewise_damper.model_values(xi["damper"])}  # fmt: skip
        rebound, compression = ("k2", "k3") if self.rebound_coefficient == "k2" else ("k3", "k2")
        damper_xi = xi["damper"]
        velocity_factor_scale = damper_xi  # F * xi: scale the velocity factor k1, k23, k4
        position_factor_scale = damper_xi if self.damper_degradation == "all_coefficients" else 1.0
        return {
            "m1": v["m1"], "m2": v["m2"],
            "c1": v["c1"] * xi["spring"], "c2": v["c2"] * xi["spring"],
            "k1": v["k1"] * velocity_factor_scale,
            "k_rebound": v[rebound] * velocity_factor_scale,
            "k_compression": v[compression] * velocity_factor_scale,
            "k4": v["k4"] * velocity_factor_scale,
            "k5": v["k5"] * position_factor_scale, "k6": v["k6"] * position_factor_scale,
            "sigma_dz": 0.01 if self.sigma_dz == "iterate" else float(self.sigma_dz),
            "v_scale": DAMPER_VELOCITY_UNITS[self.velocity_unit],
            "c3": v["c3"] * xi["tyre"], "c4": v["c4"] * xi["tyre"], "c5": v["c5"] * xi["tyre"],
            "g": v["g"],
        }  # fmt: skip


def _line_of(text: str, dotted_key: str | None) -> int | None:
    """The line of ``dotted_key`` (``table.key``, or a table ``effects.NAME``) in ``text``."""
    if not dotted_key:
        return None
    table, _, key = dotted_key.rpartition(".")
    return line_of_key(text, table or None, key) or line_of_key(text, dotted_key, None)


def _check_choice(where: str, key: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ParameterError(f"{where}: {key} must be one of {list(choices)}, got {value!r}", key=key)
