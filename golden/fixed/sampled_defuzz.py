# SPDX-License-Identifier: MIT
"""The centroid architecture's aggregate and defuzzifiers on its M samples, vectorised
(docs/fixed-point.md steps C6'-C8s and D1-D4; integer numpy only).

``aggregate`` builds ``agg[n, k]`` (max or sum aggregation, min or prod implication) from
the rule strengths; ``sampled_sums`` reduces it to the ``(num, den)`` pair each defuzzifier
hands to :func:`finish_sampled`. The model's literal path (``FixedModel.infer_raw_naive``)
computes the same numbers sample by sample with running registers, as the RTL does.
"""

from __future__ import annotations

import numpy as np

from octofuzz.golden.fixed.centroid_tables import implication
from octofuzz.golden.fixed.rounding import divide_round

__all__ = ["set_strengths", "aggregate", "sampled_sums", "finish_sampled"]


def set_strengths(w_t: np.ndarray, cons_o: np.ndarray, n_sets: int, aggregation: str):
    """C6' / C6s: ``W[s, n]`` = max (max aggregation) or sum (sum aggregation) of the
    strengths of the rules concluding set ``s`` (0 where none); ``w_t`` is ``(rules, n)``."""
    big_w = np.zeros((n_sets, w_t.shape[1]), dtype=np.int64)
    for r, s in enumerate(cons_o.tolist()):
        if s < 0:
            continue
        if aggregation == "max":
            np.maximum(big_w[s], w_t[r], out=big_w[s])
        else:
            big_w[s] += w_t[r]
    return big_w


def aggregate(w_t, cons_o, table, *, method: str, aggregation: str, g: int, mode: str):
    """``agg`` int64 ``(n, M)`` of one output (steps C6'-C8 / C6s-C8s).

    max: ``max_s imp(W_s, T[k, s])``; sum with prod implication: ``Σ_s round(W_s * T[k, s]
    / 2**G)`` (``W_s`` the sum of the set's rule strengths); sum with min implication:
    ``Σ_r min(w_r, T[k, c_r])`` (one term per rule: min does not distribute over the sum).
    """
    n_sets = table.shape[1]
    n = w_t.shape[1]
    agg = np.zeros((n, table.shape[0]), dtype=np.int64)
    if aggregation == "sum" and method == "min":
        for r, s in enumerate(cons_o.tolist()):
            if s >= 0:
                agg += np.minimum(w_t[r][:, None], table[None, :, s])
        return agg
    big_w = set_strengths(w_t, cons_o, n_sets, aggregation)
    for s in range(n_sets):
        if not (cons_o == s).any():
            continue
        v = implication(big_w[s][:, None], table[None, :, s], method, g, mode)
        if aggregation == "max":
            np.maximum(agg, v, out=agg)
        else:
            agg += v
    return agg


def sampled_sums(agg: np.ndarray, y: np.ndarray, defuzz: str) -> tuple[np.ndarray, np.ndarray]:
    """``(num, den)`` int64 ``(n,)`` of one output; ``den == 0`` exactly when every sample of
    the aggregate is 0 (the midpoint is taken).

    centroid: ``(Σ agg*y, Σ agg)``; bisector: ``(y[j], Σ agg)`` with ``j`` the first sample
    where ``2 * Σ_{k<=j} agg >= Σ agg``; mom: ``(Σ_{k in K} y, |K|)`` over the samples ``K``
    holding the maximum; som / lom: ``(y[min K] / y[max K], max agg)``.
    """
    if defuzz == "centroid":
        return agg @ y, agg.sum(axis=1)
    if defuzz == "bisector":
        cum = np.cumsum(agg, axis=1)
        total = cum[:, -1]
        j = np.argmax(2 * cum >= total[:, None], axis=1)
        return y[j], total
    peak = agg.max(axis=1)
    mask = agg == peak[:, None]
    if defuzz == "mom":
        count = np.where(peak > 0, mask.sum(axis=1), 0)
        return mask.astype(np.int64) @ y, count
    if defuzz == "som":
        return y[np.argmax(mask, axis=1)], peak
    if defuzz == "lom":
        return y[y.size - 1 - np.argmax(mask[:, ::-1], axis=1)], peak
    raise ValueError(f"unknown defuzzifier {defuzz!r}")


def finish_sampled(num, den, defuzz: str, divide_mode: str, lo: int, hi: int, mid: int):
    """C11-C12 / D5: divide (centroid, mom) or take ``num`` (bisector, som, lom), clamp,
    midpoint where ``den == 0``."""
    if defuzz in ("centroid", "mom"):
        q = divide_round(num, np.where(den == 0, 1, den), divide_mode)
    else:
        q = np.asarray(num, dtype=np.int64)
    return np.where(den == 0, mid, np.clip(q, lo, hi))
