# SPDX-License-Identifier: MIT
"""``octofuzz eval``: table, CSV in/out, one-line errors with exit code 2."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.golden.csv_io import read_columns
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

OUTPUTS = ["dW1R", "dW1L", "dW2R", "dW2L", "dW3R", "dW3L", "dW4R", "dW4L"]


def test_at_prints_eight_outputs(capsys):
    assert main(["eval", "--spec", "paper", "--at", "dtheta=-3.2", "--at", "dphi=1.7"]) == 0
    out = capsys.readouterr().out
    expected = infer(load_spec("paper"), np.array([[-3.2, 1.7]])).outputs[0]
    lines = {line.split()[0]: line.split() for line in out.splitlines() if line.strip()}
    for name, value in zip(OUTPUTS, expected, strict=True):
        assert lines[name][2] == "rpm"
        assert float(lines[name][1]) == pytest.approx(value, rel=1e-5)
    assert lines["no_rule_fired"][1] == "0"


def test_csv_in_csv_out(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("dphi,dtheta\n1.7,-3.2\n0,0\n50,-5\n")
    dst = tmp_path / "out.csv"
    assert main(["eval", "--spec", "paper", "--input", str(src), "--output", str(dst)]) == 0
    header = dst.read_text().splitlines()[0].split(",")
    assert header == [*OUTPUTS, "dtheta_saturated", "dphi_saturated", "no_rule_fired"]
    got = read_columns(dst, header)
    want = infer(load_spec("paper"), np.array([[-3.2, 1.7], [0, 0], [-5, 50]]))
    np.testing.assert_array_equal(got[:, :8], want.outputs)
    np.testing.assert_array_equal(got[:, 8:], [[0, 0, 0], [0, 0, 0], [0, 1, 0]])


def test_csv_to_stdout_and_fixed(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("dtheta,dphi\n-3.2,1.7\n")
    assert main(["eval", "--spec", "paper", "--input", str(src), "--method", "dense"]) == 0
    assert capsys.readouterr().out.startswith("dW1R,dW1L,")
    assert main(["eval", "--spec", "paper", "--fixed", "paper-q", "--input", str(src)]) == 0
    assert "dW1R_raw" in capsys.readouterr().out.splitlines()[0]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--at", "dtheta=1"], "--at: no value for input dphi (give --at dphi=VALUE)"),
        (
            ["--at", "dtheta=1", "--at", "dpsi=2"],
            "--at dpsi: unknown input (inputs: dtheta, dphi)",
        ),
        (["--at", "dtheta=x", "--at", "dphi=1"], "--at: dtheta: 'x' is not a number"),
        (["--at", "dtheta", "--at", "dphi=1"], "--at: 'dtheta': expected NAME=VALUE"),
        (["--at", "dtheta=nan", "--at", "dphi=1"], "--at: dtheta: 'nan': must be a finite number"),
    ],
)
def test_at_errors(capsys, argv, message):
    assert main(["eval", "--spec", "paper", *argv]) == 2
    err = capsys.readouterr().err
    assert err == f"octofuzz: error: {message}\n"


def test_bad_csv_names_row_and_column_and_keeps_output(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("dtheta,dphi\n1,2\n3,oops\n")
    dst = tmp_path / "out.csv"
    dst.write_text("precious\n")
    assert main(["eval", "--spec", "paper", "--input", str(src), "--output", str(dst)]) == 2
    err = capsys.readouterr().err
    assert err == f"octofuzz: error: {src}: row 2 (line 3), column dphi: 'oops' is not a number\n"
    assert dst.read_text() == "precious\n"


def test_bad_spec_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[fis]\nname = "x"\nand = "or"\n')
    assert main(["eval", "--spec", str(bad), "--at", "x=1"]) == 2
    err = capsys.readouterr().err
    assert err == f"octofuzz: error: {bad}: inputs: missing\n"
