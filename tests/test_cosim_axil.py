# SPDX-License-Identifier: MIT
"""The AXI4-Lite top (SystemVerilog + emitted register block) driven by cocotbext-axi:
MAGIC/ID/INFO, SCRATCH with byte strobes, inference by polling and by interrupt, every
output and flag equal to golden/."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.axil_cosim import read_trace, run_axil_cosim, run_hopfield_axil_cosim
from octofuzz.sim.fuzzy_verify import directed_raw

pytestmark = pytest.mark.sim

ROOT = Path(__file__).resolve().parents[1]


def test_builtin_spec_hash_is_the_file_hash():
    # the ID register hashes the spec's SHA-256: for the built-in spec, that of its file
    spec = load_spec("paper")
    data = (ROOT / "golden" / "specs" / "fuzzy" / "paper.toml").read_bytes()
    assert spec.source_sha256 == hashlib.sha256(data).hexdigest()


BUS_CASES = {
    "narrow_and_unaligned_reads",
    "byte_and_halfword_writes",
    "back_to_back_transactions",
    "reset_in_the_middle_of_transactions",
    "every_run_by_polling",
    "inputs_written_while_busy_wait_for_the_next_start",
    "interrupt_masked_raised_and_cleared",
}


@pytest.mark.parametrize(
    "config",
    [
        pytest.param("paper-q8.toml", marks=pytest.mark.xdist_group("cosim-axil-centroid")),
        pytest.param("paper-q8-wavg.toml", marks=pytest.mark.xdist_group("cosim-axil-wavg")),
    ],
)
def test_axil_top_fuzzy(tmp_path, config):
    from octofuzz.hw.plans import plan_for

    cfg = ROOT / "golden" / "configs" / config
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(cfg, spec))
    d = directed_raw(spec, c)
    rng = np.random.default_rng(3)
    # Table 4's point, both saturating corners, zero, then a spread of directed words
    x = np.concatenate([d[:1], [[127, -128], [-128, 127], [0, 0]], d[rng.choice(len(d), 12)]])
    results = run_axil_cosim("paper", cfg, x, work_dir=tmp_path)
    assert {case.name for case in results.cases} == BUS_CASES | {
        "identification_registers",
        "inference_by_interrupt",
        "inference_by_polling",
    }
    # the edge accepting the START write is edge 0: the START pulse register (edge 0) and
    # the pending register (edge 1) offer the input in cycle 2, the core's o.valid comes
    # `latency` cycles after its input cycle (hw/plans.py), and the edge ending that
    # cycle sets DONE: edge latency + 2
    latency = plan_for(c).latency
    assert read_trace(tmp_path)["start_to_done_clocks"] == latency + 2


@pytest.mark.xdist_group("cosim-axil-hopfield")
def test_axil_top_hopfield(tmp_path):
    from octofuzz.golden.hopfield import all_ternary_vectors, recall_batch_raw
    from octofuzz.golden.hopfield_spec import load_hopfield_spec

    vectors = all_ternary_vectors(3)
    results = run_hopfield_axil_cosim("hopfield-paper", vectors, work_dir=tmp_path)
    assert {case.name for case in results.cases} == BUS_CASES
    # sync mode: the core takes the input at edge 2 and raises o.valid after edge 2 + I
    # (hw/hopfield.py, I = iterations), so DONE is set by edge I + 3
    iterations = int(
        recall_batch_raw(load_hopfield_spec("hopfield-paper"), vectors[:1]).iterations[0]
    )
    assert read_trace(tmp_path)["start_to_done_clocks"] == iterations + 3
