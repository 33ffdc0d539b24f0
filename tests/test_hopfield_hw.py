# SPDX-License-Identifier: MIT
"""Hopfield core in the Amaranth simulator: documented schedule, stream rules, lint.

The bit-exact comparison over every input runs in Verilator (test_hopfield_cosim.py);
here the cycle-level schedule of docs/hopfield.md is checked, plus the paper network
against the golden model (fast, no Verilator build).
"""

import numpy as np
import pytest
from amaranth.sim import Simulator

from octofuzz.golden.hopfield import all_ternary_vectors, encode_ternary, recall_batch_raw
from octofuzz.golden.hopfield_spec import load_hopfield_spec, parse_hopfield_spec
from octofuzz.hw.emit import emit_sv, sv_text
from octofuzz.hw.hopfield import build_hopfield_core, core_layouts
from octofuzz.hw.plans import HopfieldPlan

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def paper():
    return load_hopfield_spec("hopfield-paper")


def simulate(core, words, *, ready_pattern=None):
    """Send (vector_packed, mode) words one at a time; return per word
    (accept_cycle, valid_cycle, handshake_cycle, payload fields) and a log of i.ready."""
    out = []
    ready_log = []

    async def bench(ctx):
        cycle = 0
        for vector, mode in words:
            ctx.set(core.i.payload, {"vector": vector, "mode": mode})
            ctx.set(core.i.valid, 1)
            while True:
                ready = ctx.get(core.i.ready)
                await ctx.tick()
                cycle += 1
                if ready:
                    break
            accept = cycle
            ctx.set(core.i.valid, 0)
            valid_at = None
            while True:
                valid = ctx.get(core.o.valid)
                ready_log.append(ctx.get(core.i.ready))
                o_ready = 1 if ready_pattern is None else ready_pattern(cycle)
                ctx.set(core.o.ready, o_ready)
                if valid and valid_at is None:
                    valid_at = cycle
                    payload = ctx.get(core.o.payload)
                    fields = {
                        name: int(getattr(payload, name))
                        for name in (
                            "state",
                            "iterations",
                            "converged",
                            "repaint",
                            "white",
                            "input_invalid",
                        )
                    }
                if valid:
                    # payload must hold while waiting for o.ready
                    assert int(ctx.get(core.o.payload).state) == fields["state"]
                await ctx.tick()
                cycle += 1
                if valid and o_ready:
                    break
            ctx.set(core.o.ready, 0)
            out.append((accept, valid_at, cycle, fields))

    sim = Simulator(core)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    return out, ready_log


def test_weights_and_ports_come_from_the_spec(paper):
    core = build_hopfield_core(paper)
    assert core.weights.tolist() == [[0, -2, 2], [-2, 0, -2], [2, -2, 0]]
    assert core.default_name == "hopfield_paper"
    assert core.input_layout.size == 2 * 3 + 1
    # state 6 + iterations 4 (cap 8) + converged 1 + repaint 3 + white 3 + input_invalid 1
    assert core.output_layout.size == 18
    assert "module hopfield_paper" in sv_text(core, name=core.default_name)


@pytest.mark.parametrize("name", ["hopfield-paper", "hopfield-n8", "hopfield-n16"])
def test_vector_file_layouts_match_the_core(name):
    # golden/vectors writes board vectors for this core without importing hw/: its field
    # list must be the core's payload layout, field by field, LSB first.
    from octofuzz.golden.vectors.layout import hopfield_layouts

    spec = load_hopfield_spec(name)
    pairs = zip(core_layouts(spec), hopfield_layouts(spec), strict=True)
    for struct, words in pairs:
        ours = sorted((f.offset, key, f.width) for key, f in struct)
        assert [(key, width) for _, key, width in ours] == [(f.name, f.width) for f in words.fields]


@pytest.mark.parametrize(
    ("vector", "mode", "iterations", "run_clocks"),
    [
        ((1, -1, 1), 0, 1, 1),  # memory, sync: 1 iteration = 1 clock
        ((0, -1, 1), 0, 2, 2),  # partial, sync: 2 iterations
        ((1, -1, 1), 1, 1, 3),  # memory, async: 1 sweep = N = 3 clocks
        ((0, -1, 1), 1, 2, 6),  # partial, async: 2 sweeps
        ((-1, -1, 0), 0, 8, 8),  # oscillating, sync: capped at max_iterations
    ],
)
def test_schedule_one_iteration_or_one_neuron_per_clock(
    paper, vector, mode, iterations, run_clocks
):
    core = build_hopfield_core(paper)
    packed = int(encode_ternary(np.array([vector]))[0])
    ((accept, valid_at, handshake, fields),), ready_log = simulate(core, [(packed, mode)])
    assert fields["iterations"] == iterations
    assert valid_at - accept == run_clocks  # o.valid rises run_clocks after the accept edge
    plan = HopfieldPlan(paper)  # the plan agrees with the netlist's clocks
    assert plan.latency(iterations, "async" if mode else "sync") == run_clocks
    assert handshake - valid_at == 1  # o.ready high: taken on the next edge
    assert not any(ready_log)  # i.ready stays low until the output is taken


def test_output_holds_under_backpressure(paper):
    core = build_hopfield_core(paper)
    packed = int(encode_ternary(np.array([[1, 0, 1]]))[0])
    # o.ready low for cycles < 12
    ((accept, valid_at, handshake, fields),), _ = simulate(
        core, [(packed, 0)], ready_pattern=lambda c: int(c >= 12)
    )
    assert handshake == 13 and valid_at == accept + 2
    assert fields["repaint"] == 0b010 and fields["white"] == 0  # block 1 -> black


EDGE_SPECS = {
    # cap of 1 (1-bit iteration counter), 2 neurons (1-bit neuron index)
    "cap1": {"neurons": 2, "memories": [[1, -1]], "max_iterations": 1},
    # odd sizes: 5 neurons, cap 3 (many inputs hit the cap in sync mode)
    "n5": {"neurons": 5, "memories": [[1, -1, 1, 1, -1], [1, 1, 1, -1, -1]], "max_iterations": 3},
}


@pytest.mark.parametrize("mode", [0, 1])
@pytest.mark.parametrize("name", ["hopfield-paper", "cap1", "n5"])
def test_every_input_matches_golden(name, mode):
    if name in EDGE_SPECS:
        spec = parse_hopfield_spec({"hopfield": {"name": name, **EDGE_SPECS[name]}})
    else:
        spec = load_hopfield_spec(name)
    core = build_hopfield_core(spec)
    x = all_ternary_vectors(spec.neurons)
    packed = encode_ternary(x)
    results, _ = simulate(core, [(int(p), mode) for p in packed])
    batch = recall_batch_raw(spec, x, mode=("sync", "async")[mode])
    state = encode_ternary(batch.state_raw)
    for r, (_, _, _, fields) in enumerate(results):
        assert fields["state"] == state[r]
        assert fields["iterations"] == batch.iterations[r]
        assert fields["converged"] == batch.converged[r]
        assert fields["repaint"] == sum(int(b) << i for i, b in enumerate(batch.repaint_mask[r]))
        assert fields["white"] == sum(int(b) << i for i, b in enumerate(batch.white_mask[r]))
        assert fields["input_invalid"] == 0
    if name == "n5" and mode == 0:
        assert not batch.converged.all()  # the cap is exercised


@pytest.mark.parametrize("name", ["hopfield-paper", "hopfield-n16"])
def test_emitted_sv_is_lint_clean(tmp_path, name):
    from octofuzz.hw import checks

    core = build_hopfield_core(load_hopfield_spec(name))
    sv = emit_sv(core, name=core.default_name, out_dir=tmp_path)
    checks.write_waivers(sv)
    checks.verilator_lint(sv)
    checks.pyslang_compile([sv])
    text = sv.read_text()
    for port in ("i__payload", "i__valid", "i__ready", "o__payload", "o__valid", "o__ready"):
        assert port in text
