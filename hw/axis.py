# SPDX-License-Identifier: MIT
"""AXI4-Stream top of a fuzzy core (either architecture), for an AXI DMA or any stream source.

:class:`AxiStreamFuzzy` (emitted as ``<core>_axis_core.sv``) wraps a stream core from
:func:`octofuzz.hw.build.make_core` between two :class:`octofuzz.hw.skid.SkidBuffer` register
slices:

    s_axis ─► skid ─► core (wavg: 1 / clock; centroid: 1 / II) ─► skid ─► m_axis
                 └─ tlast ─► FIFO (one entry per inference in flight) ─┘

* ``s_axis_tready``, ``m_axis_tvalid``, ``m_axis_tdata`` and ``m_axis_tlast`` are registers
  (the first two AND-ed with ``aresetn``, so that they are low in every reset clock): no
  combinational path from ``m_axis_tready`` to ``s_axis_tready``; ``m_axis_tready`` reaches
  only flip-flop inputs.
* One beat = one inference: ``s_axis_tdata`` carries every input, ``m_axis_tdata`` every
  output and the flags, packed as :func:`stream_packing` says (below). ``tlast`` of an input
  beat comes out with its result (a DMA packet of K vectors gives a packet of K results).
  No TKEEP/TSTRB (every byte of every beat is data; AXI4-Stream's default when absent), no
  TUSER/TID/TDEST (an AXI DMA drops them; the flags the PS needs are in ``tdata``).
* ``latency`` = core latency + 2 (the two skid buffers), ``ii`` = the core's.
* ``aclk`` / ``aresetn`` (active low, synchronous) are ports of the emitted module itself, as
  in the AXI4-Lite tops; :func:`render_axis_top` writes the Verilog-2001 Vivado top.

Packing (:func:`stream_packing`), the same rule for both directions, fields in order:
inputs (in spec order) in ``s_axis_tdata``; outputs (spec order), then ``flags`` in
``m_axis_tdata``. Each field sits in its own container of 8, 16, 32 or 64 bits (the
smallest that holds it), at an offset that is a multiple of the container (C struct
alignment), and the word is padded with zeros to a power-of-two number of bytes (the stream
widths an AXI DMA and the AXI4-Stream width converter accept; the output record of the
paper's configs is then 32 bytes, one Cortex-A9 cache line). Output words are sign-extended
(signed formats) or zero-extended into their containers; of an input container only the
low ``width`` bits are read. ``flags``: bit ``i`` = input ``i`` saturated, bit ``n_inputs`` =
no rule fired (as the AXI4-Lite FLAGS register).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from amaranth.hdl import Cat, ClockDomain, Const, Module, ResetInserter, Value
from amaranth.lib import data, wiring
from amaranth.lib.wiring import In, Out

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.hw.sideband_fifo import SidebandFIFO
from octofuzz.hw.skid import SkidBuffer

__all__ = ["StreamField", "StreamPacking", "stream_packing", "AxiStreamFuzzy", "render_axis_top"]


@dataclass(frozen=True)
class StreamField:
    """One field of a stream word: bits ``[lsb + width - 1 : lsb]`` of a ``container``-bit
    slot starting at ``lsb``; ``signed`` says how an output is extended into the slot."""

    name: str
    lsb: int
    width: int
    container: int
    signed: bool
    meaning: str = ""


@dataclass(frozen=True)
class StreamPacking:
    """``s_axis_tdata`` (``inputs``, ``in_width`` bits) and ``m_axis_tdata`` (``outputs``,
    ``out_width`` bits) of one config."""

    inputs: tuple[StreamField, ...]
    outputs: tuple[StreamField, ...]
    in_width: int
    out_width: int
    flag_bits: tuple[str, ...]  # meaning of flags bit 0, 1, ...

    def as_dict(self) -> dict:
        def fields(fs):
            return [
                {
                    "name": f.name,
                    "lsb": f.lsb,
                    "width": f.width,
                    "container": f.container,
                    "signed": f.signed,
                    "format": f.meaning,
                }
                for f in fs
            ]

        return {
            "s_axis_tdata_bits": self.in_width,
            "m_axis_tdata_bits": self.out_width,
            "inputs": fields(self.inputs),
            "outputs": fields(self.outputs),
            "flag_bits": list(self.flag_bits),
        }


def _container(width: int) -> int:
    for bits in (8, 16, 32, 64):
        if width <= bits:
            return bits
    raise ValueError(f"a {width}-bit field does not fit a 64-bit container")


def _place(items: list[tuple[str, int, bool, str]]) -> tuple[tuple[StreamField, ...], int]:
    fields, offset = [], 0
    for name, width, signed, meaning in items:
        slot = _container(width)
        offset = -(-offset // slot) * slot
        fields.append(StreamField(name, offset, width, slot, signed, meaning))
        offset += slot
    total_bytes = 1 << max(0, math.ceil(math.log2(max(1, offset // 8))))
    return tuple(fields), 8 * total_bytes


def stream_packing(c) -> StreamPacking:
    """The tdata layout of the stream top for ``c`` (see the module docstring)."""
    flag_bits = (*(f"{n}_saturated" for n in c.input_names), "no_rule_fired")
    ins, in_width = _place(
        [
            (n, f.width, f.signed, str(f))
            for n, f in zip(c.input_names, c.input_formats, strict=True)
        ]
    )
    outs, out_width = _place(
        [
            *[
                (n, f.width, f.signed, str(f))
                for n, f in zip(c.output_names, c.output_formats, strict=True)
            ],
            ("flags", len(flag_bits), False, "bit i: " + ", ".join(flag_bits)),
        ]
    )
    return StreamPacking(ins, outs, in_width, out_width, flag_bits)


def _extend(value, width: int, container: int, signed: bool) -> Value:
    value = Value.cast(value)[:width]
    if container == width:
        return value
    fill = value[-1].replicate(container - width) if signed else Const(0, container - width)
    return Cat(value, fill)


class AxiStreamFuzzy(wiring.Component):
    """AXI4-Stream slave ``s_axis`` / master ``m_axis`` around ``core`` (a fuzzy stream core).

    Ports (flat, AXI names): ``aclk``, ``aresetn`` (active low, synchronous to ``aclk``),
    ``s_axis_tdata`` / ``tvalid`` / ``tready`` / ``tlast`` in, ``m_axis_tdata`` / ``tvalid`` /
    ``tready`` / ``tlast`` out. Like the AXI4-Lite tops (:mod:`octofuzz.hw.axil_regfile`), the
    module clocks a reset-less ``sync`` domain from ``aclk`` and resets everything from ``aresetn``
    explicitly, so its ports are exactly these and the Vivado top has no logic.
    """

    def __init__(self, *, core):
        self.core = core
        self.packing = stream_packing(core.constants)
        self.latency = core.latency + 2
        self.ii = core.ii
        #: inferences in flight inside the core at full rate, + 1 for the clock in which one
        #: enters as another leaves (the FIFO is not writable when full), + 1 spare
        self.tlast_depth = math.ceil(core.latency / core.ii) + 2
        p = self.packing
        # built here, not in elaborate, so that the formal harness can name their registers
        self.in_skid = SkidBuffer(shape=data.StructLayout({"tdata": p.in_width, "tlast": 1}))
        self.out_skid = SkidBuffer(shape=data.StructLayout({"tdata": p.out_width, "tlast": 1}))
        self.tlast_fifo = SidebandFIFO(width=1, depth=self.tlast_depth)
        super().__init__(
            {
                "aclk": In(1),
                "aresetn": In(1),
                "s_axis_tdata": In(p.in_width),
                "s_axis_tvalid": In(1),
                "s_axis_tready": Out(1),
                "s_axis_tlast": In(1),
                "m_axis_tdata": Out(p.out_width),
                "m_axis_tvalid": Out(1),
                "m_axis_tready": In(1),
                "m_axis_tlast": Out(1),
            }
        )

    def elaborate(self, platform):
        m = Module()
        m.domains.sync = cd = ClockDomain("sync", reset_less=True)
        m.d.comb += cd.clk.eq(self.aclk)
        inner = Module()  # everything below is reset by aresetn
        m.submodules.stream = ResetInserter({"sync": ~self.aresetn})(inner)
        core, c, p = self.core, self.core.constants, self.packing
        inner.submodules.core = core
        inner.submodules.in_skid = in_skid = self.in_skid
        inner.submodules.out_skid = out_skid = self.out_skid
        inner.submodules.tlast_fifo = tlast = self.tlast_fifo

        # ---- s_axis -> skid -> core (the core takes a beat only while its tlast has room)
        m.d.comb += [
            in_skid.i.valid.eq(self.s_axis_tvalid),
            in_skid.i.payload.tdata.eq(self.s_axis_tdata),
            in_skid.i.payload.tlast.eq(self.s_axis_tlast),
            self.s_axis_tready.eq(in_skid.i.ready & self.aresetn),
            core.i.valid.eq(in_skid.o.valid & tlast.w_rdy),
            in_skid.o.ready.eq(core.i.ready & tlast.w_rdy),
            tlast.w_en.eq(core.i.valid & core.i.ready),
            tlast.w_data.eq(in_skid.o.payload.tlast),
        ]
        word = in_skid.o.payload.tdata
        for f in p.inputs:
            m.d.comb += core.i.payload[f.name].eq(word[f.lsb : f.lsb + f.width])

        # ---- core -> skid -> m_axis
        out = core.o.payload
        values = {name: out[name] for name in c.output_names}
        values["flags"] = Cat(*[out[saturated_name(n)] for n in c.input_names], out[NO_RULE_FIRED])
        parts, offset = [], 0
        for f in p.outputs:
            if f.lsb > offset:
                parts.append(Const(0, f.lsb - offset))
            parts.append(_extend(values[f.name], f.width, f.container, f.signed))
            offset = f.lsb + f.container
        if p.out_width > offset:
            parts.append(Const(0, p.out_width - offset))
        m.d.comb += [
            out_skid.i.valid.eq(core.o.valid),
            out_skid.i.payload.tdata.eq(Cat(*parts)),
            out_skid.i.payload.tlast.eq(tlast.r_data),
            core.o.ready.eq(out_skid.i.ready),
            tlast.r_en.eq(core.o.valid & core.o.ready),
            self.m_axis_tvalid.eq(out_skid.o.valid & self.aresetn),
            self.m_axis_tdata.eq(out_skid.o.payload.tdata),
            self.m_axis_tlast.eq(out_skid.o.payload.tlast),
            out_skid.o.ready.eq(self.m_axis_tready),
        ]
        return m


def render_axis_top(*, top: str, inner: str, packing: StreamPacking) -> str:
    """The Verilog-2001 Vivado top ``top`` (no logic) around the emitted stream block ``inner``:
    ``aclk`` (ASSOCIATED_BUSIF S_AXIS:M_AXIS, ASSOCIATED_RESET aresetn), ``aresetn`` (active
    low), ``S_AXIS`` (slave) and ``M_AXIS`` (master) with TDATA, TVALID, TREADY, TLAST."""
    from octofuzz.hw.verilog_top import AxisPort, Clock, Pin, Reset, render_verilog_top

    def stream(bus, prefix, role, width):
        forward, back = ("input", "output") if role == "slave" else ("output", "input")
        pins = (
            Pin(f"{prefix}_tdata", forward, width, logical="TDATA"),
            Pin(f"{prefix}_tvalid", forward, logical="TVALID"),
            Pin(f"{prefix}_tready", back, logical="TREADY"),
            Pin(f"{prefix}_tlast", forward, logical="TLAST"),
        )
        return AxisPort(bus=bus, pins=pins, role=role)

    return render_verilog_top(
        top=top,
        inner=inner,
        groups=[
            Clock(Pin("aclk", "input"), busifs=("S_AXIS", "M_AXIS"), reset="aresetn"),
            Reset(Pin("aresetn", "input"), active_low=True),
            stream("S_AXIS", "s_axis", "slave", packing.in_width),
            stream("M_AXIS", "m_axis", "master", packing.out_width),
        ],
        description=(
            "AXI4-Stream top (e.g. between the MM2S and S2MM streams of an AXI DMA); aresetn is\n"
            "active low and synchronous to aclk (proc_sys_reset), taken by the inner module.\n"
            "tdata packing: docs/hardware.md and manifest.json (cores[].axis_packing)."
        ),
    )
