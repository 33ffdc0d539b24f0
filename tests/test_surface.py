# SPDX-License-Identifier: MIT
"""Control surfaces: values equal the engine's; ``octofuzz plot surface`` writes a PNG."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.explore.surface import control_surface
from octofuzz.golden.errors import UserError
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec


def test_surface_values_are_the_engines():
    spec = load_spec("paper")
    s = control_surface(spec, "dW2R", x_name="dphi", y_name="dtheta", points=5)
    np.testing.assert_array_equal(s.x, [-30, -15, 0, 15, 30])
    want = infer(spec, np.array([[s.y[1], s.x[3]]])).outputs[0, 2]  # rows: dtheta = y
    assert s.z[1, 3] == want
    assert s.units == ("deg", "deg", "rpm")
    with pytest.raises(UserError, match=r"--output dW9: unknown output"):
        control_surface(spec, "dW9")
    with pytest.raises(UserError, match="same input"):
        control_surface(spec, "dW1R", x_name="dphi", y_name="dphi")


def test_cli_writes_the_same_png_twice(tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for path in (a, b):
        assert (
            main(
                [
                    "plot",
                    "surface",
                    "--spec",
                    "paper",
                    "--output",
                    "dW1L",
                    "--out",
                    str(path),
                    "--points",
                    "9",
                ]
            )
            == 0
        )
    assert a.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert a.read_bytes() == b.read_bytes()
    assert "wrote" in capsys.readouterr().out
    assert main(["plot", "surface", "--spec", "paper", "--output", "nope", "--out", str(a)]) == 2
