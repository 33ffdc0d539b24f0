# SPDX-License-Identifier: MIT
"""Bad input to the options added with the Table 4 fit (``paper --variants --budget/--seed``)."""

from __future__ import annotations

import pytest
from bad_input import assert_refused

CASES = [
    pytest.param(["paper", "--variants", "--budget", "0"], "--budget", id="paper-budget-zero"),
    pytest.param(["paper", "--variants", "--budget", "-5"], "--budget", id="paper-budget-negative"),
    pytest.param(
        ["paper", "--variants", "--budget", "1000000000"], "--budget", id="paper-budget-absurd"
    ),
    pytest.param(["paper", "--variants", "--seed", "-1"], "--seed", id="paper-seed-negative"),
]


@pytest.mark.parametrize(("argv", "field"), CASES)
def test_refused(argv, field, capsys):
    assert_refused(argv, field=field, capsys=capsys)
