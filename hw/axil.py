# SPDX-License-Identifier: MIT
"""AXI4-Lite bus tops of stream cores: :class:`octofuzz.hw.axil_regfile.AxiLiteRegisterFile` + a
core.

:class:`AxiLiteStreamTop` runs one input at a time through any valid/ready core;
:class:`AxiLiteFuzzy` binds it to a fuzzy core (emitted as ``<core>_axil_regs.sv``),
:class:`octofuzz.hw.hopfield_axil.AxiLiteHopfield` to the Hopfield core. A bus top has the ports of
:class:`octofuzz.hw.axil_regfile.AxiLiteSignature`: ``aclk``, ``aresetn`` (active low, synchronous),
the flat ``s_axi_*`` slave channels (32-bit data, 12-bit byte address) and ``irq``. The bus
protocol, the word-address decode, the reset behaviour and the access types are those of the
register file; this module only connects the core to the register file's field ports:

- ``IN_*`` (rw) are latched in the clock an accepted START (CTRL.START pulse while not
  BUSY) is acted on, and the latch drives the core's input words: software may write the
  next input into ``IN_*`` while BUSY (it reads back what it wrote) without touching the
  running inference, as a driver that prepares the next vector during this one expects;
- an accepted START offers one input to the core and clears DONE; BUSY is high from then
  until the result is captured;
- the clock edge of the core's output handshake (its ready is held high) captures the
  outputs into ``OUT_*`` (sign- or zero-extended) and the flags, and sets the STATUS.DONE
  event in the same edge (a software clear in that clock loses: DONE is never lost);
- ``irq`` = DONE and CTRL.IRQ_EN (the register file's interrupt).

START-to-DONE: see docs/hardware.md (measured in the cosimulation trace).
"""

from __future__ import annotations

from amaranth.hdl import Module, ResetInserter, Signal, Value
from amaranth.lib import wiring

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.hw.axil_regfile import (
    BUS_WAIVERS,
    PLANTS,
    AxiLiteRegisterFile,
    AxiLiteSignature,
    axi_sync_domain,
    field_port,
    forward_bus,
)
from octofuzz.hw.regmap import RegisterMap

__all__ = [
    "ADDR_BITS",
    "BUSY_TIMEOUT",
    "AxiLiteFuzzy",
    "AxiLiteStreamTop",
    "STREAM_TOP_WAIVERS",
    "TOP_PLANTS",
    "axil_top_groups",
    "render_axil_top",
]

ADDR_BITS = 12

#: Test-only defects of the glue (``plant`` of :class:`AxiLiteStreamTop`).
TOP_PLANTS = frozenset({"unlatched_inputs", "busy_timeout"})

#: Clocks the planted ``busy_timeout`` watchdog waits for a result (far beyond any BMC depth).
BUSY_TIMEOUT = 1 << 16

#: Verilator waivers of a bus module around a core with :mod:`amaranth.lib.stream` ports.
STREAM_TOP_WAIVERS = (
    *BUS_WAIVERS,
    (
        "UNUSEDSIGNAL",
        "*core.o__payload*",
        "the flattened core's output port wire: Yosys keeps it under the port's name while "
        "the capture registers read the same bits through other aliases (flatten artifact; "
        "every payload field is read)",
    ),
)


class AxiLiteStreamTop(wiring.Component):
    """AXI4-Lite bus top of a one-at-a-time stream core (module docstring).

    Parameters
    ----------
    core : wiring.Component
        The core, elaborated as submodule ``core`` and reset by ``aresetn``.
    regmap : RegisterMap
        Must hold CTRL.START (w1s), STATUS.BUSY (ro) and STATUS.DONE (w1c with hw_clear).
    handshake : tuple
        ``(in_valid, in_ready, out_valid, out_ready)`` signals of ``core``.
    inputs : list of (register name, core signal)
        rw registers whose (first) field drives a core input word.
    results : list of (register name, field name, core signal)
        ro fields that capture a core output at the output handshake (a signed core signal
        is sign-extended to the field width).
    plant : frozenset[str]
        Test hook: the register file's defects (:data:`octofuzz.hw.axil_regfile.PLANTS`) and
        those of :data:`TOP_PLANTS`: ``"unlatched_inputs"`` (IN_* drive the core directly, as
        before the latch), ``"busy_timeout"`` (a watchdog: BUSY drops after
        :data:`BUSY_TIMEOUT` clocks without a result and a new START is accepted while the
        core still holds the old input; too deep for any BMC, found by k-induction).

    The glue's registers are attributes (:attr:`busy`, :attr:`pending`, :attr:`busy_at_write`,
    :attr:`start`, :attr:`latched`, :attr:`held`), so that a formal harness can name them in
    white-box invariants (docs/formal.md).
    """

    def __init__(self, *, core, regmap: RegisterMap, handshake, inputs, results, plant=frozenset()):
        self.core = core
        self.regmap = regmap
        plant = frozenset(plant)
        known = PLANTS | TOP_PLANTS
        if not plant <= known:
            raise ValueError(f"unknown plant {sorted(plant - known)} (known: {sorted(known)})")
        self._unlatched = "unlatched_inputs" in plant
        self._timeout = "busy_timeout" in plant
        self.regfile = AxiLiteRegisterFile(regmap=regmap, plant=plant - TOP_PLANTS)
        self._handshake = handshake
        self._inputs = list(inputs)
        self._results = list(results)
        #: an input is offered to the core (its valid), from an accepted START to its handshake
        self.pending = Signal(name="pending")
        #: STATUS.BUSY: from an accepted START to the result
        self.busy = Signal(name="busy")
        #: BUSY as software read it in the clock of the START write (one clock late)
        self.busy_at_write = Signal(name="busy_at_write")
        #: the accepted START (the CTRL.START pulse while neither BUSY nor busy_at_write)
        self.start = Signal(name="start")
        #: ``{IN_* register name: the word latched at the accepted START}`` (drives the core)
        self.latched = {}
        for reg_name, _signal in self._inputs:
            width = len(self._port(reg_name))
            self.latched[reg_name] = Signal(
                width, name=f"latched_{reg_name.lower()}", reset_less=True
            )
        #: the captured results, one per entry of ``results``: ``{"REG" or "REG.FIELD": held}``
        self.held = {}
        for k, (reg_name, field_name, signal) in enumerate(self._results):
            shape = Value.cast(signal).shape()
            key = reg_name if field_name is None else f"{reg_name}.{field_name}"
            self.held[key] = Signal(shape, name=f"held_{k}_{reg_name.lower()}")
        super().__init__(AxiLiteSignature(addr_bits=regmap.addr_bits))

    def _port(self, reg_name: str, field_name: str | None = None, suffix: str = ""):
        """The register file's port of a field (the first field when ``field_name`` is None)."""
        reg = self.regmap.by_name(reg_name)
        fields = [f for f in reg.fields if field_name in (None, f.name)]
        return getattr(self.regfile, field_port(reg, fields[0]) + suffix)

    def elaborate(self, platform):
        m = Module()
        core, regs = self.core, self.regfile
        in_valid, in_ready, out_valid, out_ready = self._handshake
        axi_sync_domain(m, self.aclk)
        m.submodules.regs = regs
        forward_bus(m, self, regs)
        m.submodules.core = ResetInserter({"sync": ~self.aresetn})(core)
        glue = Module()  # reset by aresetn like the core
        pending, busy, busy_at_write, start = (
            self.pending,
            self.busy,
            self.busy_at_write,
            self.start,
        )
        result = Signal()
        # The START pulse comes a clock after its write: gate it with BUSY of that write clock
        # too, or a START written as the result arrives (BUSY still 1: ignored, as documented)
        # would start a new inference and clear the DONE just set (found by docs/formal.md).
        glue.d.sync += busy_at_write.eq(busy)
        glue.d.comb += [
            start.eq(self._port("CTRL", "START") & ~busy & ~busy_at_write),
            in_valid.eq(pending),
            out_ready.eq(1),
            result.eq(out_valid),
            self._port("STATUS", "BUSY").eq(busy),
            self._port("STATUS", "DONE", "_set").eq(result),
            self._port("STATUS", "DONE", "_clr").eq(start),
        ]
        for reg_name, signal in self._inputs:
            word = self._port(reg_name)
            latched = self.latched[reg_name]
            with glue.If(start):
                glue.d.sync += latched.eq(word)
            glue.d.comb += signal.eq(word if self._unlatched else latched)
        with glue.If(start):
            glue.d.sync += [pending.eq(1), busy.eq(1)]
        with glue.If(in_valid & in_ready):
            glue.d.sync += pending.eq(0)
        with glue.If(result):
            glue.d.sync += busy.eq(0)
        if self._timeout:  # planted defect: give up on a core that has not answered
            waited = Signal(range(BUSY_TIMEOUT), name="waited")
            with glue.If(start | result):
                glue.d.sync += waited.eq(0)
            with glue.Elif(busy):
                glue.d.sync += waited.eq(waited + 1)
                with glue.If(waited == BUSY_TIMEOUT - 1):
                    glue.d.sync += [busy.eq(0), pending.eq(0)]
        for held, (reg_name, field_name, signal) in zip(
            self.held.values(), self._results, strict=True
        ):
            with glue.If(result):
                glue.d.sync += held.eq(Value.cast(signal))
            glue.d.comb += self._port(reg_name, field_name).eq(held)
        m.submodules.glue = ResetInserter({"sync": ~self.aresetn})(glue)
        return m


class AxiLiteFuzzy(AxiLiteStreamTop):
    """Fuzzy core behind the register file of :func:`octofuzz.hw.regmap.fuzzy_register_map`.

    ``core``: any component with the fuzzy stream ports of
    :func:`octofuzz.hw.fuzzy_common.stream_signature` (``i`` / ``o``) and ``constants``
    (:class:`octofuzz.golden.fixed.FixedConstants`); ``plant`` as :class:`AxiLiteStreamTop`'s.
    """

    def __init__(self, *, core, regmap: RegisterMap, plant: frozenset[str] = frozenset()):
        c = core.constants
        by_signal = {r.signal: r for r in regmap.registers if r.signal}
        inputs = [(by_signal[f"i.{n}"].name, core.i.payload[n]) for n in c.input_names]
        results = [(by_signal[f"o.{n}"].name, None, core.o.payload[n]) for n in c.output_names]
        flags = regmap.by_name("FLAGS").fields
        sources = [core.o.payload[saturated_name(n)] for n in c.input_names]
        sources.append(core.o.payload[NO_RULE_FIRED])
        results += [("FLAGS", f.name, v) for f, v in zip(flags, sources, strict=True)]
        super().__init__(
            core=core,
            regmap=regmap,
            handshake=(core.i.valid, core.i.ready, core.o.valid, core.o.ready),
            inputs=inputs,
            results=results,
            plant=plant,
        )


def axil_top_groups(*, addr_bits: int = ADDR_BITS, extra=()) -> list:
    """Interface groups of an AXI4-Lite bus top
    (:func:`octofuzz.hw.verilog_top.render_verilog_top`): ``aclk`` (ASSOCIATED_BUSIF S_AXI,
    ASSOCIATED_RESET aresetn), ``aresetn`` (active low), ``S_AXI``, ``irq`` (level high), then
    ``extra`` groups."""
    from octofuzz.hw.verilog_top import Clock, Interrupt, Pin, Reset, axil_slave

    return [
        Clock(Pin("aclk", "input"), busifs=("S_AXI",), reset="aresetn"),
        Reset(Pin("aresetn", "input"), active_low=True),
        axil_slave(addr_width=addr_bits),
        Interrupt(Pin("irq", "output"), sensitivity="LEVEL_HIGH"),
        *extra,
    ]


def render_axil_top(*, top: str, inner: str, addr_bits: int = ADDR_BITS, extra=()) -> str:
    """The Verilog-2001 Vivado top ``top`` around the emitted bus module ``inner``."""
    from octofuzz.hw.verilog_top import render_verilog_top

    return render_verilog_top(
        top=top,
        inner=inner,
        groups=axil_top_groups(addr_bits=addr_bits, extra=extra),
        description=(
            "AXI4-Lite slave for the PS7 GP port (block design / module reference); aresetn is\n"
            "active low and synchronous to aclk (proc_sys_reset), taken by the inner module."
        ),
    )
