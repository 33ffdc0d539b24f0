# SPDX-License-Identifier: MIT
"""Claims made about the paper spec's interpretation, and ``octofuzz paper``."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.golden.paper_numbers import FIGURE5_VARIANTS, TABLE4_RPM, variant_spec
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec


def test_variant_a_is_the_builtin_spec():
    spec = load_spec("paper")
    a = variant_spec(spec, "A")
    assert a.inputs == spec.inputs and a.outputs == spec.outputs and a.rules == spec.rules


def test_every_input_in_range_fires_a_rule():
    spec = load_spec("paper")
    g = np.linspace(-30, 30, 241)  # 0.25 deg steps, every set boundary included
    x = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    assert not infer(spec, x).no_rule_fired.any()
    # Without shoulders (variant C), the corners of the range fire nothing.
    c = infer(variant_spec(spec, "C"), np.array([[-30.0, 0.0], [0.0, 30.0]]))
    assert c.no_rule_fired.all()


def test_rotor_symmetry_of_table_2():
    # Table 2's colours: W3R = -W1R, W3L = -W1L, W4R = -W2R, W4L = -W2L (Table 4 shows the
    # same pattern), except for one cell: rule (NL, Z) says dW1L = PL but dW3L = Z, not NL.
    spec = load_spec("paper")
    x = np.random.default_rng(0).uniform(-20, 30, (200, 2))  # NL(dtheta) = 0 here
    y = infer(spec, x).outputs
    np.testing.assert_allclose(y[:, 4:], -y[:, :4], atol=1e-9)
    y = infer(spec, np.array([[-30.0, 0.0]])).outputs[0]  # only (NL, Z) fires
    np.testing.assert_allclose(
        y[[0, 1, 4, 5]], [913.888888889, 913.888888889, -913.888888889, 0], atol=1e-6
    )
    paper = np.array(list(TABLE4_RPM.values()))
    np.testing.assert_array_equal(paper[4:], -paper[:4])


@pytest.mark.slow
def test_paper_command_prints_table_4(capsys):
    assert main(["paper", "--variants", "--budget", "100"]) == 0
    out = capsys.readouterr().out
    for name, value in TABLE4_RPM.items():
        line = next(line for line in out.splitlines() if line.startswith(name + " "))
        assert line.split()[1] == f"{value:g}"
    for key in FIGURE5_VARIANTS:
        assert any(line.startswith(f"{key} ") for line in out.splitlines())
    assert out.count("\nBest fit, ") == 2 and out.count("a plausible reading of Table 3:") == 2
