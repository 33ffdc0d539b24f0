# SPDX-License-Identifier: MIT
"""cocotb bench for the START-to-DONE diagram (:mod:`octofuzz.sim.axil_wavedrom`): one inference on
a fuzzy AXI4-Lite top, traced: IN_* written, ``CTRL = START | IRQ_EN``, STATUS polled until DONE.
``OCTOFUZZ_START_CONFIG`` (JSON): ``writes`` ([[offset, value], ...], the IN_* words), ``ctrl``,
``status`` (offsets), ``start`` (the CTRL word), ``done`` (the STATUS bit)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import cocotb

from octofuzz.sim.mmio_bridge import start_axil_master

_CFG = json.loads(Path(os.environ["OCTOFUZZ_START_CONFIG"]).read_text())


@cocotb.test()
async def start_to_done(dut):
    axil = await start_axil_master(dut)
    for offset, value in _CFG["writes"]:
        await axil.write_dword(offset, value)
    await axil.write_dword(_CFG["ctrl"], _CFG["start"])
    for _ in range(1000):
        if await axil.read_dword(_CFG["status"]) & _CFG["done"]:
            return
    raise AssertionError("DONE never set")
