# SPDX-License-Identifier: MIT
"""Amaranth-simulator tests of octofuzz.hw.divider against Python's exact integer division."""

import random
from fractions import Fraction

import pytest
from amaranth.sim import Simulator

from octofuzz.hw.divider import PipelinedDivider, RoundBitDivider


def expected(n: int, d: int, rounding: str) -> int:
    """Independent oracle: exact rational n/d rounded by hand."""
    x = Fraction(n, d)
    fl = n // d
    frac = x - fl
    if rounding == "truncate":
        return fl
    if rounding == "half-up":
        return fl + (frac >= Fraction(1, 2))
    return fl + (frac > Fraction(1, 2) or (frac == Fraction(1, 2) and fl % 2 == 1))


def vectors(q_bits, d_bits, count, seed):
    rng = random.Random(seed)
    out = [(0, 1), (1, 2), (3, 2), (5, 2), (7, 2), (2**q_bits * 3 - 1, 3)]
    dmax = 2**d_bits - 1
    out.append((dmax * 2**q_bits - 1, dmax))
    while len(out) < count:
        d = rng.randint(1, dmax)
        n = rng.randint(0, d * 2**q_bits - 1)
        out.append((n, d))
    return out


@pytest.mark.parametrize("rounding", ["truncate", "half-up", "half-even"])
def test_pipelined_divider(rounding):
    dut = PipelinedDivider(q_bits=6, d_bits=5, rounding=rounding)
    vecs = vectors(6, 5, 300, seed=1)
    got = []

    async def bench(ctx):
        # stall every third cycle: the pipeline must hold its contents while en is low
        issued = 0
        cycle = 0
        pending = []
        while len(got) < len(vecs):
            en = cycle % 3 != 2
            ctx.set(dut.en, en)
            if issued < len(vecs):
                ctx.set(dut.n, vecs[issued][0])
                ctx.set(dut.d, vecs[issued][1])
            await ctx.tick()
            if en:
                pending.append(issued if issued < len(vecs) else None)
                issued += 1
                if len(pending) >= dut.latency:
                    idx = pending.pop(0)
                    if idx is not None:
                        got.append((idx, ctx.get(dut.q)))
            cycle += 1

    sim = Simulator(dut)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    for idx, q in got:
        n, d = vecs[idx]
        assert q == expected(n, d, rounding), (n, d, q)


@pytest.mark.parametrize("rounding", ["truncate", "half-up", "half-even"])
def test_round_bit_divider(rounding):
    """The folded core's divider: quo + inc is the rounded quotient, q_bits + 1 clocks."""
    dut = RoundBitDivider(q_bits=5, d_bits=7, rounding=rounding)
    vecs = vectors(5, 7, 120, seed=2)

    async def bench(ctx):
        for n, d in vecs:
            ctx.set(dut.n, n)
            ctx.set(dut.d, d)
            ctx.set(dut.start, 1)
            await ctx.tick()
            ctx.set(dut.start, 0)
            cycles = 0
            while not ctx.get(dut.done):
                await ctx.tick()
                cycles += 1
            assert cycles == dut.cycles
            got = ctx.get(dut.quo) + ctx.get(dut.inc)
            assert got == expected(n, d, rounding), (n, d)

    sim = Simulator(dut)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
