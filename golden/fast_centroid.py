# SPDX-License-Identifier: MIT
"""Centroid of an aggregated output set without sampling it per row.

With ``min`` implication the implied set of a rule is ``min(w, mu_s(g))``. The
centroid needs only two linear functionals of the aggregated samples ``y(g)``
(area and moment, :func:`octofuzz.golden.defuzz.centroid_weights`), and a weighted sum of
a clipped fixed curve, ``C_f(L) = sum_g w_g * min(L, f_g)``, is a prefix sum:
sort ``f`` once, then ``C_f(L) = sum_{f_g < L} w_g f_g + L * sum_{f_g >= L} w_g``
with the split found by ``searchsorted``. So a row costs ``O(terms * log G)``
instead of ``O(rules * G)``.

- ``sum`` aggregation: ``y = sum_r min(w_r, mu_s(r))``, one clipped sum per rule.
- ``max`` aggregation: ``y = max_s min(L_s, mu_s)`` with ``L_s`` the strongest
  rule concluding set ``s``. The max-min inclusion-exclusion identity
  ``max_s x_s = sum_{T nonempty} (-1)^(|T|+1) min_{s in T} x_s`` with
  ``min_{s in T} min(L_s, mu_s) = min(L_T, f_T)``, ``f_T = min_{s in T} mu_s``
  (a fixed curve), turns it into clipped sums again; only the subsets whose
  sets overlap on the grid contribute (13 for seven sets overlapping in pairs).
- ``prod`` implication with ``sum`` aggregation is linear: ``sum_r w_r * A_s(r)``.

:mod:`octofuzz.golden.reference` keeps the plain dense evaluation beside this one and
the tests hold the two equal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ClippedSum", "OutputPlan", "plan_output", "MAX_TERMS"]

#: More inclusion-exclusion terms than this (heavily overlapping sets): use the dense path.
MAX_TERMS = 256


@dataclass(frozen=True)
class ClippedSum:
    """``L -> (sum_g a_g min(L, f_g), sum_g c_g min(L, f_g))`` for a fixed curve ``f >= 0``."""

    f_sorted: np.ndarray  # nonzero samples of f, ascending
    below_a: np.ndarray  # below_a[k] = sum_{i<k} a_i f_i (sorted order), length m+1
    below_c: np.ndarray
    above_a: np.ndarray  # above_a[k] = sum_{i>=k} a_i, length m+1
    above_c: np.ndarray

    @classmethod
    def of(cls, f: np.ndarray, area_w: np.ndarray, moment_w: np.ndarray) -> ClippedSum:
        keep = f > 0.0
        order = np.argsort(f[keep], kind="stable")
        fs = f[keep][order]
        a = area_w[keep][order]
        c = moment_w[keep][order]
        zero = np.zeros(1)
        below_a = np.concatenate([zero, np.cumsum(a * fs)])
        below_c = np.concatenate([zero, np.cumsum(c * fs)])
        above_a = np.concatenate([np.cumsum(a[::-1])[::-1], zero])
        above_c = np.concatenate([np.cumsum(c[::-1])[::-1], zero])
        return cls(fs, below_a, below_c, above_a, above_c)

    def __call__(self, level: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = np.searchsorted(self.f_sorted, level, side="left")
        area = self.below_a[k] + level * self.above_a[k]
        moment = self.below_c[k] + level * self.above_c[k]
        return area, moment


@dataclass(frozen=True)
class OutputPlan:
    """Precomputed clipped sums of one output: ``terms`` = (sign, set indices, ClippedSum)."""

    terms: tuple[tuple[float, tuple[int, ...], ClippedSum], ...]
    per_set: tuple[ClippedSum, ...]  # one per set (sum aggregation, min implication)
    set_area: np.ndarray  # area of each full set (prod implication, sum aggregation)
    set_moment: np.ndarray
    live: np.ndarray  # bool (n_sets,): the set is nonzero somewhere on the grid
    max_min_ok: bool  # False: too many overlapping subsets, use the dense path for max/min

    def centroid_max_min(self, levels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Area and moment of ``max_s min(levels[s], mu_s)``; ``levels`` is ``(n_sets, n)``."""
        n = levels.shape[1]
        area = np.zeros(n)
        moment = np.zeros(n)
        for sign, members, clipped in self.terms:
            if len(members) == 1:
                level = levels[members[0]]
            elif len(members) == 2:
                level = np.minimum(levels[members[0]], levels[members[1]])
            else:
                level = np.min(levels[list(members)], axis=0)
            a, m = clipped(level)
            if sign > 0:
                area += a
                moment += m
            else:
                area -= a
                moment -= m
        return area, moment


def plan_output(table: np.ndarray, area_w: np.ndarray, moment_w: np.ndarray) -> OutputPlan:
    """Plan for one output from its grid memberships ``table`` ``(n_sets, G)``.

    If more than :data:`MAX_TERMS` subsets overlap, ``max_min_ok`` is False and the
    caller uses the dense path for max aggregation.
    """
    n_sets = table.shape[0]
    live = np.any(table > 0.0, axis=1)
    per_set = tuple(ClippedSum.of(table[s], area_w, moment_w) for s in range(n_sets))
    terms: list[tuple[float, tuple[int, ...], ClippedSum]] = []
    stack: list[tuple[tuple[int, ...], np.ndarray]] = [
        ((s,), table[s]) for s in reversed(range(n_sets)) if live[s]
    ]
    overflow = False
    while stack:
        members, curve = stack.pop()
        if len(terms) >= MAX_TERMS:
            overflow = True
            break
        sign = 1.0 if len(members) % 2 == 1 else -1.0
        terms.append((sign, members, ClippedSum.of(curve, area_w, moment_w)))
        for s in range(members[-1] + 1, n_sets):
            if live[s]:
                joint = np.minimum(curve, table[s])
                if np.any(joint > 0.0):
                    stack.append(((*members, s), joint))
    return OutputPlan(
        terms=() if overflow else tuple(terms),
        per_set=per_set,
        set_area=table @ area_w,
        set_moment=table @ moment_w,
        live=live,
        max_min_ok=not overflow,
    )
