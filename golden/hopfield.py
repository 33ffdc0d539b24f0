# SPDX-License-Identifier: MIT
"""Hopfield decision network: weights (equation 6), recall, repaint decision.

Two forms that must agree on every decision:

- :func:`recall_float` -- a deliberately naive textbook model: float64 weights,
  explicit loops, one vector at a time.
- :func:`recall_batch_raw` -- the bit-accurate integer model of the RTL core,
  vectorised over a batch of ternary vectors (numpy int64, no float).
  :func:`recall` is its one-vector front end.

Rules (documented in ``docs/hopfield.md``):

- weights ``W = sum_m V_m V_m^T - M*I`` (M memories), so ``diag(W) = 0``; threshold 0;
- neuron update ``s_i <- +1 if net_i > 0, -1 if net_i < 0, s_i (unchanged) if net_i == 0``
  with ``net_i = sum_j W_ij s_j`` (Negnevitsky's sign rule; a 0 = erased input
  stays 0 only while its net input is 0);
- ``mode="sync"``: one iteration updates all neurons from the previous state;
  ``mode="async"``: one iteration is a sweep over neurons 0, 1, ..., N-1, each
  seeing the neurons already updated in that sweep;
- iterations are counted until (and including) the first iteration that changes
  nothing: a fundamental memory takes 1 iteration, a vector one step away takes 2;
- if ``spec.max_iterations`` iterations all changed the state, the recall is
  "not converged" (``converged=False``), the state is the one after the last
  iteration, and no block is repainted;
- decision: position i is repainted when converged and ``state_i != input_i``,
  with colour ``white`` for +1 and ``black`` for -1.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from octofuzz.golden.hopfield_spec import HopfieldSpec

__all__ = [
    "MODES",
    "TERNARY_CODE",
    "HopfieldBatch",
    "HopfieldResult",
    "all_ternary_vectors",
    "decode_ternary_codes",
    "encode_ternary",
    "hopfield_weights",
    "hopfield_weights_float",
    "recall",
    "recall_batch_raw",
    "recall_float",
    "recognised_memory",
    "repaint_decision",
    "validate_vector",
]

MODES = ("sync", "async")
#: 2-bit ternary code of a neuron value (two's complement): 0 -> 00, +1 -> 01, -1 -> 11.
#: The fourth code 10 is invalid; the core reads it as 0 (erased) and flags the input.
TERNARY_CODE = {0: 0b00, 1: 0b01, -1: 0b11}
_CODE_VALUE = np.array([0, 1, 0, -1], dtype=np.int64)  # indexed by code; code 2 invalid -> 0


@dataclass(frozen=True)
class HopfieldResult:
    """One recall: final ``state`` (tuple of -1/0/+1), ``iterations`` run,
    ``converged`` flag, and ``repaint`` = [(index, "white"|"black"), ...]."""

    state: tuple[int, ...]
    iterations: int
    converged: bool
    repaint: list[tuple[int, str]]


@dataclass(frozen=True)
class HopfieldBatch:
    """Batch recall, one row per input vector (what the RTL core outputs).

    ``state_raw`` int64 (n, N) in {-1, 0, 1}; ``iterations`` int64 (n,);
    ``converged`` bool (n,); ``repaint_mask`` bool (n, N) = positions to paint;
    ``white_mask`` bool (n, N) = paint white (only where ``repaint_mask``).
    """

    state_raw: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    repaint_mask: np.ndarray
    white_mask: np.ndarray


def hopfield_weights(spec: HopfieldSpec) -> np.ndarray:
    """Integer weights by equation 6: ``W = sum_m V_m V_m^T - M*I``, int64 (N, N)."""
    v = np.array(spec.memories, dtype=np.int64)  # (M, N)
    return v.T @ v - len(spec.memories) * np.eye(spec.neurons, dtype=np.int64)


def hopfield_weights_float(spec: HopfieldSpec) -> np.ndarray:
    """Float64 weights by equation 6, summed memory by memory as the paper writes it."""
    n = spec.neurons
    w = np.zeros((n, n))
    for memory in spec.memories:
        v = np.array(memory, dtype=float).reshape(n, 1)
        w += v @ v.T
    return w - len(spec.memories) * np.identity(n)


def validate_vector(spec: HopfieldSpec, vector: Sequence[int]) -> tuple[int, ...]:
    """The vector as a tuple of ints in {-1, 0, 1}; ValueError names the problem."""
    values = tuple(vector)
    if len(values) != spec.neurons:
        raise ValueError(
            f"vector has {len(values)} values, network {spec.name!r} has {spec.neurons} neurons"
        )
    for i, v in enumerate(values):
        if isinstance(v, bool) or v not in (-1, 0, 1):
            raise ValueError(f"vector[{i}] = {v!r}: must be -1, 0 or 1")
    return tuple(int(v) for v in values)


def _check_mode(mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}: must be one of {', '.join(MODES)}")


def repaint_decision(
    vector: Sequence[int], state: Sequence[int], converged: bool
) -> list[tuple[int, str]]:
    """Blocks to repaint: positions where a converged state differs from the input."""
    if not converged:
        return []
    return [
        (i, "white" if s == 1 else "black")
        for i, (x, s) in enumerate(zip(vector, state, strict=True))
        if s != x
    ]


def recall_float(
    spec: HopfieldSpec, vector: Sequence[int], *, mode: str = "sync"
) -> HopfieldResult:
    """Naive float reference: explicit loops over neurons, float64 weights."""
    _check_mode(mode)
    x = validate_vector(spec, vector)
    w = hopfield_weights_float(spec)
    n = spec.neurons
    state = [float(v) for v in x]
    converged = False
    iterations = 0
    while iterations < spec.max_iterations:
        iterations += 1
        previous = list(state)
        for i in range(n):
            # sync: every neuron reads the previous state; async: the current one
            source = previous if mode == "sync" else state
            net = sum(w[i][j] * source[j] for j in range(n))
            if net > 0:
                state[i] = 1.0
            elif net < 0:
                state[i] = -1.0
        if state == previous:
            converged = True
            break
    final = tuple(int(v) for v in state)
    return HopfieldResult(final, iterations, converged, repaint_decision(x, final, converged))


def recall_batch_raw(
    spec: HopfieldSpec, vectors_raw: np.ndarray, *, mode: str = "sync"
) -> HopfieldBatch:
    """Bit-accurate integer recall of a batch ``vectors_raw`` (n, N) with values -1/0/1."""
    _check_mode(mode)
    x = np.asarray(vectors_raw, dtype=np.int64)
    if x.ndim != 2 or x.shape[1] != spec.neurons:
        raise ValueError(f"vectors_raw must have shape (n, {spec.neurons}), got {x.shape}")
    if not np.isin(x, (-1, 0, 1)).all():
        raise ValueError("vectors_raw values must be -1, 0 or 1")
    w = hopfield_weights(spec)
    state = x.copy()
    n_rows = x.shape[0]
    iterations = np.zeros(n_rows, dtype=np.int64)
    converged = np.zeros(n_rows, dtype=bool)
    active = np.ones(n_rows, dtype=bool)
    for _ in range(spec.max_iterations):
        if not active.any():
            break
        rows = np.flatnonzero(active)
        s = state[rows]
        previous = s.copy()
        if mode == "sync":
            net = s @ w.T
            s = np.where(net > 0, 1, np.where(net < 0, -1, s))
        else:
            for i in range(spec.neurons):
                net_i = s @ w[i]
                s[:, i] = np.where(net_i > 0, 1, np.where(net_i < 0, -1, s[:, i]))
        state[rows] = s
        iterations[rows] += 1
        stable = (s == previous).all(axis=1)
        converged[rows[stable]] = True
        active[rows[stable]] = False
    repaint = (state != x) & converged[:, None]
    white = repaint & (state == 1)
    return HopfieldBatch(state, iterations, converged, repaint, white)


def recall(spec: HopfieldSpec, vector: Sequence[int], *, mode: str = "sync") -> HopfieldResult:
    """Recall one ternary vector (-1 black, 0 erased/grey, +1 white) with the integer model."""
    x = validate_vector(spec, vector)
    batch = recall_batch_raw(spec, np.array([x], dtype=np.int64), mode=mode)
    state = tuple(int(v) for v in batch.state_raw[0])
    converged = bool(batch.converged[0])
    return HopfieldResult(
        state, int(batch.iterations[0]), converged, repaint_decision(x, state, converged)
    )


def recognised_memory(spec: HopfieldSpec, state: Sequence[int]) -> int | None:
    """Index of the fundamental memory equal to ``state``, or None (spurious or partial)."""
    values = tuple(int(v) for v in state)
    return spec.memories.index(values) if values in spec.memories else None


def all_ternary_vectors(n: int) -> np.ndarray:
    """Every vector of n values in {-1, 0, 1}, int64 (3**n, n); row k = base-3 digits of k
    (digit 0 -> -1, 1 -> 0, 2 -> +1), most significant digit first."""
    k = np.arange(3**n, dtype=np.int64)
    digits = (k[:, None] // (3 ** np.arange(n - 1, -1, -1, dtype=np.int64))) % 3
    return digits - 1


def encode_ternary(vectors_raw: np.ndarray) -> np.ndarray:
    """Pack rows of -1/0/1 into integers, 2 bits per neuron, neuron i at bits [2i+1:2i]."""
    x = np.asarray(vectors_raw, dtype=np.int64)
    codes = x & 0b11  # two's complement: 0 -> 00, 1 -> 01, -1 -> 11
    packed = np.zeros(x.shape[0], dtype=object)
    for i in range(x.shape[1]):
        packed = packed + (codes[:, i].astype(object) << (2 * i))
    return packed


def decode_ternary_codes(packed: Sequence[int], n: int) -> tuple[np.ndarray, np.ndarray]:
    """Unpack 2-bit codes: values int64 (len, n) and ``invalid`` bool (len,) for code 10
    anywhere (an invalid code is read as 0, as the core does)."""
    codes = np.array(
        [[(int(p) >> (2 * i)) & 0b11 for i in range(n)] for p in packed], dtype=np.int64
    )
    codes = codes.reshape(-1, n)
    return _CODE_VALUE[codes], (codes == 0b10).any(axis=1)
