# SPDX-License-Identifier: MIT
"""An AXI4-Lite master for the Amaranth simulator (tests of components with
:class:`octofuzz.hw.axil_regfile.AxiLiteSignature`): the clock is a process toggling ``aclk``, the
bench waits on its rising edge (values read after ``posedge`` are those after the edge)."""

from __future__ import annotations

from amaranth.sim import Simulator

PERIOD = 10e-9


def simulate(dut, bench, *, until: float | None = None) -> None:
    """Run ``bench(ctx)`` against ``dut`` with a 100 MHz ``aclk``."""
    sim = Simulator(dut)

    async def clock(ctx):
        while True:
            ctx.set(dut.aclk, 0)
            await ctx.delay(PERIOD / 2)
            ctx.set(dut.aclk, 1)
            await ctx.delay(PERIOD / 2)

    sim.add_process(clock)
    sim.add_testbench(bench)
    if until is None:
        sim.run()
    else:
        sim.run_until(until)


async def edge(ctx, dut, n: int = 1) -> None:
    for _ in range(n):
        await ctx.posedge(dut.aclk)


async def reset(ctx, dut, cycles: int = 2) -> None:
    ctx.set(dut.aresetn, 0)
    await edge(ctx, dut, cycles)
    ctx.set(dut.aresetn, 1)


async def write(ctx, dut, addr: int, data: int, strb: int = 0xF, *, limit: int = 50) -> int:
    """One write (address and data together); returns BRESP."""
    ctx.set(dut.s_axi_awaddr, addr)
    ctx.set(dut.s_axi_wdata, data & 0xFFFF_FFFF)
    ctx.set(dut.s_axi_wstrb, strb)
    ctx.set(dut.s_axi_awvalid, 1)
    ctx.set(dut.s_axi_wvalid, 1)
    ctx.set(dut.s_axi_bready, 1)
    for _ in range(limit):
        accepted = ctx.get(dut.s_axi_awready) and ctx.get(dut.s_axi_wready)
        await edge(ctx, dut)
        if accepted:
            break
    else:
        raise AssertionError(f"write 0x{addr:03X} never accepted")
    ctx.set(dut.s_axi_awvalid, 0)
    ctx.set(dut.s_axi_wvalid, 0)
    for _ in range(limit):
        if ctx.get(dut.s_axi_bvalid):
            resp = ctx.get(dut.s_axi_bresp)
            await edge(ctx, dut)
            return resp
        await edge(ctx, dut)
    raise AssertionError(f"write 0x{addr:03X}: no BVALID")


async def read(ctx, dut, addr: int, *, limit: int = 50) -> tuple[int, int]:
    """One read; returns (RDATA, RRESP)."""
    ctx.set(dut.s_axi_araddr, addr)
    ctx.set(dut.s_axi_arvalid, 1)
    ctx.set(dut.s_axi_rready, 1)
    for _ in range(limit):
        accepted = ctx.get(dut.s_axi_arready)
        await edge(ctx, dut)
        if accepted:
            break
    else:
        raise AssertionError(f"read 0x{addr:03X} never accepted")
    ctx.set(dut.s_axi_arvalid, 0)
    for _ in range(limit):
        if ctx.get(dut.s_axi_rvalid):
            value = (ctx.get(dut.s_axi_rdata), ctx.get(dut.s_axi_rresp))
            await edge(ctx, dut)
            return value
        await edge(ctx, dut)
    raise AssertionError(f"read 0x{addr:03X}: no RVALID")
