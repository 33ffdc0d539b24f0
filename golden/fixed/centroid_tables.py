# SPDX-License-Identifier: MIT
"""Fast, bit-identical evaluation of the centroid sums (steps C7'..C10 of docs/fixed-point.md).

``num = Σ_k agg_k * y_k`` and ``den = Σ_k agg_k`` with ``agg_k = max_s imp(W_s, T[k, s])``
depend on the set strengths ``W`` only. Samples are grouped by which sets are non-zero
there; a group touching one or two sets is replaced by a precomputed table indexed by
those sets' strengths (integer sums are exact, so regrouping never changes a bit).
Groups touching three or more sets are evaluated sample by sample.
"""

from __future__ import annotations

import numpy as np

from octofuzz.golden.fixed.rounding import shift_right_round

__all__ = ["implication", "CentroidSums"]

#: Largest 2-D table (entries); bigger groups are evaluated sample by sample.
_MAX_TABLE = 1 << 21


def implication(w: np.ndarray, t, method: str, frac_bits: int, mode: str) -> np.ndarray:
    """Steps C7'/C7'': ``min(w, t)`` or ``round(w * t / 2**G)`` (uQ1.G)."""
    if method == "min":
        return np.minimum(w, t)
    return shift_right_round(w * t, frac_bits, mode)


class CentroidSums:
    """Numerator/denominator of one output's discretised centroid, from its set strengths."""

    def __init__(
        self,
        table: np.ndarray,
        sample_raw: np.ndarray,
        *,
        one: int,
        method: str,
        frac_bits: int,
        mode: str,
    ):
        self._imp = lambda w, t: implication(w, t, method, frac_bits, mode)
        self._one = one
        groups: dict[tuple[int, ...], list[int]] = {}
        for k in range(table.shape[0]):
            support = tuple(int(s) for s in np.flatnonzero(table[k] > 0))
            if support:
                groups.setdefault(support, []).append(k)
        self._tables: list[tuple[tuple[int, ...], np.ndarray, np.ndarray]] = []
        self._direct: list[int] = []
        levels = np.arange(one + 1, dtype=np.int64)
        for support, ks in groups.items():
            t = table[ks][:, list(support)]  # (|K|, len(support))
            y = sample_raw[ks]
            if len(support) == 1 and (one + 1) * len(ks) <= _MAX_TABLE * 8:
                v = self._imp(levels[:, None], t[None, :, 0])  # (one+1, |K|)
                self._tables.append((support, v @ y, v.sum(axis=1)))
            elif len(support) == 2 and (one + 1) ** 2 <= _MAX_TABLE:
                num = np.empty((one + 1, one + 1), dtype=np.int64)
                den = np.empty((one + 1, one + 1), dtype=np.int64)
                v2 = self._imp(levels[:, None], t[None, :, 1])  # (one+1 [w2], |K|)
                for w1 in range(one + 1):
                    v1 = self._imp(np.int64(w1), t[:, 0])  # (|K|,)
                    agg = np.maximum(v1[None, :], v2)
                    num[w1] = agg @ y
                    den[w1] = agg.sum(axis=1)
                self._tables.append((support, num.ravel(), den.ravel()))
            else:
                self._direct.extend(ks)
        self._direct.sort()
        self._table = table
        self._sample_raw = sample_raw

    def sums(self, strengths_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(num, den)`` int64 ``(n,)`` for set strengths ``W`` int64 ``(n_sets, n)``."""
        n = strengths_t.shape[1]
        num = np.zeros(n, dtype=np.int64)
        den = np.zeros(n, dtype=np.int64)
        for support, tnum, tden in self._tables:
            if len(support) == 1:
                idx = strengths_t[support[0]]
            else:
                idx = strengths_t[support[0]] * (self._one + 1)
                idx += strengths_t[support[1]]
            num += tnum[idx]
            den += tden[idx]
        for k in self._direct:
            agg = self._imp(strengths_t, self._table[k][:, None]).max(axis=0)
            num += agg * self._sample_raw[k]
            den += agg
        return num, den
