"""Property-based fuzzing of every file parser a user feeds: either a parsed result or the
package's own error, never another exception, never a hang (the profile's deadline).

The package's own errors are the :class:`shockheat.errors.InputError` family, which derive from
:class:`ValueError`; the parsers still raise plain ``ValueError`` (and the measurement reader its
own ``MeasurementFileError``, a ``ValueError``) in places, so ``ValueError`` is what a parser may
raise here. The stricter property, that the message names the file, is tested separately and
marked where today's code fails it.
"""

import sys
import tempfile
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from shockheat.io import read_measurement
from shockheat.parameters import load_parameter_set
from shockheat.road import MeasuredProfile

sys.path.insert(0, str(Path(__file__).resolve().parent))
from strategies import (  # noqa: E402
    MEASUREMENT_HEADERS,
    PROFILE_HEADERS,
    SIDECAR_TEXT,
    csv_text,
    edited_parameter_document,
    toml_document,
)

CONSISTENT = tomllib.loads(
    (resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml").read_text(encoding="utf-8")
)
FILE_CONTENT = st.one_of(st.binary(max_size=60), st.text(max_size=60).map(str.encode))


def parse(reader, path: Path):
    """The reader's result, or the ValueError it raised (any other exception propagates)."""
    try:
        return reader(path)
    except ValueError as err:
        return err


def check_measurement(m, path: Path) -> None:
    if isinstance(m, ValueError):
        return
    assert m.t.ndim == 1 and m.t.size >= 2 and np.all(np.diff(m.t) > 0) and np.all(np.isfinite(m.t))
    for values in m.channels.values():
        assert values.shape == m.t.shape and np.all(np.isfinite(values))
    assert isinstance(m.metadata, dict)


# ------------------------------------------------------------------------- measurement
@given(csv=st.one_of(csv_text(MEASUREMENT_HEADERS), st.text(max_size=80)), sidecar=st.none() | SIDECAR_TEXT)
def test_measurement_reader_parses_or_raises_its_own_error(csv, sidecar):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "m.csv"
        path.write_text(csv, encoding="utf-8")
        if sidecar is not None:
            path.with_suffix(".json").write_text(sidecar, encoding="utf-8")
        check_measurement(parse(read_measurement, path), path)


#: A user's --channel settings: a channel name, then a column by name, number or with a unit suffix.
CHANNEL_MAPS = st.dictionaries(
    st.sampled_from(["t", "zr", "dz", "F_sh", "aux"]),
    st.one_of(
        st.sampled_from(["Time", "t", "1", "2", "0", "99", "zr:mm", "x:furlong", "Body acc.", ":", ""]),
        st.text(max_size=8),
    ),
    max_size=3,
)


@given(csv=csv_text(MEASUREMENT_HEADERS), channels=CHANNEL_MAPS)
def test_measurement_reader_with_a_channel_map_parses_or_raises_its_own_error(csv, channels):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "m.csv"
        path.write_text(csv, encoding="utf-8")
        m = parse(lambda p: read_measurement(p, channels=channels), path)
        check_measurement(m, path)
        if not isinstance(m, ValueError):
            assert set(channels) - {"t"} <= set(m.channels)  # every mapped channel is there


@given(content=FILE_CONTENT)
@example(content=b"\x01\n\x0b")  # found by make fuzz: a body of whitespace-only lines (IndexError before)
def test_measurement_reader_on_arbitrary_bytes(content):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "m.csv"
        path.write_bytes(content)
        check_measurement(parse(read_measurement, path), path)


# ------------------------------------------------------------------------- road profile
def check_profile(profile) -> None:
    if isinstance(profile, ValueError):
        return
    assert profile.length > 0
    z = profile.elevation(np.linspace(0.0, profile.length, 7))
    assert np.all(np.isfinite(z))


@given(csv=st.one_of(csv_text(PROFILE_HEADERS, max_rows=10), st.text(max_size=80)))
@example(csv="x [m],z [mm]\n0,0\n1,1\n2,0\n3,1\n")
@example(csv="\n0.0,0.0\n\x0c")  # found by make fuzz: a form feed is a blank line to the reader
def test_road_profile_reader_parses_or_raises_its_own_error(csv):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "road.csv"
        path.write_text(csv, encoding="utf-8")
        check_profile(parse(MeasuredProfile.from_file, path))


@given(content=FILE_CONTENT)
def test_road_profile_reader_on_arbitrary_bytes(content):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "road.csv"
        path.write_bytes(content)
        check_profile(parse(MeasuredProfile.from_file, path))


# ------------------------------------------------------------------------- parameter TOML
def load_and_use(path: Path):
    """Load a parameter file and reach every deferred check (mileage, model values)."""
    pset = load_parameter_set(path)
    values = pset.at_mileage(100_000.0).model_values()
    assert all(isinstance(v, float) and np.isfinite(v) for v in values.values())
    return pset


@given(text=st.one_of(edited_parameter_document(CONSISTENT), st.text(max_size=80)))
@example(text='[values]\nm1 = 1.0\n[model]\n"x" = 1\n')
@example(text='[model]\n[values]\n[damper]\n"degradation" = "x"\n')
def test_parameter_file_loads_or_raises_its_own_error(text):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "car.toml"
        path.write_text(text, encoding="utf-8")
        parse(load_and_use, path)


@given(content=FILE_CONTENT)
def test_parameter_file_on_arbitrary_bytes(content):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "car.toml"
        path.write_bytes(content)
        parse(load_and_use, path)


# ------------------------------------------------------------------------- messages
@pytest.mark.parametrize(
    ("reader", "name", "content"),
    [
        (read_measurement, "m.csv", b"t [s],zr [m]\n0,\xff\n"),
        (MeasuredProfile.from_file, "road.csv", b"x [m],z [m]\n0,\xff\n"),
        (load_parameter_set, "car.toml", b"name = '\xff'\n"),
    ],
    ids=["measurement", "road-profile", "parameters"],
)
def test_undecodable_file_error_names_the_file(tmp_path, reader, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(ValueError) as info:
        reader(path)
    assert str(path) in str(info.value)


# ------------------------------------------------------------------------- found by the fuzzer
# (the sidecar and decoding cases were fixed by the io/ package; the tests stay as regressions)
@pytest.mark.parametrize("sidecar", ["3", "null", '[["x"]]', '["vehicle"]'])
def test_sidecar_that_is_not_a_json_object_is_refused(tmp_path, sidecar):
    path = tmp_path / "m.csv"
    path.write_text("t [s],zr [m]\n0,0\n1,1\n", encoding="utf-8")
    path.with_suffix(".json").write_text(sidecar, encoding="utf-8")
    with pytest.raises(ValueError, match="m.json"):
        read_measurement(path)


@pytest.mark.parametrize("section", ["values", "model", "damper", "degradation"])
def test_parameter_section_that_is_not_a_table_is_refused(tmp_path, section):
    data = {k: dict(v) if isinstance(v, dict) else v for k, v in CONSISTENT.items()}
    data[section] = 3
    path = tmp_path / "car.toml"
    path.write_text(toml_document(data), encoding="utf-8")
    with pytest.raises(ValueError, match=section):
        load_parameter_set(path)


# ------------------------------------------------------------------------- the package's own errors
def test_measurement_error_is_an_input_error_with_its_position(tmp_path):
    from shockheat.errors import MeasurementFileError

    path = tmp_path / "m.csv"
    path.write_text("t [s],zr [m]\n0,0\n1,abc\n", encoding="utf-8")
    with pytest.raises(MeasurementFileError) as info:
        read_measurement(path)
    assert (info.value.source, info.value.line, info.value.column) == (str(path), 3, 2)


def test_road_profile_error_is_an_input_error_with_its_line(tmp_path):
    from shockheat.errors import RoadProfileError

    path = tmp_path / "road.csv"
    path.write_text("x [m],z [m]\n0,0\n1,nan\n", encoding="utf-8")
    with pytest.raises(RoadProfileError) as info:
        MeasuredProfile.from_file(path)
    assert (info.value.source, info.value.line) == (str(path), 3)


def test_parameter_error_is_an_input_error_naming_the_key(tmp_path):
    from shockheat.errors import ParameterError

    path = tmp_path / "car.toml"
    text = (resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml").read_text(
        encoding="utf-8"
    )
    path.write_text(text.replace('velocity_unit = "m/s"', 'velocity_unit = "furlong/s"'), encoding="utf-8")
    with pytest.raises(ParameterError) as info:
        load_parameter_set(path)
    assert info.value.source == str(path) and info.value.key == "damper.velocity_unit"
