# SPDX-License-Identifier: MIT
"""octofuzz.hw.axis: the tdata packing against tables written from the documented rule (not from the
code), the stream top in the Amaranth simulator (bit positions, sign extension, tlast,
throughput) and the absence of any combinational path from m_axis_tready to s_axis_tready.

Bit-exactness over many vectors of both production tops is the cocotbext-axi cosimulation
(tests/test_cosim_axis.py); here the small paper-q8-wavg core keeps the Python simulator quick.
"""

import random
from types import SimpleNamespace

import pytest
from amaranth.sim import Simulator

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.qformat import QFormat
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.axis import AxiStreamFuzzy, stream_packing
from octofuzz.hw.build import make_core

OUTPUTS = ["dW1R", "dW1L", "dW2R", "dW2L", "dW3R", "dW3L", "dW4R", "dW4L"]

#: docs/hardware.md, "AXI4-Stream top": (field, lsb, width, container) written out by hand
PAPER_Q = {
    "in": [("dtheta", 0, 12, 16), ("dphi", 16, 12, 16)],
    "out": [(n, 16 * k, 16, 16) for k, n in enumerate(OUTPUTS)] + [("flags", 128, 3, 8)],
    "widths": (32, 256),
}
PAPER_Q8 = {
    "in": [("dtheta", 0, 8, 8), ("dphi", 8, 8, 8)],
    "out": [(n, 16 * k, 14, 16) for k, n in enumerate(OUTPUTS)] + [("flags", 128, 3, 8)],
    "widths": (16, 256),
}


def constants(config):
    spec = load_spec("paper")
    return build_constants(spec, load_fixed_config(f"golden/configs/{config}.toml", spec))


def table(packing):
    return {
        "in": [(f.name, f.lsb, f.width, f.container) for f in packing.inputs],
        "out": [(f.name, f.lsb, f.width, f.container) for f in packing.outputs],
        "widths": (packing.in_width, packing.out_width),
    }


@pytest.mark.parametrize(
    ("config", "want"),
    [
        ("paper-q", PAPER_Q),
        ("paper-q-wavg", PAPER_Q),
        ("paper-q8", PAPER_Q8),
        ("paper-q8-wavg", PAPER_Q8),
    ],
)
def test_paper_packing_is_the_documented_one(config, want):
    p = stream_packing(constants(config))
    assert table(p) == want
    assert [f.signed for f in p.outputs] == [True] * 8 + [False]
    assert p.flag_bits == ("dtheta_saturated", "dphi_saturated", "no_rule_fired")


def test_packing_rule_aligns_like_a_c_struct_and_pads_to_a_power_of_two():
    # 12 bits -> int16 at byte 0; 20 bits -> int32 at byte 4 (not 2); 3 flags -> byte 8;
    # 9 bytes used -> 16-byte word. Outputs: 33 bits -> 64-bit slot; 1 flag byte at byte 8.
    c = SimpleNamespace(
        input_names=["a", "b", "c"],
        input_formats=[QFormat(True, 5, 6), QFormat(False, 10, 10), QFormat(False, 3, 0)],
        output_names=["y"],
        output_formats=[QFormat(True, 20, 12)],
    )
    p = stream_packing(c)
    assert table(p) == {
        "in": [("a", 0, 12, 16), ("b", 32, 20, 32), ("c", 64, 3, 8)],
        "out": [("y", 0, 33, 64), ("flags", 64, 4, 8)],
        "widths": (128, 128),
    }


def test_a_field_wider_than_64_bits_is_refused():
    c = SimpleNamespace(
        input_names=["a"],
        input_formats=[QFormat(True, 60, 10)],
        output_names=["y"],
        output_formats=[QFormat(True, 5, 6)],
    )
    with pytest.raises(ValueError, match="a 71-bit field does not fit a 64-bit container"):
        stream_packing(c)


def pack_q8(dtheta, dphi, junk):
    """s_axis beat of paper-q8 from PAPER_Q8 (8-bit fields, no spare bits)."""
    del junk
    return (dtheta & 0xFF) | (dphi & 0xFF) << 8


def expect_q8(outs, flags):
    """m_axis beat of paper-q8 from PAPER_Q8: 14-bit outputs sign-extended into 16 bits."""
    word = 0
    for k, v in enumerate(outs):
        word |= (v & 0xFFFF) << (16 * k)  # Python's & of a negative int sign-extends
    return word | flags << 128


def run_top(top, beats, *, p_valid, p_ready, seed, probe):
    """Drive ``top`` with (tdata, tlast) beats; returns [(tdata, tlast)] out, the input and
    output handshake clocks, and how often a same-clock flip of m_axis_tready (or of
    s_axis_tvalid) showed on s_axis_tready (or m_axis_tvalid)."""
    rng = random.Random(seed)
    got, t_in, t_out = [], [], []
    leaks = {"tready": 0, "tvalid": 0}

    async def bench(ctx):
        k, cycle = 0, 0
        valid = False
        ctx.set(top.aresetn, 0)
        for _ in range(3):
            # nothing ready or valid in a reset clock
            assert not ctx.get(top.s_axis_tready) and not ctx.get(top.m_axis_tvalid)
            await ctx.posedge(top.aclk)
        ctx.set(top.aresetn, 1)
        while len(got) < len(beats):
            assert cycle < 40 * len(beats) + 400, "stream stuck"
            if not valid and k < len(beats) and rng.random() < p_valid:
                valid = True
                ctx.set(top.s_axis_tdata, beats[k][0])
                ctx.set(top.s_axis_tlast, beats[k][1])
            ctx.set(top.s_axis_tvalid, valid)
            ready = rng.random() < p_ready
            ctx.set(top.m_axis_tready, ready)
            s_ready, m_valid = ctx.get(top.s_axis_tready), ctx.get(top.m_axis_tvalid)
            if probe:
                for flip in (not ready, ready):
                    ctx.set(top.m_axis_tready, flip)
                    leaks["tready"] += ctx.get(top.s_axis_tready) != s_ready
                for flip in (not valid, valid):
                    ctx.set(top.s_axis_tvalid, flip)
                    leaks["tvalid"] += ctx.get(top.m_axis_tvalid) != m_valid
            if valid and s_ready:
                t_in.append(cycle)
                valid = False
                k += 1
            if m_valid and ready:
                t_out.append(cycle)
                got.append((ctx.get(top.m_axis_tdata), ctx.get(top.m_axis_tlast)))
            await ctx.posedge(top.aclk)
            cycle += 1

    async def clock(ctx):
        while True:
            ctx.set(top.aclk, 0)
            await ctx.delay(5e-9)
            ctx.set(top.aclk, 1)
            await ctx.delay(5e-9)

    sim = Simulator(top)
    sim.add_process(clock)
    sim.add_testbench(bench)
    sim.run()
    return got, t_in, t_out, leaks


@pytest.fixture(scope="module")
def q8_wavg():
    c = constants("paper-q8-wavg")
    rng = random.Random(5)
    fmt = c.input_formats[0]
    x = [[rng.randint(fmt.min_raw, fmt.max_raw) for _ in range(2)] for _ in range(40)]
    x[:3] = [[fmt.max_raw, fmt.min_raw], [fmt.min_raw, fmt.max_raw], [0, 0]]
    want = FixedModel(c).infer_raw(x)
    beats, expected = [], []
    for k, (a, b) in enumerate(x):
        flags = int(want.input_saturated[k, 0]) | int(want.input_saturated[k, 1]) << 1
        flags |= int(want.no_rule_fired[k]) << 2
        last = int(k % 7 == 6)
        beats.append((pack_q8(a, b, None), last))
        expected.append((expect_q8(want.outputs_raw[k].tolist(), flags), last))
    assert any(v < 0 for v in want.outputs_raw.ravel().tolist())  # the extension is exercised
    assert want.input_saturated.any()
    return c, beats, expected


def test_top_packs_every_field_where_documented_under_random_handshakes(q8_wavg):
    c, beats, expected = q8_wavg
    top = AxiStreamFuzzy(core=make_core(c))
    got, _, _, leaks = run_top(top, beats, p_valid=0.7, p_ready=0.6, seed=3, probe=True)
    assert leaks == {"tready": 0, "tvalid": 0}
    assert got == expected


@pytest.mark.slow
def test_top_sustains_one_beat_per_clock(q8_wavg):
    c, beats, expected = q8_wavg
    top = AxiStreamFuzzy(core=make_core(c))
    got, t_in, t_out, _ = run_top(top, beats, p_valid=1.0, p_ready=1.0, seed=4, probe=False)
    assert got == expected
    n = len(beats)
    assert t_in == list(range(t_in[0], t_in[0] + n))
    assert t_out == list(range(t_in[0] + top.latency, t_in[0] + top.latency + n))
    assert top.latency == top.core.latency + 2
