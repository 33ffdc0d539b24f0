# SPDX-License-Identifier: MIT
"""octofuzz.sim.harness: batched Verilator C++ streaming on the toy adder, exhaustive 2 x 8 bits."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.golden.vectors.layout import Field, WordLayout
from octofuzz.hw.emit import emit_sv
from octofuzz.sim.harness import build_stream_harness, run_stream_harness
from octofuzz.sim.toy_adder import StreamAdder

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("cosim-toy")]

IN = WordLayout((Field("a", 8), Field("b", 8)))
OUT = WordLayout((Field("s", 9),))


def test_layout_pack_unpack_round_trip():
    lay = WordLayout((Field("x", 12, True), Field("y", 60), Field("z", 5, True)))
    rng = np.random.default_rng(0)
    cols = {
        "x": rng.integers(-2048, 2048, 100),
        "y": rng.integers(0, 1 << 60, 100),
        "z": rng.integers(-16, 16, 100),
    }
    back = lay.unpack_records(lay.pack_records(cols))
    for name in cols:
        np.testing.assert_array_equal(back[name], cols[name])
    # first field in the low bits, by hand: x=1 (bit 0), y=1 (bit 12)
    rec = lay.pack_records({"x": np.array([1]), "y": np.array([1]), "z": np.array([0])})
    assert rec.shape == (1, 10) and rec[0, 0] == 1 and rec[0, 1] == 0x10


def _all_pairs():
    a, b = np.meshgrid(np.arange(256), np.arange(256), indexing="ij")
    return a.ravel(), b.ravel()


def _chunks(a, b, size=4096, offset=0):
    for k in range(0, len(a), size):
        sa, sb = a[k : k + size], b[k : k + size]
        yield IN.pack_records({"a": sa, "b": sb}), OUT.pack_records({"s": sa + sb + offset})


@pytest.mark.parametrize("plant", [0, 1])
def test_exhaustive_toy_adder(tmp_path, plant):
    """Every pair; ``plant=1`` expects a + b + 1 (one LSB off): every word must mismatch."""
    sv = emit_sv(StreamAdder(width=8), name="toy_adder", out_dir=tmp_path)
    exe = build_stream_harness(
        name="toy-adder-harness", sources=[sv], toplevel="toy_adder", in_bytes=2, out_bytes=2
    )
    a, b = _all_pairs()
    chunks = _chunks(a, b, offset=plant)
    result = run_stream_harness(exe, chunks, idle_pct=20, backpressure_pct=30, seed=5)
    assert result.records == 65536
    if plant == 0:
        assert result.mismatches == 0 and result.reported == []
    else:
        assert result.mismatches == 65536
        first = result.reported[0]
        # vector 0 is a = b = 0 (a varies slowest): the RTL says 0
        assert (
            first.index == 0
            and OUT.unpack_records(np.frombuffer(first.actual, np.uint8))["s"][0] == 0
        )
        assert len(result.reported) == 10
