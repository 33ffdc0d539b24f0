# SPDX-License-Identifier: MIT
"""octofuzz.sim.fuzzy_vectors: the directed, random and exhaustive input sets (checked by hand)."""

from __future__ import annotations

import numpy as np

from octofuzz.golden.qformat import QFormat
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_vectors import (
    critical_values_raw,
    exhaustive_chunks,
    exhaustive_count,
    exhaustive_raw,
    exhaustive_shard,
    random_raw,
    table4_raw,
)

Q8 = QFormat.parse("sQ5.2")  # LSB 0.25 deg, words -128..127


def test_table4_point_rounded_half_up_by_hand():
    spec = load_spec("paper")
    # -3.2 * 4 = -12.8 -> -13 ; 1.7 * 4 = 6.8 -> 7
    assert table4_raw(spec, [Q8, Q8]).tolist() == [[-13, 7]]
    q12 = QFormat.parse("sQ5.6")  # -204.8 -> -205 ; 108.8 -> 109
    assert table4_raw(spec, [q12, q12]).tolist() == [[-205, 109]]


def test_critical_values_cover_set_parameters_range_ends_and_beyond():
    spec = load_spec("paper")
    x = critical_values_raw(spec, [Q8, Q8])
    first = set(x[:, 0].tolist())
    # paper sets: feet/peaks at 0, +-5, +-10, +-15, +-20, +-25, +-30 deg = 4 LSB per deg
    for deg in (0, 5, 10, 15, 20, 25, 30):
        for w in (4 * deg, -4 * deg):
            assert {w - 1, w, w + 1} <= first | {128, -129}
    assert {-128, 127, 121, -121} <= first  # format extremes, one LSB beyond +-30 deg
    assert len(x) == len(first) ** 2  # cross product of the two inputs


def test_random_words_span_the_whole_format_reproducibly():
    a = random_raw([Q8, Q8], 20000, seed=3)
    b = random_raw([Q8, Q8], 20000, seed=3)
    assert (a == b).all() and a.min() == -128 and a.max() == 127


def test_exhaustive_enumeration_is_complete_and_ordered():
    assert exhaustive_count([Q8, Q8]) == 65536
    x = exhaustive_raw([Q8, Q8])
    assert x.shape == (65536, 2)
    assert x[0].tolist() == [-128, -128] and x[1].tolist() == [-128, -127]
    assert x[256].tolist() == [-127, -128] and x[-1].tolist() == [127, 127]
    assert len(np.unique(x[:, 0] * 256 + x[:, 1])) == 65536
    chunks = list(exhaustive_chunks([Q8, Q8], chunk=1000))
    assert sum(len(c) for c in chunks) == 65536
    shards = [list(exhaustive_shard([Q8, Q8], shard=k, shards=3, chunk=1000)) for k in range(3)]
    rows = sorted((start, c) for s in shards for start, c in s)
    np.testing.assert_array_equal(np.concatenate([c for _, c in rows]), x)
    assert [start for start, _ in rows] == list(range(0, 65536, 1000))
