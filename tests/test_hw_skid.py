# SPDX-License-Identifier: MIT
"""octofuzz.hw.skid.SkidBuffer in the Amaranth simulator: order kept under random valid/ready,
one payload per clock without backpressure, no combinational path between the two sides.

The reference is the obvious one: a stream register loses and repeats nothing, so the payloads
leaving ``o`` are the payloads that entered ``i``, in order.
"""

import random
import re

import pytest
from amaranth.hdl import ClockDomain, Module
from amaranth.sim import Simulator

from octofuzz.hw.emit import sv_text
from octofuzz.hw.skid import SkidBuffer

pytestmark = pytest.mark.sim

WIDTH = 12


def run(skid, *, cycles, p_valid, p_ready, seed, probe=False):
    """Drive ``skid`` with a random producer (AXI rule: payload held until taken) and a random
    consumer for ``cycles`` clocks. Returns (sent, received, log) where log holds per clock
    (i.ready, o.valid) as seen before the edge, and asserts the stream rules on ``o``."""
    rng = random.Random(seed)
    sent, received, log = [], [], []

    async def bench(ctx):
        await ctx.tick()  # out of reset
        offer = None
        held = None  # o's payload while stalled
        for _ in range(cycles):
            if offer is None and rng.random() < p_valid:
                offer = rng.randrange(1 << WIDTH)
            ctx.set(skid.i.valid, offer is not None)
            ctx.set(skid.i.payload, offer if offer is not None else rng.randrange(1 << WIDTH))
            ready = rng.random() < p_ready
            ctx.set(skid.o.ready, ready)
            i_ready, o_valid = ctx.get(skid.i.ready), ctx.get(skid.o.valid)
            o_payload = ctx.get(skid.o.payload)
            if held is not None:
                assert o_valid and o_payload == held, "o changed while stalled"
            if probe:
                # flip the other side's inputs within the clock: nothing may follow
                for flip in (not ready, ready):
                    ctx.set(skid.o.ready, flip)
                    assert ctx.get(skid.i.ready) == i_ready, "o.ready -> i.ready path"
                for flip in (offer is None, offer is not None):
                    ctx.set(skid.i.valid, flip)
                    assert ctx.get(skid.o.valid) == o_valid, "i.valid -> o.valid path"
                ctx.set(skid.i.payload, rng.randrange(1 << WIDTH))
                assert ctx.get(skid.o.payload) == o_payload, "i.payload -> o.payload path"
                ctx.set(skid.i.valid, offer is not None)
                ctx.set(skid.i.payload, offer if offer is not None else 0)
            log.append((i_ready, o_valid))
            if offer is not None and i_ready:
                sent.append(offer)
                offer = None
            if o_valid and ready:
                received.append(o_payload)
                held = None
            elif o_valid:
                held = o_payload
            await ctx.tick()

    sim = Simulator(skid)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    return sent, received, log


@pytest.mark.parametrize(
    ("p_valid", "p_ready", "seed"),
    [(0.5, 0.5, 1), (0.9, 0.3, 2), (0.3, 0.9, 3), (1.0, 0.5, 4), (0.7, 0.7, 5)],
)
def test_random_valid_ready_keeps_every_payload_in_order(p_valid, p_ready, seed):
    sent, received, _ = run(
        SkidBuffer(shape=WIDTH), cycles=600, p_valid=p_valid, p_ready=p_ready, seed=seed
    )
    assert len(sent) > 100
    # at most two payloads inside (output and skid register)
    assert received == sent[: len(received)]
    assert len(sent) - len(received) <= 2


def test_one_payload_per_clock_without_backpressure():
    sent, received, log = run(SkidBuffer(shape=WIDTH), cycles=200, p_valid=1, p_ready=1, seed=6)
    # i.ready is high from the first clock after reset, o.valid from the one after
    assert all(r for r, _ in log)
    assert not log[0][1] and all(v for _, v in log[1:])
    assert len(sent) == 200 and received == sent[:199]


def test_no_combinational_path_between_the_sides():
    sent, received, _ = run(
        SkidBuffer(shape=WIDTH), cycles=300, p_valid=0.6, p_ready=0.5, seed=7, probe=True
    )
    assert received == sent[: len(received)] and len(received) > 50


def test_nothing_ready_or_valid_during_reset():
    skid = SkidBuffer(shape=4)
    m = Module()
    m.domains.sync = sync = ClockDomain()
    m.submodules.skid = skid
    seen = []

    async def bench(ctx):
        ctx.set(skid.i.valid, 1)
        ctx.set(skid.o.ready, 0)
        for cycle in range(12):
            in_reset = cycle in (6, 7)  # a reset in the middle of a stalled stream
            ctx.set(sync.rst, in_reset)
            seen.append((in_reset, ctx.get(skid.i.ready), ctx.get(skid.o.valid)))
            await ctx.tick()

    sim = Simulator(m)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    # the first edge after a reset clock still shows the reset values
    assert [s[1:] for s in seen[:2]] == [(0, 0), (1, 0)]
    assert seen[3][1:] == (0, 1)  # stalled with both registers full
    assert [s[1:] for s in seen[7:9]] == [(0, 0), (0, 0)]
    assert seen[9][1:] == (1, 0)


def test_every_output_port_is_a_register():
    """Structural form of "no combinational path": each output port of the emitted netlist
    is declared ``reg`` and written only in an ``always @(posedge clk)`` block."""
    text = sv_text(SkidBuffer(shape=8), name="skid_t")
    for port in ("i__ready", "o__valid", "o__payload"):
        assert re.search(rf"^\s*reg (\[\d+:0\] )?{port} = ", text, re.M), port
        assert re.search(rf"always @\(posedge clk\)\s*{port} <=", text), port
        assert not re.search(rf"assign {port} ", text), port
