# SPDX-License-Identifier: MIT
"""Decisions per block through the Hopfield golden model (section 4, Figures 9 and 10).

Every run of three consecutive blocks (a triple) is recalled by the network
(``octofuzz.golden.hopfield.recall``). A block belongs to up to three triples; its
decision comes from one of them: the one with the fewest vague (0) entries,
ties broken in favour of the triple centred on the block, then the one ending
at it, then the one starting at it; a triple whose recall did not converge (an
inconsistent reading such as [1, 0, -1], one neighbour misread, makes the
synchronous network oscillate) gives no decision, so the first one in that order
that converged decides, if any.
The block is repainted (``paint_white`` / ``paint_black``) when that recall
converged to a state that differs from the input at the block's position,
otherwise kept. With fewer than three blocks there is no triple: every block
is kept with 0 iterations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from octofuzz.golden.hopfield import recall
from octofuzz.golden.hopfield_spec import load_hopfield_spec

__all__ = ["BlockDecision", "TripleRecall", "decide_blocks"]


@dataclass(frozen=True)
class TripleRecall:
    """Recall of blocks ``start .. start+2``."""

    start: int
    vector: tuple[int, int, int]
    state: tuple[int, ...]
    iterations: int
    converged: bool


@dataclass(frozen=True)
class BlockDecision:
    """``action`` is ``keep`` / ``paint_white`` / ``paint_black``; ``triple`` = start of the
    triple that decided (None without a triple)."""

    action: str
    iterations: int
    triple: int | None


@lru_cache(maxsize=8)
def _spec(name: str):
    return load_hopfield_spec(name)


def decide_blocks(
    classes: Sequence[int], *, spec: str = "hopfield-paper", mode: str = "sync"
) -> tuple[list[BlockDecision], list[TripleRecall]]:
    """Decisions for blocks with ternary ``classes`` (left to right) and every triple's recall."""
    hop = _spec(spec)
    n = len(classes)
    triples: list[TripleRecall] = []
    repaints: list[dict[int, str]] = []
    for s in range(n - 2):
        vec = tuple(int(c) for c in classes[s : s + 3])
        res = recall(hop, vec, mode=mode)
        triples.append(TripleRecall(s, vec, tuple(res.state), res.iterations, res.converged))
        repaints.append(dict(res.repaint))
    decisions = []
    for j in range(n):
        starts = [s for s in (j - 1, j - 2, j) if 0 <= s <= n - 3]
        if not starts:
            decisions.append(BlockDecision("keep", 0, None))
            continue
        order = sorted(starts, key=lambda s: (triples[s].vector.count(0), starts.index(s)))
        best = next((s for s in order if triples[s].converged), order[0])
        colour = repaints[best].get(j - best)
        action = "keep" if colour is None else f"paint_{colour}"
        decisions.append(BlockDecision(action, triples[best].iterations, best))
    return decisions, triples
