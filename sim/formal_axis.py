# SPDX-License-Identifier: MIT
"""Formal harnesses of the AXI4-Stream logic: the skid buffer (:mod:`octofuzz.hw.skid`).

The producer side is free under the AXI4-Stream source rules (``stream_handshake`` with
``SOURCE_IS_DUT = 0``: valid held until ready, payload stable while stalled, nothing valid
in reset); the consumer's ready is free in every clock. Asserted: the output follows the
same rules (``SOURCE_IS_DUT = 1``), and ``stream_fifo_order``: every payload taken at the
input comes out once, in order, unchanged, with at most two inside. :func:`comb_paths`
checks the netlist for a combinational path from ``o.ready`` to ``i.ready`` (the registered
ready of issue 14), with Yosys on the design alone.
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Instance, Module, Signal, Value

from octofuzz.sim.formal import FormalTask, run_yosys
from octofuzz.sim.formal_axil import flat_ports, formal_task

__all__ = ["comb_paths", "skid_tasks", "stream_checks", "stream_top_tasks"]

# memories (the tlast FIFO) as flip-flops: bit-vector SMT instead of arrays (measured on a
# skid buffer with an 8-slot scoreboard memory, BMC 20: 9 s, against more than 95 s to reach
# step 17 with arrays)
_MEMORY_TO_FFS = ("memory_map", "opt -fast")

#: k of the stream top's induction proofs (all three close at k = 1; docs/formal.md)
INDUCTION_DEPTH = 4


def stream_checks(m: Module, p: dict, *, i: str, o: str, width: int, max_fill: int) -> None:
    """Properties of a stream block with ports ``<i>__valid/ready/payload`` (producer side)
    and ``<o>__…`` (consumer side), clocked by Amaranth's ``clk`` / ``rst``."""
    aresetn = Signal(name="aresetn")
    m.d.comb += aresetn.eq(~p["rst"])
    clocked = {"i_i_clk": p["clk"], "i_i_aresetn": aresetn}
    for side, role in ((i, 0), (o, 1)):
        m.submodules[f"hs_{side}"] = Instance(
            "stream_handshake",
            p_WIDTH=width,
            p_SOURCE_IS_DUT=role,
            **clocked,
            i_i_valid=p[f"{side}__valid"],
            i_i_ready=p[f"{side}__ready"],
            i_i_payload=p[f"{side}__payload"],
        )
    src, dst = ([p[f"{side}__{n}"] for n in ("valid", "ready", "payload")] for side in (i, o))
    _order(m, "order", clocked, src=src, dst=dst, max_fill=max_fill)


def skid_tasks(*, width: int = 8, depth: int = 20, prefix: str = "skid") -> dict[str, FormalTask]:
    """``stream`` (BMC to ``depth``; k-induction does not close: a payload may wait in the
    skid register behind a consumer that never becomes ready) and ``cover`` tasks of a
    ``width``-bit SkidBuffer."""
    from octofuzz.hw.skid import SkidBuffer

    def attach(m, p):
        stream_checks(m, p, i="i", o="o", width=width, max_fill=2)

    tasks = {}
    for kind, mode in (("stream", "bmc"), ("cover", "cover")):
        dut = SkidBuffer(shape=width)
        ports = flat_ports(dut, sync=True)
        tasks[kind] = formal_task(
            f"{prefix}_{kind}", mode, depth, dut, attach, ports=ports, commands=_MEMORY_TO_FFS
        )
    return tasks


def comb_paths(component, *, source: str, sink: str) -> list[str]:
    """Wires and cells on combinational paths from port ``source`` to port ``sink`` of
    ``component`` (``[]`` when every path goes through a flip-flop), found by Yosys
    ``select`` on the flattened netlist: flip-flops unmapped to plain ``$dff`` (not
    followed), wire-to-wire connections made buffer cells (followed)."""
    from amaranth.back import rtlil

    text = rtlil.convert(component, name="dut", emit_src=False)
    script = "\n".join(
        [
            "read_rtlil dut.il",
            "hierarchy -top dut",
            "proc; flatten; opt_clean; async2sync; dffunmap; opt_clean; insbuf",
            # forward from source and backward from sink, never through a $dff
            f"select -set fwd w:{source} %co*:-$dff",
            f"select -set bwd w:{sink} %ci*:-$dff",
            "tee -q -o out.txt select -list @fwd @bwd %i",
        ]
    )
    out = run_yosys(script, files={"dut.il": text})
    return [line.strip() for line in out.splitlines() if line.strip().startswith("dut/")]


def _order(m, name, clocked, *, src, dst, max_fill, chain=None):
    """stream_fifo_order from ``src`` = (valid, ready, payload) to ``dst``; with ``chain``
    (``[(valid, payload), ...]``, the register slots between them, nearest the output first)
    also the stream_chain_invariant that makes it inductive."""
    track = {
        "o_o_fill": Signal(4, name=f"{name}_fill"),
        "o_o_pos": Signal(4, name=f"{name}_pos"),
        "o_o_have": Signal(name=f"{name}_have"),
        "o_o_payload": Signal(len(src[2]), name=f"{name}_payload"),
    }
    m.submodules[name] = Instance(
        "stream_fifo_order",
        p_WIDTH=len(src[2]),
        p_MAX_FILL=max_fill,
        **clocked,
        i_i_in_valid=src[0],
        i_i_in_ready=src[1],
        i_i_in_payload=src[2],
        i_i_out_valid=dst[0],
        i_i_out_ready=dst[1],
        i_i_out_payload=dst[2],
        **track,
    )
    if chain is None:
        return
    m.submodules[f"{name}_chain"] = Instance(
        "stream_chain_invariant",
        p_N=len(chain),
        p_WIDTH=len(src[2]),
        i_i_slot_valid=Cat(*(valid for valid, _ in chain)),
        i_i_slot_payload=Cat(*(payload for _, payload in chain)),
        **{f"i_i_{k[4:]}": v for k, v in track.items()},
    )


def _top_probes(bus) -> dict:
    """Registers of :class:`octofuzz.hw.axis.AxiStreamFuzzy` the invariants name: each skid buffer's
    ready, output valid, skid valid and both beats; the tlast FIFO's level and slots."""
    probes = {}
    for side in ("in", "out"):
        skid = getattr(bus, f"{side}_skid")
        probes[f"{side}_i_ready"] = skid.i.ready
        probes[f"{side}_o_valid"] = skid.o.valid
        probes[f"{side}_skid_valid"] = skid.skid_valid
        probes[f"{side}_o_beat"] = skid.o.payload.as_value()
        probes[f"{side}_skid_beat"] = skid.skid_payload.as_value()
    probes["fifo_level"] = bus.tlast_fifo.level
    probes["fifo_slots"] = bus.tlast_fifo.slots.as_value()
    return probes


def stream_top_tasks(
    constants, *, latency: int = 2, ii: int = 1, depth: int = 20, prefix: str = "axis"
) -> dict[str, FormalTask]:
    """``stream_in``, ``stream_out``, ``stream_tlast`` (k-induction, depth ``INDUCTION_DEPTH``)
    and ``cover`` (to ``depth``) tasks of :class:`octofuzz.hw.axis.AxiStreamFuzzy` around a
    :class:`octofuzz.sim.formal_axil.CoreStub` of ``constants`` (``latency`` / ``ii``: the stub's,
    which size the tlast FIFO; the stub holds at most ceil(latency / ii) inputs).

    Checked: s_axis is taken under the source rules and m_axis obeys them (tvalid low in every
    reset clock); the core sees the s_axis inputs in order and unchanged (fields sliced as
    :func:`octofuzz.hw.axis.stream_packing` places them), m_axis carries the core's results in order
    and unchanged (same), and each beat's tlast comes out with its own result. Induction
    closes with white-box invariants (``stream.sv``): the register slots between the two
    ends of each check hold exactly the beats inside, the tracked beat in its place; each
    skid register is full only behind a full output register, with its input not ready;
    the tlast FIFO holds one entry per input in flight in the core, at most its depth."""
    import math

    from octofuzz.hw.axis import AxiStreamFuzzy, stream_packing
    from octofuzz.sim.formal_axil import CoreStub, FormalDut

    c = constants
    packing = stream_packing(c)
    inside = math.ceil(latency / ii)

    def dut():
        stub = CoreStub(c, latency=latency, ii=ii)
        return FormalDut(
            stub=stub, make_bus=lambda core: AxiStreamFuzzy(core=core), probes=_top_probes
        )

    def attach(m, p, which=("in", "out", "tlast")):
        # the stream top takes aclk / aresetn itself (no Amaranth clk / rst)
        clocked = {"i_i_clk": p["aclk"], "i_i_aresetn": p["aresetn"]}
        s_beat = Cat(p["s_axis_tdata"], p["s_axis_tlast"])
        m_beat = Cat(p["m_axis_tdata"], p["m_axis_tlast"])
        for name, (valid, ready, beat, role) in {
            "s_axis": (p["s_axis_tvalid"], p["s_axis_tready"], s_beat, 0),
            "m_axis": (p["m_axis_tvalid"], p["m_axis_tready"], m_beat, 1),
        }.items():
            if role == 1 and "out" not in which:
                continue  # m_axis's rules: the stream_out task's
            m.submodules[f"hs_{name}"] = Instance(
                "stream_handshake",
                p_WIDTH=len(beat),
                p_SOURCE_IS_DUT=role,
                p_RESET_COMB=role,
                **clocked,
                i_i_valid=valid,
                i_i_ready=ready,
                i_i_payload=beat,
            )
        core_s = (p["f_core_i__valid"], p["f_core_i__ready"])
        core_m = (p["f_core_o__valid"], p["f_core_o__ready"])
        inflight = Signal(4, name="core_inflight")
        m.submodules.core = Instance(
            "stream_core_stub",
            p_MAX_INFLIGHT=inside,
            **clocked,
            i_i_s_valid=core_s[0],
            i_i_s_ready=core_s[1],
            i_i_m_valid=core_m[0],
            i_i_m_ready=core_m[1],
            o_inflight=inflight,
        )
        results = [Value.cast(p["f_core_o__payload"])]  # outputs, flags (octofuzz.hw.payload)
        m.submodules.hs_core_m = Instance(
            "stream_handshake",
            p_WIDTH=len(Cat(*results)),
            p_SOURCE_IS_DUT=0,
            **clocked,
            i_i_valid=core_m[0],
            i_i_ready=core_m[1],
            i_i_payload=Cat(*results),
        )
        # white-box invariants of the registers between the checked ends
        for side in ("in", "out"):
            m.submodules[f"inv_{side}_skid"] = Instance(
                "skid_invariant",
                i_i_in_ready=p[f"f_probe_{side}_i_ready"],
                i_i_out_valid=p[f"f_probe_{side}_o_valid"],
                i_i_skid_valid=p[f"f_probe_{side}_skid_valid"],
            )
        level = p["f_probe_fifo_level"]
        m.submodules.inv_fifo_level = Instance(
            "count_equal", p_WIDTH=4, i_i_a=level, i_i_b=inflight
        )
        tlast_depth = len(p["f_probe_fifo_slots"])
        m.submodules.inv_fifo_bounded = Instance(
            "count_equal", p_WIDTH=1, i_i_a=level <= tlast_depth, i_i_b=Const(1, 1)
        )

        def skid_slots(side, pick):
            """(valid, beat) of a skid buffer's output and skid registers, in stream order."""
            o_beat = p[f"f_probe_{side}_o_beat"]
            skid_beat = p[f"f_probe_{side}_skid_beat"]
            return [
                (p[f"f_probe_{side}_o_valid"], pick(o_beat)),
                (p[f"f_probe_{side}_skid_valid"], pick(skid_beat)),
            ]

        def fields(tdata, fs):
            return Cat(*[tdata[f.lsb : f.lsb + f.width] for f in fs])

        in_width, out_width = packing.in_width, packing.out_width
        in_fields = fields(p["s_axis_tdata"], packing.inputs)
        core_in = Cat(*[p["f_core_i__payload"][f.name] for f in packing.inputs])
        s_axis = (p["s_axis_tvalid"], p["s_axis_tready"])
        m_axis = (p["m_axis_tvalid"], p["m_axis_tready"])
        out_fields = fields(p["m_axis_tdata"], packing.outputs)
        if "in" in which:
            src, dst = (*s_axis, in_fields), (*core_s, core_in)
            chain = skid_slots("in", lambda beat: fields(beat[:in_width], packing.inputs))
            _order(m, "order_in", clocked, src=src, dst=dst, max_fill=2, chain=chain)
        if "out" in which:
            src, dst = (*core_m, Cat(*results)), (*m_axis, out_fields)
            chain = skid_slots("out", lambda beat: fields(beat[:out_width], packing.outputs))
            _order(m, "order_out", clocked, src=src, dst=dst, max_fill=2, chain=chain)
        if "tlast" in which:
            src, dst = (*s_axis, p["s_axis_tlast"]), (*m_axis, p["m_axis_tlast"])
            slots = p["f_probe_fifo_slots"]
            fifo = [(level > k, slots[k]) for k in range(tlast_depth)]
            chain = [
                *skid_slots("out", lambda beat: beat[out_width]),
                *fifo,
                *skid_slots("in", lambda beat: beat[in_width]),
            ]
            _order(m, "order_tlast", clocked, src=src, dst=dst, max_fill=4 + inside, chain=chain)

    tasks = {}
    for kind, mode, which, task_depth in (
        ("stream_in", "prove", ("in",), INDUCTION_DEPTH),
        ("stream_out", "prove", ("out",), INDUCTION_DEPTH),
        ("stream_tlast", "prove", ("tlast",), INDUCTION_DEPTH),
        ("cover", "cover", ("in", "out", "tlast"), depth),
    ):
        d = dut()
        tasks[kind] = formal_task(
            f"{prefix}_{kind}",
            mode,
            task_depth,
            d,
            lambda m, p, which=which: attach(m, p, which),
            ports=flat_ports(d),
            commands=_MEMORY_TO_FFS,
        )
    return tasks
