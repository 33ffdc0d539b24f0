# SPDX-License-Identifier: MIT
"""Formal harness of the AXI4-Lite register file: the bus logic with the datapath cut.

The fuzzy core behind the register file is replaced by :class:`CoreStub`, whose outputs are
free inputs of the formal top (``f_core_*``): the solver picks ``s_ready``, ``m_valid`` and
every result bit in every clock, under ``stream_core_stub``'s assumptions (a result only
while an input is in flight). :class:`FormalTop` wires the design under test to the
property modules of ``sim/properties/`` (SystemVerilog, read by ``read_verilog -formal
-sv``): AXI4-Lite slave protocol (``axil_slave.sv``, after ZipCPU's faxil_slave), register
model (``axil_regs.sv``), stream handshake (``stream.sv``).

:func:`axil_tasks` returns the three tasks of one design: ``protocol`` (reset, handshakes,
outstanding bound, no response without request), ``regs`` (register model and responses)
and ``cover`` (the transactions a bus sees, so that none of the assumptions makes them
impossible).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from typing import Callable

from amaranth.back import rtlil
from amaranth.hdl import ClockSignal, Const, Instance, Module, ResetSignal, Signal
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from hw.fuzzy_common import stream_signature
from sim.formal import FormalTask

__all__ = [
    "CoreStub",
    "FormalDut",
    "FormalTop",
    "AxilDesign",
    "axil_tasks",
    "property_sources",
]

ADDR_BITS = 12

# AXI4-Lite signals driven by the master (inputs of the slave) and by the slave
_MASTER = {
    "awaddr": ADDR_BITS,
    "awvalid": 1,
    "wdata": 32,
    "wstrb": 4,
    "wvalid": 1,
    "bready": 1,
    "araddr": ADDR_BITS,
    "arvalid": 1,
    "rready": 1,
}
_SLAVE = {"awready": 1, "wready": 1, "bresp": 2, "bvalid": 1, "arready": 1, "rdata": 32}
_SLAVE |= {"rresp": 2, "rvalid": 1}


def property_sources(*names: str) -> dict[str, str]:
    """Texts of the property files ``sim/properties/<name>``."""
    folder = resources.files("sim") / "properties"
    return {name: (folder / name).read_text(encoding="utf-8") for name in names}


class CoreStub(wiring.Component):
    """Stands where a fuzzy stream core of ``constants`` stands (same ports, same
    ``latency`` / ``ii`` attributes); drives nothing itself."""

    def __init__(self, constants, *, latency: int = 1, ii: int = 1):
        self.constants = constants
        self.latency = latency
        self.ii = ii
        super().__init__(stream_signature(constants))

    def elaborate(self, platform):
        return Module()


class FormalDut(wiring.Component):
    """The bus component ``make_bus(stub)`` with the stub's ports brought out as
    ``f_core_<port>`` (stub outputs become inputs here, stub inputs outputs)."""

    def __init__(self, *, stub: CoreStub, make_bus: Callable):
        self.stub = stub
        self.bus = make_bus(self.stub)
        members = dict(self.bus.signature.members)
        for name, member in self.stub.signature.members.items():
            flow = In if member.flow == Out else Out
            members[f"f_core_{name}"] = flow(member.shape)
        super().__init__(wiring.Signature(members))

    def elaborate(self, platform):
        m = Module()
        m.submodules.bus = self.bus
        for name, member in self.bus.signature.members.items():
            outer, inner = getattr(self, name), getattr(self.bus, name)
            m.d.comb += inner.eq(outer) if member.flow == In else outer.eq(inner)
        for name, member in self.stub.signature.members.items():
            outer, inner = getattr(self, f"f_core_{name}"), getattr(self.stub, name)
            m.d.comb += inner.eq(outer) if member.flow == Out else outer.eq(inner)
        return m


@dataclass(frozen=True)
class RegisterChecks:
    """What the register model checks, taken from the register map."""

    rw: tuple[tuple[str, int, int, int], ...]  # name, offset, rw mask, must-read-0 mask
    const: tuple[tuple[str, int, int], ...]  # name, offset, value
    results: tuple[tuple[str, int, str, int, bool], ...]  # name, offset, core port, width, signed
    mapped: int  # one bit per word
    status: int
    ctrl: int
    done_bit: int
    start_bit: int
    irq_en_bit: int


def register_checks(rmap, constants) -> RegisterChecks:
    """The register model of ``rmap`` (a :class:`hw.regmap.RegisterMap`)."""
    c = constants
    rw, const, results = [], [], []
    mapped = 0
    for reg in rmap.registers:
        mapped |= 1 << (reg.offset >> 2)
        if reg.value is not None:
            const.append((reg.name, reg.offset, reg.value))
            continue
        rw_mask = sum(f.mask for f in reg.fields if f.access == "rw")
        w1s_mask = sum(f.mask for f in reg.fields if f.access == "w1s")
        if rw_mask:
            zero = w1s_mask
            if reg.signal is None:
                zero |= 0xFFFFFFFF & ~sum(f.mask for f in reg.fields)
            rw.append((reg.name, reg.offset, rw_mask, zero))
        if reg.signal is not None and reg.signal.startswith("m_"):
            name = reg.signal.removeprefix("m_")
            fmt = c.output_formats[c.output_names.index(name)]
            results.append((reg.name, reg.offset, reg.signal, fmt.width, fmt.signed))
    status = rmap.by_name("STATUS")
    ctrl = rmap.by_name("CTRL")

    def bit(reg, field):
        return next(f.lsb for f in reg.fields if f.name == field)

    return RegisterChecks(
        rw=tuple(rw),
        const=tuple(const),
        results=tuple(results),
        mapped=mapped,
        status=status.offset,
        ctrl=ctrl.offset,
        done_bit=bit(status, "DONE"),
        start_bit=bit(ctrl, "START"),
        irq_en_bit=bit(ctrl, "IRQ_EN"),
    )


@dataclass(frozen=True)
class AxilDesign:
    """A register-file design to verify.

    ``dut`` is the :class:`FormalDut`; ``wrap`` (optional) names a Verilog top module (in
    ``extra_sources``) that instantiates the DUT's module the way the shipped top does; its
    ports are ``aclk``, ``aresetn``, ``s_axi_*`` and ``irq``. ``reset_comb``: BVALID/RVALID
    are low in every reset cycle (not only the one after). ``unmapped_resp``: BRESP/RRESP of
    an unmapped word (0 OKAY, 2 SLVERR)."""

    dut: FormalDut
    checks: RegisterChecks
    dut_name: str = "dut"
    wrap: str | None = None
    extra_sources: tuple[tuple[str, str], ...] = ()
    reset_comb: bool = False
    unmapped_resp: int = 0
    max_outstanding: int = 1


class FormalTop(wiring.Component):
    """Free inputs (master side and core results) → DUT → property modules."""

    def __init__(self, design: AxilDesign, *, regs: bool):
        self.design = design
        self.regs = regs
        members = {f"s_axi_{n}": In(w) for n, w in _MASTER.items()}
        for name, member in design.dut.signature.members.items():
            if name.startswith("f_core_") and member.flow == In:
                members[name] = In(member.shape)
        super().__init__(wiring.Signature(members))

    def elaborate(self, platform):
        m = Module()
        d = self.design
        aresetn = Signal()
        m.d.comb += aresetn.eq(~ResetSignal())
        slave = {n: Signal(w, name=f"s_axi_{n}") for n, w in _SLAVE.items()}
        irq = Signal()
        core_out = {}
        for name, member in d.dut.signature.members.items():
            if name.startswith("f_core_") and member.flow == Out:
                core_out[name] = Signal(member.shape, name=name)
        axi = {f"s_axi_{n}": getattr(self, f"s_axi_{n}") for n in _MASTER}
        axi |= {f"s_axi_{n}": s for n, s in slave.items()}

        # ---- the design under test, inside its shipped top when there is one
        ports = {}
        for name in axi:
            ports[("i_" if name[6:] in _MASTER else "o_") + name] = axi[name]
        if d.wrap is None:
            ports |= {"i_clk": ClockSignal(), "i_rst": ResetSignal(), "o_irq": irq}
            for name, member in d.dut.signature.members.items():
                if name.startswith("f_core_"):
                    value = getattr(self, name) if member.flow == In else core_out[name]
                    ports[("i_" if member.flow == In else "o_") + name] = value
            m.submodules.dut = Instance(d.dut_name, **ports)
        else:
            ports |= {"i_aclk": ClockSignal(), "i_aresetn": aresetn, "o_irq": irq}
            m.submodules.dut = Instance(d.wrap, **ports)

        bus = dict(i_i_clk=ClockSignal(), i_i_aresetn=aresetn)
        for name, sig in axi.items():
            bus[f"i_i_{name[6:]}"] = sig
        m.submodules.axi = Instance(
            "axil_slave_props",
            p_AW=ADDR_BITS,
            p_F_MAXOUT=d.max_outstanding,
            p_F_OPT_RESET_COMB=int(d.reset_comb),
            p_F_OPT_ONE_AT_A_TIME=int(self.regs),
            o_f_awr_outstanding=Signal(4),
            o_f_wr_outstanding=Signal(4),
            o_f_rd_outstanding=Signal(4),
            **{k: v for k, v in bus.items()},
        )
        if d.wrap is not None:
            return m  # the core side is not reachable through the shipped top

        # ---- the core side: a legal stream core, and a regfile that drives it legally
        s_valid, s_ready = core_out["f_core_s_valid"], self.f_core_s_ready
        m_valid, m_ready = self.f_core_m_valid, core_out["f_core_m_ready"]
        clk_rst = dict(i_i_clk=ClockSignal(), i_i_aresetn=aresetn)
        m.submodules.core = Instance(
            "stream_core_stub",
            **clk_rst,
            i_i_s_valid=s_valid,
            i_i_s_ready=s_ready,
            i_i_m_valid=m_valid,
            i_i_m_ready=m_ready,
        )
        s_payload = [v for n, v in sorted(core_out.items()) if n.startswith("f_core_s_")]
        s_payload = [v for v in s_payload if v is not s_valid]
        if s_payload and not self.regs:  # checked in the protocol task
            from amaranth.hdl import Cat

            payload = Cat(*s_payload)
            m.submodules.core_in = Instance(
                "stream_handshake",
                p_WIDTH=len(payload),
                p_SOURCE_IS_DUT=1,
                **clk_rst,
                i_i_valid=s_valid,
                i_i_ready=s_ready,
                i_i_payload=payload,
            )
        result_names = [
            n
            for n, mem in d.dut.signature.members.items()
            if n.startswith("f_core_m_") and mem.flow == In and n != "f_core_m_valid"
        ]
        from amaranth.hdl import Cat

        result_payload = Cat(*[getattr(self, n) for n in result_names])
        m.submodules.core_out = Instance(
            "stream_handshake",
            p_WIDTH=len(result_payload),
            p_SOURCE_IS_DUT=0,
            **clk_rst,
            i_i_valid=m_valid,
            i_i_ready=m_ready,
            i_i_payload=result_payload,
        )
        if not self.regs:
            return m

        # ---- register model
        result = Signal()
        m.d.comb += result.eq(m_valid & m_ready)
        w = {n: Signal(ADDR_BITS if "addr" in n else 32 if "data" in n else 4 if "strb" in n else 1)
             for n in ("wr_issue", "wr_addr", "wr_data", "wr_strb", "wr_active", "rd_take",
                       "rd_addr", "rd_clean", "rd_quiet", "past_ok")}
        m.submodules.watch = Instance(
            "axil_watch",
            p_AW=ADDR_BITS,
            **{k: v for k, v in bus.items() if k[4:] not in ("wstrb", "bresp", "rdata", "rresp")
               and k[4:] not in ("awaddr",)},
            i_i_awaddr=axi["s_axi_awaddr"],
            i_i_wstrb=axi["s_axi_wstrb"],
            i_i_result=result,
            o_o_wr_issue=w["wr_issue"],
            o_o_wr_addr=w["wr_addr"],
            o_o_wr_data=w["wr_data"],
            o_o_wr_strb=w["wr_strb"],
            o_o_wr_active=w["wr_active"],
            o_o_rd_take=w["rd_take"],
            o_o_rd_addr=w["rd_addr"],
            o_o_rd_clean=w["rd_clean"],
            o_o_rd_quiet=w["rd_quiet"],
            o_f_past_ok=w["past_ok"],
        )
        rdata = slave["rdata"]
        wr = dict(i_i_wr_issue=w["wr_issue"], i_i_wr_addr=w["wr_addr"],
                  i_i_wr_data=w["wr_data"], i_i_wr_strb=w["wr_strb"])
        rd = dict(i_i_rd_take=w["rd_take"], i_i_rd_addr=w["rd_addr"], i_i_rdata=rdata,
                  i_i_past_ok=w["past_ok"])
        c = d.checks
        for name, offset, mask, zero in c.rw:
            m.submodules[f"rw_{name.lower()}"] = Instance(
                "axil_rw_word",
                p_AW=ADDR_BITS,
                p_ADDR=Const(offset, ADDR_BITS),
                p_MASK=Const(mask, 32),
                p_ZERO=Const(zero, 32),
                **clk_rst, **wr, **rd,
                i_i_rd_clean=w["rd_clean"],
            )
        for name, offset, value in c.const:
            m.submodules[f"ro_{name.lower()}"] = Instance(
                "axil_ro_const",
                p_AW=ADDR_BITS,
                p_ADDR=Const(offset, ADDR_BITS),
                p_VALUE=Const(value, 32),
                **rd,
            )
        for name, offset, port, width, signed in c.results:
            m.submodules[f"out_{name.lower()}"] = Instance(
                "axil_ro_result",
                p_AW=ADDR_BITS,
                p_ADDR=Const(offset, ADDR_BITS),
                p_WIDTH=width,
                p_SIGNED=int(signed),
                **clk_rst, **rd,
                i_i_result=result,
                i_i_value=getattr(self, f"f_core_{port}"),
                i_i_rd_quiet=w["rd_quiet"],
            )
        m.submodules.done = Instance(
            "axil_done_model",
            p_AW=ADDR_BITS,
            p_STATUS_ADDR=Const(c.status, ADDR_BITS),
            p_DONE_BIT=c.done_bit,
            p_CTRL_ADDR=Const(c.ctrl, ADDR_BITS),
            p_START_BIT=c.start_bit,
            p_IRQ_EN_BIT=c.irq_en_bit,
            **clk_rst, **wr, **rd,
            i_i_result=result,
            i_i_wr_active=w["wr_active"],
            i_i_rd_clean=w["rd_clean"],
            i_i_rd_quiet=w["rd_quiet"],
            i_i_irq=irq,
        )
        m.submodules.resp = Instance(
            "axil_resp_model",
            p_AW=ADDR_BITS,
            p_MAPPED=Const(c.mapped, 1 << (ADDR_BITS - 2)),
            p_UNMAPPED_RESP=Const(d.unmapped_resp, 2),
            **clk_rst,
            i_i_wr_issue=w["wr_issue"],
            i_i_wr_addr=w["wr_addr"],
            i_i_bvalid=slave["bvalid"],
            i_i_bready=axi["s_axi_bready"],
            i_i_bresp=slave["bresp"],
            i_i_rd_take=w["rd_take"],
            i_i_rd_addr=w["rd_addr"],
            i_i_rdata=rdata,
            i_i_rresp=slave["rresp"],
            i_i_past_ok=w["past_ok"],
        )
        return m


def _top_rtlil(design: AxilDesign, *, regs: bool) -> str:
    return rtlil.convert(FormalTop(design, regs=regs), name="formal_top", emit_src=False)


def axil_tasks(design: AxilDesign, *, prefix: str, depth: int = 20) -> dict[str, FormalTask]:
    """The ``protocol``, ``regs`` and ``cover`` tasks of ``design`` (named ``<prefix>_*``)."""
    dut_il = rtlil.convert(design.dut, name=design.dut_name, emit_src=False)
    props = property_sources("axil_slave.sv", "axil_regs.sv", "stream.sv")
    extra = dict(design.extra_sources)
    common = {"dut.il": dut_il, **extra, **props}
    # a shipped top leaves the stub's ports unconnected: make them free
    commands = ("flatten", "setundef -undriven -anyseq") if design.wrap is not None else ()
    tasks = {}
    for kind, mode, regs in (("protocol", "bmc", False), ("regs", "bmc", True),
                             ("cover", "cover", False)):
        if design.wrap is not None and kind == "regs":
            continue
        tasks[kind] = FormalTask(
            name=f"{prefix}_{kind}",
            top="formal_top",
            mode=mode,
            depth=depth,
            sources={"top.il": _top_rtlil(design, regs=regs), **common},
            commands=commands,
        )
    return tasks
