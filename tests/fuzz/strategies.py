"""Hypothesis strategies for the text a user feeds shockheat: CSV tables, JSON sidecars, TOML files.

Each builds text from a grammar near the valid format (so the search reaches the deep checks) with
arbitrary text and bytes mixed in (so it also reaches the decoders).
"""

from __future__ import annotations

import json
import math
from typing import Any

from hypothesis import strategies as st

NUMBER_CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
    st.sampled_from(["", " ", "nan", "-inf", "1e999", "0x10", "1,5", "abc", "1_000", "+", "--1", "\t2"]),
    st.text(max_size=6),
)


def csv_text(headers: st.SearchStrategy[str], max_rows: int = 8) -> st.SearchStrategy[str]:
    """A table: a header row from ``headers``, then rows of number-like cells, any row lengths,
    separated by a comma (the own format, drawn most often), a semicolon, a tab or blanks."""

    @st.composite
    def build(draw: st.DrawFn) -> str:
        header = draw(st.lists(headers, min_size=0, max_size=5))
        width = max(len(header), 1)
        rows = draw(st.lists(st.lists(NUMBER_CELLS, min_size=width - 1, max_size=width + 1), max_size=max_rows))
        separator = draw(st.sampled_from([",", ",", ";", "\t", "  "]))  # the dialects a rig may write
        lines = [separator.join(header)] + [separator.join(r) for r in rows]
        sep = draw(st.sampled_from(["\n", "\r\n", "\n\n"]))
        return sep.join(lines) + draw(st.sampled_from(["", "\n"]))

    return build()


def header_cell(names: list[str], units: list[str]) -> st.SearchStrategy[str]:
    return st.one_of(
        st.builds(lambda n, u: f"{n} [{u}]", st.sampled_from(names), st.sampled_from(units)),
        st.builds(lambda n, u: f"{n} ({u})", st.sampled_from(names), st.sampled_from(units)),
        st.builds(lambda n, u: f"{n}/{u}", st.sampled_from(names), st.sampled_from(units)),
        st.sampled_from(names),
        st.text(max_size=10),
    )


MEASUREMENT_HEADERS = header_cell(
    ["t", "zr", "z1", "z2", "a2", "dv", "F_sh", "T_sh", "P", "x1", "9bad", "Time", "Body acc.", "stroke_mm"],
    ["s", "ms", "m", "mm", "m/s", "N", "kN", "K", "degC", "g", "W", "furlong", "", " m "],
)
PROFILE_HEADERS = header_cell(["x", "z", "d", "h"], ["m", "cm", "mm", "km", "um", "µm", "ft", ""])

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=False) | st.integers() | st.text(max_size=8),
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=8), children, max_size=3),
    max_leaves=8,
)


def _not_json_or_object(text: str) -> bool:
    try:
        return isinstance(json.loads(text), dict)
    except ValueError:
        return True


SIDECAR_KEYS = ["speed_m_s", "mileage_km", "ambient_degC", "vehicle", "kind", "description", "channels", "other"]
#: Sidecar text: JSON objects (the format), or text that is not JSON. JSON that is valid but not an
#: object is tested on its own (test_fuzz_parsers.py).
SIDECAR_TEXT = st.one_of(
    st.dictionaries(st.sampled_from(SIDECAR_KEYS), JSON_VALUES, max_size=4).map(json.dumps),
    st.text(max_size=30).filter(_not_json_or_object),
)


# ----------------------------------------------------------------------------- TOML
def toml_scalar(value: object) -> str:
    """TOML text of a scalar, array or inline table (a small writer for the fuzz grammar)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if isinstance(value, list):
        return "[" + ", ".join(toml_scalar(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_scalar(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


TOML_VALUES = st.recursive(
    st.booleans() | st.integers(-(10**6), 10**6) | st.floats() | st.text(max_size=8),
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=5), children, max_size=2),
    max_leaves=4,
)


def toml_document(data: dict[str, object]) -> str:
    """TOML text of a two-level mapping: top-level scalars first, then one table per dict value."""
    head = [f"{json.dumps(k)} = {toml_scalar(v)}" for k, v in data.items() if not isinstance(v, dict)]
    tables = [
        f"[{json.dumps(k)}]\n" + "\n".join(f"{json.dumps(kk)} = {toml_scalar(vv)}" for kk, vv in v.items())
        for k, v in data.items()
        if isinstance(v, dict)
    ]
    return "\n".join(head) + "\n\n" + "\n\n".join(tables) + "\n"


@st.composite
def edited_parameter_document(draw: st.DrawFn, base: dict[str, object]) -> str:
    """A valid parameter file's mapping with keys dropped, values replaced and keys added."""
    data: dict[str, Any] = {k: dict(v) if isinstance(v, dict) else v for k, v in base.items()}
    paths = [(k, None) for k in data] + [(k, kk) for k, v in data.items() if isinstance(v, dict) for kk in v]
    for section, key in draw(st.lists(st.sampled_from(paths), max_size=4, unique=True)):
        action = draw(st.sampled_from(["drop", "replace", "number"]))
        if key is None or not isinstance(data.get(section), dict):
            # A section is dropped or emptied; one that is not a table is tested on its own.
            if action == "drop":
                data.pop(section, None)
            elif isinstance(data.get(section), dict):
                data[section] = {}
            elif section in data and key is None:
                data[section] = draw(TOML_VALUES.filter(lambda v: not isinstance(v, dict)))
            continue
        if action == "drop":
            data[section].pop(key, None)
        elif action == "number":
            data[section][key] = draw(st.floats() | st.integers(-(10**20), 10**20))
        else:
            data[section][key] = draw(TOML_VALUES)
    for _ in range(draw(st.integers(0, 2))):
        section = draw(st.sampled_from([*data, "extra"]))
        if isinstance(data.get(section), dict):
            data[section][draw(st.text(min_size=1, max_size=6))] = draw(TOML_VALUES)
    return toml_document(data)
