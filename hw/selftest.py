# SPDX-License-Identifier: MIT
"""Self-test wrapper: replays an exported vector set from block RAM through a core.

Two ROMs, initialised from the set's ``inputs.mem`` and ``expected.mem`` (read through
:func:`octofuzz.golden.vectors.read_mem`, so the RTL holds exactly the words the files hold), feed
the core's input stream at full rate and compare every output word with the expected one.
The core is any stream core whose fields carry the vector layout's names: the fuzzy cores'
flat ports (``s_valid``/``s_ready``/``s_<input>``, ``m_valid``/``m_ready``/``m_<field>``) or
an :mod:`amaranth.lib.stream` pair ``i``/``o`` with struct payloads (the Hopfield core).

Ports of :class:`SelfTest`: ``start`` (pulse; ignored while ``busy``), ``busy``, ``done``,
``passed`` (done and no mismatch), ``mismatches`` (number of wrong output words),
``first_fail`` (index of the first wrong word, all ones when none), ``cycles`` (clocks
from start to done). With ``autostart`` the run also starts once after reset, so the
pass/fail LED works without the PS. ROMs use non-transparent synchronous read ports
(they map to block RAM in Vivado).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from amaranth.hdl import Cat, Module, Mux, ResetInserter, Signal, Value, unsigned
from amaranth.lib import memory, wiring
from amaranth.lib.wiring import In, Out

from octofuzz.golden.atomic_write import write_text_atomic
from octofuzz.golden.errors import InputDataError
from octofuzz.golden.names import clean_identifier
from octofuzz.golden.vectors import (
    MANIFEST,
    WordLayout,
    check_recorded_hashes,
    load_manifest,
    read_mem,
)
from octofuzz.hw.axil import STREAM_TOP_WAIVERS, render_axil_top
from octofuzz.hw.axil_regfile import (
    AxiLiteRegisterFile,
    AxiLiteSignature,
    axi_sync_domain,
    forward_bus,
)
from octofuzz.hw.checks import write_waivers
from octofuzz.hw.emit import emit_sv
from octofuzz.hw.regmap import (
    Field,
    Register,
    RegisterMap,
    render_c_header,
    render_markdown,
    version_word,
)

__all__ = [
    "NO_FAIL",
    "SELFTEST_MAGIC",
    "SELFTEST_WAIVERS",
    "LoadedVectors",
    "SelfTest",
    "SelfTestAxiLite",
    "load_vectors",
    "render_selftest_top",
    "selftest_for_set",
    "selftest_register_map",
    "check_fit",
    "stream_ports",
    "write_selftest_rtl",
]

#: ``first_fail`` when no word mismatched.
NO_FAIL = 0xFFFF_FFFF


@dataclass(frozen=True)
class LoadedVectors:
    """What the ROMs hold: layouts, words, and the set's identity."""

    set_name: str
    kind: str
    input_layout: WordLayout
    expected_layout: WordLayout
    input_words: tuple[int, ...]
    expected_words: tuple[int, ...]
    expected_id: int  # first 32 bits of SHA-256(expected.mem as read)

    @property
    def count(self) -> int:
        return len(self.input_words)


def load_vectors(directory, *, check_hashes: bool = True) -> LoadedVectors:
    """Read ``inputs.mem`` / ``expected.mem`` of an exported set. With ``check_hashes``
    (default) a set with any file whose SHA-256 differs from ``manifest.json`` is refused
    (:class:`InputDataError`, one line); tests pass ``False`` to plant a corrupted word."""
    d = Path(directory)
    manifest = load_manifest(d / MANIFEST)
    layouts = {
        "inputs.mem": WordLayout.from_list(manifest["layout"]["inputs"]),
        "expected.mem": WordLayout.from_list(manifest["layout"]["expected"]),
    }
    if check_hashes:
        check_recorded_hashes(d, manifest)
    words = {}
    for name, layout in layouts.items():
        words[name] = tuple(read_mem(d / name, layout, count=manifest["count"]))
    if not words["inputs.mem"]:
        raise InputDataError(f"{d / 'inputs.mem'}: no vectors")
    return LoadedVectors(
        set_name=manifest["set"],
        kind=manifest["kind"],
        input_layout=layouts["inputs.mem"],
        expected_layout=layouts["expected.mem"],
        input_words=words["inputs.mem"],
        expected_words=words["expected.mem"],
        expected_id=int(hashlib.sha256((d / "expected.mem").read_bytes()).hexdigest()[:8], 16),
    )


@dataclass(frozen=True)
class _Ports:
    in_valid: Value
    in_ready: Value
    in_fields: dict
    out_valid: Value
    out_ready: Value
    out_fields: dict


def check_fit(signature, input_layout: WordLayout, expected_layout: WordLayout) -> None:
    """Refuse (ValueError naming the field) a core signature whose ``i`` / ``o`` payloads
    lack a field of the vector layouts or hold it in another width. Takes the signature, so
    a caller can check before it builds the core (nothing built is left unused)."""
    members = getattr(signature, "members", {})
    if "i" not in members or "o" not in members:
        raise ValueError(f"{signature!r}: no i / o stream ports")
    for kind, port, layout in (("input", "i", input_layout), ("output", "o", expected_layout)):
        payload = dict(members[port].signature.members["payload"].shape)
        for f in layout.fields:
            if f.name not in payload:
                raise ValueError(f"core has no {kind} field {f.name!r} (vector layout)")
            width = payload[f.name].shape.width
            if width != f.width:
                raise ValueError(
                    f"core {kind} field {f.name!r} is {width} bits, the vectors have {f.width}"
                )


def stream_ports(core, input_layout: WordLayout, expected_layout: WordLayout) -> _Ports:
    """The core's handshake signals and its field values, by the layouts' names (checked by
    :func:`check_fit` first)."""
    check_fit(core.signature, input_layout, expected_layout)
    ins = {n: core.i.payload[n] for n in input_layout.names}
    outs = {n: core.o.payload[n] for n in expected_layout.names}
    return _Ports(core.i.valid, core.i.ready, ins, core.o.valid, core.o.ready, outs)


class SelfTest(wiring.Component):
    """Replays ``vectors`` through ``core`` and counts mismatches (module docstring).

    Parameters
    ----------
    core : wiring.Component
        The stream core under test (elaborated as the submodule ``core``).
    vectors : LoadedVectors
        The ROM contents (:func:`load_vectors`).
    autostart : bool
        Run once after reset (default True).
    """

    def __init__(self, *, core, vectors: LoadedVectors, autostart: bool = True):
        self._core = core
        self._vectors = vectors
        self._autostart = autostart
        self._ports = stream_ports(core, vectors.input_layout, vectors.expected_layout)
        super().__init__(
            {
                "start": In(1),
                "busy": Out(1),
                "done": Out(1),
                "passed": Out(1),
                "mismatches": Out(32),
                "first_fail": Out(32, init=NO_FAIL),
                "cycles": Out(32),
            }
        )

    @property
    def vectors(self) -> LoadedVectors:
        return self._vectors

    def elaborate(self, platform):
        m = Module()
        v = self._vectors
        p = self._ports
        n = v.count
        m.submodules.core = self._core
        in_rom = memory.Memory(
            shape=unsigned(v.input_layout.width), depth=n, init=list(v.input_words)
        )
        exp_rom = memory.Memory(
            shape=unsigned(v.expected_layout.width), depth=n, init=list(v.expected_words)
        )
        m.submodules.input_rom = in_rom
        m.submodules.expected_rom = exp_rom
        in_rd = in_rom.read_port(domain="sync", transparent_for=())
        exp_rd = exp_rom.read_port(domain="sync", transparent_for=())

        running = Signal()
        primed = Signal()  # the input ROM's data holds the word at send_idx
        send_idx = Signal(range(n + 1))
        recv_idx = Signal(range(n + 1))
        boot = Signal(init=int(self._autostart))
        go = Signal()
        m.d.comb += go.eq((self.start | boot) & ~running)

        send = Signal()
        recv = Signal()
        m.d.comb += [
            p.in_valid.eq(running & primed & (send_idx < n)),
            send.eq(p.in_valid & p.in_ready),
            p.out_ready.eq(running),
            recv.eq(p.out_valid & p.out_ready),
        ]

        def next_addr(idx, step):
            nxt = idx + step
            return Mux(go | (nxt >= n), 0, nxt)[: len(in_rd.addr)]

        m.d.comb += [
            in_rd.en.eq(1),
            exp_rd.en.eq(1),
            in_rd.addr.eq(next_addr(send_idx, send)),
            exp_rd.addr.eq(next_addr(recv_idx, recv)),
        ]
        offsets = v.input_layout.offsets()
        for f, off in zip(v.input_layout.fields, offsets, strict=True):
            m.d.comb += p.in_fields[f.name].eq(in_rd.data[off : off + f.width])
        actual = Cat(*[Value.cast(p.out_fields[f.name]) for f in v.expected_layout.fields])
        wrong = Signal()
        m.d.comb += wrong.eq(actual != exp_rd.data)

        m.d.comb += [
            self.busy.eq(running),
            self.passed.eq(self.done & (self.mismatches == 0)),
        ]
        with m.If(go):
            m.d.sync += [
                boot.eq(0),
                running.eq(1),
                primed.eq(0),
                send_idx.eq(0),
                recv_idx.eq(0),
                self.done.eq(0),
                self.mismatches.eq(0),
                self.first_fail.eq(NO_FAIL),
                self.cycles.eq(0),
            ]
        with m.Elif(running):
            m.d.sync += [primed.eq(1), self.cycles.eq(self.cycles + 1)]
            with m.If(send):
                m.d.sync += send_idx.eq(send_idx + 1)
            with m.If(recv):
                m.d.sync += recv_idx.eq(recv_idx + 1)
                with m.If(wrong):
                    m.d.sync += self.mismatches.eq(self.mismatches + 1)
                    with m.If(self.first_fail == NO_FAIL):
                        m.d.sync += self.first_fail.eq(recv_idx)
                with m.If(recv_idx == n - 1):
                    m.d.sync += [running.eq(0), self.done.eq(1)]
        return m


#: MAGIC register of the self-test block: ASCII "OFST".
SELFTEST_MAGIC = 0x4F465354


def selftest_register_map(vectors: LoadedVectors, *, core: str) -> RegisterMap:
    """Registers of :class:`SelfTestAxiLite` (rendered by :mod:`octofuzz.hw.regmap` into C /
    Markdown)."""

    def ro(name, offset, description, field_desc, value=None):
        return Register(name, offset, description, (Field(name, 0, 32, "ro", field_desc),), value)

    regs = (
        ro(
            "MAGIC",
            0x00,
            'Constant 0x4F465354 ("OFST"): the self-test block is there.',
            "0x4F465354",
            SELFTEST_MAGIC,
        ),
        ro(
            "VECTORS_ID",
            0x04,
            "First 32 bits of SHA-256(expected.mem) of the set in BRAM "
            "(vectors.h: OCTOFUZZ_VEC_EXPECTED_ID).",
            "set hash",
            vectors.expected_id,
        ),
        ro("COUNT", 0x08, "Number of vectors in BRAM.", "vectors", vectors.count),
        Register(
            "CTRL",
            0x0C,
            "Write START=1 to replay every vector (ignored while BUSY); IRQ_EN enables the "
            "interrupt on DONE.",
            (
                Field("START", 0, 1, "w1s", "write 1: start (reads 0)"),
                Field("IRQ_EN", 1, 1, "rw", "1: irq = DONE"),
            ),
        ),
        Register(
            "STATUS",
            0x10,
            "BUSY while replaying; DONE (event) when the last output was compared, write 1 "
            "to clear (an accepted START clears it too); PASS = finished with no mismatch "
            "(the LED pin).",
            (
                Field("BUSY", 0, 1, "ro", "replay running"),
                Field(
                    "DONE",
                    1,
                    1,
                    "w1c",
                    "replay finished (interrupt source)",
                    irq_enable="CTRL.IRQ_EN",
                    hw_clear=True,
                ),
                Field("PASS", 2, 1, "ro", "finished with 0 mismatches"),
            ),
        ),
        ro("MISMATCHES", 0x14, "Output words that differed from expected.mem.", "count"),
        ro(
            "FIRST_FAIL",
            0x18,
            "Vector index of the first wrong output word (its line in expected.mem is "
            "index + 2); 0xFFFFFFFF when none.",
            "vector index",
        ),
        ro("CYCLES", 0x1C, "Clocks from START to DONE.", "clocks"),
        Register(
            "SCRATCH",
            0x20,
            "Read/write scratch word (byte strobes honoured): checks the AXI path.",
            (Field("SCRATCH", 0, 32, "rw", "any value"),),
        ),
        Register(
            "VERSION",
            0x24,
            "octofuzz version that generated the RTL.",
            (
                Field("PATCH", 0, 8, "ro", "patch"),
                Field("MINOR", 8, 8, "ro", "minor"),
                Field("MAJOR", 16, 8, "ro", "major"),
            ),
            value=version_word(),
        ),
    )
    base = clean_identifier(core).upper()
    return RegisterMap(core=core, prefix=f"OFZ_ST_{base}", registers=regs)


class SelfTestAxiLite(wiring.Component):
    """:class:`SelfTest` behind :class:`octofuzz.hw.axil_regfile.AxiLiteRegisterFile` (ports of
    :class:`octofuzz.hw.axil_regfile.AxiLiteSignature`: ``aclk``, ``aresetn``, ``s_axi_*``, ``irq``)
    plus LED pins ``led_pass`` (done, 0 mismatches) and ``led_done``.

    Bus protocol, decode, reset and access types are those of the register file. ``irq`` is
    STATUS.DONE and CTRL.IRQ_EN: masked by IRQ_EN, cleared by writing 1 to STATUS.DONE (or
    by the next START). The self-test and its core are reset by ``aresetn``.
    """

    def __init__(
        self,
        *,
        core,
        vectors: LoadedVectors,
        core_name: str,
        autostart: bool = True,
        plant: frozenset[str] = frozenset(),
    ):
        self.selftest = SelfTest(core=core, vectors=vectors, autostart=autostart)
        self.regmap = selftest_register_map(vectors, core=core_name)
        self.regfile = AxiLiteRegisterFile(regmap=self.regmap, plant=plant)
        super().__init__(
            AxiLiteSignature(
                addr_bits=self.regmap.addr_bits,
                extra={"led_pass": Out(1), "led_done": Out(1)},
            )
        )

    def elaborate(self, platform):
        m = Module()
        st, regs = self.selftest, self.regfile
        axi_sync_domain(m, self.aclk)
        m.submodules.regs = regs
        forward_bus(m, self, regs)
        m.submodules.selftest = ResetInserter({"sync": ~self.aresetn})(st)
        glue = Module()
        done_q = Signal()  # st.done one clock ago: DONE is set on its rising edge
        glue.d.sync += done_q.eq(st.done)
        m.submodules.glue = ResetInserter({"sync": ~self.aresetn})(glue)
        m.d.comb += [
            st.start.eq(regs.ctrl_start),
            regs.status_busy.eq(st.busy),
            regs.status_pass.eq(st.passed),
            regs.status_done_set.eq(st.done & ~done_q),
            regs.status_done_clr.eq(regs.ctrl_start & ~st.busy),
            regs.mismatches.eq(st.mismatches),
            regs.first_fail.eq(st.first_fail),
            regs.cycles.eq(st.cycles),
            self.led_pass.eq(st.passed),
            self.led_done.eq(st.done),
        ]
        return m


def render_selftest_top(*, top: str, inner: str) -> str:
    """The Verilog-2001 Vivado top (:func:`octofuzz.hw.axil.render_axil_top`) plus the two LED
    pins."""
    from octofuzz.hw.verilog_top import Pin, Wire

    return render_axil_top(
        top=top,
        inner=inner,
        extra=[
            Wire(Pin("led_pass", "output"), "LED pins: PASS = all vectors matched"),
            Wire(Pin("led_done", "output"), "DONE = replay finished"),
        ],
    )


#: Waivers of the self-test block on top of :data:`octofuzz.hw.checks.VLT_WAIVERS` (reason each).
SELFTEST_WAIVERS = STREAM_TOP_WAIVERS


def write_selftest_rtl(core, vectors: LoadedVectors, out_dir, *, name: str) -> dict[str, Path]:
    """Write ``name_regs.sv`` (the Amaranth netlist: core, ROMs, checker, AXI4-Lite slave)
    with its Verilator waivers ``name_regs.vlt``, ``name.v`` (the Verilog-2001 Vivado top) and
    ``name_regs.h`` / ``.md`` (register map); returns their paths."""
    inner = f"{name}_regs"
    block = SelfTestAxiLite(core=core, vectors=vectors, core_name=name)
    out = Path(out_dir)
    inner_sv = emit_sv(block, name=inner, out_dir=out)
    paths = {
        "inner": inner_sv,
        "waivers": write_waivers(inner_sv, extra=SELFTEST_WAIVERS),
        "top": write_text_atomic(out / f"{name}.v", render_selftest_top(top=name, inner=inner)),
        "header": write_text_atomic(out / f"{name}_regs.h", render_c_header([block.regmap])),
        "markdown": write_text_atomic(out / f"{name}_regs.md", render_markdown([block.regmap])),
    }
    return paths


def selftest_for_set(vector_dir, out_dir, *, check_hashes: bool = True) -> dict[str, Path]:
    """Self-test RTL for the set in ``vector_dir`` around the core its spec (+ config)
    describes: module ``octofuzz_selftest_<set>`` (see :func:`write_selftest_rtl`)."""
    from octofuzz.golden.vectors import load_sources
    from octofuzz.hw.build import core_signature, make_core

    manifest, spec, config = load_sources(vector_dir, check_hashes=check_hashes)
    if manifest["kind"] == "fuzzy":
        from octofuzz.golden.fixed import build_constants

        source = build_constants(spec, config)
    else:
        source = spec
    vectors = load_vectors(vector_dir, check_hashes=check_hashes)
    check_fit(core_signature(source), vectors.input_layout, vectors.expected_layout)
    core = make_core(source)
    base = clean_identifier(vectors.set_name.lower(), digit_first=True)
    return write_selftest_rtl(core, vectors, out_dir, name=f"octofuzz_selftest_{base}")
