# SPDX-License-Identifier: MIT
"""Integer rounding of the datapath against exact rational oracles."""

from fractions import Fraction

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from octofuzz.golden.fixed.rounding import divide_round, shift_right_round

MODES = ("truncate", "half-up", "half-even")


def _oracle(v: Fraction, mode: str) -> int:
    if mode == "half-even":
        return round(v)  # Python: ties to even
    mag = abs(v)
    q = int(mag)  # floor of a non-negative
    if mode == "half-up" and mag - q >= Fraction(1, 2):
        q += 1
    return q if v >= 0 else -q


@given(st.lists(st.integers(-(2**40), 2**40), min_size=1, max_size=30), st.integers(0, 20))
def test_shift_right_round(values, shift):
    arr = np.array(values, dtype=np.int64)
    for mode in MODES:
        got = shift_right_round(arr, shift, mode).tolist()
        assert got == [_oracle(Fraction(v, 2**shift), mode) for v in values]


@given(
    st.lists(
        st.tuples(st.integers(-(2**40), 2**40), st.integers(1, 2**20)), min_size=1, max_size=30
    )
)
def test_divide_round(pairs):
    num = np.array([p[0] for p in pairs], dtype=np.int64)
    den = np.array([p[1] for p in pairs], dtype=np.int64)
    for mode in MODES:
        got = divide_round(num, den, mode).tolist()
        assert got == [_oracle(Fraction(n, d), mode) for n, d in pairs]


def test_divide_ties_by_hand():
    num = np.array([5, -5, 7, -7, 6, 1])
    den = np.array([2, 2, 2, 2, 4, 3])
    assert divide_round(num, den, "half-up").tolist() == [3, -3, 4, -4, 2, 0]
    assert divide_round(num, den, "half-even").tolist() == [2, -2, 4, -4, 2, 0]
    assert divide_round(num, den, "truncate").tolist() == [2, -2, 3, -3, 1, 0]
