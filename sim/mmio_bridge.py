# SPDX-License-Identifier: MIT
"""Synchronous ``read(offset)`` / ``write(offset, value)`` over a cocotbext-axi master.

A driver written for a board (blocking MMIO calls, :mod:`octofuzz.driver`) runs unchanged in
cosimulation: call it inside a function decorated with cocotb's :func:`cocotb.task.bridge`
(a thread the scheduler runs while the simulation waits), and each call here blocks that
thread on the bus transaction through :func:`cocotb.task.resume`::

    @bridge
    def session():
        return FuzzyDriver(CocotbMmio(axil), regmap).infer(dtheta=1.0, dphi=0.0)

    result = await session()
"""

from __future__ import annotations

from cocotb.clock import Clock
from cocotb.task import resume
from cocotb.triggers import ClockCycles
from cocotbext.axi import AxiLiteBus, AxiLiteMaster

__all__ = ["CocotbMmio", "start_axil_master"]


async def start_axil_master(dut, *, period_ns: int = 10) -> AxiLiteMaster:
    """Start ``aclk``, hold ``aresetn`` low for 5 clocks, and return a cocotbext-axi master
    on the ``s_axi_*`` ports of ``dut`` (an octofuzz AXI4-Lite top), 3 clocks after reset."""
    Clock(dut.aclk, period_ns, unit="ns").start()
    axil = AxiLiteMaster(
        AxiLiteBus.from_prefix(dut, "s_axi"), dut.aclk, dut.aresetn, reset_active_level=False
    )
    dut.aresetn.value = 0
    await ClockCycles(dut.aclk, 5)
    dut.aresetn.value = 1
    await ClockCycles(dut.aclk, 3)
    return axil


class CocotbMmio:
    """32-bit register access through ``axil`` (a cocotbext-axi ``AxiLiteMaster``); counts
    the transactions in ``reads`` / ``writes``."""

    def __init__(self, axil):
        self._read = resume(axil.read_dword)
        self._write = resume(axil.write_dword)
        self.reads = 0
        self.writes = 0

    def read(self, offset: int) -> int:
        self.reads += 1
        return int(self._read(offset))

    def write(self, offset: int, value: int) -> None:
        self.writes += 1
        self._write(offset, int(value) & 0xFFFF_FFFF)
