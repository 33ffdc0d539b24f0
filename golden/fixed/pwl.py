# SPDX-License-Identifier: MIT
"""The piecewise-linear membership unit (``membership_unit = "pwl"``, docs/fixed-point.md step 2).

Per input set one :class:`PwlTable`: breakpoints ``starts`` (raw input words, the first one
the format's ``min_raw``), and per segment an integer slope ``K`` and offset ``H``; with
``d = x - min_raw`` (the word's unsigned address offset, ``0 <= d < 2**W``) and ``j`` the last
segment with ``starts[j] <= x``::

    mu(x) = (d * K[j] + H[j]) >> shift          (arithmetic shift = floor division)

Words outside the spec range lie in constant segments (``K = 0``) holding the value at the
range end, so the unit needs no separate clamp.

* triangle, trapezoid, singleton, lins, linz: the segments are the shape's linear pieces between its
  parameters, each fitted so that the floor above equals ``membership_rom``'s row for EVERY
  word of the piece (checked here, word by word; a piece that cannot be fitted with
  ``shift <= MAX_SHIFT`` is split in two until it can, so exactness always holds).
* every other shape: a segment table, ``2**p`` words per segment starting at the range's
  low end (``p`` from the input format: at most ``2**SEGMENT_BITS`` segments over the
  range), endpoint values ``y_j = round_constants(mu(t_j) * 2**F)`` at the exact real
  breakpoint ``t_j``, and in between ``y_j + floor(((x - t_j) * (y_{j+1} - y_j) + 2**(p-1))
  / 2**p)`` (linear interpolation rounded half up, exact when ``p = 0``). Its difference
  from the ROM's row (``round_constants(mu(x) * 2**F)``) is :func:`approximation_error`.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from octofuzz.golden.fixed.exact_shapes import exact_membership, membership_table
from octofuzz.golden.qformat import QFormat, round_fraction

__all__ = [
    "MEMBERSHIP_UNITS",
    "EXACT_SHAPES",
    "SEGMENT_BITS",
    "MAX_SHIFT",
    "PwlTable",
    "build_pwl_table",
    "evaluate_pwl",
    "pwl_rows",
    "membership_rows",
    "approximation_error",
]

MEMBERSHIP_UNITS = ("rom", "pwl")
#: Shapes the pwl unit reproduces bit for bit (their pieces are linear).
EXACT_SHAPES = ("triangle", "trapezoid", "singleton", "lins", "linz")
#: Segment table of the other shapes: at most 2**SEGMENT_BITS segments over the input range.
SEGMENT_BITS = 6
#: Largest shift tried for an exact piece (products stay far inside int64 and a DSP48E1's
#: 48-bit accumulator for inputs up to 20 bits).
MAX_SHIFT = 24


@dataclass(frozen=True)
class PwlTable:
    """One set's segments: ``mu(x) = ((x - origin) * slopes[j] + offsets[j]) >> shift``."""

    origin: int  # the input format's min_raw
    starts: tuple[int, ...]
    slopes: tuple[int, ...]
    offsets: tuple[int, ...]
    shift: int
    exact: bool  # fitted to the ROM rows (linear shapes) or a segment table

    @property
    def segments(self) -> int:
        return len(self.starts)


def evaluate_pwl(table: PwlTable, x) -> np.ndarray:
    """``mu`` (int64) at the raw words ``x`` (int array), the unit's integer arithmetic."""
    x = np.asarray(x, dtype=np.int64)
    j = np.searchsorted(np.asarray(table.starts, dtype=np.int64), x, side="right") - 1
    k = np.asarray(table.slopes, dtype=np.int64)[j]
    h = np.asarray(table.offsets, dtype=np.int64)[j]
    return ((x - table.origin) * k + h) >> table.shift


def pwl_rows(tables, fmt: QFormat) -> np.ndarray:
    """``(2**W, S)`` membership rows addressed like ``membership_rom`` (bit pattern of the word)."""
    raw = fmt.from_address(np.arange(1 << fmt.width, dtype=np.int64))
    rows = np.empty((raw.size, len(tables)), dtype=np.int64)
    for s, t in enumerate(tables):
        rows[:, s] = evaluate_pwl(t, raw)
    return rows


def membership_rows(c, i: int) -> np.ndarray:
    """Step 2's table of input ``i`` as the unit computes it: the ROM, or the pwl tables
    evaluated at every word (so a planted error in a pwl table changes the model's bits)."""
    if getattr(c, "membership_unit", "rom") == "pwl":
        return pwl_rows(c.membership_pwl[i], c.input_formats[i])
    return c.membership_rom[i]


def _fit(d: np.ndarray, t: np.ndarray, slope: Fraction) -> tuple[int, int, int] | None:
    """Smallest ``shift`` and ``(K, H)`` with ``(d*K + H) >> shift == t`` for every point."""
    big = int(d.max()) * (abs(slope) + 1) * (1 << MAX_SHIFT) + int(t.max()) * (1 << MAX_SHIFT)
    if big >= 1 << 62:  # exact Python integers for very wide formats
        d, t = d.astype(object), t.astype(object)
    for shift in range(MAX_SHIFT + 1):
        scale = 1 << shift
        base = slope * scale
        for k in sorted(
            {base.numerator // base.denominator, -((-base.numerator) // base.denominator)}
        ):
            lo = int((t * scale - d * k).max())
            hi = int((t * scale + scale - 1 - d * k).min())
            if lo <= hi:
                return shift, k, lo
    return None


def _fit_exact(d: np.ndarray, t: np.ndarray, slope: Fraction, out: list) -> None:
    fit = _fit(d, t, slope) if d.size > 1 else (0, 0, int(t[0]))
    if fit is None:  # e.g. half-even ties: split until every half fits
        half = d.size // 2
        _fit_exact(d[:half], t[:half], slope, out)
        _fit_exact(d[half:], t[half:], slope, out)
        return
    out.append((int(d[0]), *fit))


def _normalise(origin: int, pieces, exact: bool) -> PwlTable:
    """Common shift, adjacent equal segments merged."""
    shift = max(p[1] for p in pieces)
    starts, slopes, offsets = [], [], []
    for d0, s, k, h in pieces:
        k, h = k << (shift - s), h << (shift - s)
        if slopes and slopes[-1] == k and offsets[-1] == h:
            continue
        starts.append(origin + d0)
        slopes.append(k)
        offsets.append(h)
    return PwlTable(origin, tuple(starts), tuple(slopes), tuple(offsets), shift, exact)


def build_pwl_table(fs, var, fmt: QFormat, mfmt: QFormat, mode: str, rom_column) -> PwlTable:
    """The pwl table of set ``fs`` of input ``var`` (``rom_column``: its ROM rows in address
    order, the exact target of the linear shapes)."""
    one = 1 << mfmt.frac_bits
    origin = fmt.min_raw
    raw = fmt.from_address(np.arange(1 << fmt.width, dtype=np.int64))
    order = np.argsort(raw)
    words = raw[order]  # min_raw .. max_raw
    target = np.asarray(rom_column, dtype=np.int64)[order]
    lo_w, hi_w = Fraction(var.lo) / fmt.lsb, Fraction(var.hi) / fmt.lsb
    lo_raw = -((-lo_w.numerator) // lo_w.denominator)
    hi_raw = hi_w.numerator // hi_w.denominator
    if fs.shape in EXACT_SHAPES:
        cuts = {fmt.min_raw, lo_raw, hi_raw + 1}
        for p in fs.params:
            w = Fraction(p) / fmt.lsb
            fl = w.numerator // w.denominator
            cuts.update((fl, fl + 1))
        cuts = sorted(c for c in cuts if fmt.min_raw <= c <= fmt.max_raw)
        bounds = [*cuts, fmt.max_raw + 1]
        fit_to = target
        if mode == "half-even":  # fit half-up, then the ties it rounds the other way
            sat = np.clip(words, lo_raw, hi_raw)
            den = 1 << fmt.frac_bits
            fit_to = np.array(membership_table(fs, sat.tolist(), den, one, "half-up"))
        pieces: list = []
        for u, v in zip(bounds[:-1], bounds[1:], strict=True):
            if v <= u:
                continue
            a, b = u - origin, v - origin
            d = words[a:b] - origin
            t = fit_to[a:b]
            if lo_raw <= u and v - 1 <= hi_raw and v - 1 > u:
                m0 = exact_membership(fs, Fraction(u) * fmt.lsb)
                m1 = exact_membership(fs, Fraction(v - 1) * fmt.lsb)
                slope = (m1 - m0) * one / (v - 1 - u)
            else:
                slope = Fraction(0)
            _fit_exact(d, t, slope, pieces)
        ties = np.flatnonzero(fit_to != target)
        if ties.size:
            by_start = {p[0]: p for p in pieces}
            firsts = sorted(by_start)
            for e in ties.tolist():
                cover = by_start[firsts[int(np.searchsorted(firsts, e, side="right")) - 1]]
                by_start[e] = (e, 0, 0, int(target[e]))
                if e + 1 < target.size and e + 1 not in by_start:
                    by_start[e + 1] = (e + 1, *cover[1:])
            pieces = [by_start[k] for k in sorted(by_start)]
        table = _normalise(origin, pieces, True)
        if not np.array_equal(evaluate_pwl(table, words), target):  # pragma: no cover
            raise AssertionError(f"pwl fit of set {fs.name!r} differs from the ROM")
        return table
    span = hi_raw - lo_raw + 1
    p = max(0, (span - 1).bit_length() - SEGMENT_BITS)
    half = (1 << (p - 1)) if p else 0
    ys = []
    n_seg = -(-span // (1 << p))
    for j in range(n_seg + 1):
        t = Fraction(lo_raw + (j << p)) * fmt.lsb
        value = round_fraction(exact_membership(fs, t) * one, mode)
        ys.append(min(max(value, 0), one))
    pieces = []
    if lo_raw > fmt.min_raw:
        pieces.append((0, p, 0, ys[0] << p))
    for j in range(n_seg):
        t0 = (lo_raw + (j << p)) - origin
        dy = ys[j + 1] - ys[j]
        pieces.append((t0, p, dy, (ys[j] << p) + half - t0 * dy))
    if hi_raw < fmt.max_raw:
        tmp = _normalise(origin, pieces, False)
        top = int(evaluate_pwl(tmp, np.array([hi_raw]))[0])
        pieces.append((hi_raw + 1 - origin, p, 0, top << p))
    return _normalise(origin, pieces, False)


def approximation_error(c, i: int) -> np.ndarray:
    """Per set of input ``i``: max |pwl - ROM row| over the words, in membership LSBs
    (0 for the ROM unit and for the exact shapes)."""
    if getattr(c, "membership_unit", "rom") != "pwl":
        return np.zeros(c.membership_rom[i].shape[1], dtype=np.int64)
    return np.abs(membership_rows(c, i) - c.membership_rom_exact[i]).max(axis=0)
