# SPDX-License-Identifier: MIT
"""octofuzz.hw.sideband_fifo.SidebandFIFO behaves clock for clock as amaranth.lib.fifo.SyncFIFO (the
library FIFO it replaces in the AXI4-Stream top), under random reads and writes."""

import random

import pytest
from amaranth.hdl import Module
from amaranth.lib.fifo import SyncFIFO
from amaranth.sim import Simulator

from octofuzz.hw.sideband_fifo import SidebandFIFO


@pytest.mark.parametrize(("width", "depth"), [(1, 1), (1, 4), (3, 5)])
def test_same_as_syncfifo_every_clock(width, depth):
    m = Module()
    m.submodules.ours = ours = SidebandFIFO(width=width, depth=depth)
    m.submodules.ref = ref = SyncFIFO(width=width, depth=depth)
    rng = random.Random(width * 100 + depth)
    seen = {"reads": 0, "full": 0}

    async def bench(ctx):
        for _ in range(600):
            w_en, r_en, w_data = rng.random() < 0.55, rng.random() < 0.5, rng.randrange(1 << width)
            for fifo in (ours, ref):
                ctx.set(fifo.w_en, w_en)
                ctx.set(fifo.r_en, r_en)
                ctx.set(fifo.w_data, w_data)
            for name in ("w_rdy", "r_rdy", "level"):
                assert ctx.get(getattr(ours, name)) == ctx.get(getattr(ref, name)), name
            if ctx.get(ref.r_rdy):
                assert ctx.get(ours.r_data) == ctx.get(ref.r_data)
                seen["reads"] += r_en
            seen["full"] += ctx.get(ref.level) == depth
            await ctx.tick()

    sim = Simulator(m)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    assert seen["reads"] > 100 and seen["full"] > 10  # the run went through full and reads
