"""The measurement interchange format and the numeric-table reader it shares with road profiles:
round trip, unit conversion, the table rules (BOM, comments, blank lines), speed, clear errors,
atomic writing."""

import numpy as np
import pytest
from shockheat.errors import InputError, MeasurementFileError, RoadProfileError
from shockheat.io import read_measurement, read_numeric_table, write_measurement
from shockheat.road import MeasuredProfile


def test_round_trip_keeps_values_and_metadata(tmp_path):
    t = np.linspace(0, 1, 11)
    channels = {"zr": np.sin(t) * 1e-3, "F_sh": np.cos(t) * 100, "P": t**2}
    path = write_measurement(tmp_path / "run.csv", t, channels, {"zr": "m", "F_sh": "N", "P": "W"}, {"speed_m_s": 10.0})
    m = read_measurement(path)
    np.testing.assert_array_equal(m.t, t)  # 17 significant digits round-trip a double exactly
    for name, values in channels.items():
        np.testing.assert_array_equal(m[name], values)
    assert m.metadata == {"speed_m_s": 10.0}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.json"]  # no temporary left


def test_alternative_units_are_converted_to_si(tmp_path):
    f = tmp_path / "dyno.csv"
    f.write_text("t [ms],dz [mm],dv [mm/s],F_sh [kN],T_sh [degC],a2 [g]\n0,1,2,0.5,20,1\n10,2,3,1.5,21,0\n")
    m = read_measurement(f)
    np.testing.assert_allclose(m.t, [0, 0.01])
    assert m["dz"][0] == pytest.approx(1e-3) and m["dv"][1] == pytest.approx(3e-3)
    assert m["F_sh"][1] == pytest.approx(1500.0) and m["T_sh"][0] == pytest.approx(293.15)
    assert m["a2"][0] == pytest.approx(9.80665)


@pytest.mark.parametrize(
    ("text", "line", "column", "message"),
    [
        ("zr [m]\n0\n1\n", 1, None, "no time column"),
        ("t [s],zr [furlong]\n0,1\n1,2\n", 1, 2, "unknown unit 'furlong'"),
        ("t [s],zr [N]\n0,1\n1,2\n", 1, 2, "channel zr needs a unit of m"),
        ("t [s],zr\n0,1\n1,2\n", 1, 2, r"header states no unit; state it: --channel zr=zr:UNIT"),
        ("t [s],zr [m],zr [mm]\n0,1,1\n1,2,2\n", 1, 3, "are both channel zr"),
        ("t [s],zr [m]\n0,1\n1,abc\n", 3, 2, r"'abc' is not a number \(column 'zr \[m\]'\)"),
        ("t [s],zr [m]\n0,1\n1,nan\n", 3, 2, "not finite"),
        ("t [s],zr [m]\n0,1\n0,2\n", 3, 1, "duplicate time 0 s after 0 s"),
        ("t [s],zr [m]\n0,1\n1,2\n0.5,3\n", 4, 1, "decreasing time 0.5 s after 1 s"),
        ("t [s],zr [m]\n0,1\n1\n", 3, None, "1 cells, the header has 2"),
        ("t [s],zr [m]\n0,1\n", None, None, "1 sample"),
        ("", None, None, "the file is empty"),
    ],
)
def test_bad_files_name_file_line_and_column(tmp_path, text, line, column, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(MeasurementFileError, match=message) as err:
        read_measurement(f)
    assert err.value.source == str(f) and (err.value.line, err.value.column) == (line, column)
    assert "np.float64" not in str(err.value)  # numbers printed plainly


def test_bom_comments_and_blank_lines_read_the_same_in_both_readers(tmp_path):
    # The same table text, once with the rules' noise (BOM, comment lines, blank lines between rows and a
    # trailing one, CRLF line ends), once plain: both readers must give identical numbers from both.
    rows = ["0,0.001", "0.5,0.002", "1,-0.001", "1.5,0.0"]
    plain = "\n".join(rows) + "\n"
    noisy = "\ufeff# recorded on a test track\r\n{header}\r\n" + "\r\n\r\n# gap\r\n".join(rows) + "\r\n\r\n"
    for header, reader in (("t [s],zr [m]", lambda p: read_measurement(p)["zr"]),
                           ("x [m],z [m]", lambda p: MeasuredProfile.from_file(p, rezero=False).z)):  # fmt: skip
        (tmp_path / "plain.csv").write_text(header + "\n" + plain, encoding="utf-8")
        (tmp_path / "noisy.csv").write_bytes(noisy.format(header=header).encode("utf-8"))
        np.testing.assert_array_equal(reader(tmp_path / "noisy.csv"), reader(tmp_path / "plain.csv"))
    table = read_numeric_table(tmp_path / "noisy.csv")
    assert table.header == ("x [m]", "z [m]") and table.header_line == 2
    assert list(table.lines) == [3, 6, 9, 12]  # every line counted: BOM line 1, comments, blanks


def test_a_missing_file_is_the_same_kind_of_error_in_both_readers(tmp_path):
    missing = tmp_path / "nowhere.csv"
    for read, family in ((read_measurement, MeasurementFileError), (MeasuredProfile.from_file, RoadProfileError)):
        with pytest.raises(family) as err:
            read(missing)
        assert isinstance(err.value, InputError) and isinstance(err.value, FileNotFoundError)
        assert err.value.source == str(missing) and "does not exist" in str(err.value)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"t [s],zr [m]\n0,\xff\xfe\n", r"line 2: is not UTF-8 text \(byte 0xff"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "not a text file"),
    ],
)
def test_binary_or_non_utf8_files_are_refused_by_name(tmp_path, content, message):
    f = tmp_path / "odd.csv"
    f.write_bytes(content)
    for read, family in ((read_measurement, MeasurementFileError), (MeasuredProfile.from_file, RoadProfileError)):
        with pytest.raises(family, match=message) as err:
            read(f)
        assert str(f) in str(err.value)


@pytest.mark.parametrize(
    ("sidecar", "message"),
    [
        ("42", "must be one JSON object {key: value}, found int 42"),
        ("[1, 2]", "found list"),
        ('{"speed": 3}', r"unknown key 'speed'"),
        ('{"speed_m_s": "fast"}', "speed_m_s must be a finite number, got 'fast'"),
        ('{"kind": "lab"}', "kind must be one of vehicle, damper_dyno"),
        ('{"speed_m_s": 3,', "line 1, column"),
    ],
)
def test_bad_sidecars_are_named(tmp_path, sidecar, message):
    f = tmp_path / "run.csv"
    f.write_text("t [s],zr [m]\n0,1\n1,2\n")
    (tmp_path / "run.json").write_text(sidecar)
    with pytest.raises(MeasurementFileError, match=message) as err:
        read_measurement(f)
    assert "run.json" in str(err.value)


def test_a_bad_sidecar_key_leaves_nothing_behind(tmp_path):
    with pytest.raises(MeasurementFileError, match="unknown key 'speed'"):
        write_measurement(tmp_path / "run.csv", [0.0, 1.0], {"zr": [0.0, 1.0]}, {"zr": "m"}, {"speed": 3})
    assert list(tmp_path.iterdir()) == []


def test_an_existing_file_is_replaced_whole_or_not_at_all(tmp_path):
    path = write_measurement(tmp_path / "run.csv", [0.0, 1.0], {"zr": [0.0, 1.0]}, {"zr": "m"}, {"speed_m_s": 10.0})
    before = path.read_bytes(), (tmp_path / "run.json").read_bytes()
    with pytest.raises(MeasurementFileError, match="has shape"):
        write_measurement(path, [0.0, 1.0, 2.0], {"zr": [0.0, 1.0]}, {"zr": "m"}, {"speed_m_s": 20.0})
    assert (path.read_bytes(), (tmp_path / "run.json").read_bytes()) == before
    # Rewritten without metadata, the old sidecar (which described other data) goes.
    write_measurement(path, [0.0, 1.0], {"zr": [0.0, 2.0]}, {"zr": "m"})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]


def test_json_is_refused_as_a_data_path(tmp_path):
    with pytest.raises(MeasurementFileError, match=r"\.json is the name of its sidecar"):
        write_measurement(tmp_path / "run.json", [0.0, 1.0], {"zr": [0.0, 1.0]}, {"zr": "m"})
    with pytest.raises(MeasurementFileError, match="is a sidecar"):
        read_measurement(tmp_path / "run.json")
    assert list(tmp_path.iterdir()) == []


def _big_file(path, rows, channels=8):
    rng = np.random.default_rng(0)
    data = np.column_stack([np.arange(rows) * 1e-3, rng.normal(size=(rows, channels - 1))])
    names = ["t [s]"] + [f"c{k} [m]" for k in range(channels - 1)]
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header=",".join(names), comments="")
    return data


def test_a_large_file_reads_back_exactly(tmp_path):
    # 17 significant digits round-trip a double exactly; the reader's speed is measured by
    # benchmarks/bench_user.py (rows per second beside the target), never asserted in a test.
    path = tmp_path / "big.csv"
    data = _big_file(path, 100_000)
    m = read_measurement(path)
    np.testing.assert_array_equal(m.t, data[:, 0])
    np.testing.assert_array_equal(m["c6"], data[:, 7])


def test_the_slow_path_names_a_bad_cell_deep_in_a_big_file(tmp_path):
    path = tmp_path / "big.csv"
    _big_file(path, 50_000)
    lines = path.read_text().split("\n")
    cells = lines[40_001].split(",")
    cells[5] = "1.0.0"
    lines[40_001] = ",".join(cells)
    path.write_text("\n".join(lines))
    with pytest.raises(MeasurementFileError, match=r"line 40002, column 6: '1.0.0' is not a number"):
        read_measurement(path)
