# SPDX-License-Identifier: MIT
"""cocotb tests: any one-stream-in / one-stream-out core against a file of expected words.

The bench is told everything through ``OCTOFUZZ_TB_CONFIG``, a JSON file written by
:func:`octofuzz.sim.fuzzy_cosim.write_tb_config` (or any caller)::

    {"vectors": "<.npz with uint8 arrays 'inputs' (n, in_bytes) and 'expected' (n, out_bytes)>",
     "out_fields": [["dW1R_raw", 16], ...],   # output payload layout, for readable mismatches
     "signed": ["dW1R_raw", ...],
     "idle": 0.3, "backpressure": 0.4, "seed": 1,
     "max_cycles_per_word": 64,
     "ii": 1, "latency": 7}                   # optional: checked by the full-rate test

Every output word and flag is compared with golden/'s (the scoreboard compares the whole
packed payload). Tests: the whole file under random idle cycles and backpressure; a reset in
the middle of the stream, after which the whole file is sent again and must come out right
(nothing stale); and the file at full rate with no pauses.
"""

from __future__ import annotations

import json
import os

import cocotb
import numpy as np
from cocotb.triggers import RisingEdge

from octofuzz.sim.streams import StreamTB, unpack_fields

_CONFIG = json.loads(open(os.environ["OCTOFUZZ_TB_CONFIG"]).read())
_DATA = np.load(_CONFIG["vectors"])
INPUTS = [int.from_bytes(row.tobytes(), "little") for row in _DATA["inputs"]]
EXPECTED = [int.from_bytes(row.tobytes(), "little") for row in _DATA["expected"]]
OUT_FIELDS = [tuple(f) for f in _CONFIG["out_fields"]]
SIGNED = set(_CONFIG.get("signed", ()))
PER_WORD = int(_CONFIG.get("max_cycles_per_word", 64))
II = _CONFIG.get("ii")  # documented initiation interval, checked at full rate if given
LATENCY = int(_CONFIG.get("latency", 0))


def _describe(expected: int, actual: int) -> str | None:
    if expected == actual:
        return None
    e = unpack_fields(expected, OUT_FIELDS, SIGNED)
    a = unpack_fields(actual, OUT_FIELDS, SIGNED)
    diff = [f"{k}: expected {e[k]} got {a[k]}" for k in e if e[k] != a[k]]
    return "; ".join(diff)


def _tb(dut, *, idle: float, backpressure: float, seed: int) -> StreamTB:
    return StreamTB(dut, idle=idle, backpressure=backpressure, seed=seed, describe=_describe)


def _send_all(tb: StreamTB) -> None:
    for word, expected in zip(INPUTS, EXPECTED, strict=True):
        tb.send(word, expected)


@cocotb.test()
async def vectors_with_idle_and_backpressure(dut):
    seed = int(_CONFIG.get("seed", 1))
    tb = _tb(
        dut,
        idle=float(_CONFIG.get("idle", 0.3)),
        backpressure=float(_CONFIG.get("backpressure", 0.4)),
        seed=seed,
    )
    await tb.reset()
    _send_all(tb)
    await tb.drain(timeout_cycles=PER_WORD * 4 * len(INPUTS) + 1000)
    tb.check()
    assert tb.scoreboard.matched == len(INPUTS)


@cocotb.test()
async def reset_mid_stream(dut):
    seed = int(_CONFIG.get("seed", 1)) + 100
    tb = _tb(dut, idle=0.2, backpressure=0.5, seed=seed)
    await tb.reset()
    _send_all(tb)
    target = max(1, len(INPUTS) // 3)
    for _ in range(PER_WORD * 4 * len(INPUTS) + 1000):
        if tb.driver.accepted >= target:
            break
        await RisingEdge(tb.clock)
    # some words are now inside the pipeline: reset while they are in flight
    dropped = await tb.reset(cycles=2)
    assert dropped + tb.last_reset_in_flight > 0, "the reset interrupted nothing"
    before = tb.scoreboard.compared
    _send_all(tb)
    await tb.drain(timeout_cycles=PER_WORD * 4 * len(INPUTS) + 1000)
    tb.check()
    assert tb.scoreboard.compared - before == len(INPUTS)


@cocotb.test()
async def vectors_at_full_rate(dut):
    tb = _tb(dut, idle=0.0, backpressure=0.0, seed=0)
    await tb.reset()
    start = tb.sink.cycles
    _send_all(tb)
    await tb.drain(timeout_cycles=PER_WORD * len(INPUTS) + 1000)
    tb.check()
    assert tb.scoreboard.matched == len(INPUTS)
    if II is not None:
        elapsed = tb.sink.cycles - start
        bound = int(II) * len(INPUTS) + LATENCY + 4
        assert elapsed <= bound, f"{elapsed} cycles for {len(INPUTS)} words, II {II}: > {bound}"
