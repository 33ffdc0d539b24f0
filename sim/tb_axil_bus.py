# SPDX-License-Identifier: MIT
"""cocotb tests of the AXI4-Lite protocol of any octofuzz bus top (cocotbext-axi master).

Shared by every AXI4-Lite top (both fuzzy architectures, the Hopfield core, the self-test):
narrow and unaligned reads, byte and halfword writes at unaligned addresses, back-to-back
writes and reads, reset in the middle of a write and of a read, unmapped words, input words
written while BUSY (the running inference keeps the ones latched at START), and the
interrupt (masked, raised, cleared) around one run whose START-to-DONE clocks it measures.

Told everything through ``OCTOFUZZ_BUS_CONFIG`` (JSON, written by
:func:`octofuzz.sim.axil_cosim.write_bus_config`)::

    {"magic": [0, 1330010673], "scratch": 24, "unmapped": 4092,
     "ctrl": 12, "status": 16, "start": 1, "irq_en": 2, "busy": 1, "done": 2,
     "runs": [{"writes": [[64, 5], ...], "expect": [[96, 4294967293], ...]}, ...],
     "trace": "/path/trace.json"}        # where the measured START-to-DONE clocks go

A run writes ``writes`` (offset, word), starts, and after DONE expects ``expect`` words (from
golden/, computed by the caller); every run is done by polling, the first one also with the
interrupt.
"""

from __future__ import annotations

import json
import os

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, Combine, FallingEdge, ReadOnly, RisingEdge
from cocotbext.axi import AxiLiteBus, AxiLiteMaster

_CFG = json.loads(open(os.environ["OCTOFUZZ_BUS_CONFIG"]).read())
SCRATCH = _CFG["scratch"]


async def _clock_and_reset(dut) -> None:
    Clock(dut.aclk, 10, unit="ns").start()
    for name in ("awvalid", "wvalid", "arvalid", "bready", "rready"):
        getattr(dut, f"s_axi_{name}").value = 0
    dut.aresetn.value = 0
    await ClockCycles(dut.aclk, 4)
    dut.aresetn.value = 1
    await ClockCycles(dut.aclk, 2)


def _master(dut) -> AxiLiteMaster:
    return AxiLiteMaster(
        AxiLiteBus.from_prefix(dut, "s_axi"), dut.aclk, dut.aresetn, reset_active_level=False
    )


async def _setup(dut) -> AxiLiteMaster:
    await _clock_and_reset(dut)
    return _master(dut)


@cocotb.test()
async def narrow_and_unaligned_reads(dut):
    axil = await _setup(dut)
    await axil.write_dword(SCRATCH, 0x4433_2211)
    word = bytes.fromhex("11223344")
    for k in range(4):  # byte reads at every byte address of the word
        got = (await axil.read(SCRATCH + k, 1)).data
        assert got == word[k : k + 1], f"byte read at +{k}: {got.hex()}"
    for k in (1, 2):  # halfword reads, aligned (+2) and unaligned (+1)
        got = (await axil.read(SCRATCH + k, 2)).data
        assert got == word[k : k + 2], f"halfword read at +{k}: {got.hex()}"
    offset, value = _CFG["magic"]
    assert (await axil.read(offset + 2, 2)).data == value.to_bytes(4, "little")[2:]
    resp = await axil.read(_CFG["unmapped"], 4)
    assert resp.data == bytes(4) and int(resp.resp) == 0, "unmapped word: 0 and OKAY"


@cocotb.test()
async def byte_and_halfword_writes(dut):
    axil = await _setup(dut)
    await axil.write_dword(SCRATCH, 0x1234_5678)
    await axil.write(SCRATCH + 1, b"\xee")  # one byte lane, unaligned address
    assert await axil.read_dword(SCRATCH) == 0x1234_EE78
    await axil.write(SCRATCH + 2, b"\xcd\xab")  # upper halfword
    assert await axil.read_dword(SCRATCH) == 0xABCD_EE78
    await axil.write(SCRATCH + 3, b"\x01")
    assert await axil.read_dword(SCRATCH) == 0x01CD_EE78
    offset, value = _CFG["magic"]
    await axil.write_dword(offset, ~value & 0xFFFF_FFFF)  # read-only: ignored, OKAY
    assert await axil.read_dword(offset) == value
    await axil.write_dword(_CFG["unmapped"], 0xFFFF_FFFF)
    assert await axil.read_dword(_CFG["unmapped"]) == 0


async def _count_accepts(dut, channel: str, clocks: int, out: dict) -> None:
    """Clocks with ``channel`` VALID and READY; the longest run of consecutive ones."""
    valid, ready = getattr(dut, f"s_axi_{channel}valid"), getattr(dut, f"s_axi_{channel}ready")
    total = run = best = 0
    for _ in range(clocks):
        await RisingEdge(dut.aclk)
        await ReadOnly()
        if int(valid.value) and int(ready.value):
            total, run = total + 1, run + 1
            best = max(best, run)
        else:
            run = 0
    out.update(total=total, best=best)


@cocotb.test()
async def back_to_back_transactions(dut):
    axil = await _setup(dut)
    n = 8
    writes, reads = {}, {}
    watch_w = cocotb.start_soon(_count_accepts(dut, "aw", 60, writes))
    values = [0x0101_0101 * (k + 1) for k in range(n)]
    await Combine(*[cocotb.start_soon(axil.write_dword(SCRATCH, v)) for v in values])
    await watch_w
    assert writes["total"] == n, f"{writes['total']} writes accepted, {n} issued"
    assert await axil.read_dword(SCRATCH) == values[-1], "writes applied out of order"
    watch_r = cocotb.start_soon(_count_accepts(dut, "ar", 60, reads))
    offset, value = _CFG["magic"]
    tasks = [cocotb.start_soon(axil.read_dword(SCRATCH if k % 2 else offset)) for k in range(n)]
    got = [await t for t in tasks]
    await watch_r
    assert got == [values[-1] if k % 2 else value for k in range(n)]
    assert reads["total"] == n
    dut._log.info(
        "back to back: %d writes (longest run %d clocks), %d reads (longest run %d)",
        writes["total"],
        writes["best"],
        reads["total"],
        reads["best"],
    )
    assert writes["best"] >= 2 and reads["best"] >= 2, "no two transactions in a row"


async def _offer_write(dut, addr: int, data: int) -> None:
    dut.s_axi_awaddr.value = addr
    dut.s_axi_wdata.value = data
    dut.s_axi_wstrb.value = 0xF
    dut.s_axi_awvalid.value = 1
    dut.s_axi_wvalid.value = 1


@cocotb.test()
async def reset_in_the_middle_of_transactions(dut):
    await _clock_and_reset(dut)
    # a write accepted, its response held (BREADY low), and a read accepted, RREADY low
    await FallingEdge(dut.aclk)
    await _offer_write(dut, SCRATCH, 0xCAFE_F00D)
    dut.s_axi_araddr.value = _CFG["magic"][0]
    dut.s_axi_arvalid.value = 1
    await RisingEdge(dut.aclk)  # both accepted here
    await FallingEdge(dut.aclk)
    dut.s_axi_awvalid.value = 0
    dut.s_axi_wvalid.value = 0
    dut.s_axi_arvalid.value = 0
    assert int(dut.s_axi_bvalid.value) == 1 and int(dut.s_axi_rvalid.value) == 1
    # reset while both responses wait; a new write is offered through the reset
    dut.aresetn.value = 0
    await _offer_write(dut, SCRATCH, 0xFFFF_FFFF)
    dut.s_axi_arvalid.value = 1
    for k in range(3):
        await ReadOnly()
        for name in ("awready", "wready", "arready", "bvalid", "rvalid"):
            level = int(getattr(dut, f"s_axi_{name}").value)
            assert level == 0, f"{name} high in reset clock {k}"
        await FallingEdge(dut.aclk)
    dut.s_axi_awvalid.value = 0
    dut.s_axi_wvalid.value = 0
    dut.s_axi_arvalid.value = 0
    dut.aresetn.value = 1
    await ClockCycles(dut.aclk, 2)
    await ReadOnly()
    assert int(dut.s_axi_bvalid.value) == 0 and int(dut.s_axi_rvalid.value) == 0
    await FallingEdge(dut.aclk)
    axil = _master(dut)
    assert await axil.read_dword(SCRATCH) == 0, "SCRATCH not reset (or a write in reset taken)"
    await axil.write_dword(SCRATCH, 0x600D_600D)
    assert await axil.read_dword(SCRATCH) == 0x600D_600D


async def _start_and_time(dut, axil, ctrl_value: int) -> int:
    """Write CTRL (START | ...) and count the rising edges from the one that accepts it
    (edge 0) to the one after which STATUS.DONE is set (seen on ``irq``, IRQ_EN set).
    Signals are sampled at the falling edge, half a clock from any change."""
    seen = {}

    async def watch():
        k = 0
        while True:
            await FallingEdge(dut.aclk)
            if "accepted" not in seen:
                taken = int(dut.s_axi_awvalid.value) and int(dut.s_axi_awready.value)
                if taken and int(dut.s_axi_awaddr.value) == _CFG["ctrl"]:
                    seen["accepted"] = True  # at the coming rising edge: edge 0
                continue
            k += 1  # rising edges 0 .. k - 1 have passed
            if int(dut.irq.value):
                return k - 1

    task = cocotb.start_soon(watch())
    await axil.write_dword(_CFG["ctrl"], ctrl_value)
    return await task


async def _write_run_inputs(axil, run: int = 0) -> None:
    for offset, value in _CFG["runs"][run]["writes"]:
        await axil.write_dword(offset, value)


async def _check_run_outputs(axil, run: int = 0) -> None:
    for offset, want in _CFG["runs"][run]["expect"]:
        got = await axil.read_dword(offset)
        assert got == want, f"run {run}: word at 0x{offset:03X}: 0x{got:08X}, expected 0x{want:08X}"


@cocotb.test()
async def every_run_by_polling(dut):
    axil = await _setup(dut)
    ctrl, status = _CFG["ctrl"], _CFG["status"]
    for run in range(len(_CFG["runs"])):
        await _write_run_inputs(axil, run)
        await axil.write_dword(ctrl, _CFG["start"])  # an accepted START clears DONE
        for _ in range(20_000):
            word = await axil.read_dword(status)
            if word & _CFG["done"]:
                break
        else:
            raise AssertionError(f"run {run}: DONE never set")
        assert not word & _CFG["busy"], f"run {run}: BUSY with DONE"
        await _check_run_outputs(axil, run)


#: the input-latch bench needs two runs with input words; a top without them (the self-test)
#: does not get it at all (not a skipped test: octofuzz.sim.runner counts a skip as a failure)
_TWO_INPUT_RUNS = len(_CFG["runs"]) >= 2 and all(run["writes"] for run in _CFG["runs"][:2])


async def inputs_written_while_busy_wait_for_the_next_start(dut):
    """START run 0, and queue run 1's input writes right behind it (back to back, so the first
    lands before the core has even taken its input): run 0's result is what it must be, as
    the input words were latched at START; a second START then computes run 1. (Not run
    for a top without input words: the self-test.)"""
    axil = await _setup(dut)
    ctrl, status = _CFG["ctrl"], _CFG["status"]
    await _write_run_inputs(axil, 0)
    writes = [axil.write_dword(ctrl, _CFG["start"] | _CFG["irq_en"])]
    writes += [axil.write_dword(o, v) for o, v in _CFG["runs"][1]["writes"]]
    await Combine(*[cocotb.start_soon(w) for w in writes])
    assert int(dut.irq.value) == 0, "the inference ended before the input writes: not mid-run"
    for _ in range(20_000):
        if await axil.read_dword(status) & _CFG["done"]:
            break
    else:
        raise AssertionError("DONE never set")
    await _check_run_outputs(axil, 0)
    await axil.write_dword(ctrl, _CFG["start"])
    for _ in range(20_000):
        if await axil.read_dword(status) & _CFG["done"]:
            break
    else:
        raise AssertionError("DONE never set (second START)")
    await _check_run_outputs(axil, 1)


if _TWO_INPUT_RUNS:
    inputs_written_while_busy_wait_for_the_next_start = cocotb.test()(
        inputs_written_while_busy_wait_for_the_next_start
    )
else:
    del inputs_written_while_busy_wait_for_the_next_start


@cocotb.test()
async def interrupt_masked_raised_and_cleared(dut):
    axil = await _setup(dut)
    ctrl, status = _CFG["ctrl"], _CFG["status"]
    start, irq_en, done = _CFG["start"], _CFG["irq_en"], _CFG["done"]
    await axil.write_dword(status, done)  # a self-test may have run after reset
    await _write_run_inputs(axil)
    # masked: DONE comes, irq stays low
    await axil.write_dword(ctrl, start)
    for _ in range(20_000):
        if await axil.read_dword(status) & done:
            break
    else:
        raise AssertionError("DONE never set")
    assert int(dut.irq.value) == 0, "irq high with IRQ_EN = 0"
    await _check_run_outputs(axil)
    # enabling the interrupt with DONE pending raises it; clearing DONE drops it
    await axil.write_dword(ctrl, irq_en)
    await RisingEdge(dut.aclk)
    assert int(dut.irq.value) == 1, "DONE and IRQ_EN but no irq"
    await axil.write_dword(status, done)
    await RisingEdge(dut.aclk)
    assert int(dut.irq.value) == 0, "irq still high after DONE was cleared"
    assert not await axil.read_dword(status) & done
    # a timed run: START with IRQ_EN; START-to-DONE clocks go to the trace file
    clocks = await _start_and_time(dut, axil, start | irq_en)
    await _check_run_outputs(axil)
    dut._log.info("START-to-DONE: %d clocks", clocks)
    with open(_CFG["trace"], "w") as f:
        json.dump({"start_to_done_clocks": clocks}, f)
    await axil.write_dword(status, done)
    await RisingEdge(dut.aclk)
    assert int(dut.irq.value) == 0
