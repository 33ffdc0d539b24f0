# SPDX-License-Identifier: MIT
"""The AXI4-Lite register file (octofuzz.hw.axil_regfile) in the Amaranth simulator, on a small map
written here: every access type, narrow and unaligned accesses, unmapped words, reset, the
event rule (hardware set wins) and each planted defect caught by the same checks."""

from __future__ import annotations

import pytest
from axil_sim import edge, read, reset, simulate, write

from octofuzz.hw.axil_regfile import AxiLiteRegisterFile
from octofuzz.hw.emit import sv_text
from octofuzz.hw.regmap import Field, Register, RegisterMap

pytestmark = pytest.mark.sim

MAP = RegisterMap(
    core="t",
    prefix="T",
    registers=(
        Register("K", 0x00, "constant", (Field("K", 0, 32, "ro", ""),), value=0xC0DE_1234),
        Register(
            "CTRL",
            0x04,
            "",
            (
                Field("GO", 0, 1, "w1s", ""),
                Field("IE", 1, 1, "rw", ""),
                Field("MODE", 8, 4, "rw", "", reset=0x5),
            ),
        ),
        Register(
            "STATUS",
            0x08,
            "",
            (
                Field("BUSY", 0, 1, "ro", ""),
                Field("DONE", 1, 1, "w1c", "", irq_enable="CTRL.IE", hw_clear=True),
            ),
        ),
        Register("DATA", 0x0C, "", (Field("DATA", 0, 32, "rw", ""),)),
        Register("HW", 0x10, "", (Field("HW", 0, 32, "ro", ""),)),
    ),
)


def _dut(plant=frozenset()):
    return AxiLiteRegisterFile(regmap=MAP, plant=plant)


def _run(dut, bench):
    seen = {}

    async def tb(ctx):
        await reset(ctx, dut)
        await bench(ctx, seen)

    simulate(dut, tb)
    return seen


def test_ports_are_the_signature_only():
    text = sv_text(_dut(), name="rf")
    start = text.index("module rf(")
    ports = set(
        text[start + len("module rf(") : text.index(");", start)].replace("\n", "").split(", ")
    )
    assert ports == {
        "aclk",
        "aresetn",
        *(
            f"s_axi_{n}"
            for n in "awaddr awvalid awready wdata wstrb wvalid wready bresp bvalid "
            "bready araddr arvalid arready rdata rresp rvalid rready".split()
        ),
        "irq",
        "ctrl_go",
        "ctrl_ie",
        "ctrl_mode",
        "status_busy",
        "status_done",
        "status_done_set",
        "status_done_clr",
        "data",
        "hw",
    }


def test_reads_constant_ro_and_unmapped():
    dut = _dut()

    async def bench(ctx, seen):
        ctx.set(dut.hw, 0xA5A5_0F0F)
        ctx.set(dut.status_busy, 1)
        seen["k"] = await read(ctx, dut, 0x00)
        seen["hw"] = await read(ctx, dut, 0x10)
        seen["status"] = await read(ctx, dut, 0x08)
        seen["unmapped"] = await read(ctx, dut, 0x7FC)
        seen["wr_unmapped"] = await write(ctx, dut, 0x7FC, 0xFFFF_FFFF)
        seen["wr_ro"] = await write(ctx, dut, 0x10, 0)
        seen["hw2"] = await read(ctx, dut, 0x10)

    seen = _run(dut, bench)
    assert seen["k"] == (0xC0DE_1234, 0)
    assert seen["hw"] == (0xA5A5_0F0F, 0)
    assert seen["status"] == (0b01, 0)
    assert seen["unmapped"] == (0, 0)  # read 0 + OKAY (docstring)
    assert seen["wr_unmapped"] == 0 and seen["wr_ro"] == 0
    assert seen["hw2"] == (0xA5A5_0F0F, 0)


def test_narrow_and_unaligned_accesses_hit_the_word():
    dut = _dut()

    async def bench(ctx, seen):
        await write(ctx, dut, 0x0C, 0x1122_3344)
        # byte store to byte 2 of DATA, at the unaligned byte address 0x0E
        await write(ctx, dut, 0x0E, 0x00AB_0000, strb=0b0100)
        seen["after_byte"] = (await read(ctx, dut, 0x0C))[0]
        # halfword store at 0x0D (lanes 1 and 2) and a read at 0x0F
        await write(ctx, dut, 0x0D, 0x00CD_EF00, strb=0b0110)
        seen["at_0f"] = (await read(ctx, dut, 0x0F))[0]
        seen["at_0e"] = (await read(ctx, dut, 0x0E))[0]
        # CTRL.MODE is in byte 1: a write with only lane 0 strobed leaves it
        seen["mode_reset"] = (await read(ctx, dut, 0x04))[0]
        await write(ctx, dut, 0x05, 0x0000_0A00, strb=0b0010)
        await write(ctx, dut, 0x04, 0x0000_0F02, strb=0b0001)
        seen["ctrl"] = (await read(ctx, dut, 0x06))[0]
        ctx.set(dut.hw, 0xDEAD_BEEF)
        seen["hw_half"] = (await read(ctx, dut, 0x12))[0]

    seen = _run(dut, bench)
    assert seen["after_byte"] == 0x11AB_3344
    assert seen["at_0f"] == 0x11CD_EF44
    assert seen["at_0e"] == 0x11CD_EF44
    assert seen["mode_reset"] == 0x0000_0500
    assert seen["ctrl"] == 0x0000_0A02  # MODE from the lane-1 write, IE from lane 0
    assert seen["hw_half"] == 0xDEAD_BEEF


def test_w1s_pulses_once_and_reads_zero():
    dut = _dut()

    async def bench(ctx, seen):
        ctx.set(dut.s_axi_awaddr, 0x04)
        ctx.set(dut.s_axi_wdata, 0x1)
        ctx.set(dut.s_axi_wstrb, 0x1)
        ctx.set(dut.s_axi_awvalid, 1)
        ctx.set(dut.s_axi_wvalid, 1)
        ctx.set(dut.s_axi_bready, 1)
        seen["before"] = ctx.get(dut.ctrl_go)
        await edge(ctx, dut)  # accepted here
        ctx.set(dut.s_axi_awvalid, 0)
        ctx.set(dut.s_axi_wvalid, 0)
        pulses = []
        for _ in range(6):
            pulses.append(ctx.get(dut.ctrl_go))
            await edge(ctx, dut)
        seen["pulses"] = pulses
        seen["ctrl"] = (await read(ctx, dut, 0x04))[0]
        # GO written as 0, or as 1 with its lane not strobed: no pulse
        await write(ctx, dut, 0x04, 0x0)
        await write(ctx, dut, 0x04, 0x1, strb=0b0010)
        seen["quiet"] = ctx.get(dut.ctrl_go)

    seen = _run(dut, bench)
    assert seen["before"] == 0
    assert seen["pulses"] == [1, 0, 0, 0, 0, 0]
    assert seen["ctrl"] & 1 == 0 and seen["quiet"] == 0


def test_event_set_wins_over_a_simultaneous_clear():
    dut = _dut()

    async def bench(ctx, seen):
        await write(ctx, dut, 0x04, 0x2)  # IE
        ctx.set(dut.status_done_set, 1)
        await edge(ctx, dut)
        ctx.set(dut.status_done_set, 0)
        seen["irq_set"] = ctx.get(dut.irq)
        # a software clear accepted in the same clock as a new hardware set
        ctx.set(dut.s_axi_awaddr, 0x08)
        ctx.set(dut.s_axi_wdata, 0x2)
        ctx.set(dut.s_axi_wstrb, 0xF)
        ctx.set(dut.s_axi_awvalid, 1)
        ctx.set(dut.s_axi_wvalid, 1)
        ctx.set(dut.s_axi_bready, 1)
        assert ctx.get(dut.s_axi_awready)
        ctx.set(dut.status_done_set, 1)
        await edge(ctx, dut)
        ctx.set(dut.status_done_set, 0)
        ctx.set(dut.s_axi_awvalid, 0)
        ctx.set(dut.s_axi_wvalid, 0)
        seen["after_race"] = ctx.get(dut.status_done)
        await edge(ctx, dut)
        # a plain clear clears, and the interrupt drops
        await write(ctx, dut, 0x08, 0x2)
        seen["after_clear"] = ctx.get(dut.status_done)
        seen["irq_clear"] = ctx.get(dut.irq)
        # the hardware clear port clears too; masked with IE = 0 the irq stays low
        ctx.set(dut.status_done_set, 1)
        await edge(ctx, dut)
        ctx.set(dut.status_done_set, 0)
        await write(ctx, dut, 0x04, 0x0)
        seen["irq_masked"] = ctx.get(dut.irq)
        seen["done_masked"] = ctx.get(dut.status_done)
        ctx.set(dut.status_done_clr, 1)
        await edge(ctx, dut)
        ctx.set(dut.status_done_clr, 0)
        seen["after_hw_clear"] = ctx.get(dut.status_done)

    seen = _run(dut, bench)
    assert seen["irq_set"] == 1
    assert seen["after_race"] == 1, "a hardware set in the clock of a clear was lost"
    assert seen["after_clear"] == 0 and seen["irq_clear"] == 0
    assert seen["done_masked"] == 1 and seen["irq_masked"] == 0
    assert seen["after_hw_clear"] == 0


def test_nothing_accepted_and_no_response_in_reset():
    dut = _dut()

    async def bench(ctx, seen):
        await write(ctx, dut, 0x0C, 0x1234_5678)
        # a write and a read offered; the first reset clock comes with them
        ctx.set(dut.s_axi_awaddr, 0x0C)
        ctx.set(dut.s_axi_wdata, 0xFFFF_FFFF)
        ctx.set(dut.s_axi_wstrb, 0xF)
        ctx.set(dut.s_axi_awvalid, 1)
        ctx.set(dut.s_axi_wvalid, 1)
        ctx.set(dut.s_axi_bready, 0)
        ctx.set(dut.s_axi_araddr, 0x0C)
        ctx.set(dut.s_axi_arvalid, 1)
        ctx.set(dut.s_axi_rready, 0)
        ctx.set(dut.aresetn, 0)
        in_reset = []
        for _ in range(3):
            in_reset.append(
                tuple(
                    ctx.get(getattr(dut, f"s_axi_{n}"))
                    for n in ("awready", "wready", "arready", "bvalid", "rvalid")
                )
            )
            await edge(ctx, dut)
        seen["in_reset"] = in_reset
        ctx.set(dut.s_axi_awvalid, 0)
        ctx.set(dut.s_axi_wvalid, 0)
        ctx.set(dut.s_axi_arvalid, 0)
        ctx.set(dut.aresetn, 1)
        await edge(ctx, dut)
        seen["bvalid_after"] = ctx.get(dut.s_axi_bvalid)
        seen["rvalid_after"] = ctx.get(dut.s_axi_rvalid)
        seen["data"] = (await read(ctx, dut, 0x0C))[0]

    seen = _run(dut, bench)
    assert all(v == (0, 0, 0, 0, 0) for v in seen["in_reset"]), seen["in_reset"]
    assert seen["bvalid_after"] == 0 and seen["rvalid_after"] == 0
    assert seen["data"] == 0  # DATA was reset, the offered write was not taken


def test_back_to_back_writes_take_one_clock_each():
    dut = _dut()

    async def bench(ctx, seen):
        ctx.set(dut.s_axi_bready, 1)
        ctx.set(dut.s_axi_awvalid, 1)
        ctx.set(dut.s_axi_wvalid, 1)
        ctx.set(dut.s_axi_wstrb, 0xF)
        accepted = 0
        for k in range(4):
            ctx.set(dut.s_axi_awaddr, 0x0C)
            ctx.set(dut.s_axi_wdata, 0x100 + k)
            accepted += ctx.get(dut.s_axi_awready)
            await edge(ctx, dut)
        ctx.set(dut.s_axi_awvalid, 0)
        ctx.set(dut.s_axi_wvalid, 0)
        await edge(ctx, dut)
        seen["accepted"] = accepted
        seen["data"] = (await read(ctx, dut, 0x0C))[0]

    seen = _run(dut, bench)
    assert seen["accepted"] == 4 and seen["data"] == 0x103


@pytest.mark.parametrize(
    ("plant", "test"),
    [
        ("byte_address", test_narrow_and_unaligned_accesses_hit_the_word),
        ("clear_wins", test_event_set_wins_over_a_simultaneous_clear),
        ("late_reset", test_nothing_accepted_and_no_response_in_reset),
    ],
)
def test_each_planted_defect_is_caught(plant, test, monkeypatch):
    monkeypatch.setitem(globals(), "_dut", lambda: AxiLiteRegisterFile(regmap=MAP, plant={plant}))
    with pytest.raises(AssertionError):
        test()


@pytest.mark.filterwarnings("ignore:.*created but never used")
def test_unknown_plant_and_bad_maps_are_refused():
    with pytest.raises(ValueError, match=r"unknown plant \['typo'\]"):
        AxiLiteRegisterFile(regmap=MAP, plant={"typo"})
    bad = RegisterMap("t", "T", (Register("A", 0x02, "", (Field("A", 0, 8, "rw", ""),)),))
    with pytest.raises(ValueError, match="A: offset 0x2 is not a word"):
        AxiLiteRegisterFile(regmap=bad)
    with pytest.raises(ValueError, match="access 'rc'"):
        Field("A", 0, 1, "rc", "")
