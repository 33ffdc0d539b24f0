# SPDX-License-Identifier: MIT
"""Self-test wrapper (octofuzz.hw.selftest) in the Amaranth simulator: pass, planted mismatches at
indices chosen here, restart, the fuzzy cores' flat ports, and refusals."""

from __future__ import annotations

import shutil

import pytest
from amaranth.sim import Simulator

from octofuzz.golden.errors import InputDataError
from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.vectors import VectorParams, generate, write_vector_set
from octofuzz.hw.build import core_signature, make_core
from octofuzz.hw.hopfield import build_hopfield_core
from octofuzz.hw.selftest import NO_FAIL, SelfTest, check_fit, load_vectors, selftest_register_map


@pytest.fixture(scope="module")
def hopfield_set(tmp_path_factory):
    out = tmp_path_factory.mktemp("hset")
    write_vector_set(generate(VectorParams("hopfield", "hopfield-paper", "", "exhaustive")), out)
    return out


def _flip(path, index: int, bit: int) -> None:
    lines = path.read_text().split("\n")
    word = lines[index + 1]  # one header line
    lines[index + 1] = format(int(word, 16) ^ (1 << bit), f"0{len(word)}x")
    path.write_text("\n".join(lines))


def _run(dut, *, restart_after_done: bool = False, limit: int = 20000) -> dict:
    sim = Simulator(dut)
    sim.add_clock(1e-8)
    seen: dict = {}

    async def bench(ctx):
        for _cycle in range(limit):
            await ctx.tick()
            if ctx.get(dut.done):
                break
        else:
            raise AssertionError("self-test never finished")
        if restart_after_done:
            ctx.set(dut.start, 1)
            await ctx.tick()
            ctx.set(dut.start, 0)
            seen["busy_after_start"] = ctx.get(dut.busy)
            seen["done_after_start"] = ctx.get(dut.done)
            for _ in range(limit):
                await ctx.tick()
                if ctx.get(dut.done):
                    break
        for name in ("done", "passed", "mismatches", "first_fail", "cycles"):
            seen[name] = ctx.get(getattr(dut, name))

    sim.add_testbench(bench)
    sim.run()
    return seen


def _hopfield_dut(vector_dir, **kw):
    core = build_hopfield_core(load_hopfield_spec("hopfield-paper"))
    return SelfTest(core=core, vectors=load_vectors(vector_dir, **kw))


def test_good_set_passes(hopfield_set):
    seen = _run(_hopfield_dut(hopfield_set))
    assert seen["done"] == 1 and seen["passed"] == 1
    assert seen["mismatches"] == 0 and seen["first_fail"] == NO_FAIL
    assert seen["cycles"] >= 54 * 3  # a sync recall takes at least 3 clocks per vector


def test_two_corrupted_words_count_two_and_name_the_first(hopfield_set, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(hopfield_set, bad)
    _flip(bad / "expected.mem", 41, bit=10)  # converged flag of vector 41
    _flip(bad / "expected.mem", 13, bit=0)  # state bit 0 of vector 13
    seen = _run(_hopfield_dut(bad, check_hashes=False))
    assert seen["done"] == 1 and seen["passed"] == 0
    assert seen["mismatches"] == 2 and seen["first_fail"] == 13


def test_start_reruns_and_clears_done(hopfield_set, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(hopfield_set, bad)
    _flip(bad / "expected.mem", 53, bit=2)  # the last vector
    seen = _run(_hopfield_dut(bad, check_hashes=False), restart_after_done=True)
    assert seen["busy_after_start"] == 1 and seen["done_after_start"] == 0
    assert seen["mismatches"] == 1 and seen["first_fail"] == 53  # not 2: counters restart


def test_start_while_busy_is_ignored(hopfield_set):
    dut = _hopfield_dut(hopfield_set)
    sim = Simulator(dut)
    sim.add_clock(1e-8)
    seen = {}

    async def bench(ctx):
        for _ in range(40):
            await ctx.tick()
        seen["before"] = ctx.get(dut.cycles)
        ctx.set(dut.start, 1)
        await ctx.tick()
        ctx.set(dut.start, 0)
        await ctx.tick()
        seen["after"] = ctx.get(dut.cycles)
        while not ctx.get(dut.done):
            await ctx.tick()
        seen["total"] = ctx.get(dut.cycles)

    sim.add_testbench(bench)
    sim.run()
    assert seen["before"] > 30 and seen["after"] == seen["before"] + 2  # counting on, no reset
    assert seen["total"] == _run(_hopfield_dut(hopfield_set))["cycles"]  # same run length


@pytest.mark.slow
def test_fuzzy_wavg_core_flat_ports(tmp_path):
    spec = load_spec("paper")
    config = load_fixed_config("paper-q8-wavg", spec)
    out = tmp_path / "fz"
    write_vector_set(
        generate(VectorParams("fuzzy", "paper", "paper-q8-wavg", "random", 40, 2)), out
    )
    core = make_core(build_constants(spec, config))
    seen = _run(SelfTest(core=core, vectors=load_vectors(out)))
    assert seen["passed"] == 1 and seen["mismatches"] == 0
    # a pipelined core takes one vector a clock: 40 vectors + its latency, plus priming
    assert seen["cycles"] <= 40 + core.latency + 4
    _flip(out / "expected.mem", 17, bit=0)
    core = make_core(build_constants(spec, config))
    seen = _run(SelfTest(core=core, vectors=load_vectors(out, check_hashes=False)))
    assert seen["mismatches"] == 1 and seen["first_fail"] == 17


@pytest.mark.slow
def test_fuzzy_centroid_core_one_vector_per_initiation_interval(tmp_path):
    spec = load_spec("paper")
    config = load_fixed_config("paper-q", spec)
    out = tmp_path / "fc"
    write_vector_set(generate(VectorParams("fuzzy", "paper", "paper-q", "random", 16, 4)), out)
    core = make_core(build_constants(spec, config))
    seen = _run(SelfTest(core=core, vectors=load_vectors(out)))
    assert seen["passed"] == 1
    assert 16 * core.ii <= seen["cycles"] <= 16 * core.ii + core.latency + 4


def test_corrupted_file_is_refused_unless_told(hopfield_set, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(hopfield_set, bad)
    _flip(bad / "expected.mem", 3, bit=1)
    with pytest.raises(InputDataError) as info:
        load_vectors(bad)
    assert str(info.value).startswith(f"{bad}/expected.mem: sha256 ")
    assert f"{bad}/manifest.json records" in str(info.value)


def test_vectors_of_another_network_do_not_fit(tmp_path):
    out = tmp_path / "n8"
    write_vector_set(generate(VectorParams("hopfield", "hopfield-n8", "", "random", 10, 1)), out)
    vectors = load_vectors(out)
    with pytest.raises(
        ValueError, match="core input field 'vector' is 6 bits, the vectors have 16"
    ):
        check_fit(
            core_signature(load_hopfield_spec("hopfield-paper")),
            vectors.input_layout,
            vectors.expected_layout,
        )


def test_register_map_offsets_and_constants(hopfield_set):
    rmap = selftest_register_map(load_vectors(hopfield_set), core="octofuzz_selftest_x")
    offsets = {r.name: r.offset for r in rmap.registers}
    assert offsets == {
        "MAGIC": 0x00,
        "VECTORS_ID": 0x04,
        "COUNT": 0x08,
        "CTRL": 0x0C,
        "STATUS": 0x10,
        "MISMATCHES": 0x14,
        "FIRST_FAIL": 0x18,
        "CYCLES": 0x1C,
        "SCRATCH": 0x20,
        "VERSION": 0x24,
    }
    access = {r.name: r.access for r in rmap.registers}
    assert access["CTRL"] == "rw/w1s" and access["STATUS"] == "ro/w1c"
    assert access["SCRATCH"] == "rw" and access["CYCLES"] == "ro"
    assert rmap.by_name("COUNT").value == 54
    assert rmap.by_name("MAGIC").value == int.from_bytes(b"OFST", "big")


@pytest.mark.sim
def test_emitted_selftest_rtl_is_lint_clean(hopfield_set, tmp_path):
    from octofuzz.hw.checks import pyslang_compile, verilator_lint
    from octofuzz.hw.selftest import selftest_for_set

    paths = selftest_for_set(hopfield_set, tmp_path)
    assert paths["waivers"].name == "octofuzz_selftest_hopfield_paper_regs.vlt"
    problems = pyslang_compile([paths["inner"], paths["top"]])
    assert not [p for p in problems if "error" in p]
    verilator_lint(
        paths["top"], extra_files=[paths["waivers"], paths["inner"]], language="1364-2005"
    )  # raises
    assert paths["top"].suffix == ".v"
    header = paths["header"].read_text()
    assert "#define OFZ_ST_OCTOFUZZ_SELFTEST_HOPFIELD_PAPER_FIRST_FAIL_OFFSET 0x018u" in header
    assert "led_pass" in paths["top"].read_text()
