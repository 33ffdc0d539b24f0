# SPDX-License-Identifier: MIT
"""QFormat: text form, sizes, conversions, rounding on the magnitude."""

from decimal import ROUND_HALF_UP, Decimal, localcontext
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from octofuzz.golden.qformat import QFormat, round_fraction


@pytest.mark.parametrize(
    "text, signed, width, lo, hi, lsb",
    [
        ("sQ5.10", True, 16, -32768, 32767, Fraction(1, 1024)),
        ("uQ0.8", False, 8, 0, 255, Fraction(1, 256)),
        ("uQ1.8", False, 9, 0, 511, Fraction(1, 256)),
        ("sQ11.4", True, 16, -32768, 32767, Fraction(1, 16)),
        ("sQ7.0", True, 8, -128, 127, Fraction(1)),
    ],
)
def test_parse_sizes(text, signed, width, lo, hi, lsb):
    fmt = QFormat.parse(text)
    assert str(fmt) == text
    assert (fmt.signed, fmt.width, fmt.min_raw, fmt.max_raw, fmt.lsb) == (
        signed,
        width,
        lo,
        hi,
        lsb,
    )


def test_real_range_of_paper_input():
    fmt = QFormat.parse("sQ5.6")
    assert fmt.min_real == -32 and fmt.max_real == Fraction(2047, 64)
    assert fmt.holds(-30) and fmt.holds(30) and not fmt.holds(32)


@pytest.mark.parametrize("text", ["Q5.10", "sQ5", "sQ-1.3", "xQ1.2", "sq5.10", "", "sQ5.10 x"])
def test_parse_rejects(text):
    with pytest.raises(ValueError, match="is not a Q format"):
        QFormat.parse(text)


def test_from_real_rounding_modes_on_magnitude():
    fmt = QFormat.parse("sQ6.0")
    x = np.array([2.5, -2.5, 3.5, -3.5, 2.7, -2.7, 2.2, -2.2])
    assert fmt.from_real(x, "half-up")[0].tolist() == [3, -3, 4, -4, 3, -3, 2, -2]
    assert fmt.from_real(x, "half-even")[0].tolist() == [2, -2, 4, -4, 3, -3, 2, -2]
    assert fmt.from_real(x, "truncate")[0].tolist() == [2, -2, 3, -3, 2, -2, 2, -2]


def test_from_real_saturates_and_reports():
    fmt = QFormat.parse("sQ3.0")
    raw, over = fmt.from_real(np.array([100.0, -100.0, 7.0, -8.0, 7.6]))
    assert raw.tolist() == [7, -8, 7, -8, 7]
    assert over.tolist() == [True, True, False, False, True]


def test_from_real_rejects_nan():
    with pytest.raises(ValueError, match="NaN"):
        QFormat.parse("sQ3.4").from_real(np.array([np.nan]))


def test_to_real_and_addresses():
    fmt = QFormat.parse("sQ5.6")
    assert fmt.to_real(np.array([64, -96])).tolist() == [1.0, -1.5]
    assert fmt.to_address(np.array([-1, -2048, 2047, 0])).tolist() == [4095, 2048, 2047, 0]
    assert fmt.from_address(np.array([4095, 2048, 2047, 0])).tolist() == [-1, -2048, 2047, 0]


def test_raw_from_fraction_saturates():
    fmt = QFormat.parse("sQ11.4")
    assert fmt.raw_from_fraction(Fraction(-1050)) == -16800
    assert fmt.raw_from_fraction(5000) == 32767


fractions = st.fractions(min_value=-(10**6), max_value=10**6, max_denominator=4096)


@pytest.mark.slow
@given(fractions)
def test_round_half_even_matches_python(v):
    # Python's round() on a Fraction rounds ties to even: an independent oracle
    assert round_fraction(v, "half-even") == round(v)


@given(fractions)
def test_round_half_up_matches_decimal(v):
    with localcontext() as ctx:
        ctx.prec = 60
        expected = (Decimal(v.numerator) / Decimal(v.denominator)).quantize(
            Decimal(1), rounding=ROUND_HALF_UP
        )  # ties away from zero
    assert round_fraction(v, "half-up") == int(expected)


@given(fractions)
def test_truncate_and_antisymmetry(v):
    assert round_fraction(v, "truncate") == int(v)  # int() truncates toward zero
    for mode in ("truncate", "half-up", "half-even"):
        assert round_fraction(-v, mode) == -round_fraction(v, mode)
