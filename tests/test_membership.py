# SPDX-License-Identifier: MIT
"""Membership functions against scikit-fuzzy (bit for bit) and hand-worked values."""

from __future__ import annotations

import numpy as np
import pytest
import skfuzzy as fuzz

from octofuzz.golden.membership import grid_memberships, membership, output_grid
from octofuzz.golden.spec import FuzzySet, Variable

X = np.concatenate([np.linspace(-12, 12, 4801), [-10, -5, -2, 0, 3, 7, 10]])

CASES = [
    (FuzzySet("t", "triangle", (-10.0, -2.0, 7.0)), lambda x: fuzz.trimf(x, [-10, -2, 7])),
    (FuzzySet("l", "triangle", (-5.0, -5.0, 3.0)), lambda x: fuzz.trimf(x, [-5, -5, 3])),
    (FuzzySet("r", "triangle", (-5.0, 3.0, 3.0)), lambda x: fuzz.trimf(x, [-5, 3, 3])),
    (
        FuzzySet("z", "trapezoid", (-10.0, -5.0, 0.0, 10.0)),
        lambda x: fuzz.trapmf(x, [-10, -5, 0, 10]),
    ),
    (
        FuzzySet("s", "trapezoid", (-10.0, -10.0, -5.0, 3.0)),
        lambda x: fuzz.trapmf(x, [-10, -10, -5, 3]),
    ),
    (FuzzySet("p", "trapezoid", (-2.0, 0.0, 0.0, 7.0)), lambda x: fuzz.trapmf(x, [-2, 0, 0, 7])),
    (FuzzySet("g", "gaussian", (1.5, 2.5)), lambda x: fuzz.gaussmf(x, 1.5, 2.5)),
    (FuzzySet("b", "gbell", (2.0, 3.0, -1.0)), lambda x: fuzz.gbellmf(x, 2.0, 3.0, -1.0)),
]


@pytest.mark.parametrize(("fuzzy_set", "oracle"), CASES, ids=[c[0].name for c in CASES])
def test_equals_scikit_fuzzy_bit_for_bit(fuzzy_set, oracle):
    np.testing.assert_array_equal(membership(fuzzy_set, X), oracle(X))


def test_hand_worked_values():
    tri = FuzzySet("NS", "triangle", (-10.0, -5.0, 0.0))
    np.testing.assert_allclose(
        membership(tri, [-3.2, -5, -10, 0, 1, -7.5]), [0.64, 1, 0, 0, 0, 0.5]
    )
    shoulder = FuzzySet("NL", "trapezoid", (-30.0, -30.0, -25.0, -20.0))
    np.testing.assert_allclose(membership(shoulder, [-30, -27, -22.5, -20, -31]), [1, 1, 0.5, 0, 0])
    single = FuzzySet("Z", "singleton", (0.0,))
    np.testing.assert_array_equal(membership(single, [0.0, 1e-12, -0.0]), [1, 0, 1])


def test_output_singleton_on_nearest_sample():
    var = Variable(
        "y",
        "",
        0.0,
        10.0,
        (
            FuzzySet("a", "singleton", (2.4,)),
            FuzzySet("b", "singleton", (2.5,)),
            FuzzySet("c", "singleton", (10.0,)),
            FuzzySet("t", "triangle", (0.0, 5.0, 10.0)),
        ),
    )
    grid = output_grid(var, 11)
    np.testing.assert_array_equal(grid, np.arange(11.0))
    table = grid_memberships(var, 11)
    assert table.shape == (4, 11)
    assert list(np.flatnonzero(table[0])) == [2]
    assert list(np.flatnonzero(table[1])) == [2]  # tie: the lower sample
    assert list(np.flatnonzero(table[2])) == [10]
    np.testing.assert_allclose(table[3], [0, 0.2, 0.4, 0.6, 0.8, 1, 0.8, 0.6, 0.4, 0.2, 0])
