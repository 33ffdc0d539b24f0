# SPDX-License-Identifier: MIT
"""An independent oracle for the integer roundings: ``apytypes`` (a C++ fixed-point
library, test dependency) quantises the same values with its own code.

Modes: ``truncate`` = ``TO_ZERO``, ``half-up`` (ties away from zero) = ``TIES_AWAY``,
``half-even`` = ``TIES_EVEN``; apytypes is given enough intermediate bits (the source's
fractional bits, one integer bit of headroom for the rounding carry), so the only rounding
is the one under test. Ties are in every set (every ``k + 1/2`` of the shifted grid).
"""

from __future__ import annotations

from fractions import Fraction

import apytypes
import numpy as np
import pytest

from octofuzz.golden.fixed.rounding import divide_round, shift_right_round
from octofuzz.golden.qformat import QFormat, round_fraction

Q = apytypes.QuantizationMode
MODES = {"truncate": Q.TO_ZERO, "half-up": Q.TIES_AWAY, "half-even": Q.TIES_EVEN}


def _apy_round(raw: np.ndarray, int_bits: int, frac_bits: int, mode: str, to_frac: int = 0):
    """Signed raw words of ``sQ(int_bits).(frac_bits)`` rounded by apytypes to ``to_frac``
    fractional bits; returns the raw integers of the result."""
    width = 1 + int_bits + frac_bits
    pattern = [int(v) & ((1 << width) - 1) for v in raw.tolist()]
    a = apytypes.APyFixedArray(pattern, int_bits=int_bits + 1, frac_bits=frac_bits)
    b = a.cast(int_bits=int_bits + 2, frac_bits=to_frac, quantization=MODES[mode])
    out_width = int_bits + 2 + to_frac
    bits = np.array(b.to_bits(), dtype=np.int64).reshape(-1)
    return np.where(bits >= 1 << (out_width - 1), bits - (1 << out_width), bits)


@pytest.mark.parametrize("mode", list(MODES))
def test_shift_right_round_agrees_with_apytypes(mode):
    """Every signed 16-bit word, shifts 1..8 (524,288 values with 2**(16-s) ties each), and
    20,000 random 40-bit words at shifts 1..20."""
    words = np.arange(-(1 << 15), 1 << 15, dtype=np.int64)
    checked = 0
    for shift in range(1, 9):
        ours = shift_right_round(words, shift, mode)
        theirs = _apy_round(words, 15 - shift, shift, mode)
        np.testing.assert_array_equal(ours, theirs)
        checked += len(words)
    rng = np.random.default_rng(17)
    big = rng.integers(-(1 << 39), 1 << 39, 20_000, dtype=np.int64)
    for shift in range(1, 21):
        np.testing.assert_array_equal(
            shift_right_round(big, shift, mode), _apy_round(big, 39 - shift, shift, mode)
        )
        checked += len(big)
    assert checked == 8 * (1 << 16) + 20 * 20_000


@pytest.mark.parametrize("mode", list(MODES))
def test_qformat_quantisation_agrees_with_apytypes(mode):
    """``round_fraction`` and ``QFormat.from_real`` to sQ5.6 of every sQ5.12 value in
    [-32, 32) (262,144 values, 4,096 exact ties), the way the constants are made."""
    fmt = QFormat.parse("sQ5.6")
    src = np.arange(-(1 << 17), 1 << 17, dtype=np.int64)  # sQ5.12 raw words
    theirs = _apy_round(src, 5, 12, mode, to_frac=6)
    reals = src / 4096.0  # exact in float64
    raw, _ = fmt.from_real(reals, mode)
    inside = (theirs >= fmt.min_raw) & (theirs <= fmt.max_raw)
    np.testing.assert_array_equal(raw[inside], theirs[inside])
    assert inside.sum() > 262_000  # only the top tie/carry words leave the format
    step = 37  # round_fraction is pure Python: every 37th word (7,085, ties included)
    picked = src[::step]
    ours = [round_fraction(Fraction(int(v), 4096) * 64, mode) for v in picked.tolist()]
    np.testing.assert_array_equal(np.array(ours), theirs[::step])
    ties = (picked % 64) == 32
    assert ties.sum() > 100


def _apy_divide(num: np.ndarray, den: np.ndarray, mode: str) -> np.ndarray:
    """``num / den`` by apytypes: the quotient of two APyFixed arrays (``K + 17``-bit
    fractional dividend: the quotient gets 55 fractional bits, apytypes truncating toward
    zero beyond them), then a cast to an integer with ``mode``. A non-tie quotient is at
    least ``1 / (2 den) > 2**-17`` from the nearest tie, far more than the truncation, so
    the cast is the only rounding that matters."""
    nb, db, k = 32, 17, 20
    scaled = [(int(v) << (k + db)) & ((1 << (nb + 1 + k + db)) - 1) for v in num.tolist()]
    a = apytypes.APyFixedArray(scaled, int_bits=nb + 1, frac_bits=k + db)
    b = apytypes.APyFixedArray([int(v) for v in den.tolist()], int_bits=db + 1, frac_bits=0)
    q = (a / b).cast(int_bits=nb + 2, frac_bits=0, quantization=MODES[mode])
    w = nb + 2
    bits = [int(v) for v in np.array(q.to_bits(), dtype=object).reshape(-1)]
    return np.array([v - (1 << w) if v >= 1 << (w - 1) else v for v in bits], dtype=np.int64)


def _division_cases():
    rng = np.random.default_rng(5)
    n = 20_000
    den = rng.integers(1, 1 << 15, n)
    num = rng.integers(-(1 << 30), 1 << 30, n)
    even = 2 * rng.integers(1, 1 << 14, n // 4)
    halves = rng.integers(-(1 << 12), 1 << 12, n // 4)
    ties = (2 * halves + 1) * even // 2  # exactly (q + 1/2) * den
    return np.concatenate([num, ties]), np.concatenate([den, even]), n


@pytest.mark.parametrize("mode", list(MODES))
def test_divide_round_agrees_with_apytypes(mode):
    """The final division of both architectures (and Sugeno wtaver, mom): 20,000 random
    signed numerators over 15-bit denominators and 5,000 exact ties, both signs."""
    num, den, n = _division_cases()
    assert (2 * (np.abs(num[n:]) % den[n:]) == den[n:]).all()  # the ties are ties
    assert (divide_round(num, den, mode) == _apy_divide(num, den, mode)).all()


def test_the_division_oracle_tells_the_modes_apart():
    num, den, n = _division_cases()
    tie_num, tie_den = num[n:], den[n:]
    up, even, trunc = (
        _apy_divide(tie_num, tie_den, m) for m in ("half-up", "half-even", "truncate")
    )
    assert (up != even).sum() > 1000 and (up != trunc).all()
