# SPDX-License-Identifier: MIT
"""Hopfield core RTL (Verilator) == golden integer model, bit for bit (sim/tb_hopfield.py).

One Verilator build per network; the update mode is a runtime input, so each build
covers both modes. N = 3 and N = 8: all 3^N ternary inputs; N = 16: random inputs.
"""

from __future__ import annotations

import pytest

from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.hw.emit import emit_sv
from octofuzz.hw.hopfield import build_hopfield_core
from octofuzz.sim import runner

pytestmark = pytest.mark.sim

CASES = [
    ("hopfield-paper", "all"),
    ("hopfield-n8", "all"),
    ("hopfield-n16", "random:3000"),
]


@pytest.mark.parametrize(
    ("spec_name", "vectors"),
    [pytest.param(s, v, marks=pytest.mark.xdist_group(f"cosim-{s}")) for s, v in CASES],
)
def test_hopfield_core_matches_golden(tmp_path, spec_name, vectors):
    spec = load_hopfield_spec(spec_name)
    core = build_hopfield_core(spec)
    sv = emit_sv(core, name=core.default_name, out_dir=tmp_path)
    results = runner.run_cocotb(
        name=core.default_name,
        sources=[sv],
        toplevel=core.default_name,
        test_module="octofuzz.sim.tb_hopfield",
        build_args=["--output-split", "0"],
        extra_env={"OCTOFUZZ_HOPFIELD_SPEC": spec_name, "OCTOFUZZ_HOPFIELD_VECTORS": vectors},
    )
    assert {c.name for c in results.cases} == {
        "every_input_both_modes_with_idle_and_backpressure",
        "reset_mid_stream",
        "invalid_codes_read_as_zero_and_flagged",
    }


@pytest.mark.xdist_group("cosim-hopfield-paper")
def test_bench_catches_a_core_that_differs_from_golden(tmp_path):
    # Same build as above (paper network); the bench is told the network is Negnevitsky's
    # (memories (1,1,1) and (-1,-1,-1), same N and cap, so the same word layout): the
    # expected outputs differ and every cocotb test must fail.
    other = tmp_path / "negnevitsky.toml"
    other.write_text(
        '[hopfield]\nname = "negnevitsky"\nneurons = 3\n'
        "memories = [[1, 1, 1], [-1, -1, -1]]\nmax_iterations = 8\n"
    )
    core = build_hopfield_core(load_hopfield_spec("hopfield-paper"))
    sv = emit_sv(core, name=core.default_name, out_dir=tmp_path)
    with pytest.raises(runner.CocotbTestFailure, match="3 of 3 cocotb tests failed"):
        runner.run_cocotb(
            name=core.default_name,
            sources=[sv],
            toplevel=core.default_name,
            test_module="octofuzz.sim.tb_hopfield",
            build_args=["--output-split", "0"],
            extra_env={"OCTOFUZZ_HOPFIELD_SPEC": str(other), "OCTOFUZZ_HOPFIELD_VECTORS": "all"},
        )
