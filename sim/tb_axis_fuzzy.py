# SPDX-License-Identifier: MIT
"""cocotb tests of the AXI4-Stream top of a fuzzy core, driven by cocotbext-axi.

Told everything through ``OCTOFUZZ_TB_CONFIG`` (JSON, written by
:func:`octofuzz.sim.axis_cosim.write_axis_tb_config`)::

    {"packing": {...},                 # octofuzz.hw.axis.StreamPacking.as_dict(): field bit
    positions
     "latency": 30, "ii": 1,           # documented; checked by the full-rate trace
     "vectors": [{"in": [-13, 7], "out": [...], "flags": 0}, ...],   # golden/
     "frames": [3, 1, 5, ...],         # beats per packet (tlast on the last beat)
     "pause": {"source": 0.3, "sink": 0.4}, "seed": 1,
     "trace_out": "<path>"}            # the full-rate trace is written there (JSON)

Every output and flag of every beat is compared with golden/; the padding bits and the
extension bits of every container are checked too. Tests: every vector at full rate with no
pause (the measured trace: N beats in, N results out, clocks counted at the handshakes);
random pauses on both sides (cocotbext-axi pause generators), with random junk in the unused
upper bits of the input containers; ``s_axis_tready`` held over a clock while
``m_axis_tready`` toggles inside it (no combinational ready path).
"""

from __future__ import annotations

import json
import os
import random

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge, RisingEdge, Timer
from cocotbext.axi import AxiStreamBus, AxiStreamFrame, AxiStreamSink, AxiStreamSource

_CFG = json.loads(open(os.environ["OCTOFUZZ_TB_CONFIG"]).read())
PACK = _CFG["packing"]
IN_BYTES = PACK["s_axis_tdata_bits"] // 8
OUT_BYTES = PACK["m_axis_tdata_bits"] // 8
VECTORS = _CFG["vectors"]


def pack_inputs(values, rng: random.Random | None = None) -> bytes:
    """One s_axis beat: each input sign/zero-extended into its container, or (``rng``) with
    random bits above its width (the top reads the low ``width`` bits only)."""
    word = 0
    for f, v in zip(PACK["inputs"], values, strict=True):
        w, slot = f["width"], f["container"]
        bits = v & ((1 << w) - 1)
        if rng is not None:
            bits |= rng.getrandbits(slot - w) << w
        elif f["signed"] and v < 0:
            bits |= ((1 << (slot - w)) - 1) << w
        word |= bits << f["lsb"]
    return word.to_bytes(IN_BYTES, "little")


def unpack_outputs(beat: bytes) -> tuple[list[int], int, list[str]]:
    """(outputs, flags, problems) of one m_axis beat; problems name bad extension or pad bits."""
    word = int.from_bytes(beat, "little")
    problems, outs, flags, used = [], [], None, 0
    for f in PACK["outputs"]:
        slot = (word >> f["lsb"]) & ((1 << f["container"]) - 1)
        used |= ((1 << f["container"]) - 1) << f["lsb"]
        value = slot & ((1 << f["width"]) - 1)
        if f["signed"] and value >> (f["width"] - 1):
            value -= 1 << f["width"]
        if (value & ((1 << f["container"]) - 1)) != slot:
            problems.append(f"{f['name']}: container {slot:#x} is not {value} extended")
        if f["name"] == "flags":
            flags = value
        else:
            outs.append(value)
    if word & ~used:
        problems.append(f"padding bits set: {word & ~used:#x}")
    return outs, flags, problems


class TB:
    """Clock, reset, cocotbext-axi source and sink, and a handshake counter."""

    def __init__(self, dut, *, sink: bool = True):
        self.dut = dut
        Clock(dut.aclk, 10, unit="ns").start()
        self.source = AxiStreamSource(
            AxiStreamBus.from_prefix(dut, "s_axis"), dut.aclk, dut.aresetn, reset_active_level=False
        )
        self.sink = None
        if sink:
            self.sink = AxiStreamSink(
                AxiStreamBus.from_prefix(dut, "m_axis"),
                dut.aclk,
                dut.aresetn,
                reset_active_level=False,
            )
        self.cycle = 0
        self.in_cycles: list[int] = []
        self.out_cycles: list[int] = []
        cocotb.start_soon(self._count())

    async def _count(self):
        dut = self.dut
        while True:
            await RisingEdge(dut.aclk)
            self.cycle += 1
            if dut.aresetn.value == 1:
                if dut.s_axis_tvalid.value == 1 and dut.s_axis_tready.value == 1:
                    self.in_cycles.append(self.cycle)
                if dut.m_axis_tvalid.value == 1 and dut.m_axis_tready.value == 1:
                    self.out_cycles.append(self.cycle)

    async def reset(self):
        self.dut.aresetn.value = 0
        await ClockCycles(self.dut.aclk, 4)
        self.dut.aresetn.value = 1
        await ClockCycles(self.dut.aclk, 2)


def frames(vectors, sizes, rng=None):
    """Split the vectors into packets of ``sizes`` beats (cycled); yields (first, count)."""
    k, i = 0, 0
    while k < len(vectors):
        n = min(sizes[i % len(sizes)], len(vectors) - k)
        yield k, n
        k += n
        i += 1


async def send_and_check(tb: TB, rng=None, *, timeout_cycles: int) -> int:
    packets = list(frames(VECTORS, _CFG["frames"]))
    for first, n in packets:
        beats = b"".join(pack_inputs(v["in"], rng) for v in VECTORS[first : first + n])
        await tb.source.send(AxiStreamFrame(beats))
    mismatches = []
    for first, n in packets:
        frame = await tb.sink.recv()  # one frame per tlast: the packet boundaries survive
        assert len(frame.tdata) == n * OUT_BYTES, (
            f"packet at vector {first}: {len(frame.tdata) // OUT_BYTES} beats, not {n} (tlast)"
        )
        for j in range(n):
            vec = VECTORS[first + j]
            outs, flags, problems = unpack_outputs(
                bytes(frame.tdata[j * OUT_BYTES : (j + 1) * OUT_BYTES])
            )
            if outs != vec["out"] or flags != vec["flags"] or problems:
                mismatches.append(
                    f"vector {first + j} {vec['in']}: outputs {outs} flags {flags} "
                    f"(golden {vec['out']} flags {vec['flags']}) {'; '.join(problems)}"
                )
    assert tb.cycle < timeout_cycles
    assert not mismatches, f"{len(mismatches)} mismatches, first: {mismatches[:3]}"
    return len(mismatches)


def gaps(cycles: list[int]) -> list[int]:
    """The distinct distances between consecutive handshakes."""
    return sorted({b - a for a, b in zip(cycles, cycles[1:], strict=False)})


@cocotb.test()
async def full_rate_trace(dut):
    """No pause on either side: N beats in, N results out; the measured trace."""
    tb = TB(dut)
    await tb.reset()
    n = len(VECTORS)
    mismatches = await send_and_check(tb, timeout_cycles=10 * n * _CFG["ii"] + 10_000)
    first_in, last_in = tb.in_cycles[0], tb.in_cycles[-1]
    first_out, last_out = tb.out_cycles[0], tb.out_cycles[-1]
    trace = {
        "n": n,
        "inputs_accepted_in_clocks": last_in - first_in + 1,
        "first_result_after_clocks": first_out - first_in,
        "clocks_first_input_to_last_result": last_out - first_in + 1,
        "input_gaps": gaps(tb.in_cycles),
        "output_gaps": gaps(tb.out_cycles),
        "mismatches": mismatches,
    }
    if _CFG.get("trace_out"):
        with open(_CFG["trace_out"], "w") as fh:
            json.dump(trace, fh, indent=1)
    assert len(tb.in_cycles) == n and len(tb.out_cycles) == n
    assert trace["first_result_after_clocks"] == _CFG["latency"], trace
    assert trace["output_gaps"] == [_CFG["ii"]], trace
    # N results in (N - 1) * II + latency + 1 clocks counted from the first input handshake
    assert trace["clocks_first_input_to_last_result"] == (n - 1) * _CFG["ii"] + _CFG["latency"] + 1


@cocotb.test()
async def random_pauses_both_sides(dut):
    """Random pauses on the source and the sink, junk above each input's width."""
    tb = TB(dut)
    rng = random.Random(_CFG["seed"])
    pause = _CFG["pause"]

    def pauses(p, seed):
        r = random.Random(seed)
        while True:
            yield r.random() < p

    tb.source.set_pause_generator(pauses(pause["source"], _CFG["seed"] + 1))
    tb.sink.set_pause_generator(pauses(pause["sink"], _CFG["seed"] + 2))
    await tb.reset()
    n = len(VECTORS)
    await send_and_check(tb, rng, timeout_cycles=40 * n * _CFG["ii"] + 20_000)
    assert len(tb.out_cycles) == n


@cocotb.test()
async def tready_toggling_inside_a_clock(dut):
    """``m_axis_tready`` flips twice between two edges (and randomly from clock to clock);
    ``s_axis_tready`` must not follow within the clock, and nothing is lost."""
    tb = TB(dut, sink=False)
    rng = random.Random(_CFG["seed"] + 3)
    dut.m_axis_tready.value = 0
    await tb.reset()
    n = min(len(VECTORS), 24)
    beats = b"".join(pack_inputs(v["in"]) for v in VECTORS[:n])
    await tb.source.send(AxiStreamFrame(beats))
    got, changes = [], 0
    for _ in range(n * _CFG["ii"] * 4 + 400):
        await FallingEdge(dut.aclk)
        before = dut.s_axis_tready.value
        for level in (1, 0, rng.random() < 0.5):
            dut.m_axis_tready.value = int(level)
            await Timer(1, unit="ns")
            if dut.s_axis_tready.value != before:
                changes += 1
        await RisingEdge(dut.aclk)
        if dut.m_axis_tvalid.value == 1 and dut.m_axis_tready.value == 1:
            got.append(bytes(dut.m_axis_tdata.value.to_bytes(byteorder="little")))
        if len(got) == n:
            break
    assert changes == 0, f"s_axis_tready changed {changes} times inside a clock"
    assert len(got) == n
    for k, beat in enumerate(got):
        outs, flags, problems = unpack_outputs(beat)
        assert (outs, flags, problems) == (VECTORS[k]["out"], VECTORS[k]["flags"], [])
