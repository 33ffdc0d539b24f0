# SPDX-License-Identifier: MIT
"""Membership functions of the spec's shapes, in float64.

The formulas follow scikit-fuzzy's ``trimf``/``trapmf``/``gaussmf``/``gbellmf``
operation for operation (so results are equal bit for bit, which matters for
``mom``/``som``/``lom`` ties): a triangle or trapezoid foot with ``a == b``
is a vertical edge that includes its end point (a shoulder).

The other MATLAB shapes follow MATLAB's documented formulas (``sigmf``, ``dsigmf``,
``psigmf``, ``gauss2mf``, ``pimf``, ``smf``, ``zmf``, ``linsmf``, ``linzmf``; parameter order
in ``docs/spec-format.md``), equal to scikit-fuzzy's where it has them (``tests/test_membership``).

A ``singleton`` at ``v`` is 1 where ``x == v`` and 0 elsewhere. On an output
universe sampled at ``resolution`` points (:func:`grid_memberships`) it is 1 at
the sample nearest to ``v`` (the lower one on a tie), so it is never lost
between samples.
"""

from __future__ import annotations

import numpy as np

from octofuzz.golden.spec import FuzzySet, Variable

__all__ = ["membership", "output_grid", "grid_memberships"]


def _triangle(x: np.ndarray, a: float, b: float, c: float) -> np.ndarray:
    y = np.zeros(x.shape)
    if a != b:
        y = np.where((a < x) & (x < b), (x - a) / float(b - a), y)
    if b != c:
        y = np.where((b < x) & (x < c), (c - x) / float(c - b), y)
    return np.where(x == b, 1.0, y)


def _trapezoid(x: np.ndarray, a: float, b: float, c: float, d: float) -> np.ndarray:
    y = np.ones(x.shape)
    y = np.where(x <= b, _triangle(x, a, b, b), y)
    y = np.where(x >= c, _triangle(x, c, c, d), y)
    return np.where((x < a) | (x > d), 0.0, y)


def _sig(x: np.ndarray, a: float, c: float) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-a * (x - c)))


def _s_curve(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """MATLAB ``smf`` [a b], a < b: 0, 2((x-a)/(b-a))^2, 1-2((x-b)/(b-a))^2, 1."""
    mid = (a + b) / 2.0
    w = b - a
    y = np.where(x <= a, 0.0, np.where(x >= b, 1.0, 0.0))
    y = np.where((a < x) & (x <= mid), 2.0 * ((x - a) / w) ** 2, y)
    return np.where((mid < x) & (x < b), 1.0 - 2.0 * ((x - b) / w) ** 2, y)


def _z_curve(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """MATLAB ``zmf`` [a b], a < b: 1, 1-2((x-a)/(b-a))^2, 2((x-b)/(b-a))^2, 0."""
    mid = (a + b) / 2.0
    w = b - a
    y = np.where(x <= a, 1.0, 0.0)
    y = np.where((a < x) & (x <= mid), 1.0 - 2.0 * ((x - a) / w) ** 2, y)
    return np.where((mid < x) & (x < b), 2.0 * ((x - b) / w) ** 2, y)


def _lin_s(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """MATLAB ``linsmf`` [a b]: 0 below a, linear to 1 at b; a == b: a step (1 from a on)."""
    if a == b:
        return np.where(x >= a, 1.0, 0.0)
    return np.clip((x - a) / (b - a), 0.0, 1.0)


def _lin_z(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """MATLAB ``linzmf`` [a b]: 1 below a, linear to 0 at b; a == b: a step (0 from a on)."""
    if a == b:
        return np.where(x < a, 1.0, 0.0)
    return np.clip((b - x) / (b - a), 0.0, 1.0)


def _gauss(x: np.ndarray, mean: float, sigma: float) -> np.ndarray:
    return np.exp(-((x - mean) ** 2.0) / (2 * sigma**2.0))


def membership(fuzzy_set: FuzzySet, x) -> np.ndarray:
    """Degree of membership of ``x`` (array, the variable's unit) in ``fuzzy_set``, in [0, 1]."""
    x = np.asarray(x, dtype=np.float64)
    with np.errstate(over="ignore", under="ignore"):
        return _membership(fuzzy_set.shape, fuzzy_set.params, x)


def _membership(shape: str, p: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    if shape == "triangle":
        return _triangle(x, *p)
    if shape == "trapezoid":
        return _trapezoid(x, *p)
    if shape == "gaussian":
        return _gauss(x, *p)
    if shape == "gbell":
        a, b, c = p
        return 1.0 / (1.0 + np.abs((x - c) / a) ** (2 * b))
    if shape == "singleton":
        return np.where(x == p[0], 1.0, 0.0)
    if shape == "gauss2":  # MATLAB gauss2mf: left gaussian up to mean1, right one from mean2
        m1, s1, m2, s2 = p
        left = np.where(x <= m1, _gauss(x, m1, s1), 1.0)
        right = np.where(x >= m2, _gauss(x, m2, s2), 1.0)
        return left * right
    if shape == "sigmoid":
        return _sig(x, *p)
    if shape == "dsigmoid":  # MATLAB dsigmf: |f1 - f2|
        return np.abs(_sig(x, p[0], p[1]) - _sig(x, p[2], p[3]))
    if shape == "psigmoid":
        return _sig(x, p[0], p[1]) * _sig(x, p[2], p[3])
    if shape == "pi":  # MATLAB pimf = smf(x, [a b]) .* zmf(x, [c d])
        return _s_curve(x, p[0], p[1]) * _z_curve(x, p[2], p[3])
    if shape == "s":
        return _s_curve(x, *p)
    if shape == "z":
        return _z_curve(x, *p)
    if shape == "lins":
        return _lin_s(x, *p)
    if shape == "linz":
        return _lin_z(x, *p)
    raise ValueError(f"unknown membership shape {shape!r}")


def output_grid(var: Variable, resolution: int) -> np.ndarray:
    """The ``resolution`` equally spaced samples of ``[var.lo, var.hi]`` (both ends included)."""
    return np.linspace(var.lo, var.hi, resolution)


def grid_memberships(var: Variable, resolution: int) -> np.ndarray:
    """Membership of every set of ``var`` on its output grid: float64 ``(n_sets, resolution)``.

    Singletons sit on the nearest sample (lower one on a tie).
    """
    grid = output_grid(var, resolution)
    table = np.zeros((len(var.sets), resolution))
    step = (var.hi - var.lo) / (resolution - 1)
    for k, fs in enumerate(var.sets):
        if fs.shape == "singleton":
            pos = (fs.params[0] - var.lo) / step
            index = int(np.clip(np.ceil(pos - 0.5), 0, resolution - 1))
            table[k, index] = 1.0
        else:
            table[k] = membership(fs, grid)
    return table
