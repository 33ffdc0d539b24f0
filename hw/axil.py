# SPDX-License-Identifier: MIT
"""AXI4-Lite bus top of a fuzzy core: :class:`hw.axil_regfile.AxiLiteRegisterFile` + the core.

:class:`AxiLiteFuzzy` (emitted as ``<core>_axil_regs.v``/``.sv``) has the ports of
:class:`hw.axil_regfile.AxiLiteSignature`: ``aclk``, ``aresetn`` (active low, synchronous),
the flat ``s_axi_*`` slave channels (32-bit data, 12-bit byte address) and ``irq``. The bus
protocol, the word-address decode, the reset behaviour and the access types are those of the
register file; this module only connects the core to the register file's field ports:

- ``IN_*`` (rw) drive the core's ``s_<input>`` words;
- an accepted START (CTRL.START pulse while not BUSY) offers one input to the core and clears
  DONE; BUSY is high from then until the result is captured;
- the clock edge where the core's ``m_valid`` is high captures the outputs into ``OUT_*``
  (sign- or zero-extended to 32 bits) and the flags into FLAGS, and sets the STATUS.DONE
  event in the same edge (a software clear in that clock loses: DONE is never lost);
- ``irq`` = DONE and CTRL.IRQ_EN (the register file's interrupt).

START-to-DONE: see docs/hardware.md (measured in the cosimulation trace).
"""

from __future__ import annotations

from amaranth.hdl import Cat, Module, ResetInserter, Signal
from amaranth.lib import wiring

from hw.axil_regfile import (
    AxiLiteRegisterFile,
    AxiLiteSignature,
    axi_sync_domain,
    field_port,
    forward_bus,
)
from hw.regmap import RegisterMap

__all__ = ["ADDR_BITS", "AxiLiteFuzzy", "axil_top_groups", "render_axil_top"]

ADDR_BITS = 12


class AxiLiteFuzzy(wiring.Component):
    """AXI4-Lite slave exposing ``core`` through ``regmap`` (module docstring).

    Parameters
    ----------
    core : wiring.Component
        Any core with the fuzzy stream ports ``s_valid``/``s_ready``/``s_<input>``,
        ``m_valid``/``m_ready``/``m_<output>``/``m_<input>_saturated``/``m_no_rule_fired``
        and ``constants`` (:class:`golden.fixed.FixedConstants`).
    regmap : RegisterMap
        :func:`hw.regmap.fuzzy_register_map` of the core.
    plant : frozenset[str]
        Test hook handed to the register file (:data:`hw.axil_regfile.PLANTS`).
    """

    def __init__(self, *, core, regmap: RegisterMap, plant: frozenset[str] = frozenset()):
        self.core = core
        self.regmap = regmap
        self.regfile = AxiLiteRegisterFile(regmap=regmap, plant=plant)
        super().__init__(AxiLiteSignature(addr_bits=regmap.addr_bits))

    def _port(self, reg_name: str, field_name: str | None = None, suffix: str = ""):
        """The register file's port of a field (the first field when ``field_name`` is None)."""
        reg = self.regmap.by_name(reg_name)
        fields = [f for f in reg.fields if field_name in (None, f.name)]
        return getattr(self.regfile, field_port(reg, fields[0]) + suffix)

    def elaborate(self, platform):
        m = Module()
        core, rmap, regs = self.core, self.regmap, self.regfile
        c = core.constants
        axi_sync_domain(m, self.aclk)
        m.submodules.regs = regs
        forward_bus(m, self, regs)
        m.submodules.core = ResetInserter({"sync": ~self.aresetn})(core)

        by_signal = {r.signal: r for r in rmap.registers if r.signal}
        for name in c.input_names:
            reg = by_signal[f"s_{name}"]
            m.d.comb += getattr(core, f"s_{name}").eq(self._port(reg.name))

        glue = Module()  # reset by aresetn like the core
        pending = Signal()
        busy = Signal()
        start = Signal()
        glue.d.comb += [
            start.eq(self._port("CTRL", "START") & ~busy),
            core.s_valid.eq(pending),
            core.m_ready.eq(1),
            self._port("STATUS", "BUSY").eq(busy),
            self._port("STATUS", "DONE", "_set").eq(core.m_valid),
            self._port("STATUS", "DONE", "_clr").eq(start),
        ]
        with glue.If(start):
            glue.d.sync += [pending.eq(1), busy.eq(1)]
        with glue.If(core.s_valid & core.s_ready):
            glue.d.sync += pending.eq(0)

        flags = self.regmap.by_name("FLAGS")
        flag_values = [getattr(core, f"m_{n}_saturated") for n in c.input_names]
        flag_values.append(core.m_no_rule_fired)
        for name, fmt in zip(c.output_names, c.output_formats, strict=True):
            reg = by_signal[f"m_{name}"]
            held = Signal(fmt.width, name=f"out_{name}")
            with glue.If(core.m_valid):
                glue.d.sync += held.eq(getattr(core, f"m_{name}"))
            glue.d.comb += self._port(reg.name).eq(held.as_signed() if fmt.signed else held)
        held_flags = Signal(len(flag_values))
        with glue.If(core.m_valid):
            glue.d.sync += [held_flags.eq(Cat(*flag_values)), busy.eq(0)]
        for i, f in enumerate(flags.fields):
            glue.d.comb += getattr(regs, field_port(flags, f)).eq(held_flags[i])
        m.submodules.glue = ResetInserter({"sync": ~self.aresetn})(glue)
        return m


def axil_top_groups(*, addr_bits: int = ADDR_BITS, extra=()) -> list:
    """Interface groups of an AXI4-Lite bus top (:func:`hw.verilog_top.render_verilog_top`):
    ``aclk`` (ASSOCIATED_BUSIF S_AXI, ASSOCIATED_RESET aresetn), ``aresetn`` (active low),
    ``S_AXI``, ``irq`` (level high), then ``extra`` groups."""
    from hw.verilog_top import Clock, Interrupt, Pin, Reset, axil_slave

    return [
        Clock(Pin("aclk", "input"), busifs=("S_AXI",), reset="aresetn"),
        Reset(Pin("aresetn", "input"), active_low=True),
        axil_slave(addr_width=addr_bits),
        Interrupt(Pin("irq", "output"), sensitivity="LEVEL_HIGH"),
        *extra,
    ]


def render_axil_top(*, top: str, inner: str, addr_bits: int = ADDR_BITS, extra=()) -> str:
    """The Verilog-2001 Vivado top ``top`` around the emitted bus module ``inner``."""
    from hw.verilog_top import render_verilog_top

    return render_verilog_top(
        top=top,
        inner=inner,
        groups=axil_top_groups(addr_bits=addr_bits, extra=extra),
        description=(
            "AXI4-Lite slave for the PS7 GP port (block design / module reference); aresetn is\n"
            "active low and synchronous to aclk (proc_sys_reset), taken by the inner module."
        ),
    )
