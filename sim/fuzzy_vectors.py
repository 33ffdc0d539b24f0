# SPDX-License-Identifier: MIT
"""Input vectors (raw fixed-point words) for cosimulating a fuzzy controller core.

All functions return int64 arrays ``(n, n_inputs)`` of raw input words, each inside its
input's Q format (so words beyond the spec's range are included where the format has room:
they exercise the saturation flags).

- :func:`table4_raw`: the paper's Table 4 point (dtheta = -3.2 deg, dphi = 1.7 deg), for a
  spec whose first two inputs are the paper's errors.
- :func:`critical_values_raw`: per input every set parameter (feet, peaks, plateau ends),
  the range ends, zero, the format's extremes, and the words one LSB either side of each;
  the cross product over inputs (for two inputs, a few thousand pairs).
- :func:`random_raw`: uniform random words over each input's whole format.
- :func:`exhaustive_raw` / :func:`exhaustive_chunks` / :func:`exhaustive_shard`: every word
  combination, in order (input 0 slowest), in chunks so that 2 x 12 bits need not sit in
  memory, or every n-th chunk for parallel harness processes.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from fractions import Fraction

import numpy as np

from octofuzz.golden.qformat import QFormat
from octofuzz.golden.spec import FisSpec

__all__ = [
    "TABLE4_DEG",
    "table4_raw",
    "critical_values_raw",
    "random_raw",
    "exhaustive_count",
    "exhaustive_raw",
    "exhaustive_chunks",
    "exhaustive_shard",
    "exhaustive_rows",
]

#: Table 4 of the paper: (dtheta, dphi) in degrees.
TABLE4_DEG = (-3.2, 1.7)


def table4_raw(spec: FisSpec, formats: Sequence[QFormat]) -> np.ndarray:
    """Table 4's point as raw words (half-up), if the spec has at least two inputs."""
    if len(spec.inputs) < 2:
        return np.zeros((0, len(spec.inputs)), dtype=np.int64)
    x = list(TABLE4_DEG) + [0.0] * (len(spec.inputs) - 2)
    row = [fmt.raw_from_fraction(Fraction(v)) for v, fmt in zip(x, formats, strict=True)]
    return np.array([row], dtype=np.int64)


def _critical_words(var, fmt: QFormat) -> list[int]:
    reals = {Fraction(0), Fraction(var.lo), Fraction(var.hi)}
    for fuzzy_set in var.sets:
        for p in fuzzy_set.params:
            reals.add(Fraction(p))
    words = {fmt.min_raw, fmt.max_raw}
    for r in reals:
        for mode in ("truncate", "half-up"):
            w = fmt.raw_from_fraction(r, mode)
            words.update({w - 1, w, w + 1})
    return sorted(w for w in words if fmt.min_raw <= w <= fmt.max_raw)


def critical_values_raw(spec: FisSpec, formats: Sequence[QFormat]) -> np.ndarray:
    """Cross product of every input's critical words (set parameters, range ends, zero,
    format extremes, each with its +-1 LSB neighbours)."""
    per_input = [_critical_words(v, f) for v, f in zip(spec.inputs, formats, strict=True)]
    return np.array(list(itertools.product(*per_input)), dtype=np.int64)


def random_raw(formats: Sequence[QFormat], count: int, *, seed: int) -> np.ndarray:
    """``count`` uniform random words per input over the whole format (reproducible)."""
    rng = np.random.default_rng(seed)
    cols = [rng.integers(f.min_raw, f.max_raw + 1, size=count, dtype=np.int64) for f in formats]
    return np.stack(cols, axis=1) if cols else np.zeros((count, 0), dtype=np.int64)


def exhaustive_count(formats: Sequence[QFormat]) -> int:
    """Number of input combinations (2 ** total input width)."""
    return 1 << sum(f.width for f in formats)


def exhaustive_chunks(formats: Sequence[QFormat], *, chunk: int = 1 << 16) -> Iterator[np.ndarray]:
    """Every combination of input words, input 0 varying slowest, ``chunk`` rows at a time."""
    for _, x in exhaustive_shard(formats, chunk=chunk):
        yield x


def exhaustive_shard(
    formats: Sequence[QFormat], *, shard: int = 0, shards: int = 1, chunk: int = 1 << 16
) -> Iterator[tuple[int, np.ndarray]]:
    """``(start, rows)`` of the chunks numbered ``shard``, ``shard + shards``, ... of the
    exhaustive enumeration (``start`` = index of the first row in the whole enumeration)."""
    total = exhaustive_count(formats)
    for start in range(shard * chunk, total, chunk * shards):
        yield start, exhaustive_rows(formats, start, min(start + chunk, total))


def exhaustive_rows(formats: Sequence[QFormat], start: int, stop: int) -> np.ndarray:
    """Rows ``start .. stop - 1`` of the exhaustive enumeration (the flattened input index).

    Index ``n`` holds one digit per input, input 0 in the most significant bits: input ``k``'s
    digit ``d`` (``0 .. 2**width_k - 1``) is its ``d``-th raw word counted from the format's
    minimum (``min_raw + d``; for unsigned inputs, ``d`` itself)."""
    total = exhaustive_count(formats)
    if not 0 <= start <= stop <= total:
        raise ValueError(f"rows {start}:{stop} outside the input space 0:{total}")
    widths = [f.width for f in formats]
    index = np.arange(start, stop, dtype=np.int64)
    cols, shift = [], sum(widths)
    for f, w in zip(formats, widths, strict=True):
        shift -= w
        address = (index >> shift) & ((1 << w) - 1)
        # address 0 .. 2**w-1 in two's complement order -> raw from min to max
        cols.append(f.from_address(address ^ (1 << (w - 1))) if f.signed else address)
    return np.stack(cols, axis=1).reshape(len(index), len(formats))


def exhaustive_raw(formats: Sequence[QFormat]) -> np.ndarray:
    """All combinations at once (only for small configs, e.g. 2 x 8 bits = 65,536 rows)."""
    return np.concatenate(list(exhaustive_chunks(formats, chunk=1 << 20)))
