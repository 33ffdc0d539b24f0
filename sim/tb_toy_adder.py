# SPDX-License-Identifier: MIT
"""cocotb tests of :class:`octofuzz.sim.toy_adder.StreamAdder` (proves runner + stream parts).

Environment: ``OCTOFUZZ_ADDER_WIDTH`` (default 8), ``OCTOFUZZ_TB_WORDS`` (default 400),
``OCTOFUZZ_TB_EXPECT_OFFSET`` (default 0; 1 makes the bench expect ``a + b + 1``, so that a
test can show that a failing cocotb test fails the pytest run, without a second build).
The expected sum is computed here, independently of the RTL.
"""

from __future__ import annotations

import os
import random

import cocotb

from octofuzz.sim.streams import StreamTB, pack_fields

WIDTH = int(os.environ.get("OCTOFUZZ_ADDER_WIDTH", "8"))
WORDS = int(os.environ.get("OCTOFUZZ_TB_WORDS", "400"))
OFFSET = int(os.environ.get("OCTOFUZZ_TB_EXPECT_OFFSET", "0"))
LAYOUT = (("a", WIDTH), ("b", WIDTH))


def _word(rng: random.Random) -> tuple[int, int]:
    a, b = rng.randrange(1 << WIDTH), rng.randrange(1 << WIDTH)
    return pack_fields({"a": a, "b": b}, LAYOUT), a + b + OFFSET


@cocotb.test()
async def stream_with_idle_and_backpressure(dut):
    rng = random.Random(1)
    tb = StreamTB(dut, idle=0.3, backpressure=0.4, seed=2)
    await tb.reset()
    for _ in range(WORDS):
        tb.send(*_word(rng))
    await tb.drain(timeout_cycles=WORDS * 20)
    tb.check()
    assert tb.scoreboard.matched == WORDS


@cocotb.test()
async def reset_mid_stream(dut):
    rng = random.Random(3)
    tb = StreamTB(dut, idle=0.2, backpressure=0.5, seed=4)
    await tb.reset()
    for _ in range(WORDS):
        tb.send(*_word(rng))
    while tb.driver.accepted < WORDS // 3:
        await cocotb.triggers.RisingEdge(tb.clock)
    await tb.reset(cycles=2)
    before = tb.scoreboard.compared
    for _ in range(WORDS // 2):
        tb.send(*_word(rng))
    await tb.drain(timeout_cycles=WORDS * 20)
    tb.check()
    assert tb.scoreboard.compared - before == WORDS // 2
