# SPDX-License-Identifier: MIT
"""cocotb bench of the self-test wrapper's Vivado top (:mod:`octofuzz.hw.selftest`) over AXI4-Lite.

The DUT is the Verilog-2001 top (``aclk``/``aresetn``, ``s_axi_*``, ``irq``, ``led_pass``,
``led_done``) around a core and the ROMs initialised from a vector set. The bench drives it
as the Zynq PS would, with cocotbext-axi's ``AxiLiteMaster``.

Environment (set by ``tests/test_selftest_cosim.py``), what the registers must show:

- ``OCTOFUZZ_ST_COUNT``: vectors in the set;
- ``OCTOFUZZ_ST_VECTORS_ID``: first 32 bits of SHA-256(expected.mem), hex;
- ``OCTOFUZZ_ST_MISMATCHES``: wrong words (0 for a good set);
- ``OCTOFUZZ_ST_FIRST_FAIL``: index of the first wrong word, or ``none``;
- ``OCTOFUZZ_ST_VERSION``: the VERSION word (hex) of the installed octofuzz;
- ``OCTOFUZZ_ST_CORRUPT``: ``INDEX:BIT`` for :func:`corrupted_rom_word_reports_its_index`,
  which flips that bit of that word of the expected-output block RAM (through VPI, in the
  running simulation) and expects the self-test to name exactly that index.
"""

from __future__ import annotations

import os

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, RisingEdge
from cocotbext.axi import AxiLiteBus, AxiLiteMaster

REG = {
    "MAGIC": 0x00,
    "VECTORS_ID": 0x04,
    "COUNT": 0x08,
    "CTRL": 0x0C,
    "STATUS": 0x10,
    "MISMATCHES": 0x14,
    "FIRST_FAIL": 0x18,
    "CYCLES": 0x1C,
    "SCRATCH": 0x20,
    "VERSION": 0x24,
}
MAGIC = 0x4F465354  # "OFST"
BUSY, DONE, PASS = 1, 2, 4
START, IRQ_EN = 1, 2
NO_FAIL = 0xFFFFFFFF


def _expect() -> dict:
    first = os.environ["OCTOFUZZ_ST_FIRST_FAIL"]
    return {
        "count": int(os.environ["OCTOFUZZ_ST_COUNT"]),
        "vectors_id": int(os.environ["OCTOFUZZ_ST_VECTORS_ID"], 16),
        "mismatches": int(os.environ["OCTOFUZZ_ST_MISMATCHES"]),
        "first_fail": NO_FAIL if first == "none" else int(first),
    }


async def _start(dut) -> AxiLiteMaster:
    cocotb.start_soon(Clock(dut.aclk, 10, unit="ns").start())
    master = AxiLiteMaster(
        AxiLiteBus.from_prefix(dut, "s_axi"), dut.aclk, dut.aresetn, reset_active_level=False
    )
    dut.aresetn.value = 0
    await ClockCycles(dut.aclk, 4)
    dut.aresetn.value = 1
    return master


async def _read(master, name: str) -> int:
    return await master.read_dword(REG[name])


async def _wait_done(dut, master, budget: int) -> int:
    for _ in range(budget):
        status = await _read(master, "STATUS")
        if status & DONE:
            return status
        await ClockCycles(dut.aclk, 8)
    raise AssertionError(f"self-test not DONE after {budget} polls (STATUS {status:#x})")


async def _check_result(dut, master, want: dict) -> None:
    status = await _read(master, "STATUS")
    passed = want["mismatches"] == 0
    assert status == DONE | (PASS if passed else 0), f"STATUS {status:#x}"
    assert await _read(master, "MISMATCHES") == want["mismatches"]
    first = await _read(master, "FIRST_FAIL")
    assert first == want["first_fail"], f"FIRST_FAIL {first:#x}, expected {want['first_fail']:#x}"
    cycles = await _read(master, "CYCLES")
    assert cycles >= want["count"], f"CYCLES {cycles} < {want['count']} vectors"
    assert int(dut.led_pass.value) == int(passed)
    assert int(dut.led_done.value) == 1
    dut._log.info(
        "self-test: %d vectors, %d mismatches, first fail %#x, %d cycles",
        want["count"],
        want["mismatches"],
        first,
        cycles,
    )


@cocotb.test()
async def autostart_after_reset_reports_result(dut):
    want = _expect()
    master = await _start(dut)
    assert await _read(master, "MAGIC") == MAGIC
    assert await _read(master, "VECTORS_ID") == want["vectors_id"]
    assert await _read(master, "COUNT") == want["count"]
    for value in (0xA5C3_0F96, 0x0123_4567):
        await master.write_dword(REG["SCRATCH"], value)
        assert await _read(master, "SCRATCH") == value
    await master.write(REG["SCRATCH"] + 1, b"\xee")  # one byte lane (WSTRB = 0b0010)
    assert await _read(master, "SCRATCH") == 0x0123_EE67
    await _wait_done(dut, master, budget=want["count"] * 64 + 100)
    await _check_result(dut, master, want)
    # the interrupt: masked after reset, raised by IRQ_EN, cleared by writing 1 to DONE
    assert int(dut.irq.value) == 0, "irq high with IRQ_EN = 0"
    await master.write_dword(REG["CTRL"], IRQ_EN)
    await RisingEdge(dut.aclk)
    assert int(dut.irq.value) == 1, "irq low with DONE and IRQ_EN"
    await master.write_dword(REG["STATUS"], DONE)
    await RisingEdge(dut.aclk)
    assert int(dut.irq.value) == 0, "irq still high after clearing DONE"
    status = await _read(master, "STATUS")
    assert status == PASS, f"STATUS {status:#x} after clearing DONE"
    version = await _read(master, "VERSION")
    assert version == int(os.environ["OCTOFUZZ_ST_VERSION"], 16), f"VERSION {version:#x}"


@cocotb.test()
async def start_register_reruns_the_replay(dut):
    want = _expect()
    master = await _start(dut)
    await _wait_done(dut, master, budget=want["count"] * 64 + 100)
    await master.write_dword(REG["CTRL"], START | IRQ_EN)
    status = await _read(master, "STATUS")
    assert status & BUSY and not status & DONE, f"STATUS {status:#x} right after START"
    assert int(dut.led_done.value) == 0 and int(dut.led_pass.value) == 0
    assert int(dut.irq.value) == 0, "irq high while the replay runs"
    # a second START while busy must not disturb the result (tests/test_selftest.py checks
    # cycle by cycle that it is ignored)
    await master.write_dword(REG["CTRL"], START | IRQ_EN)
    for _ in range(want["count"] * 64 + 100):
        await RisingEdge(dut.aclk)
        if int(dut.irq.value):
            break
    else:
        raise AssertionError("no interrupt at the end of the replay")
    await _check_result(dut, master, want)
    await RisingEdge(dut.aclk)


def _expected_rom(dut):
    """The expected-output ROM array inside the register block (Verilator names the escaped
    identifier ``\\selftest.expected_rom`` with its trailing space)."""
    for key in ("\\selftest.expected_rom ", "\\selftest.expected_rom\\", "selftest.expected_rom"):
        try:
            return dut.u_inner[key]
        except KeyError:
            continue
    raise AssertionError("expected-output ROM not found in u_inner")


@cocotb.test()
async def corrupted_rom_word_reports_its_index(dut):
    want = _expect()
    index, bit = (int(v) for v in os.environ["OCTOFUZZ_ST_CORRUPT"].split(":"))
    master = await _start(dut)
    budget = want["count"] * 64 + 100
    await _wait_done(dut, master, budget=budget)
    await _check_result(dut, master, want)  # the good run first
    word = _expected_rom(dut)[index]
    good = int(word.value)
    word.value = good ^ (1 << bit)
    await master.write_dword(REG["CTRL"], 1)
    await _wait_done(dut, master, budget=budget)
    bad = dict(want, mismatches=1, first_fail=index)
    await _check_result(dut, master, bad)
    word.value = good  # repaired: the next replay passes again
    await master.write_dword(REG["CTRL"], 1)
    await _wait_done(dut, master, budget=budget)
    await _check_result(dut, master, want)
