"""Measurement files as rigs and loggers write them: table dialects, header cells with their units
in other spellings, and the mapping of a file's columns to the model's channels.

Every expected number is the array the test wrote: each dialect is the same numbers, written once
in the package's own format and once in the dialect (the same digits, ``repr`` of each double, a
decimal comma by replacing the point), and the two must read the same to the bit.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from shockheat.errors import MeasurementFileError
from shockheat.io import read_measurement, read_numeric_table, write_measurement
from shockheat.io.units import split_header_cell

RNG = np.random.default_rng(20261215)
T = np.arange(12) * 0.001
DZ = RNG.normal(0.0, 0.01, T.size)
F = RNG.normal(0.0, 800.0, T.size)


def _rows(separator: str, decimal: str = ".", trailing: str = "") -> list[str]:
    def cell(x: float) -> str:
        return repr(float(x)).replace(".", decimal)

    return [separator.join(cell(x) for x in row) + trailing for row in zip(T, DZ, F)]


def _reference(tmp_path: Path) -> Path:
    return write_measurement(tmp_path / "own.csv", T, {"dz": DZ, "F_sh": F}, {"dz": "m", "F_sh": "N"})


DIALECTS = {
    "semicolon": "t [s];dz [m];F_sh [N]\n" + "\n".join(_rows(";")) + "\n",
    "semicolon-decimal-comma": "t [s];dz [m];F_sh [N]\n" + "\n".join(_rows(";", ",")) + "\n",
    "semicolon-trailing": "t [s];dz [m];F_sh [N];\n" + "\n".join(_rows(";", ",", ";")) + "\n",
    "tab": "# logger 7\nt [s]\tdz [m]\tF_sh [N]\n" + "\n".join(_rows("\t")) + "\n",
    "tab-decimal-comma": "t [s]\tdz [m]\tF_sh [N]\n" + "\n".join(_rows("\t", ",")) + "\n",
    "blanks": "t [s]   dz [m]  F_sh [N]\n" + "\n".join("  " + r for r in _rows("   ")) + "\n",
    "quoted-bom-crlf": '\ufeff"t [s]","dz [m]","F_sh [N]"\r\n'
    + "\r\n".join(",".join(f'"{c}"' for c in r.split(",")) for r in _rows(","))
    + "\r\n",
    "quoted-semicolon-cells": '"t [s]";"dz [m]";"F_sh, load cell [N]"\n' + "\n".join(_rows(";", ",")) + "\n",
}


@pytest.mark.parametrize("dialect", list(DIALECTS))
def test_each_dialect_reads_the_numbers_of_the_own_format(tmp_path, dialect):
    own = read_measurement(_reference(tmp_path))
    path = tmp_path / "rig.csv"
    path.write_bytes(DIALECTS[dialect].encode("utf-8"))
    m = read_measurement(path, channels={"F_sh": "3"} if dialect == "quoted-semicolon-cells" else None)
    np.testing.assert_array_equal(m.t, own.t)
    np.testing.assert_array_equal(m["dz"], own["dz"])
    np.testing.assert_array_equal(m["F_sh"], own["F_sh"])


def test_a_plain_comma_table_keeps_its_dialect_and_a_decimal_comma_table_says_so(tmp_path):
    path = tmp_path / "rig.csv"
    path.write_text(DIALECTS["semicolon-decimal-comma"])
    assert read_numeric_table(path).dialect.describe() == "';' separated, decimal comma"
    assert read_numeric_table(_reference(tmp_path)).dialect.describe() == "',' separated, decimal point"


@pytest.mark.parametrize(
    ("cell", "name", "unit"),
    [
        ("t [s]", "t", "s"),
        ("Displacement [mm]", "Displacement", "mm"),
        ("Body acc. (g)", "Body acc.", "g"),
        ("Force/kN", "Force", "kN"),
        ("a/m/s^2", "a", "m/s^2"),
        ("Kraft in N", "Kraft", "N"),
        ("stroke_mm", "stroke", "mm"),
        ('"Temp (°C)"', "Temp", "°C"),
        ("dz/dt", "dz/dt", None),  # dt is no unit: the slash is part of the name
        ("F_sh", "F_sh", None),  # sh is no unit
        ("Force-rebound", "Force-rebound", None),
        ("time", "time", None),
    ],
)
def test_header_cells_in_the_spellings_rigs_write(cell, name, unit):
    assert split_header_cell(cell) == (name, unit)


def _dyno_export(path: Path) -> Path:
    """A damper dyno's export: its own names, kN, mm, degC."""
    lines = ["Time [s],Displacement [mm],Velocity [m/s],Force [kN],Temperature [degC]"]
    lines += [f"{float(t)!r},{float(z)!r},0.5,{float(f)!r},21.5" for t, z, f in zip(T, DZ * 1e3, F * 1e-3)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_mapped_dyno_export_reads_as_the_model_channels_in_si(tmp_path):
    path = _dyno_export(tmp_path / "dyno.csv")
    m = read_measurement(
        path, channels={"dz": "Displacement", "dv": "velocity", "F_sh": "4", "T_sh": "Temperature [degC]"}
    )
    np.testing.assert_array_equal(m.t, T)  # "Time" is the time without a mapping
    np.testing.assert_allclose(m["dz"], DZ, rtol=1e-15)  # mm -> m: the written values times 1e-3
    np.testing.assert_allclose(m["F_sh"], F, rtol=1e-15)
    np.testing.assert_array_equal(m["dv"], 0.5)
    np.testing.assert_array_equal(m["T_sh"], 21.5 + 273.15)
    assert m.units == {"dz": "m", "dv": "m/s", "F_sh": "N", "T_sh": "K"}
    assert [c.channel for c in m.columns] == ["t", "dz", "dv", "F_sh", "T_sh"]


def test_unmapped_columns_stay_auxiliary_under_identifier_names(tmp_path):
    path = tmp_path / "drive.csv"
    path.write_text("TIME (ms),zr [mm],Body acc. (g),valve current,2nd sensor\n0,1,1,3,4\n10,2,0.5,3,4\n")
    m = read_measurement(path)
    np.testing.assert_array_equal(m.t, [0.0, 0.01])
    assert list(m.channels) == ["zr", "Body_acc", "valve_current", "c_2nd_sensor"]
    np.testing.assert_array_equal(m["Body_acc"], [9.80665, 0.5 * 9.80665])  # g -> m/s^2, the standard gravity
    assert m.units["Body_acc"] == "m/s^2" and m.units["valve_current"] == ""  # no unit: kept as written


def test_a_unit_suffix_states_or_overrides_the_unit_of_a_column(tmp_path):
    path = tmp_path / "rig.tsv"
    path.write_text("time\tstroke\tforce_N\n" + "\n".join(_rows("\t")) + "\n")
    m = read_measurement(path, channels={"t": "time:s", "dz": "stroke:m", "F_sh": "force_N:kN"})
    np.testing.assert_array_equal(m["dz"], DZ)
    np.testing.assert_allclose(m["F_sh"], F * 1e3, rtol=1e-15)  # the header's N overridden by kN


def test_the_sidecar_maps_channels_and_the_option_wins(tmp_path):
    path = _dyno_export(tmp_path / "dyno.csv")
    (tmp_path / "dyno.json").write_text(
        json.dumps({"kind": "damper_dyno", "channels": {"dz": "Displacement", "F_sh": 4}})
    )
    m = read_measurement(path)
    assert [c.channel for c in m.columns] == ["t", "dz", "Velocity", "F_sh", "Temperature"]
    m = read_measurement(path, channels={"dz": "Velocity:m", "zr": "Displacement"})
    np.testing.assert_array_equal(m["dz"], 0.5)
    np.testing.assert_allclose(m["zr"], DZ, rtol=1e-15)


@pytest.mark.parametrize(
    ("sidecar", "message"),
    [
        ({"channels": ["dz"]}, "channels must map channel names"),
        ({"channels": {"d z": "Displacement"}}, "channels must map channel names"),
        ({"channels": {"dz": 1.5}}, "channels must map channel names"),
        ({"channels": {"dz": "Stroke"}}, r"channels\.dz dz=Stroke: the file has no such column"),
    ],
)
def test_bad_sidecar_channel_maps_are_named(tmp_path, sidecar, message):
    path = _dyno_export(tmp_path / "dyno.csv")
    (tmp_path / "dyno.json").write_text(json.dumps(sidecar))
    with pytest.raises(MeasurementFileError, match=message) as err:
        read_measurement(path)
    assert "dyno" in str(err.value)


@pytest.mark.parametrize(
    ("text", "channels", "line", "column", "message"),
    [
        ("x;y,z\n1;2,3\n", None, 1, None, "the separator is ambiguous"),
        ("t [s];zr [m]\n0,5;1.5\n1;2\n", None, 2, None, r"both decimal commas \(line 2\) and points"),
        ("Zeit [s],Weg [mm]\n0,1\n1,2\n", None, 1, None, r"no time column.*--channel t=Zeit$"),
        ("tau,Weg [mm]\n0,1\n1,2\n", None, 1, None, r"--channel t=tau:s$"),
        ("t [s],Time [s],zr [m]\n0,0,1\n1,1,2\n", None, 1, 2, "could each be the time; name it: --channel t=t"),
        ("time,zr [m]\n0,1\n1,2\n", None, 1, 1, "states no unit; state it: --channel t=time:UNIT"),
        (
            "t,zr,a2\n0,1,2\n1,1,2\n",
            None,
            1,
            1,
            r"in SI units that is --channel t=t:s --channel zr=zr:m --channel a2=a2:m/s\^2$",
        ),
        ("t [s],Weg\n0,1\n1,2\n", {"dz": "Weg"}, 1, 2, r"--channel dz=Weg:UNIT with UNIT one of m, km"),
        (
            "t [s],Weg [mm]\n0,1\n1,2\n",
            {"dz": "Stroke"},
            1,
            None,
            r"the file has no such column; its columns are 1 't' \[s\]",
        ),
        ("t [s],Weg [mm]\n0,1\n1,2\n", {"dz": "Weg:inch"}, None, None, "unknown unit 'inch'"),
        ("t [s],F [N],F [kN]\n0,1,2\n1,2,3\n", {"F_sh": "F"}, 1, None, r"several columns are named so \(2, 3\): give"),
        ("t [s],Weg [mm]\n0,1\n1,2\n", {"dz": "2", "zr": "Weg"}, 1, 2, "to both dz and zr"),
        ("t [s],Weg [N]\n0,1\n1,2\n", {"dz": "Weg"}, 1, 2, "channel dz needs a unit of m"),
        ("t\tzr [m]\n0\t1\n1\t2 3\n", None, 3, 2, r"'2 3' is not a number .*read as tab separated"),
    ],
)
def test_rig_file_mistakes_name_line_column_and_the_fix(tmp_path, text, channels, line, column, message):
    path = tmp_path / "rig.csv"
    path.write_text(text)
    with pytest.raises(MeasurementFileError, match=message) as err:
        read_measurement(path, channels=channels)
    assert err.value.source == str(path) and (err.value.line, err.value.column) == (line, column)


def test_a_row_of_units_below_the_header_states_the_units(tmp_path):
    # a US dyno's export: names, then units in inches and pound-force (1 in = 0.0254 m and
    # 1 lbf = 4.4482216152605 N exactly, by definition)
    path = tmp_path / "dyno.csv"
    path.write_text("Time,Displacement,Velocity,Force\nsec,in,[in/s],lbf\n0,1,0.5,50\n0.01,2,-0.5,60\n")
    m = read_measurement(path, channels={"dz": "Displacement", "dv": "Velocity", "F_sh": "Force"})
    np.testing.assert_array_equal(m.t, [0.0, 0.01])
    np.testing.assert_allclose(m["dz"], [0.0254, 0.0508], rtol=1e-15)
    np.testing.assert_allclose(m["dv"], [0.0127, -0.0127], rtol=1e-15)
    np.testing.assert_allclose(m["F_sh"], [222.41108076302500, 266.89329691563], rtol=1e-14)
    assert list(read_numeric_table(path).lines) == [3, 4]  # the units row is no data row


def test_a_row_of_units_that_contradicts_the_header_is_refused(tmp_path):
    path = tmp_path / "rig.csv"
    path.write_text("t [s];zr [mm]\ns;m\n0;1\n1;2\n")
    with pytest.raises(MeasurementFileError, match=r"the header says \[mm\], the row of units below it 'm'") as err:
        read_measurement(path)
    assert (err.value.line, err.value.column) == (1, 2)


def test_a_loggers_preamble_above_the_header_is_skipped(tmp_path):
    path = tmp_path / "logger.csv"
    preamble = "Date: 2026-12-15\nSample rate: 1000 Hz\nDevice;Dyno 3\n"
    path.write_text(preamble + "Time;Weg;Kraft\ns;mm;kN\n" + "\n".join(_rows(";", ",")) + "\n")
    table = read_numeric_table(path)
    assert (table.header, table.header_line, table.units) == (("Time", "Weg", "Kraft"), 4, ("s", "mm", "kN"))
    m = read_measurement(path, channels={"dz": "Weg", "F_sh": "Kraft"})
    np.testing.assert_array_equal(m.t, T)
    np.testing.assert_allclose(m["dz"], DZ * 1e-3, rtol=1e-15)  # the numbers written, in mm
    np.testing.assert_allclose(m["F_sh"], F * 1e3, rtol=1e-15)
