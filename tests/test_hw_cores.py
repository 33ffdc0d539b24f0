# SPDX-License-Identifier: MIT
"""Amaranth-simulator checks of the fuzzy cores against the golden fixed-point model.

Quick unit checks (a few hundred vectors, random idle cycles and backpressure); the
exhaustive RTL-vs-golden proof is the Verilator cosimulation in sim/.
"""

import numpy as np
import pytest
from amaranth.hdl import ClockDomain, Module
from amaranth.sim import Simulator
from hw_fixtures import constants_for, write_tiny

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.build import make_core
from octofuzz.hw.fuzzy_common import stream_signature
from octofuzz.hw.plans import plan_for
from octofuzz.hw.stream_sim import run_stream

pytestmark = pytest.mark.slow


def paper_constants(config):
    spec = load_spec("paper")
    return build_constants(spec, load_fixed_config(f"golden/configs/{config}.toml", spec))


def interesting_inputs(c, count, seed):
    """Boundaries, peaks, zero, Table 4's point, both ends and beyond, then random words."""
    fmt = c.input_formats[0]
    scale = 2**fmt.frac_bits
    words = {fmt.min_raw, fmt.max_raw, 0, -1, 1}
    for i in range(len(c.input_names)):
        words |= {
            c.input_lo_raw[i],
            c.input_hi_raw[i],
            c.input_lo_raw[i] - 1,
            c.input_hi_raw[i] + 1,
        }
    for v in (-30, -25, -20, -15, -10, -5, 5, 10, 15, 20, 25, 30):
        words.add(int(round(v * scale)))
    words = sorted(w for w in words if fmt.min_raw <= w <= fmt.max_raw)
    rows = [[a, b] for a in words[:: max(1, len(words) // 8)] for b in words]
    rows.append([int(round(-3.2 * scale)), int(round(1.7 * scale))])
    rng = np.random.default_rng(seed)
    extra = rng.integers(fmt.min_raw, fmt.max_raw + 1, size=(max(0, count - len(rows)), 2))
    return np.vstack([np.array(rows, dtype=np.int64), extra])[:count]


def check_against_golden(c, x, *, seed):
    core = make_core(c)
    got = run_stream(core, x, seed=seed, idle=0.25, stall=0.3)
    want = FixedModel(c).infer_raw(x)
    bad = np.flatnonzero(
        (got["outputs_raw"] != want.outputs_raw).any(axis=1)
        | (got["input_saturated"] != want.input_saturated).any(axis=1)
        | (got["no_rule_fired"] != want.no_rule_fired)
    )
    assert bad.size == 0, (
        f"{bad.size} mismatches, first input {x[bad[0]].tolist()}: "
        f"rtl {got['outputs_raw'][bad[0]].tolist()} golden {want.outputs_raw[bad[0]].tolist()}"
    )
    return core, got


def test_wavg_paper_q_matches_golden():
    c = paper_constants("paper-q-wavg")
    x = interesting_inputs(c, 400, seed=1)
    core, got = check_against_golden(c, x, seed=2)
    assert core.ii == 1


def test_wavg_paper_q8_matches_golden():
    c = paper_constants("paper-q8-wavg")
    check_against_golden(c, interesting_inputs(c, 300, seed=3), seed=4)


def test_centroid_paper_q8_matches_golden():
    c = paper_constants("paper-q8")
    check_against_golden(c, interesting_inputs(c, 120, seed=5), seed=6)


def test_centroid_paper_q_matches_golden():
    c = paper_constants("paper-q")
    check_against_golden(c, interesting_inputs(c, 40, seed=7), seed=8)


@pytest.mark.parametrize(
    ("arch", "dont_care"),
    [("wavg", False), ("wavg", True), ("centroid", False), ("centroid", True)],
)
def test_tiny_exhaustive(tmp_path, arch, dont_care):
    """Every input pair of a 2 x 6-bit config (4096 pairs) through the core (both cores:
    the sparse-window and, with a don't-care rule, the dense front end)."""
    c = constants_for(*write_tiny(tmp_path, arch=arch, dont_care=dont_care))
    expect = "dense" if dont_care else "sparse"
    assert plan_for(c).summary()["front_end"] == expect
    fmt = c.input_formats[0]
    words = np.arange(fmt.min_raw, fmt.max_raw + 1)
    x = np.array([[a, b] for a in words for b in words], dtype=np.int64)
    if arch == "centroid":
        x = x[::7]  # folded core: 1 inference per M/lanes clocks; a stride keeps it quick
    check_against_golden(c, x, seed=9)


@pytest.mark.parametrize("divide", ["truncate", "half-up"])
def test_tiny_centroid_divide_roundings(tmp_path, divide):
    """The centroid core's divider rounds with one more quotient step (half-even: the tiny
    exhaustive test above); the other two modes over a stride of all input pairs."""
    c = constants_for(*write_tiny(tmp_path, arch="centroid", divide=divide))
    fmt = c.input_formats[0]
    words = np.arange(fmt.min_raw, fmt.max_raw + 1)
    x = np.array([[a, b] for a in words for b in words], dtype=np.int64)[::11]
    check_against_golden(c, x, seed=18)


def assert_latency_and_ii(core):
    x = np.array([[0, 0], [5, -7], [20, 3], [-9, 1]], dtype=np.int64)
    got = run_stream(core, x, idle=0.0, stall=0.0)
    assert got["output_cycle"][0] - got["accept_cycle"][0] == core.latency
    gaps = np.diff(got["output_cycle"])
    assert set(gaps.tolist()) == {core.ii}


@pytest.mark.parametrize("config", ["paper-q8-wavg", "paper-q8", "paper-q"])
def test_latency_and_ii_as_documented(config):
    """docs/hardware.md: paper-q8-wavg 26 / 1, paper-q8 49 / 16, paper-q 99 / 64."""
    core = make_core(paper_constants(config))
    assert (core.latency, core.ii) == {
        "paper-q8-wavg": (26, 1),
        "paper-q8": (49, 16),
        "paper-q": (99, 64),
    }[config]
    assert_latency_and_ii(core)


def test_centroid_paper_q_with_8_lanes(tmp_path):
    """paper-q with lanes = 8 (the faster variant of docs/hardware.md): exact, latency
    71 and II 32 as measured."""
    from pathlib import Path

    text = Path("golden/configs/paper-q.toml").read_text()
    assert "\nlanes = 4" in text
    cfg = tmp_path / "paper-q-lanes8.toml"
    cfg.write_text(text.replace("\nlanes = 4", "\nlanes = 8"))
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(str(cfg), spec))
    core, _ = check_against_golden(c, interesting_inputs(c, 40, seed=16), seed=17)
    assert (core.latency, core.ii) == (71, 32)
    assert_latency_and_ii(make_core(c))


def test_centroid_dense_front_end(monkeypatch):
    """The centroid core's folded dense front end (every rule, several per clock; used
    when the sparse windows do not apply) forced on paper-q8: exact, and it does not
    lower the throughput (its steps fit in the engine's initiation interval)."""
    import octofuzz.hw.plans

    monkeypatch.setattr(octofuzz.hw.plans, "sparse_windows", lambda c: None)
    c = paper_constants("paper-q8")
    core, _ = check_against_golden(c, interesting_inputs(c, 120, seed=14), seed=15)
    summary = core.plan.summary()
    assert summary["front_end"] == "dense"
    assert summary["slots"] > 1 and summary["steps"] * summary["slots"] >= c.n_rules
    assert core.ii == core.plan.engine_ii == 16
    assert_latency_and_ii(make_core(c))


def test_widths_follow_the_config(tmp_path):
    """Changing the config's widths changes the RTL ports without code changes."""
    narrow = constants_for(*write_tiny(tmp_path / "n", arch="wavg", input_fmt="sQ3.2"))
    wide = constants_for(*write_tiny(tmp_path / "w", arch="wavg", input_fmt="sQ3.5"))
    payloads = [
        stream_signature(c).members["i"].signature.members["payload"] for c in (narrow, wide)
    ]
    assert [p.shape["a"].shape.width for p in payloads] == [6, 9]
    check_against_golden(wide, interesting_inputs(wide, 200, seed=10), seed=11)


def test_wavg_reset_mid_stream_drains():
    """A synchronous reset in the middle of a stream: nothing stale comes out after it,
    and the next input after the reset comes out right."""
    c = paper_constants("paper-q8-wavg")
    core = make_core(c)
    want = FixedModel(c).infer_raw(np.array([[33, -50]])).outputs_raw[0].tolist()
    log = {}

    async def bench(ctx):
        ctx.set(core.o.ready, 1)
        for k in range(10):  # ten inferences in flight
            ctx.set(core.i.valid, 1)
            ctx.set(core.i.payload.dtheta, k)
            ctx.set(core.i.payload.dphi, -k)
            await ctx.tick()
        ctx.set(core.i.valid, 0)
        ctx.set(domain.rst, 1)
        await ctx.tick()
        ctx.set(domain.rst, 0)
        valids = []
        for _ in range(core.latency + 5):
            await ctx.tick()
            valids.append(ctx.get(core.o.valid))
        log["stale"] = any(valids)
        ctx.set(core.i.valid, 1)
        ctx.set(core.i.payload.dtheta, 33)
        ctx.set(core.i.payload.dphi, -50)
        await ctx.tick()
        ctx.set(core.i.valid, 0)
        for _ in range(core.latency + 2):
            if ctx.get(core.o.valid):
                log["out"] = [ctx.get(core.o.payload[n]) for n in c.output_names]
                break
            await ctx.tick()

    top = Module()
    top.domains.sync = domain = ClockDomain("sync")
    top.submodules.core = core
    sim = Simulator(top)
    sim.add_clock(1e-8, domain="sync")
    sim.add_testbench(bench)
    sim.run()
    assert log["stale"] is False
    assert log["out"] == want


@pytest.mark.parametrize("config", ["paper-q8-wavg", "paper-q8"])
def test_output_clamp_when_constants_exceed_the_range(config):
    """The clamp of W9/C12 is left out only when it cannot act; with a planted narrower
    output range (constants outside it) the RTL clamps exactly like the golden model."""
    import dataclasses

    from octofuzz.hw.fuzzy_common import clamp_needed

    c = paper_constants(config)
    n = len(c.output_names)
    c = dataclasses.replace(c, output_lo_raw=(-2500,) * n, output_hi_raw=(3000,) * n)
    assert all(clamp_needed(c, o) for o in range(n))
    x = interesting_inputs(c, 150 if config.endswith("wavg") else 60, seed=12)
    want = FixedModel(c).infer_raw(x)
    assert (want.outputs_raw == 3000).any() and (want.outputs_raw == -2500).any()
    check_against_golden(c, x, seed=13)
