# SPDX-License-Identifier: MIT
"""Formal harnesses of the AXI4-Lite bus logic: the register file, and a bus top with its
core cut away.

:class:`FormalTop` puts the design under test (a module read from Amaranth's RTLIL) between
free inputs and the property modules of ``sim/properties/`` (SystemVerilog, read by
``read_verilog -formal -sv``): every input port of the design is an input of the formal top,
which the solver may set to anything in every clock, within the assumptions.

- Register file (:class:`octofuzz.hw.axil_regfile.AxiLiteRegisterFile`): its hardware ports (``ro``
  values, event ``_set`` / ``_clr``) are free; the AXI4-Lite slave rules
  (``axil_slave.sv``, after ZipCPU's faxil_slave) and one model per field of the register
  map, chosen by access type (``axil_regs.sv``), check it.
- Bus top of a fuzzy core (:class:`octofuzz.hw.axil.AxiLiteFuzzy`): the core is replaced by
  :class:`CoreStub`, whose outputs are free (``f_core_*``) under the assumptions of a legal
  stream core (``stream.sv``); the datapath is gone, the glue (START, BUSY, result capture,
  DONE) stays, and DONE is checked end to end. :func:`axil_top_probes` brings the glue's and
  the register file's registers out (``f_probe_*``) for the white-box invariants that make
  the bus-level models inductive.

:func:`regfile_tasks` and :func:`top_tasks` give the :class:`octofuzz.sim.formal.FormalTask` of
each.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources

from amaranth.back import rtlil
from amaranth.hdl import Cat, Const, Instance, Module, Signal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from octofuzz.hw.fuzzy_common import stream_signature
from octofuzz.hw.regmap import RegisterMap
from octofuzz.sim.formal import FormalTask

__all__ = [
    "CoreStub",
    "FormalDut",
    "FormalTop",
    "flat_ports",
    "formal_task",
    "property_sources",
    "regfile_tasks",
    "top_tasks",
    "TOP_INDUCTION_DEPTH",
    "axil_top_probes",
]

_PROPERTY_FILES = ("axil_slave.sv", "axil_regs.sv", "stream.sv")
_MASTER = ("awaddr", "awvalid", "wdata", "wstrb", "wvalid", "bready", "araddr", "arvalid")
_MASTER += ("rready",)
_SLAVE = ("awready", "wready", "bresp", "bvalid", "arready", "rdata", "rresp", "rvalid")


def property_sources(*names: str) -> dict[str, str]:
    """Texts of the property files ``sim/properties/<name>`` (all of them by default)."""
    folder = resources.files("octofuzz.sim") / "properties"
    return {name: (folder / name).read_text(encoding="utf-8") for name in names or _PROPERTY_FILES}


class CoreStub(wiring.Component):
    """Stands where a fuzzy stream core of ``constants`` stands (same ports, ``latency`` /
    ``ii`` attributes); drives nothing itself: :class:`FormalDut` brings its ports out."""

    def __init__(self, constants, *, latency: int = 1, ii: int = 1):
        self.constants = constants
        self.latency = latency
        self.ii = ii
        super().__init__(stream_signature(constants))

    def elaborate(self, platform):
        return Module()


class FormalDut(wiring.Component):
    """``make_bus(stub)`` with the stub's ports brought out as ``f_core_<port>`` (the
    stub's outputs become inputs here, its inputs outputs), and each value of
    ``probes(bus)`` (``{name: value}``: registers inside the bus top, for white-box
    invariants) as an output ``f_probe_<name>``."""

    def __init__(self, *, stub: CoreStub, make_bus: Callable, probes: Callable | None = None):
        self.stub = stub
        self.bus = make_bus(stub)
        self._probes = {} if probes is None else dict(probes(self.bus))
        members = dict(self.bus.signature.members)
        #: the stub's ports as ``f_core_<path>`` (``f_core_i__valid``, ``f_core_o__payload``)
        self._stub_ports = []
        for path, member, value in stub.signature.flatten(stub):
            name = "f_core_" + "__".join(map(str, path))
            members[name] = (In if member.flow == Out else Out)(member.shape)
            self._stub_ports.append((name, member.flow, value))
        for name, value in self._probes.items():
            members[f"f_probe_{name}"] = Out(len(Value.cast(value)))
        super().__init__(wiring.Signature(members))

    def elaborate(self, platform):
        m = Module()
        m.submodules.bus = self.bus
        for name, member in self.bus.signature.members.items():
            outer, inner = getattr(self, name), getattr(self.bus, name)
            m.d.comb += inner.eq(outer) if member.flow == In else outer.eq(inner)
        for name, flow, inner in self._stub_ports:
            outer = getattr(self, name)
            m.d.comb += inner.eq(outer) if flow == Out else outer.eq(inner)
        for name, value in self._probes.items():
            m.d.comb += getattr(self, f"f_probe_{name}").eq(value)
        return m


def flat_ports(component: wiring.Component, *, sync: bool = False) -> dict[str, tuple]:
    """``{name: (flow, shape)}`` of the ports of ``component`` as its RTLIL module names
    them (signature paths joined with ``__``), plus Amaranth's ``clk`` / ``rst`` with
    ``sync`` (a component clocked in a ``sync`` domain it does not define)."""
    ports = {"clk": (In, 1), "rst": (In, 1)} if sync else {}
    for path, member, _value in component.signature.flatten(component):
        ports["__".join(map(str, path))] = (member.flow, member.shape)
    return ports


class FormalTop(wiring.Component):
    """Free inputs → the module ``dut_name`` (``ports``: ``{name: (flow, shape)}``) →
    ``attach(m, signals)``, which adds the property instances; ``signals`` maps every port
    name of the design to its signal here."""

    def __init__(self, *, dut_name: str, ports: dict, attach: Callable):
        self._dut_name = dut_name
        self._ports = dict(ports)
        self._attach = attach
        inputs = {n: In(shape) for n, (flow, shape) in self._ports.items() if flow == In}
        super().__init__(wiring.Signature(inputs))

    def elaborate(self, platform):
        m = Module()
        signals, conns = {}, {}
        for name, (flow, shape) in self._ports.items():
            if flow == In:
                signals[name] = getattr(self, name)
                conns[f"i_{name}"] = signals[name]
            else:
                signals[name] = Signal(shape, name=name)
                conns[f"o_{name}"] = signals[name]
        m.submodules.dut = Instance(self._dut_name, **conns)
        self._attach(m, signals)
        return m


# ---- property instances ------------------------------------------------------------------


def _clocked(p) -> dict:
    return {"i_i_clk": p["aclk"], "i_i_aresetn": p["aresetn"]}


def _protocol(m: Module, p: dict, *, addr_bits: int, reset_comb: bool = True) -> None:
    """octofuzz.hw.axil_regfile's documented protocol: at most one write and one read outstanding,
    each answered in the next clock, nothing valid in any reset clock."""
    m.submodules.axi = Instance(
        "axil_slave_props",
        p_AW=addr_bits,
        p_F_MAXOUT=1,
        p_F_OPT_RESET_COMB=int(reset_comb),
        p_F_OPT_RESP_NEXT_CLOCK=1,
        **_clocked(p),
        **{f"i_i_{n}": p[f"s_axi_{n}"] for n in _MASTER + _SLAVE},
        o_f_awr_outstanding=Signal(4),
        o_f_wr_outstanding=Signal(4),
        o_f_rd_outstanding=Signal(4),
    )


def _watch(m: Module, p: dict, *, addr_bits: int, result, together: bool = False) -> dict:
    widths = {"wr_addr": addr_bits, "rd_addr": addr_bits, "wr_data": 32, "wr_strb": 4}
    names = ("wr_issue", "wr_addr", "wr_data", "wr_strb", "wr_active", "ar_hs", "rd_show")
    names += ("rd_addr", "rd_clean", "rd_quiet")
    w = {n: Signal(widths.get(n, 1), name=f"w_{n}") for n in names}
    w["past_ok"] = Signal(name="w_past_ok")
    bus = ("awaddr", "awvalid", "awready", "wdata", "wstrb", "wvalid", "wready", "bvalid")
    bus += ("bready", "araddr", "arvalid", "arready", "rvalid", "rready")
    m.submodules.watch = Instance(
        "axil_watch",
        p_AW=addr_bits,
        p_F_OPT_TOGETHER=int(together),
        **_clocked(p),
        **{f"i_i_{n}": p[f"s_axi_{n}"] for n in bus},
        i_i_result=result,
        **{f"o_o_{n}": w[n] for n in names},
        o_f_past_ok=w["past_ok"],
    )
    return w


def _addr(offset: int, addr_bits: int) -> Const:
    return Const(offset, addr_bits)


def _write_read_ports(p: dict, w: dict) -> tuple[dict, dict]:
    """Instance ports of the watched write (issue, address, data, strobes) and read."""
    wr = {f"i_i_{n}": w[n] for n in ("wr_issue", "wr_addr", "wr_data", "wr_strb")}
    rd = {"i_i_rd_show": w["rd_show"], "i_i_rd_addr": w["rd_addr"], "i_i_past_ok": w["past_ok"]}
    rd["i_i_rdata"] = p["s_axi_rdata"]
    return wr, rd


def _const_check(m: Module, reg, where: dict, rd: dict) -> bool:
    """An axil_ro_const for a constant register (True), nothing for another (False)."""
    if reg.value is None:
        return False
    m.submodules[f"const_{reg.name.lower()}"] = Instance(
        "axil_ro_const", **where, p_VALUE=Const(reg.value, 32), **rd
    )
    return True


def _regfile_model(m: Module, p: dict, w: dict, rmap: RegisterMap) -> None:
    """One field model per field of ``rmap`` (axil_regs.sv), the interrupt, responses."""
    from octofuzz.hw.axil_regfile import field_port

    ab = rmap.addr_bits
    wr, rd = _write_read_ports(p, w)
    irq_terms = []
    for reg in rmap.registers:
        tag = reg.name.lower()
        where = {"p_AW": ab, "p_ADDR": _addr(reg.offset, ab)}
        if _const_check(m, reg, where, rd):
            continue
        used = 0
        for f in reg.fields:
            used |= f.mask
            port = p[field_port(reg, f)]
            here = {**where, "p_LSB": f.lsb, "p_WIDTH": f.width, "i_i_port": port}
            name = f"{f.access}_{tag}_{f.name.lower()}"
            if f.access == "rw":
                m.submodules[name] = Instance(
                    "axil_field_rw",
                    **here,
                    p_RESET=Const(f.reset, f.width),
                    **_clocked(p),
                    **wr,
                    **rd,
                    i_i_ar_hs=w["ar_hs"],
                )
            elif f.access == "ro":
                m.submodules[name] = Instance(
                    "axil_field_ro", **here, i_i_clk=p["aclk"], i_i_ar_hs=w["ar_hs"], **rd
                )
            elif f.access == "w1s":
                m.submodules[name] = Instance("axil_field_w1s", **here, **_clocked(p), **wr, **rd)
            elif f.access == "w1c":
                clr = p[f"{field_port(reg, f)}_clr"] if f.hw_clear else Const(0, f.width)
                m.submodules[name] = Instance(
                    "axil_field_w1c",
                    **here,
                    p_HW_CLEAR=int(f.hw_clear),
                    **_clocked(p),
                    **wr,
                    **rd,
                    i_i_ar_hs=w["ar_hs"],
                    i_i_set=p[f"{field_port(reg, f)}_set"],
                    i_i_clr=clr,
                )
                if f.irq_enable is not None:
                    en_reg, en_field = f.irq_enable.split(".")
                    en = rmap.by_name(en_reg)
                    en_f = next(x for x in en.fields if x.name == en_field)
                    irq_terms.append((port & p[field_port(en, en_f)]).any())
            else:
                raise ValueError(f"{reg.name}.{f.name}: no formal model for {f.access!r}")
        if used != 0xFFFF_FFFF:
            m.submodules[f"rsvd_{tag}"] = Instance(
                "axil_reserved_zero", **where, p_MASK=Const(0xFFFF_FFFF & ~used, 32), **rd
            )
    want_irq = Const(0, 1)
    for term in irq_terms:
        want_irq = want_irq | term
    m.submodules.irq = Instance(
        "axil_irq_model", i_i_past_ok=w["past_ok"], i_i_irq=p["irq"], i_i_want=want_irq
    )
    _responses(m, p, w, rmap)


def _responses(m: Module, p: dict, w: dict, rmap: RegisterMap) -> None:
    ab = rmap.addr_bits
    mapped = 0
    for reg in rmap.registers:
        mapped |= 1 << (reg.offset >> 2)
    m.submodules.resp = Instance(
        "axil_resp_model",
        p_AW=ab,
        p_MAPPED=Const(mapped, 1 << (ab - 2)),
        p_UNMAPPED_RESP=Const(0, 2),  # octofuzz.hw.axil_regfile: unmapped words read 0 with OKAY
        **_clocked(p),
        i_i_wr_issue=w["wr_issue"],
        i_i_wr_addr=w["wr_addr"],
        i_i_bvalid=p["s_axi_bvalid"],
        i_i_bready=p["s_axi_bready"],
        i_i_bresp=p["s_axi_bresp"],
        i_i_rd_show=w["rd_show"],
        i_i_rd_addr=w["rd_addr"],
        i_i_rdata=p["s_axi_rdata"],
        i_i_rresp=p["s_axi_rresp"],
        i_i_past_ok=w["past_ok"],
    )


def _core_side(m: Module, p: dict, constants, *, check_input: bool, glue: bool = True):
    """The stub's assumptions (a legal core) and, with ``check_input``, the stream rules on
    what the bus top offers the core; with ``glue`` the white-box invariants of the glue
    (``axil_glue_invariant``, probes of :func:`axil_top_probes`). Returns the result strobe
    (output handshake)."""
    clocked = _clocked(p)
    inflight = Signal(4, name="core_inflight")
    s_valid, s_ready = p["f_core_i__valid"], p["f_core_i__ready"]
    m_valid, m_ready = p["f_core_o__valid"], p["f_core_o__ready"]
    m.submodules.core = Instance(
        "stream_core_stub",
        p_IDLE_READY=1,
        **clocked,
        i_i_s_valid=s_valid,
        i_i_s_ready=s_ready,
        i_i_m_valid=m_valid,
        i_i_m_ready=m_ready,
        o_inflight=inflight,
    )
    if glue:
        m.submodules.inv_glue = Instance(
            "axil_glue_invariant",
            i_i_aresetn=p["aresetn"],
            i_i_busy=p["f_probe_busy"],
            i_i_pending=p["f_probe_pending"],
            i_i_inflight=inflight,
            i_i_start_pulse=p["f_probe_start_pulse"],
            i_i_bvalid=p["s_axi_bvalid"],
        )
    out_payload = Value.cast(p["f_core_o__payload"])
    m.submodules.core_out = Instance(
        "stream_handshake",
        p_WIDTH=len(out_payload),
        p_SOURCE_IS_DUT=0,
        **clocked,
        i_i_valid=m_valid,
        i_i_ready=m_ready,
        i_i_payload=out_payload,
    )
    if check_input:
        in_payload = Value.cast(p["f_core_i__payload"])
        m.submodules.core_in = Instance(
            "stream_handshake",
            p_WIDTH=len(in_payload),
            p_SOURCE_IS_DUT=1,
            **clocked,
            i_i_valid=s_valid,
            i_i_ready=s_ready,
            i_i_payload=in_payload,
        )
    result = Signal(name="core_result")
    m.d.comb += result.eq(m_valid & m_ready)
    return result


def _top_model(m: Module, p: dict, w: dict, rmap: RegisterMap, constants, result) -> None:
    """Bus-level model of a fuzzy bus top: rw words, constants, results, DONE and irq."""
    ab = rmap.addr_bits
    c = constants
    wr, rd = _write_read_ports(p, w)
    for reg in rmap.registers:
        tag = reg.name.lower()
        where = {"p_AW": ab, "p_ADDR": _addr(reg.offset, ab)}
        if _const_check(m, reg, where, rd):
            continue
        rw = sum(f.mask for f in reg.fields if f.access == "rw")
        if rw and reg.signal is None:  # IN_* (signal i.*): axil_input_latch below
            zero = sum(f.mask for f in reg.fields if f.access == "w1s")
            zero |= 0xFFFF_FFFF & ~sum(f.mask for f in reg.fields)
            shadow = Signal(32, name=f"rw_{tag}_shadow")
            m.submodules[f"rw_{tag}"] = Instance(
                "axil_rw_word",
                **where,
                p_MASK=Const(rw, 32),
                p_ZERO=Const(zero, 32),
                **_clocked(p),
                **wr,
                **rd,
                i_i_rd_clean=w["rd_clean"],
                o_o_shadow=shadow,
            )
            m.submodules[f"inv_rw_{tag}"] = Instance(
                "model_is_rtl",
                p_WIDTH=32,
                i_i_when=Const(1, 1),
                i_i_model=shadow,  # holds only the rw bits (0 elsewhere), as the probe
                i_i_rtl=p[f"f_probe_word_{tag}"],
            )
        if reg.signal is not None and reg.signal.startswith("o."):
            name = reg.signal.removeprefix("o.")
            fmt = c.output_formats[c.output_names.index(name)]
            have, shadow = (
                Signal(name=f"out_{tag}_have"),
                Signal(fmt.width, name=f"out_{tag}_shadow"),
            )
            m.submodules[f"out_{tag}"] = Instance(
                "axil_ro_result",
                **where,
                p_WIDTH=fmt.width,
                p_SIGNED=int(fmt.signed),
                **_clocked(p),
                **rd,
                i_i_result=result,
                i_i_value=p["f_core_o__payload"][name],
                i_i_rd_quiet=w["rd_quiet"],
                o_o_have=have,
                o_o_shadow=shadow,
            )
            m.submodules[f"inv_out_{tag}"] = Instance(
                "model_is_rtl",
                p_WIDTH=fmt.width,
                i_i_when=have,
                i_i_model=shadow,
                i_i_rtl=p[f"f_probe_held_{tag}"],
            )
    status, ctrl = rmap.by_name("STATUS"), rmap.by_name("CTRL")

    def bit(reg, name):
        return next(f.lsb for f in reg.fields if f.name == name)

    done = {n: Signal(name=f"done_{n}") for n in ("pending", "cleared", "irq_en")}
    m.submodules.done = Instance(
        "axil_done_model",
        p_AW=ab,
        p_STATUS_ADDR=_addr(status.offset, ab),
        p_DONE_BIT=bit(status, "DONE"),
        p_CTRL_ADDR=_addr(ctrl.offset, ab),
        p_START_BIT=bit(ctrl, "START"),
        p_IRQ_EN_BIT=bit(ctrl, "IRQ_EN"),
        **_clocked(p),
        **wr,
        **rd,
        i_i_result=result,
        i_i_wr_active=w["wr_active"],
        i_i_rd_clean=w["rd_clean"],
        i_i_rd_quiet=w["rd_quiet"],
        i_i_irq=p["irq"],
        **{f"o_o_{n}": v for n, v in done.items()},
    )
    m.submodules.inv_done = Instance(
        "axil_done_invariant",
        i_i_pending=done["pending"],
        i_i_cleared=done["cleared"],
        i_i_irq_en=done["irq_en"],
        i_i_flag=p["f_probe_done_flag"],
        i_i_irq_en_rtl=p["f_probe_irq_en"],
        i_i_start_pulse=p["f_probe_start_pulse"],
        i_i_busy_at_write=p["f_probe_busy_at_write"],
    )
    _responses(m, p, w, rmap)


def _latch_model(m: Module, p: dict, w: dict, rmap: RegisterMap, result) -> None:
    """Each IN_* word reaches the core as it was when the START of the inference was written."""
    ab = rmap.addr_bits
    wr, _rd = _write_read_ports(p, w)
    ctrl = rmap.by_name("CTRL")
    for reg in rmap.registers:
        if reg.signal is None or not reg.signal.startswith("i."):
            continue
        tag = reg.name.lower()
        where = {"p_AW": ab, "p_ADDR": _addr(reg.offset, ab)}
        rw = sum(f.mask for f in reg.fields if f.access == "rw")
        core_in = p["f_core_i__payload"][reg.signal.removeprefix("i.")]
        state = {n: Signal(32, name=f"latch_{tag}_{n}") for n in ("shadow", "snap")}
        state["running"] = Signal(name=f"latch_{tag}_running")
        m.submodules[f"latch_{tag}"] = Instance(
            "axil_input_latch",
            **where,
            p_WIDTH=len(core_in),
            p_MASK=Const(rw, 32),
            p_CTRL_ADDR=_addr(ctrl.offset, ab),
            p_START_BIT=next(f.lsb for f in ctrl.fields if f.name == "START"),
            **_clocked(p),
            **wr,
            i_i_result=result,
            i_i_core_valid=p["f_core_i__valid"],
            i_i_core_in=core_in,
            i_i_past_ok=w["past_ok"],
            **{f"o_o_{n}": v for n, v in state.items()},
        )
        m.submodules[f"inv_latch_{tag}"] = Instance(
            "axil_latch_invariant",
            p_WIDTH=len(core_in),
            p_MASK=Const(rw, 32),
            i_i_running=state["running"],
            i_i_shadow=state["shadow"],
            i_i_snap=state["snap"],
            i_i_busy=p["f_probe_busy"],
            i_i_start=p["f_probe_start"],
            i_i_word=p[f"f_probe_word_{tag}"],
            i_i_latched=p[f"f_probe_latched_{tag}"],
        )


# ---- tasks ---------------------------------------------------------------------------------

#: k of the bus top's induction proofs (docs/formal.md gives the smallest k measured to close)
TOP_INDUCTION_DEPTH = 4


def axil_top_probes(bus) -> dict:
    """Registers of a one-at-a-time bus top (:class:`octofuzz.hw.axil.AxiLiteStreamTop`) that the
    white-box invariants name: the glue's ``busy``, ``pending``, ``busy_at_write`` and accepted
    ``start``; the register file's CTRL.START pulse, STATUS.DONE flag and CTRL.IRQ_EN bit;
    ``word_<reg>``: the rw bits of each register holding rw fields, in their places of the
    32-bit word; ``latched_<reg>`` of each IN_* word and ``held_<reg>`` of each OUT_* result."""
    from octofuzz.hw.axil_regfile import field_port

    rmap, rf = bus.regmap, bus.regfile

    def port(reg_name, field_name):
        reg = rmap.by_name(reg_name)
        return getattr(rf, field_port(reg, next(f for f in reg.fields if f.name == field_name)))

    probes = {
        "busy": bus.busy,
        "pending": bus.pending,
        "busy_at_write": bus.busy_at_write,
        "start": bus.start,
        "start_pulse": port("CTRL", "START"),
        "done_flag": port("STATUS", "DONE"),
        "irq_en": port("CTRL", "IRQ_EN"),
    }
    for reg in rmap.registers:
        tag = reg.name.lower()
        rw = sorted((f for f in reg.fields if f.access == "rw"), key=lambda f: f.lsb)
        if reg.value is None and rw:
            parts, at = [], 0
            for f in rw:
                parts += [Const(0, f.lsb - at)] if f.lsb > at else []
                parts.append(getattr(rf, field_port(reg, f)))
                at = f.lsb + f.width
            parts += [Const(0, 32 - at)] if at < 32 else []
            probes[f"word_{tag}"] = Cat(*parts)
        if reg.name in bus.latched:
            probes[f"latched_{tag}"] = bus.latched[reg.name]
        if reg.name in bus.held:
            probes[f"held_{tag}"] = bus.held[reg.name]
    return probes


def formal_task(
    name, mode, depth, dut, attach, *, ports=None, engine=None, commands=()
) -> FormalTask:
    """A task checking ``dut`` (an Amaranth component) with the properties ``attach`` adds
    (``attach(m, signals)``, see :class:`FormalTop`); ``ports`` defaults to
    :func:`flat_ports`; ``commands`` run after ``prep``."""
    dut_name = "dut"
    ports = flat_ports(dut) if ports is None else ports
    top = FormalTop(dut_name=dut_name, ports=ports, attach=attach)
    sources = {
        "top.il": rtlil.convert(top, name="formal_top", emit_src=False),
        "dut.il": rtlil.convert(dut, name=dut_name, emit_src=False),
        **property_sources(),
    }
    extra = {} if engine is None else {"engine": engine}
    return FormalTask(
        name=name,
        top="formal_top",
        mode=mode,
        depth=depth,
        sources=sources,
        commands=tuple(commands),
        **extra,
    )


def regfile_tasks(
    rmap: RegisterMap, *, plant: frozenset[str] = frozenset(), prefix: str = "regfile"
) -> dict[str, FormalTask]:
    """Tasks of the register file of ``rmap`` (with the defects ``plant`` put back):
    ``protocol`` and ``regs`` (k-induction; measured to close at depths 3 and 5, depths 4
    and 6 leave room), ``cover`` (every cover within 8 clocks; they need 4)."""
    from octofuzz.hw.axil_regfile import AxiLiteRegisterFile

    def dut():
        return AxiLiteRegisterFile(regmap=rmap, plant=plant)

    ab = rmap.addr_bits

    def protocol(m, p):
        _protocol(m, p, addr_bits=ab)

    def regs(m, p):
        _protocol(m, p, addr_bits=ab)
        w = _watch(m, p, addr_bits=ab, result=Const(0, 1))
        _regfile_model(m, p, w, rmap)

    return {
        "protocol": formal_task(f"{prefix}_protocol", "prove", 4, dut(), protocol),
        "regs": formal_task(f"{prefix}_regs", "prove", 6, dut(), regs),
        "cover": formal_task(f"{prefix}_cover", "cover", 8, dut(), protocol),
    }


def top_tasks(
    constants,
    rmap: RegisterMap,
    *,
    make_bus: Callable,
    latency: int = 1,
    prefix: str = "top",
    mode: str = "prove",
    depth: int = TOP_INDUCTION_DEPTH,
) -> dict[str, FormalTask]:
    """Tasks of the bus top ``make_bus(core)`` of a fuzzy core of ``constants``, with the
    core cut away (:class:`CoreStub`, ready while idle): ``protocol`` (slave rules and the
    stream rules towards the core), ``regs`` (bus-level register model, DONE and irq end to
    end from the core's result) and ``latch`` (the core computes on the IN_* words as they
    were at START, whatever is written to them while BUSY). All three by k-induction
    (``mode`` / ``depth``: ``"bmc"`` to look for a counterexample of a given length): the
    white-box invariants tie the models' state to the top's registers
    (:func:`axil_top_probes`, ``axil_regs.sv``)."""
    ab = rmap.addr_bits

    def dut():
        return FormalDut(
            stub=CoreStub(constants, latency=latency), make_bus=make_bus, probes=axil_top_probes
        )

    def protocol(m, p):
        _protocol(m, p, addr_bits=ab)
        _core_side(m, p, constants, check_input=True)

    def regs(m, p):
        _protocol(m, p, addr_bits=ab)
        result = _core_side(m, p, constants, check_input=False)
        w = _watch(m, p, addr_bits=ab, result=result, together=True)
        _top_model(m, p, w, rmap, constants, result)

    def latch(m, p):
        _protocol(m, p, addr_bits=ab)
        result = _core_side(m, p, constants, check_input=False)
        w = _watch(m, p, addr_bits=ab, result=result, together=True)
        _latch_model(m, p, w, rmap, result)

    return {
        kind: formal_task(f"{prefix}_{kind}", mode, depth, dut(), attach)
        for kind, attach in (("protocol", protocol), ("regs", regs), ("latch", latch))
    }
