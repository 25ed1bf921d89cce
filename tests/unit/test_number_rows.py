"""The core's reader of plain numeric rows (``_core.parse_number_rows``), the fast path of
:func:`shockheat.io.table.read_numeric_table`: the numbers Python's ``float`` reads from the same
cells (correctly rounded, an independent conversion), and None for every text the general reader
must see (it then names the line and column of what is wrong)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shockheat import _core
from shockheat.io import read_numeric_table

CELLS = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False).map(repr),  # shortest round-trip digits
    st.floats(allow_nan=False, allow_infinity=False).map(lambda v: f"{v:.17g}"),
    st.floats(allow_nan=False, allow_infinity=False, width=32).map(lambda v: f"{v:.6e}"),
    st.integers(-(10**20), 10**20).map(str),
    st.sampled_from(
        ["0", "-0", "5.", ".5", "-.5", "1e5", "1E-5", "2.5e+03", "0.000", "4.9e-324", "1.7976931348623157e308"]
    ),
)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 6).flatmap(lambda n: st.lists(st.lists(CELLS, min_size=n, max_size=n), min_size=1, max_size=20)))
def test_plain_rows_read_as_python_floats_read_them(rows):
    text = "head\n" + "\n".join(",".join(row) for row in rows) + "\n"
    columns = _core.parse_number_rows(text, 5, len(rows[0]))
    expected = np.array([[float(cell) for cell in row] for row in rows])
    assert columns is not None
    assert columns.shape == (len(rows[0]), len(rows))
    assert np.array_equal(columns.T, expected)  # -0.0 == 0.0: the sign is checked apart
    assert np.array_equal(np.signbit(columns.T), np.signbit(expected))


@pytest.mark.parametrize(
    "body",
    [
        "1,2\n# a comment\n3,4",  # a comment line
        "1,2\n\n3,4",  # a blank line
        "1,2\r\n3,4",  # a carriage return
        "1,2\n3",  # a row with fewer cells
        "1,2\n3,4,5",  # a row with more cells
        "1,2,\n3,4",  # a trailing comma
        "1, 2\n3,4",  # a blank inside a row
        "+1,2\n3,4",  # a sign Python accepts and from_chars does not
        "1,nan\n3,4",  # not finite
        "1,inf\n3,4",
        "1,1e400\n3,4",  # beyond the largest double
        "1,x\n3,4",  # not a number
        "1,2\n3,4é",  # not ASCII
        "",  # no row
        " \n\t\n",
    ],
)
def test_anything_but_plain_rows_is_left_to_the_general_reader(body):
    assert _core.parse_number_rows("a,b\n" + body, 4, 2) is None


def test_threads_give_the_same_bits():
    """Each thread starts at a line end and knows its first row: splitting cannot change a bit."""
    values = np.random.default_rng(1).normal(0.0, 1.0, (20_000, 3))
    text = "\n".join(",".join(repr(float(v)) for v in row) for row in values)
    one, two, three = (_core.parse_number_rows(text, 0, 3, threads=t) for t in (1, 2, 3))
    assert one is not None and two is not None and three is not None
    assert np.array_equal(one.T, values) and np.array_equal(one, two) and np.array_equal(one, three)


@pytest.mark.parametrize(
    "content",
    [
        "x [m],z [m]\n0,1.5\n1,2.5\n",  # plain: the core's path
        "\ufeffx [m],z [m]\n0,1.5\n1,2.5\n\n",  # a byte-order mark and a trailing blank line
        "# profile\nx [m],z [m]\n# comment\n0,1.5\n\n1, 2.5\n",  # comments, a blank line, a blank in a cell
        "x [m],z [m]\r\n0,1.5\r\n1,2.5\r\n",  # CRLF line ends
    ],
)
def test_both_paths_give_one_table(tmp_path, content):
    """The same rows, line numbers and header through the core's path and the general one."""
    path = tmp_path / "table.csv"
    path.write_text(content, encoding="utf-8", newline="")
    table = read_numeric_table(path)
    assert table.header == ("x [m]", "z [m]")
    assert np.array_equal(table.data, [[0.0, 1.5], [1.0, 2.5]])
    lines = content.lstrip("\ufeff").replace("\r\n", "\n").split("\n")
    assert [lines[n - 1].replace(" ", "") for n in table.lines] == ["0,1.5", "1,2.5"]
