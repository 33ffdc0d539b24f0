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

from amaranth.hdl import Instance, Module, Signal

from octofuzz.sim.formal import FormalTask, run_yosys
from octofuzz.sim.formal_axil import flat_ports, formal_task

__all__ = ["comb_paths", "skid_tasks", "stream_checks", "stream_top_tasks"]

# memories (the tlast FIFO) as flip-flops: bit-vector SMT instead of arrays (measured on a
# skid buffer with an 8-slot scoreboard memory, BMC 20: 9 s, against more than 95 s to reach
# step 17 with arrays)
_MEMORY_TO_FFS = ("memory_map", "opt -fast")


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


def _order(m, name, clocked, *, src, dst, max_fill):
    """stream_fifo_order from ``src`` = (valid, ready, payload) to ``dst``."""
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
    )


def stream_top_tasks(
    constants, *, latency: int = 2, ii: int = 1, depth: int = 20, prefix: str = "axis"
) -> dict[str, FormalTask]:
    """``stream_in`` / ``stream_out`` (BMC to ``depth``), ``stream_tlast`` (BMC to 12) and
    ``cover`` tasks of :class:`octofuzz.hw.axis.AxiStreamFuzzy`
    around a :class:`octofuzz.sim.formal_axil.CoreStub` of ``constants`` (``latency`` / ``ii``: the
    stub's, which size the tlast FIFO; the stub holds at most ceil(latency / ii) inputs).

    Checked: s_axis is taken under the source rules and m_axis obeys them (tvalid low in every
    reset clock); the core sees the s_axis inputs in order and unchanged (fields sliced as
    :func:`octofuzz.hw.axis.stream_packing` places them), m_axis carries the core's results in order
    and unchanged (same), and each beat's tlast comes out with its own result."""
    import math

    from amaranth.hdl import Cat

    from octofuzz.hw.axis import AxiStreamFuzzy, stream_packing
    from octofuzz.sim.formal_axil import CoreStub, FormalDut

    c = constants
    packing = stream_packing(c)
    inside = math.ceil(latency / ii)

    def dut():
        stub = CoreStub(c, latency=latency, ii=ii)
        return FormalDut(stub=stub, make_bus=lambda core: AxiStreamFuzzy(core=core))

    def attach(m, p, which=("in", "out", "tlast")):
        # the stream top takes aclk / aresetn itself (no Amaranth clk / rst)
        clocked = {"i_i_clk": p["aclk"], "i_i_aresetn": p["aresetn"]}
        s_beat = Cat(p["s_axis_tdata"], p["s_axis_tlast"])
        m_beat = Cat(p["m_axis_tdata"], p["m_axis_tlast"])
        for name, (valid, ready, beat, role) in {
            "s_axis": (p["s_axis_tvalid"], p["s_axis_tready"], s_beat, 0),
            "m_axis": (p["m_axis_tvalid"], p["m_axis_tready"], m_beat, 1),
        }.items():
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
        core_s = (p["f_core_s_valid"], p["f_core_s_ready"])
        core_m = (p["f_core_m_valid"], p["f_core_m_ready"])
        m.submodules.core = Instance(
            "stream_core_stub",
            p_MAX_INFLIGHT=inside,
            **clocked,
            i_i_s_valid=core_s[0],
            i_i_s_ready=core_s[1],
            i_i_m_valid=core_m[0],
            i_i_m_ready=core_m[1],
        )
        results = [p[f"f_core_m_{n}"] for n in c.output_names]
        flags = Cat(*[p[f"f_core_m_{n}_saturated"] for n in c.input_names])
        results.append(Cat(flags, p["f_core_m_no_rule_fired"]))
        m.submodules.hs_core_m = Instance(
            "stream_handshake",
            p_WIDTH=len(Cat(*results)),
            p_SOURCE_IS_DUT=0,
            **clocked,
            i_i_valid=core_m[0],
            i_i_ready=core_m[1],
            i_i_payload=Cat(*results),
        )
        in_fields = Cat(*[p["s_axis_tdata"][f.lsb : f.lsb + f.width] for f in packing.inputs])
        core_in = Cat(*[p[f"f_core_s_{f.name}"] for f in packing.inputs])
        s_axis = (p["s_axis_tvalid"], p["s_axis_tready"])
        m_axis = (p["m_axis_tvalid"], p["m_axis_tready"])
        out_fields = Cat(*[p["m_axis_tdata"][f.lsb : f.lsb + f.width] for f in packing.outputs])
        if "in" in which:
            src, dst = (*s_axis, in_fields), (*core_s, core_in)
            _order(m, "order_in", clocked, src=src, dst=dst, max_fill=2)
        if "out" in which:
            src, dst = (*core_m, Cat(*results)), (*m_axis, out_fields)
            _order(m, "order_out", clocked, src=src, dst=dst, max_fill=2)
        if "tlast" in which:
            src, dst = (*s_axis, p["s_axis_tlast"]), (*m_axis, p["m_axis_tlast"])
            _order(m, "order_tlast", clocked, src=src, dst=dst, max_fill=4 + inside)

    # one task per order check: together they took more than 7 minutes to reach BMC step 17.
    # tlast crosses the whole top (up to 4 + ceil(latency / ii) beats inside) and its BMC
    # time grows about 4x every 2 steps (step 13 after 28 s to 64 s here): depth 12 only.
    tasks = {}
    for kind, mode, which, task_depth in (
        ("stream_in", "bmc", ("in",), depth),
        ("stream_out", "bmc", ("out",), depth),
        ("stream_tlast", "bmc", ("tlast",), min(depth, 12)),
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
