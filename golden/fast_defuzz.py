# SPDX-License-Identifier: MIT
"""The fast path's aggregated set: evaluated only where a defuzzifier needs it.

:class:`ChunkAggregate` holds one output's aggregate over a chunk of rows as per-set levels
(``max`` aggregation: the strongest rule per set; ``sum`` with ``prod`` implication: the sum
of the strengths per set) or per-rule strengths (``sum`` with ``min``), and evaluates it

- :meth:`~ChunkAggregate.exact` at given (row, sample) pairs, **bit for bit** the value the
  dense path (:func:`octofuzz.golden.reference.aggregate_dense`) computes there: ``max``
  aggregation is order-free and ``impl(max_r w_r, t) == max_r impl(w_r, t)`` holds in
  float64 too (``min`` is exact, rounding of ``w * t`` is monotone in ``w``); ``sum`` folds
  the rules in the dense path's order;
- :meth:`~ChunkAggregate.approx_at` the same, per set instead of per rule for ``sum`` with
  ``prod`` (within a few ulp);
- :meth:`~ChunkAggregate.upper` as an upper bound on each block of :data:`BLOCK` samples
  (``impl`` of the level with the set's maximum over the block, aggregated);
- :meth:`~ChunkAggregate.full` on the whole grid, set by set rather than rule by rule.

:func:`maximisers` finds every sample where the aggregate of a row reaches its maximum
(what ``mom`` / ``som`` / ``lom`` use) without sampling the row everywhere: only the blocks
whose bound reaches a lower bound of the maximum are evaluated, with a relative margin
:data:`SLACK` far above the rounding of the bounds (a few ulp per term). The maximisers
are then the dense path's in every row, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["BLOCK", "GROUP", "SLACK", "BlockPlan", "plan_blocks", "ChunkAggregate", "maximisers"]

#: Samples per block of the upper bounds.
BLOCK = 16
#: Blocks per coarse block (the first level of the bounds).
GROUP = 4
#: Relative margin between the maximum found and the bound of any block left out.
SLACK = 1e-9


@dataclass(frozen=True)
class BlockPlan:
    """Per output: ``table`` padded with zeros to whole blocks, and each set's block maxima."""

    padded: np.ndarray  # (n_sets, n_blocks * BLOCK)
    block_max: np.ndarray  # (n_sets, n_blocks)
    padded_t: np.ndarray  # (n_blocks * BLOCK, n_sets): a sample's memberships contiguous
    blocks_t: np.ndarray  # (n_blocks, BLOCK, n_sets): the same, block by block
    coarse_max: np.ndarray  # (n_sets, n_coarse): maxima over GROUP blocks
    groups_t: np.ndarray  # (n_coarse, GROUP, n_sets): block maxima, coarse block by coarse block


def plan_blocks(table: np.ndarray) -> BlockPlan:
    n_sets, g = table.shape
    n_coarse = -(-g // (BLOCK * GROUP))
    n_blocks = n_coarse * GROUP
    padded = np.zeros((n_sets, n_blocks * BLOCK))
    padded[:, :g] = table
    padded_t = np.ascontiguousarray(padded.T)
    block_max = padded.reshape(n_sets, n_blocks, BLOCK).max(axis=2)
    return BlockPlan(
        padded,
        block_max,
        padded_t,
        padded_t.reshape(n_blocks, BLOCK, n_sets),
        block_max.reshape(n_sets, n_coarse, GROUP).max(axis=2),
        np.ascontiguousarray(block_max.T).reshape(n_coarse, GROUP, n_sets),
    )


class ChunkAggregate:
    """Output ``j``'s aggregate over ``n`` rows; see the module docstring."""

    def __init__(
        self,
        strengths_t: np.ndarray,
        rules: np.ndarray,
        sets: np.ndarray,
        table: np.ndarray,
        implication: str,
        aggregation: str,
    ):
        self.n = strengths_t.shape[1]
        self.table = table
        self.impl_min = implication == "min"
        self.sum = aggregation == "sum"
        self.rules_w = strengths_t[rules]  # (R, n)
        self.rules_w_t = np.ascontiguousarray(self.rules_w.T)  # (n, R)
        self.sets = sets
        n_sets = table.shape[0]
        self.levels = None
        if not self.sum or not self.impl_min:
            levels = np.zeros((n_sets, self.n))
            reduce = np.add if self.sum else np.maximum
            for k, s in enumerate(sets):
                reduce(levels[s], self.rules_w[k], out=levels[s])
            self.levels = levels
            self.levels_t = np.ascontiguousarray(levels.T)  # (n, n_sets)
        self.live = [s for s in range(n_sets) if levels_any(self.levels, s)]

    def _impl(self, w, t):
        return np.minimum(w, t) if self.impl_min else w * t

    def upper(self, block_max: np.ndarray) -> np.ndarray:
        """``(n, n_blocks)``: at least the aggregate's value anywhere in the block (to
        rounding)."""
        ub = np.zeros((self.n, block_max.shape[1]))
        if self.sum and not self.impl_min:  # not a matrix product: BLAS threads cost more here
            for s in self.live:
                ub += self.levels[s][:, None] * block_max[s]
            return ub
        if self.sum:
            for k, s in enumerate(self.sets):
                ub += np.minimum(self.rules_w[k][:, None], block_max[s])
            return ub
        for s in self.live:
            np.maximum(ub, self._impl(self.levels[s][:, None], block_max[s]), out=ub)
        return ub

    @property
    def approx_is_exact(self) -> bool:
        return not (self.sum and not self.impl_min)

    def approx_blocks(self, plan: BlockPlan, rows: np.ndarray, blocks: np.ndarray) -> np.ndarray:
        """``(m, BLOCK)``: the samples of block ``blocks[k]`` of row ``rows[k]``; exact, except
        ``sum`` with ``prod`` (per set, not per rule: within a few ulp)."""
        return self._evaluate(plan.blocks_t[blocks], rows)

    def block_bounds(self, plan: BlockPlan, rows: np.ndarray, coarse: np.ndarray) -> np.ndarray:
        """``(m, GROUP)``: :meth:`upper` of the blocks of coarse block ``coarse[k]``, row
        ``rows[k]`` (the aggregate's formula applied to the sets' block maxima)."""
        return self._evaluate(plan.groups_t[coarse], rows)

    def _evaluate(self, tables: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The aggregate's formula on ``tables`` ``(m, k, n_sets)``, row ``rows[i]`` for
        ``tables[i]``."""
        if self.sum and not self.impl_min:
            return np.einsum("ms,mks->mk", self.levels_t[rows], tables)
        if not self.sum:
            return self._impl(self.levels_t[rows][:, None, :], tables).max(axis=2, initial=0.0)
        w = self.rules_w[:, rows][:, :, None]  # (R, m, 1)
        acc = np.zeros(tables.shape[:2])
        for k, s in enumerate(self.sets):  # the dense path's rule order
            acc = acc + self._impl(w[k], tables[:, :, s])
        return acc

    def exact(self, plan: BlockPlan, rows: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """The dense path's aggregate at the (row, sample) pairs (1-D), bit for bit."""
        if not self.sum:  # max is exact in any order; levels 0 give 0
            return self._impl(self.levels_t[rows], plan.padded_t[idx]).max(axis=1, initial=0.0)
        terms = self._impl(self.rules_w_t[rows], plan.padded_t[idx][:, self.sets])
        acc = np.zeros(len(rows))
        for k in range(terms.shape[1]):  # the dense path's rule order
            acc = acc + terms[:, k]
        return acc

    def full(self, rows: np.ndarray | None = None, *, exact: bool = False) -> np.ndarray:
        """``(n_rows, G)`` on the whole grid (all rows, or ``rows``): bit for bit the dense
        path's, except ``sum`` with ``prod`` unless ``exact`` (a matrix product over the sets
        instead of the rules one by one: within a few ulp)."""
        sel = slice(None) if rows is None else rows
        g = self.table.shape[1]
        if self.sum and not self.impl_min and not exact:
            return self.levels[:, sel].T @ self.table
        n = self.n if rows is None else len(rows)
        agg = np.zeros((n, g))
        if self.sum:
            for k, s in enumerate(self.sets):
                agg = agg + self._impl(self.rules_w[k][sel][:, None], self.table[s])
            return agg
        for s in self.live:
            np.maximum(agg, self._impl(self.levels[s][sel][:, None], self.table[s]), out=agg)
        return agg


def levels_any(levels: np.ndarray | None, s: int) -> bool:
    return levels is None or bool(np.any(levels[s] > 0.0))


@dataclass(frozen=True)
class Maximisers:
    """``empty`` is ``(n,)`` bool (the aggregate is 0 everywhere); ``rows`` / ``idx`` list
    every (row, sample) where a non-empty row reaches its maximum, in row-major order."""

    empty: np.ndarray
    rows: np.ndarray
    idx: np.ndarray


def _segment_max(values: np.ndarray, rows: np.ndarray, n: int) -> np.ndarray:
    """``(n,)``: the largest of ``values`` per row (``rows`` ascending; 0 where none)."""
    best = np.zeros(n)
    if rows.size:
        starts = np.flatnonzero(np.r_[True, rows[1:] != rows[:-1]])
        best[rows[starts]] = np.maximum.reduceat(values, starts)
    return best


def maximisers(agg: ChunkAggregate, plan: BlockPlan) -> Maximisers:
    """Every sample where each row's aggregate reaches its maximum (bit for bit the dense
    path's ``mu == mu.max()``).

    1. Bounds ``ub`` per coarse block (:data:`GROUP` blocks); in the one of the largest
       bound, the samples of its block of the largest bound give a lower bound ``low`` of
       the row's maximum.
    2. Candidates: every block whose bound reaches ``low`` (less :data:`SLACK`), found in
       the coarse blocks whose bound does; no sample elsewhere can reach the maximum. The
       aggregate is evaluated there (per set).
    3. Samples within :data:`SLACK` of the largest value found are evaluated exactly (the
       dense path's rule order) and those equal to the row's exact maximum kept.
    """
    n = agg.n
    ub = agg.upper(plan.coarse_max)  # (n, n_coarse)
    if ub.shape[1] == 0:
        return Maximisers(np.ones(n, dtype=bool), np.zeros(0, np.intp), np.zeros(0, np.intp))
    empty = ~(ub.max(axis=1) > 0.0)
    every = np.arange(n)
    top = np.argmax(ub, axis=1)
    first = top * GROUP + np.argmax(agg.block_bounds(plan, every, top), axis=1)
    vals0 = agg.approx_blocks(plan, every, first)
    low = vals0.max(axis=1)
    cut = low * (1.0 - SLACK)
    rows_c, coarse = np.nonzero((ub >= cut[:, None]) & ~empty[:, None])
    fine = agg.block_bounds(plan, rows_c, coarse) >= cut[rows_c][:, None]
    k_c, k_f = np.nonzero(fine)
    rows_b, blocks = rows_c[k_c], coarse[k_c] * GROUP + k_f
    again = blocks == first[rows_b]  # evaluated already
    rows_b, blocks = rows_b[~again], blocks[~again]
    vals_b = agg.approx_blocks(plan, rows_b, blocks)
    high = np.maximum(low, _segment_max(vals_b.max(axis=1, initial=0.0), rows_b, n))
    found = []
    for r, b, v in ((every, first, vals0), (rows_b, blocks, vals_b)):
        if agg.approx_is_exact:
            sel = v == high[r][:, None]
        else:
            sel = v >= (high[r] * (1.0 - SLACK))[:, None]
        sel &= ~empty[r][:, None]
        k_b, k_s = np.nonzero(sel)
        found.append((r[k_b], b[k_b] * BLOCK + k_s))
    rows = np.concatenate([f[0] for f in found])
    idx = np.concatenate([f[1] for f in found])
    if agg.approx_is_exact:
        return Maximisers(empty, rows, idx)
    ex = agg.exact(plan, rows, idx)
    best = np.zeros(n)
    np.maximum.at(best, rows, ex)
    keep = ex == best[rows]
    return Maximisers(empty, rows[keep], idx[keep])
