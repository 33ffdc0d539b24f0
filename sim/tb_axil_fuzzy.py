# SPDX-License-Identifier: MIT
"""cocotb tests of the AXI4-Lite top of a fuzzy core, driven by cocotbext-axi.

Told everything through ``OCTOFUZZ_TB_CONFIG`` (JSON, written by
:func:`octofuzz.sim.axil_cosim.write_axil_tb_config`)::

    {"regs": {"MAGIC": 0, "ID": 4, ..., "IN_DTHETA": 32, "OUT_DW1R": 64, ...},
     "magic": 1330010673, "id": <expected ID>, "info": <expected INFO>,
     "inputs": [["IN_DTHETA", 8], ...],               # register, raw width
     "outputs": ["OUT_DW1R", ...],                    # raw words, sign-extended to 32 bits
     "flags_width": 3,
     "vectors": [{"in": [-13, 7], "out": [...], "flags": 0}, ...]}

The expected outputs and flags come from golden/; MAGIC/ID/INFO from the config and spec
hashes, computed by the caller independently of the RTL.
"""

from __future__ import annotations

import json
import os

import cocotb
from cocotb.triggers import RisingEdge, Timer
from cocotbext.axi import AxiLiteMaster

from octofuzz.sim.mmio_bridge import start_axil_master

_CFG = json.loads(open(os.environ["OCTOFUZZ_TB_CONFIG"]).read())
REGS = _CFG["regs"]
START, IRQ_EN = 0x1, 0x2
BUSY, DONE = 0x1, 0x2


def _signed32(v: int) -> int:
    return v - (1 << 32) if v & (1 << 31) else v


async def _setup(dut) -> AxiLiteMaster:
    return await start_axil_master(dut)


async def _write_inputs(axil, values) -> None:
    for (reg, width), value in zip(_CFG["inputs"], values, strict=True):
        await axil.write_dword(REGS[reg], value & ((1 << width) - 1))


async def _read_result(axil) -> tuple[list[int], int]:
    outs = [_signed32(await axil.read_dword(REGS[r])) for r in _CFG["outputs"]]
    flags = await axil.read_dword(REGS["FLAGS"])
    return outs, flags


def _compare(k: int, vec, outs, flags) -> None:
    assert outs == vec["out"], f"vector {k} {vec['in']}: outputs {outs} != golden {vec['out']}"
    assert flags == vec["flags"], f"vector {k} {vec['in']}: flags {flags} != {vec['flags']}"


@cocotb.test()
async def identification_registers(dut):
    axil = await _setup(dut)
    assert await axil.read_dword(REGS["MAGIC"]) == _CFG["magic"]
    assert await axil.read_dword(REGS["ID"]) == _CFG["id"]
    assert await axil.read_dword(REGS["INFO"]) == _CFG["info"]
    # SCRATCH: full word, then the two low byte lanes only (aligned address, WSTRB = 0011)
    await axil.write_dword(REGS["SCRATCH"], 0x12345678)
    assert await axil.read_dword(REGS["SCRATCH"]) == 0x12345678
    await axil.write(REGS["SCRATCH"], b"\xcd\xab")
    assert await axil.read_dword(REGS["SCRATCH"]) == 0x1234ABCD
    # read-only registers ignore writes
    await axil.write_dword(REGS["ID"], 0)
    assert await axil.read_dword(REGS["ID"]) == _CFG["id"]


@cocotb.test()
async def inference_by_polling(dut):
    axil = await _setup(dut)
    for k, vec in enumerate(_CFG["vectors"]):
        await _write_inputs(axil, vec["in"])
        await axil.write_dword(REGS["CTRL"], START)
        for _ in range(10_000):
            status = await axil.read_dword(REGS["STATUS"])
            if status & DONE:
                break
        else:
            raise AssertionError(f"vector {k}: DONE never set")
        assert not status & BUSY
        outs, flags = await _read_result(axil)
        _compare(k, vec, outs, flags)
        # DONE is write-1-to-clear
        await axil.write_dword(REGS["STATUS"], DONE)
        assert not (await axil.read_dword(REGS["STATUS"])) & DONE


@cocotb.test()
async def inference_by_interrupt(dut):
    axil = await _setup(dut)
    await axil.write_dword(REGS["CTRL"], IRQ_EN)
    assert dut.irq.value == 0
    for k, vec in enumerate(_CFG["vectors"][:8]):
        await _write_inputs(axil, vec["in"])
        await axil.write_dword(REGS["CTRL"], IRQ_EN | START)
        for _ in range(10_000):
            await RisingEdge(dut.aclk)
            if dut.irq.value == 1:
                break
        else:
            raise AssertionError(f"vector {k}: no interrupt")
        outs, flags = await _read_result(axil)
        _compare(k, vec, outs, flags)
        await axil.write_dword(REGS["STATUS"], DONE)  # acknowledge
        await Timer(1, unit="ns")
        await RisingEdge(dut.aclk)
        assert dut.irq.value == 0, f"vector {k}: irq still high after clearing DONE"
