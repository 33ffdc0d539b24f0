# SPDX-License-Identifier: MIT
"""Membership functions and set centroids in exact rational arithmetic.

Same conventions as :mod:`octofuzz.golden.membership` (scikit-fuzzy ``trimf``/``trapmf``
edge rules, singletons on the nearest output sample, lower one on a tie), but
evaluated with :class:`fractions.Fraction` for triangle, trapezoid and singleton
so that mirror-image sets give mirror-image tables bit for bit. Gaussian and
gbell are evaluated in float64 (:func:`octofuzz.golden.membership.membership`) and then
taken exactly.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from octofuzz.golden.membership import membership as float_membership
from octofuzz.golden.qformat import round_fraction
from octofuzz.golden.spec import FuzzySet, Variable

__all__ = [
    "exact_membership",
    "membership_table",
    "exact_grid",
    "grid_membership_exact",
    "grid_points",
    "set_centroid_exact",
]


def _triangle(x: Fraction, a: Fraction, b: Fraction, c: Fraction) -> Fraction:
    if x == b:
        return Fraction(1)
    if a != b and a < x < b:
        return (x - a) / (b - a)
    if b != c and b < x < c:
        return (c - x) / (c - b)
    return Fraction(0)


def _trapezoid(x: Fraction, a: Fraction, b: Fraction, c: Fraction, d: Fraction) -> Fraction:
    if x < a or x > d:
        return Fraction(0)
    if x >= c:
        return _triangle(x, c, c, d)
    if x <= b:
        return _triangle(x, a, b, b)
    return Fraction(1)


def exact_membership(fuzzy_set: FuzzySet, x: Fraction) -> Fraction:
    """Degree of membership of the exact real ``x`` in ``fuzzy_set`` (a Fraction in [0, 1])."""
    p = tuple(Fraction(v) for v in fuzzy_set.params)
    if fuzzy_set.shape == "triangle":
        return _triangle(Fraction(x), *p)
    if fuzzy_set.shape == "trapezoid":
        return _trapezoid(Fraction(x), *p)
    if fuzzy_set.shape == "singleton":
        return Fraction(1) if Fraction(x) == p[0] else Fraction(0)
    value = float(float_membership(fuzzy_set, np.array([float(x)]))[0])
    return Fraction(min(max(value, 0.0), 1.0))


def _ratio_triangle(x: int, a: int, b: int, c: int) -> tuple[int, int]:
    if x == b:
        return 1, 1
    if a != b and a < x < b:
        return x - a, b - a
    if b != c and b < x < c:
        return c - x, c - b
    return 0, 1


def _ratio_trapezoid(x: int, a: int, b: int, c: int, d: int) -> tuple[int, int]:
    if x < a or x > d:
        return 0, 1
    if x >= c:
        return _ratio_triangle(x, c, c, d)
    if x <= b:
        return _ratio_triangle(x, a, b, b)
    return 1, 1


def _round_ratio(n: int, d: int, mode: str) -> int:
    """``n / d`` (both >= 0) rounded as ``octofuzz.golden.qformat.round_fraction`` does."""
    q, r = divmod(n, d)
    if mode == "half-up":
        return q + (2 * r >= d)
    if mode == "half-even":
        return q + (2 * r > d or (2 * r == d and q % 2 == 1))
    return q


def membership_table(fs: FuzzySet, nums: list[int], den: int, one: int, mode: str) -> list[int]:
    """``round(mu(x) * one)`` at the exact points ``x = nums[j] / den``, clamped to [0, one].

    Integer arithmetic (same values as :func:`exact_membership`, much faster) for triangle,
    trapezoid and singleton; float64 for the other shapes.
    """
    params = [Fraction(p) for p in fs.params]
    if fs.shape not in ("triangle", "trapezoid", "singleton"):
        return [
            min(max(round_fraction(exact_membership(fs, Fraction(n, den)) * one, mode), 0), one)
            for n in nums
        ]
    scale = den
    for p in params:
        scale = math.lcm(scale, p.denominator)
    k = scale // den
    ip = [int(p * scale) for p in params]
    out = []
    for n in nums:
        x = n * k
        if fs.shape == "triangle":
            a, d = _ratio_triangle(x, *ip)
        elif fs.shape == "trapezoid":
            a, d = _ratio_trapezoid(x, *ip)
        else:
            a, d = (1, 1) if x == ip[0] else (0, 1)
        out.append(min(max(_round_ratio(a * one, d, mode), 0), one))
    return out


def exact_grid(var: Variable, samples: int) -> list[Fraction]:
    """``samples`` equally spaced exact points of ``[lo, hi]``, both ends included."""
    lo, hi = Fraction(var.lo), Fraction(var.hi)
    return [lo + (hi - lo) * k / (samples - 1) for k in range(samples)]


def grid_points(var: Variable, samples: int) -> tuple[list[int], int]:
    """The exact grid of :func:`exact_grid` as integer numerators over one denominator."""
    lo, hi = Fraction(var.lo), Fraction(var.hi)
    den = (samples - 1) * math.lcm(lo.denominator, hi.denominator)
    lo_n, span_n = int(lo * den), int((hi - lo) * den)
    return [lo_n + span_n * k // (samples - 1) for k in range(samples)], den


def grid_membership_exact(var: Variable, samples: int, one: int, mode: str) -> list[list[int]]:
    """``round(mu_s(y_k) * one)`` as ``[k][s]`` on the exact output grid (singletons: nearest
    sample, the lower one on a tie, as in :func:`octofuzz.golden.membership.grid_memberships`)."""
    lo, hi = Fraction(var.lo), Fraction(var.hi)
    step = (hi - lo) / (samples - 1)
    nums, den = grid_points(var, samples)
    table = [[0] * len(var.sets) for _ in range(samples)]
    for s, fs in enumerate(var.sets):
        if fs.shape == "singleton":
            pos = (Fraction(fs.params[0]) - lo) / step
            # ceil(pos - 1/2): nearest sample, the lower one on a tie
            shifted = pos - Fraction(1, 2)
            index = -((-shifted.numerator) // shifted.denominator)
            table[min(max(index, 0), samples - 1)][s] = one
        else:
            for k, value in enumerate(membership_table(fs, nums, den, one, mode)):
                table[k][s] = value
    return table


def _breakpoints(fs: FuzzySet, lo: Fraction, hi: Fraction) -> list[Fraction]:
    points = {lo, hi} | {Fraction(p) for p in fs.params if lo < Fraction(p) < hi}
    return sorted(points)


def set_centroid_exact(fs: FuzzySet, var: Variable) -> Fraction | None:
    """Centroid of ``fs`` restricted to ``[lo, hi]``; ``None`` when its area there is 0.

    Exact for triangle and trapezoid (piecewise-linear integration), the point itself for a
    singleton inside the range, a 200,001-point trapezoidal rule in float64 otherwise.
    """
    lo, hi = Fraction(var.lo), Fraction(var.hi)
    if fs.shape == "singleton":
        v = Fraction(fs.params[0])
        return v if lo <= v <= hi else None
    if fs.shape in ("triangle", "trapezoid"):
        area = Fraction(0)
        moment = Fraction(0)
        pts = _breakpoints(fs, lo, hi)
        for p, q in zip(pts, pts[1:], strict=False):
            h = q - p
            # linear inside (p, q): take it at 1/3 and 2/3 and extrapolate to the ends
            m1 = exact_membership(fs, p + h / 3)
            m2 = exact_membership(fs, p + 2 * h / 3)
            u, v = 2 * m1 - m2, 2 * m2 - m1
            area += h * (u + v) / 2
            moment += h * (p * (2 * u + v) + q * (u + 2 * v)) / 6
        return moment / area if area > 0 else None
    y = np.linspace(float(lo), float(hi), 200_001)
    mu = float_membership(fs, y)
    area_f = float(np.trapezoid(mu, y))
    if area_f <= 0.0:
        return None
    return Fraction(float(np.trapezoid(mu * y, y)) / area_f)
