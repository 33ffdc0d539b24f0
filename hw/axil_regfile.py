# SPDX-License-Identifier: MIT
"""One AXI4-Lite slave register file, generated from a :class:`octofuzz.hw.regmap.RegisterMap`.

Every bus-facing core (both fuzzy architectures, the Hopfield core, the self-test) puts this
component in front of its logic; what a register does comes from the access type of each of
its fields in the map, never from its name:

- ``ro``: reads the hardware input port ``<reg>_<field>`` (a register with a constant ``value``
  has no port and reads that constant); writes are ignored.
- ``rw``: a register inside the file, output port ``<reg>_<field>``; each byte lane is written
  only where its WSTRB bit is set (reset value ``Field.reset``).
- ``w1s``: writing 1 (in a strobed lane) gives a one-clock pulse on output ``<reg>_<field>``
  in the clock after the write is accepted; reads 0.
- ``w1c``: an event flag, output ``<reg>_<field>``: the hardware input ``<reg>_<field>_set``
  sets it, writing 1 clears it, and a set in the same clock as a clear WINS (the flag stays 1:
  a result is never lost). ``Field.hw_clear`` adds an input ``<reg>_<field>_clr`` that clears
  it too (a set wins over that as well). ``Field.irq_enable = "REG.FIELD"`` names the ``rw``
  bit that routes it to ``irq`` (irq = OR of every enabled event).

Bus protocol (AXI4-Lite, 32-bit data, ``regmap.addr_bits`` byte address):

- Decode on the word address ``addr[addr_bits-1:2]``: a narrow or unaligned access to any
  byte of a word hits that word (read data is always the whole word; the master picks its
  lanes, WSTRB selects the written ones).
- Unmapped words read 0 with RRESP = OKAY, writes to them (and to ``ro`` fields) are ignored
  with BRESP = OKAY. OKAY rather than SLVERR because a Zynq GP port turns SLVERR into an
  external abort: a register dump or a probe of the 4 KiB window from Linux (``devmem``, a
  debugger) would kill the process instead of showing zeros; a wrong base address is caught
  by MAGIC and ID instead.
- A write is accepted (AWREADY = WREADY, one clock) when AWVALID and WVALID are both high and
  the write-response slot is free (no BVALID, or BREADY this clock); BVALID follows the next
  clock. A read is accepted when no read response is pending or it is taken this clock; RVALID
  and RDATA follow the next clock. Reads have no side effects. One write and one read may be
  accepted in the same clock.
- Reset: ``aresetn`` (active low, synchronous to ``aclk``) is taken here directly: in every
  clock where it is low, AWREADY/WREADY/ARREADY/BVALID/RVALID are low (nothing is accepted and
  no response is shown), and every register of the file is reset at that clock edge.

The component clocks its registers in its own local, reset-less domain ``axil`` driven from
``aclk``; every reset is explicit from ``aresetn``, so the emitted module has exactly the ports
of its signature (no Amaranth ``clk``/``rst``), alone or inside a bus top (which defines
``sync`` from the same ``aclk`` for its core: :func:`axi_sync_domain`).

``plant`` (test hook, keyword-only) puts a known defect back, so that a test can show the
formal run and the cosimulation catch it: ``"byte_address"`` decodes the full byte address
(``addr == offset``), ``"clear_wins"`` lets a software clear in the same clock as a hardware
set win, ``"late_reset"`` registers ``aresetn`` one clock late and leaves the readies and
valids ungated in reset.
"""

from __future__ import annotations

import operator
from functools import reduce

from amaranth.hdl import Cat, ClockDomain, Const, Module, Mux, Signal
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from octofuzz.hw.regmap import Field, Register, RegisterMap

__all__ = [
    "AXI_CHANNELS",
    "BUS_WAIVERS",
    "PLANTS",
    "AxiLiteSignature",
    "AxiLiteRegisterFile",
    "RegisterFileSignature",
    "axi_sync_domain",
    "field_port",
    "forward_bus",
]

#: The AXI4-Lite channel ports, seen from the slave: (name after ``s_axi_``, In/Out, width);
#: a width of ``None`` is the address width.
AXI_CHANNELS = (
    ("awaddr", "in", None),
    ("awvalid", "in", 1),
    ("awready", "out", 1),
    ("wdata", "in", 32),
    ("wstrb", "in", 4),
    ("wvalid", "in", 1),
    ("wready", "out", 1),
    ("bresp", "out", 2),
    ("bvalid", "out", 1),
    ("bready", "in", 1),
    ("araddr", "in", None),
    ("arvalid", "in", 1),
    ("arready", "out", 1),
    ("rdata", "out", 32),
    ("rresp", "out", 2),
    ("rvalid", "out", 1),
    ("rready", "in", 1),
)

#: Verilator waivers of a module holding the register file
# (:func:`octofuzz.hw.checks.write_waivers`).
BUS_WAIVERS = tuple(
    (
        "UNUSEDSIGNAL",
        f"*s_axi_{ch}addr*",
        "registers are decoded on the word address addr[11:2]; the byte lanes of a write are "
        "given by WSTRB, so addr[1:0] is deliberately not read",
    )
    for ch in ("aw", "ar")
)

#: Names accepted by ``plant`` (see the module docstring).
PLANTS = frozenset({"byte_address", "clear_wins", "late_reset"})


class AxiLiteSignature(wiring.Signature):
    """``aclk``, ``aresetn``, the flat ``s_axi_*`` slave channels and ``irq`` (32-bit data,
    ``addr_bits``-bit byte address). Flat names, so that an HDL harness or the Vivado top
    binds them by name."""

    def __init__(self, *, addr_bits: int = 12, extra: dict | None = None):
        members = {"aclk": In(1), "aresetn": In(1)}
        for name, direction, width in AXI_CHANNELS:
            w = addr_bits if width is None else width
            members[f"s_axi_{name}"] = In(w) if direction == "in" else Out(w)
        members["irq"] = Out(1)
        members.update(extra or {})
        self.addr_bits = addr_bits
        super().__init__(members)


def field_port(reg: Register, f: Field) -> str:
    """Hardware port name of field ``f`` of ``reg``: ``<reg>_<field>`` in lower case (just
    ``<reg>`` when the field carries the register's name)."""
    name = reg.name if f.name == reg.name else f"{reg.name}_{f.name}"
    return name.lower()


class RegisterFileSignature(AxiLiteSignature):
    """:class:`AxiLiteSignature` plus one hardware port per field (module docstring)."""

    def __init__(self, regmap: RegisterMap):
        extra = {}
        for reg in regmap.registers:
            if reg.value is not None:
                continue
            for f in reg.fields:
                port = field_port(reg, f)
                if f.access == "ro":
                    extra[port] = In(f.width)
                elif f.access in ("rw", "w1s"):
                    extra[port] = Out(f.width, init=f.reset if f.access == "rw" else 0)
                elif f.access == "w1c":
                    extra[port] = Out(f.width)
                    extra[f"{port}_set"] = In(f.width)
                    if f.hw_clear:
                        extra[f"{port}_clr"] = In(f.width)
        super().__init__(addr_bits=regmap.addr_bits, extra=extra)


def _check_map(regmap: RegisterMap) -> None:
    words = {}
    rw_fields = set()
    for reg in regmap.registers:
        if reg.offset % 4 or not 0 <= reg.offset < 1 << regmap.addr_bits:
            raise ValueError(f"{reg.name}: offset 0x{reg.offset:X} is not a word in the window")
        if reg.offset in words:
            raise ValueError(
                f"{reg.name}: offset 0x{reg.offset:X} already used by {words[reg.offset]}"
            )
        words[reg.offset] = reg.name
        used = 0
        for f in reg.fields:
            if f.lsb < 0 or f.width < 1 or f.lsb + f.width > 32:
                raise ValueError(f"{reg.name}.{f.name}: bits outside the 32-bit word")
            if used & f.mask:
                raise ValueError(f"{reg.name}.{f.name}: overlaps another field")
            used |= f.mask
            if f.access == "rw":
                rw_fields.add(f"{reg.name}.{f.name}")
    for reg in regmap.registers:
        for f in reg.fields:
            if f.irq_enable is not None and (f.access != "w1c" or f.irq_enable not in rw_fields):
                raise ValueError(
                    f"{reg.name}.{f.name}: irq_enable needs a w1c field and an rw field name"
                )


class AxiLiteRegisterFile(wiring.Component):
    """AXI4-Lite slave holding the registers of ``regmap`` (see the module docstring).

    Parameters
    ----------
    regmap : RegisterMap
        The description; offsets, access types, reset values and constants come from it.
    plant : frozenset[str]
        Test hook: defects to put back (:data:`PLANTS`); empty in every product build.
    """

    def __init__(self, *, regmap: RegisterMap, plant: frozenset[str] = frozenset()):
        plant = frozenset(plant)
        if not plant <= PLANTS:
            raise ValueError(f"unknown plant {sorted(plant - PLANTS)} (known: {sorted(PLANTS)})")
        _check_map(regmap)
        self.regmap = regmap
        self.plant = plant
        super().__init__(RegisterFileSignature(regmap))

    def elaborate(self, platform):
        m = Module()
        rmap, plant = self.regmap, self.plant
        m.domains.axil = cd = ClockDomain("axil", local=True, reset_less=True)
        m.d.comb += cd.clk.eq(self.aclk)

        # reset: every register below is reset-less and cleared explicitly while `reset`
        reset = Signal()
        live = Signal()  # gates readies and valids: low in every reset clock
        if "late_reset" in plant:
            late = Signal(init=1, reset_less=True)
            m.d.axil += late.eq(~self.aresetn)
            m.d.comb += [reset.eq(late), live.eq(1)]
        else:
            m.d.comb += [reset.eq(~self.aresetn), live.eq(self.aresetn)]

        def hit(addr, reg):
            if "byte_address" in plant:
                return addr == reg.offset
            return addr[2:] == reg.offset >> 2

        # ---- write channel
        bvalid = Signal(reset_less=True)
        take_w = Signal()
        m.d.comb += [
            take_w.eq(
                live & self.s_axi_awvalid & self.s_axi_wvalid & (~bvalid | self.s_axi_bready)
            ),
            self.s_axi_awready.eq(take_w),
            self.s_axi_wready.eq(take_w),
            self.s_axi_bvalid.eq(bvalid & live),
            self.s_axi_bresp.eq(0),
        ]
        with m.If(reset):
            m.d.axil += bvalid.eq(0)
        with m.Elif(take_w):
            m.d.axil += bvalid.eq(1)
        with m.Elif(self.s_axi_bready):
            m.d.axil += bvalid.eq(0)

        data, strb = self.s_axi_wdata, self.s_axi_wstrb
        # bit mask of the strobed byte lanes
        lanes = Cat(*[strb[b].replicate(8) for b in range(4)])

        values = {}  # "REG.FIELD" -> Value read back
        for reg in rmap.registers:
            if reg.value is not None:
                continue
            w_hit = Signal(name=f"wr_{reg.name.lower()}")
            m.d.comb += w_hit.eq(take_w & hit(self.s_axi_awaddr, reg))
            for f in reg.fields:
                port = getattr(self, field_port(reg, f))
                sl = slice(f.lsb, f.lsb + f.width)
                written = (data & lanes)[sl]  # the field's bits of this write, 0 where unstrobed
                key = f"{reg.name}.{f.name}"
                if f.access == "ro":
                    values[key] = port
                elif f.access == "rw":
                    store = Signal(f.width, init=f.reset, reset_less=True, name=f"{key}".lower())
                    merged = (store & ~lanes[sl]) | (data[sl] & lanes[sl])
                    with m.If(reset):
                        m.d.axil += store.eq(f.reset)
                    with m.Elif(w_hit):
                        m.d.axil += store.eq(merged)
                    m.d.comb += port.eq(store)
                    values[key] = store
                elif f.access == "w1s":
                    pulse = Signal(f.width, reset_less=True, name=f"{key}".lower())
                    with m.If(reset):
                        m.d.axil += pulse.eq(0)
                    with m.Else():
                        m.d.axil += pulse.eq(Mux(w_hit, written, 0))
                    m.d.comb += port.eq(pulse)
                    values[key] = Const(0, f.width)
                elif f.access == "w1c":
                    flag = Signal(f.width, reset_less=True, name=f"{key}".lower())
                    hw_set = getattr(self, f"{field_port(reg, f)}_set")
                    clear = Mux(w_hit, written, 0)
                    if f.hw_clear:
                        clear = clear | getattr(self, f"{field_port(reg, f)}_clr")
                    with m.If(reset):
                        m.d.axil += flag.eq(0)
                    with m.Else():
                        if "clear_wins" in plant:
                            m.d.axil += flag.eq((flag | hw_set) & ~clear)
                        else:
                            m.d.axil += flag.eq((flag & ~clear) | hw_set)
                    m.d.comb += port.eq(flag)
                    values[key] = flag
                else:
                    raise ValueError(f"{key}: unknown access {f.access!r}")

        # ---- interrupt: OR of the enabled events
        sources = []
        for reg in rmap.registers:
            for f in reg.fields:
                if f.irq_enable is not None:
                    sources.append((values[f"{reg.name}.{f.name}"] & values[f.irq_enable]).any())
        m.d.comb += self.irq.eq(reduce(operator.or_, sources) if sources else 0)

        # ---- read channel: AND-OR mux over the words (unmapped words read 0)
        rvalid = Signal(reset_less=True)
        rdata = Signal(32, reset_less=True)
        take_r = Signal()
        m.d.comb += [
            take_r.eq(live & self.s_axi_arvalid & (~rvalid | self.s_axi_rready)),
            self.s_axi_arready.eq(take_r),
            self.s_axi_rvalid.eq(rvalid & live),
            self.s_axi_rdata.eq(rdata),
            self.s_axi_rresp.eq(0),
        ]
        terms = []
        for reg in rmap.registers:
            if reg.value is not None:
                word = Const(reg.value, 32)
            else:
                word = Signal(32, name=f"rd_{reg.name.lower()}")
                parts = []
                for f in reg.fields:
                    parts.append((f.lsb, f.width, values[f"{reg.name}.{f.name}"]))
                m.d.comb += [word[lsb : lsb + w].eq(v) for lsb, w, v in parts]
            terms.append(Mux(hit(self.s_axi_araddr, reg), word, 0))
        with m.If(reset):
            m.d.axil += [rvalid.eq(0), rdata.eq(0)]
        with m.Elif(take_r):
            m.d.axil += [rvalid.eq(1), rdata.eq(reduce(operator.or_, terms))]
        with m.Elif(self.s_axi_rready):
            m.d.axil += rvalid.eq(0)
        return m


def axi_sync_domain(m: Module, aclk) -> None:
    """Define the reset-less ``sync`` domain of a bus top on ``aclk`` (resets come from
    ``aresetn`` explicitly: :class:`amaranth.hdl.ResetInserter` around the core)."""
    m.domains.sync = cd = ClockDomain("sync", reset_less=True)
    m.d.comb += cd.clk.eq(aclk)


def forward_bus(m: Module, outer: wiring.Component, regfile: AxiLiteRegisterFile) -> None:
    """Connect the clock, reset, AXI channels and ``irq`` of ``outer`` (a component with an
    :class:`AxiLiteSignature`) straight to ``regfile``."""
    m.d.comb += [regfile.aclk.eq(outer.aclk), regfile.aresetn.eq(outer.aresetn)]
    for name, direction, _width in AXI_CHANNELS:
        mine, theirs = getattr(outer, f"s_axi_{name}"), getattr(regfile, f"s_axi_{name}")
        m.d.comb += theirs.eq(mine) if direction == "in" else mine.eq(theirs)
    m.d.comb += outer.irq.eq(regfile.irq)
