# SPDX-License-Identifier: MIT
"""Self-test wrapper: replays an exported vector set from block RAM through a core.

Two ROMs, initialised from the set's ``inputs.mem`` and ``expected.mem`` (read through
:func:`golden.vectors.read_mem`, so the RTL holds exactly the words the files hold), feed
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
import operator
from dataclasses import dataclass
from functools import reduce
from pathlib import Path

from amaranth.hdl import Cat, Const, Module, Mux, Signal, Value, unsigned
from amaranth.lib import memory, wiring
from amaranth.lib.wiring import In, Out

from golden.atomic_write import write_text_atomic
from golden.errors import InputDataError
from golden.names import clean_identifier
from golden.vectors import (
    MANIFEST,
    WordLayout,
    check_recorded_hashes,
    load_manifest,
    read_mem,
)
from hw.axil import axil_signature, render_sv_top
from hw.emit import emit_sv
from hw.regmap import Field, Register, RegisterMap, render_c_header, render_markdown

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


def stream_ports(core, input_layout: WordLayout, expected_layout: WordLayout) -> _Ports:
    """The core's handshake signals and its field values, by the layouts' names; a missing
    field or one of another width raises ValueError naming it."""
    if hasattr(core, "s_valid"):
        ins = {n: getattr(core, f"s_{n}", None) for n in input_layout.names}
        outs = {n: getattr(core, f"m_{n}", None) for n in expected_layout.names}
        valid_ready = (core.s_valid, core.s_ready, core.m_valid, core.m_ready)
    elif hasattr(core, "i") and hasattr(core, "o"):
        ins = {n: getattr(core.i.payload, n, None) for n in input_layout.names}
        outs = {n: getattr(core.o.payload, n, None) for n in expected_layout.names}
        valid_ready = (core.i.valid, core.i.ready, core.o.valid, core.o.ready)
    else:
        raise ValueError(f"{core!r}: neither s_*/m_* stream ports nor i/o streams")
    for kind, layout, found in (("input", input_layout, ins), ("output", expected_layout, outs)):
        for f in layout.fields:
            port = found[f.name]
            if port is None:
                raise ValueError(f"core has no {kind} field {f.name!r} (vector layout)")
            width = len(Value.cast(port))
            if width != f.width:
                raise ValueError(
                    f"core {kind} field {f.name!r} is {width} bits, the vectors have {f.width}"
                )
    return _Ports(valid_ready[0], valid_ready[1], ins, valid_ready[2], valid_ready[3], outs)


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
        try:
            self._ports = stream_ports(core, vectors.input_layout, vectors.expected_layout)
        except ValueError:
            # neither object will be elaborated: no "created but never used" warning
            self._MustUse__silence = core._MustUse__silence = True
            raise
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
    """Registers of :class:`SelfTestAxiLite` (rendered by :mod:`hw.regmap` into C / Markdown)."""

    def ro(name, offset, description, field_desc, value=None, fields=None):
        return Register(
            name, offset, description, fields or (Field(name, 0, 32, "ro", field_desc),), value
        )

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
            "Write START=1 to replay every vector (ignored while BUSY).",
            (Field("START", 0, 1, "w1s", "write 1: start (reads 0)"),),
        ),
        Register(
            "STATUS",
            0x10,
            "BUSY while replaying; DONE when the last output was compared; "
            "PASS = DONE and no mismatch (the LED pin).",
            (
                Field("BUSY", 0, 1, "ro", "replay running"),
                Field("DONE", 1, 1, "ro", "replay finished"),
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
    )
    base = clean_identifier(core).upper()
    return RegisterMap(core=core, prefix=f"OFZ_ST_{base}", registers=regs)


class SelfTestAxiLite(wiring.Component):
    """:class:`SelfTest` behind an AXI4-Lite slave (``s_axi_*`` as :func:`hw.axil.axil_signature`),
    ``irq`` = DONE, and LED pins ``led_pass`` (done, 0 mismatches) and ``led_done``.

    Protocol as :mod:`hw.axil`: a write is taken when AWVALID and WVALID are both high and
    answered OKAY; a read is answered the cycle after it is taken. Registers are decoded on
    the word address (``addr[11:2]``, so a byte access reaches its word, with ``WSTRB``);
    unmapped words read 0 and ignore writes.
    """

    def __init__(self, *, core, vectors: LoadedVectors, core_name: str, autostart: bool = True):
        self.selftest = SelfTest(core=core, vectors=vectors, autostart=autostart)
        self.regmap = selftest_register_map(vectors, core=core_name)
        members = dict(axil_signature().members)
        members["led_pass"] = Out(1)
        members["led_done"] = Out(1)
        super().__init__(wiring.Signature(members))

    def elaborate(self, platform):
        m = Module()
        st = self.selftest
        m.submodules.selftest = st
        m.d.comb += [
            self.irq.eq(st.done),
            self.led_pass.eq(st.passed),
            self.led_done.eq(st.done),
        ]
        scratch = Signal(32)
        values = {
            "CTRL": 0,
            "SCRATCH": scratch,
            "STATUS": Cat(st.busy, st.done, st.passed),
            "MISMATCHES": st.mismatches,
            "FIRST_FAIL": st.first_fail,
            "CYCLES": st.cycles,
        }
        # write channel: CTRL.START and SCRATCH
        take_write = Signal()
        m.d.comb += [
            take_write.eq(self.s_axi_awvalid & self.s_axi_wvalid & ~self.s_axi_bvalid),
            self.s_axi_awready.eq(take_write),
            self.s_axi_wready.eq(take_write),
            self.s_axi_bresp.eq(0),
            self.s_axi_rresp.eq(0),
        ]
        ctrl = self.regmap.by_name("CTRL").offset
        m.d.comb += st.start.eq(
            take_write
            & (self.s_axi_awaddr[2:] == ctrl >> 2)
            & self.s_axi_wstrb[0]
            & self.s_axi_wdata[0]
        )
        with m.If(
            take_write & (self.s_axi_awaddr[2:] == self.regmap.by_name("SCRATCH").offset >> 2)
        ):
            for b in range(4):
                with m.If(self.s_axi_wstrb[b]):
                    m.d.sync += scratch[8 * b : 8 * b + 8].eq(self.s_axi_wdata[8 * b : 8 * b + 8])
        with m.If(take_write):
            m.d.sync += self.s_axi_bvalid.eq(1)
        with m.Elif(self.s_axi_bready):
            m.d.sync += self.s_axi_bvalid.eq(0)
        # read channel
        m.d.comb += self.s_axi_arready.eq(~self.s_axi_rvalid)
        with m.If(self.s_axi_arvalid & ~self.s_axi_rvalid):
            m.d.sync += self.s_axi_rvalid.eq(1)
            # AND-OR read mux (one term per register; unmapped words read 0)
            word = self.s_axi_araddr[2:]
            terms = []
            for reg in self.regmap.registers:
                value = reg.value if reg.value is not None else values[reg.name]
                hit = word == reg.offset >> 2
                terms.append(Mux(hit, Const(value, 32) if isinstance(value, int) else value, 0))
            m.d.sync += self.s_axi_rdata.eq(reduce(operator.or_, terms))
        with m.Elif(self.s_axi_rready):
            m.d.sync += self.s_axi_rvalid.eq(0)
        return m


_TOP_IRQ = "  output wire        irq\n);"
_TOP_IRQ_CONN = "    .irq(irq)\n  );"


def render_selftest_top(*, top: str, inner: str) -> str:
    """The Vivado top (:func:`hw.axil.render_sv_top`) plus the two LED pins."""
    text = render_sv_top(top=top, inner=inner)
    if _TOP_IRQ not in text or _TOP_IRQ_CONN not in text:
        raise RuntimeError("hw.axil.render_sv_top changed: cannot add the LED pins")
    text = text.replace(
        _TOP_IRQ,
        "  output wire        irq,\n"
        "  // LED pins: PASS = all vectors matched, DONE = replay finished\n"
        "  output wire        led_pass,\n"
        "  output wire        led_done\n);",
    )
    return text.replace(
        _TOP_IRQ_CONN, "    .irq(irq),\n    .led_pass(led_pass),\n    .led_done(led_done)\n  );"
    )


#: Waivers of the self-test block on top of :data:`hw.checks.VLT_WAIVERS` (reason each).
SELFTEST_WAIVERS = (
    (
        "UNUSEDSIGNAL",
        "*s_axi_?raddr*",
        "the registers are decoded on the word address addr[11:2]; the byte lanes of a write "
        "are given by WSTRB, so addr[1:0] is deliberately not read",
    ),
    (
        "UNUSEDSIGNAL",
        "*s_axi_awaddr*",
        "the registers are decoded on the word address addr[11:2]; the byte lanes of a write "
        "are given by WSTRB, so addr[1:0] is deliberately not read",
    ),
    (
        "UNUSEDSIGNAL",
        "*selftest.core.o__payload*",
        "the flattened core's output port wire: Yosys keeps it under the port's name while "
        "the comparator reads the same bits through other aliases (flatten artifact; the "
        "comparator uses every payload field, see hw.selftest.stream_ports)",
    ),
)


def _write_waivers(sv_path: Path) -> Path:
    """``NAME.vlt`` beside ``NAME.sv``: :func:`hw.checks.write_waivers` + the self-test's."""
    from hw.checks import write_waivers

    vlt = write_waivers(sv_path)
    lines = [vlt.read_text().rstrip("\n")]
    for rule, match, reason in SELFTEST_WAIVERS:
        lines.append(f"// {rule}: {reason}")
        lines.append(f'lint_off -rule {rule} -file "*{sv_path.name}" -match "{match}"')
    return write_text_atomic(vlt, "\n".join(lines) + "\n")


def write_selftest_rtl(core, vectors: LoadedVectors, out_dir, *, name: str) -> dict[str, Path]:
    """Write ``name_regs.sv`` (the Amaranth netlist: core, ROMs, checker, AXI4-Lite slave)
    with its Verilator waivers ``name_regs.vlt``, ``name.sv`` (the Vivado top) and
    ``name_regs.h`` / ``.md`` (register map); returns their paths."""
    inner = f"{name}_regs"
    block = SelfTestAxiLite(core=core, vectors=vectors, core_name=name)
    out = Path(out_dir)
    inner_sv = emit_sv(block, name=inner, out_dir=out)
    paths = {
        "inner": inner_sv,
        "waivers": _write_waivers(inner_sv),
        "top": write_text_atomic(out / f"{name}.sv", render_selftest_top(top=name, inner=inner)),
        "header": write_text_atomic(out / f"{name}_regs.h", render_c_header([block.regmap])),
        "markdown": write_text_atomic(out / f"{name}_regs.md", render_markdown([block.regmap])),
    }
    return paths


def selftest_for_set(vector_dir, out_dir, *, check_hashes: bool = True) -> dict[str, Path]:
    """Self-test RTL for the set in ``vector_dir`` around the core its spec (+ config)
    describes: module ``octofuzz_selftest_<set>`` (see :func:`write_selftest_rtl`)."""
    from golden.vectors import load_sources

    manifest, spec, config = load_sources(vector_dir, check_hashes=check_hashes)
    if manifest["kind"] == "fuzzy":
        from golden.fixed import build_constants
        from hw.build import make_fuzzy_core

        core = make_fuzzy_core(build_constants(spec, config))
    else:
        from hw.hopfield import build_hopfield_core

        core = build_hopfield_core(spec)
    vectors = load_vectors(vector_dir, check_hashes=check_hashes)
    base = clean_identifier(vectors.set_name.lower(), digit_first=True)
    return write_selftest_rtl(core, vectors, out_dir, name=f"octofuzz_selftest_{base}")
