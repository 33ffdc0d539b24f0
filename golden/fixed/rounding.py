# SPDX-License-Identifier: MIT
"""Integer rounding operations of the datapath (docs/fixed-point.md), on int64 arrays.

All of them round the magnitude and restore the sign, with ``truncate`` (toward
zero), ``half-up`` (ties away from zero) or ``half-even``.
"""

from __future__ import annotations

import numpy as np

from octofuzz.golden.qformat import ROUNDING_MODES

__all__ = ["shift_right_round", "divide_round"]


def _check(mode: str) -> None:
    if mode not in ROUNDING_MODES:
        raise ValueError(f"unknown rounding mode {mode!r} (expected one of {ROUNDING_MODES})")


def shift_right_round(value, shift: int, mode: str) -> np.ndarray:
    """``value / 2**shift`` rounded on the magnitude; ``value`` int64 (any sign).

    ``shift == 0`` returns ``value`` itself (no copy)."""
    _check(mode)
    v = np.asarray(value, dtype=np.int64)
    if shift == 0:
        return v
    neg = v < 0
    mag = np.abs(v)
    q = mag >> shift
    if mode != "truncate":
        rem = mag & ((1 << shift) - 1)
        half = 1 << (shift - 1)
        if mode == "half-up":
            q = q + (rem >= half)
        else:
            q = q + ((rem > half) | ((rem == half) & ((q & 1) == 1)))
    return np.where(neg, -q, q)


def divide_round(num, den, mode: str) -> np.ndarray:
    """``num / den`` rounded on the magnitude (sign of ``num``); ``den`` int64 > 0 everywhere.

    ``q0 = |num| // den``, ``rem = |num| - q0*den``; half-up adds ``2*rem >= den``,
    half-even adds ``2*rem > den or (2*rem == den and q0 odd)``.
    """
    _check(mode)
    n = np.asarray(num, dtype=np.int64)
    d = np.asarray(den, dtype=np.int64)
    mag = np.abs(n)
    q = mag // d
    if mode != "truncate":
        twice_rem = 2 * (mag - q * d)
        if mode == "half-up":
            q = q + (twice_rem >= d)
        else:
            q = q + ((twice_rem > d) | ((twice_rem == d) & ((q & 1) == 1)))
    return np.where(n < 0, -q, q)
