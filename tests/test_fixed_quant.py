# SPDX-License-Identifier: MIT
"""``octofuzz quant``: the error table, the 0.5 % bound of the default config, user errors."""

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.golden.fixed.quant import quant_errors
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

SPEC = load_spec("paper")


@pytest.mark.slow
def test_default_config_meets_half_percent_bound(capsys):
    # the acceptance command, on the full 601 x 601 grid
    assert (
        main(
            ["quant", "--spec", "paper", "--fixed", "golden/configs/paper-q.toml", "--bound", "0.5"]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "grid 601 x 601 = 361201 points" in out
    assert "dtheta = -3.2, dphi = 1.7" in out
    assert "meets the bound of 0.5 %" in out
    assert sum(line.startswith("dW") for line in out.splitlines()) == 8


def test_statistics_against_direct_computation():
    report = quant_errors(SPEC, "paper-q8-wavg", points_per_input=21)
    g = np.linspace(-30, 30, 21)
    x = np.stack([m.ravel() for m in np.meshgrid(g, g, indexing="ij")], axis=1)
    from octofuzz.golden.fixed import evaluate_fixed

    cols = evaluate_fixed(SPEC, "paper-q8-wavg", x)
    err = np.abs(cols["dW2L"] - infer(SPEC, x).outputs[:, 3])
    o = report.outputs[3]
    assert o.name == "dW2L" and report.n_points == 441
    assert o.max_abs == pytest.approx(err.max()) and o.rms == pytest.approx(
        np.sqrt(np.mean(err**2))
    )
    assert o.pct(o.max_abs) == pytest.approx(100 * err.max() / 2100)


def test_bound_exceeded_exits_1(capsys):
    assert (
        main(
            [
                "quant",
                "--spec",
                "paper",
                "--fixed",
                "paper-q8-wavg",
                "--grid",
                "21",
                "--bound",
                "0.5",
            ]
        )
        == 1
    )
    assert "EXCEEDS the bound of 0.5 %" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["--at", "dtheta=1"],
            "octofuzz: error: --at: no value for input dphi (give --at dphi=VALUE)",
        ),
        (
            ["--at", "roll=1", "--at", "dphi=0", "--at", "dtheta=0"],
            "octofuzz: error: --at roll: unknown input (inputs: dtheta, dphi)",
        ),
        (["--at", "dtheta"], "octofuzz: error: --at: 'dtheta': expected NAME=VALUE"),
        (["--grid", "1"], "octofuzz: error: --grid: 1: points per input must be in [2, 100000]"),
    ],
)
def test_user_errors(capsys, argv, message):
    assert main(["quant", "--spec", "paper", "--fixed", "paper-q8-wavg", *argv]) == 2
    assert capsys.readouterr().err.strip() == message


def test_bad_config_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[fixed]\narchitecture = "wavg"\n')
    assert main(["quant", "--spec", "paper", "--fixed", str(bad)]) == 2
    assert capsys.readouterr().err.strip() == f"octofuzz: error: {bad}: formats: missing table"
