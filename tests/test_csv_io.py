# SPDX-License-Identifier: MIT
"""CSV reading names the row and column of every bad cell; writing is atomic and exact."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.golden.csv_io import format_columns, read_columns, write_columns
from octofuzz.golden.errors import InputDataError


def _csv(tmp_path, text):
    path = tmp_path / "in.csv"
    path.write_text(text)
    return path


def test_reads_named_columns_in_any_order(tmp_path):
    path = _csv(tmp_path, "extra,dphi,dtheta\n9,1.5,-2\n\n8,0.25,3e1\n")
    np.testing.assert_array_equal(read_columns(path, ["dtheta", "dphi"]), [[-2, 1.5], [30, 0.25]])
    assert read_columns(_csv(tmp_path, "dtheta,dphi\n"), ["dtheta", "dphi"]).shape == (0, 2)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("dtheta\n1\n", "column dphi: missing from the header (header: dtheta)"),
        ("dtheta,dphi\n1,2\n3,abc\n", "row 2 (line 3), column dphi: 'abc' is not a number"),
        ("dtheta,dphi\n1,2\n3,4\nnan,1\n", "row 3 (line 4), column dtheta: NaN"),
        ("dtheta,dphi\n1,2\n3,-inf\n", "row 2 (line 3), column dphi: infinite"),
        ("dtheta,dphi\n1,2\n3\n", "row 2 (line 3): has 1 cells, expected 2 (dtheta, dphi)"),
        ("dtheta,dphi\n1,2,3\n", "row 1 (line 2): has 3 cells, expected 2 (dtheta, dphi)"),
        ("dtheta,dphi\n,2\n", "row 1 (line 2), column dtheta: '' is not a number"),
        ("dtheta,dphi,dphi\n1,2,3\n", "column dphi: appears twice in the header"),
        ("", "line 1: empty header (expected dtheta, dphi)"),
    ],
)
def test_errors_name_row_and_column(tmp_path, text, message):
    path = _csv(tmp_path, text)
    with pytest.raises(InputDataError) as info:
        read_columns(path, ["dtheta", "dphi"])
    assert str(info.value) == f"{path}: {message}"


def test_missing_file(tmp_path):
    with pytest.raises(InputDataError, match="no such file"):
        read_columns(tmp_path / "nope.csv", ["x"])


def test_write_round_trips_floats_and_flags(tmp_path):
    values = np.array([0.1, -1 / 3, 1e-300, 123456789.125])
    path = tmp_path / "out.csv"
    write_columns(
        path, {"y": values, "y_saturated": np.array([True, False, True, False]), "k": np.arange(4)}
    )
    text = path.read_text()
    assert text.splitlines()[0] == "y,y_saturated,k"
    assert text.splitlines()[1] == "0.1,1,0"
    np.testing.assert_array_equal(read_columns(path, ["y"])[:, 0], values)
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]  # no temporary left behind
    with pytest.raises(ValueError, match="different lengths"):
        format_columns({"a": np.zeros(2), "b": np.zeros(3)})
