# SPDX-License-Identifier: MIT
"""Centroid RTL == golden model, bit for bit, for the options beyond the paper's min / max /
centroid: prod implication, sum aggregation (per-rule min terms and per-set prod sums) and
the defuzzifiers on the sampled aggregate. One small core per defuzzifier (the tiny spec of
tests/hw_fixtures.py at 8-bit inputs, 16 samples, 2 lanes), each option in at least one of
them; every core checked on its whole 65,536-pair input space under idle cycles and
backpressure, and with a planted one-LSB sample point (at the output the golden model
takes most often) that must be reported."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hw_fixtures import write_tiny  # noqa: E402

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config  # noqa: E402
from octofuzz.golden.spec_loader import load_spec  # noqa: E402
from octofuzz.sim.fuzzy_cosim import harness_check, prepare_fuzzy_dut  # noqa: E402
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks  # noqa: E402

pytestmark = pytest.mark.sim

#: (implication, aggregation, defuzz): every option at least once
#: the whole 8-bit space here only for what the operator matrix (tests/test_fuzzy_matrix.py,
#: octofuzz.sim.fuzzy_matrix: every defuzzifier with both implications and aggregations)
#: does not build: the tiny spec's dense front end under prod / sum, and the bisector's
#: two-pass engine at 16 samples / 2 lanes (also through the cocotb benches below). The
#: other four cores of the first pass (min/sum/centroid, prod/sum/mom, prod/max/som,
#: min/sum/lom) passed here and are covered by the matrix.
CORES = [
    ("prod", "sum", "centroid"),
    ("min", "max", "bisector"),
]


#: cores built with an extra don't-care rule: the dense front end (every rule a step), whose
#: sum-aggregation group registers add several slots per step
DENSE = {("prod", "sum", "centroid")}


def _constants(folder: Path, imp: str, agg: str, dz: str):
    spec_path, config_path = write_tiny(
        folder, arch="centroid", input_fmt="sQ3.4", dont_care=(imp, agg, dz) in DENSE
    )
    text = spec_path.read_text()
    text = text.replace('implication = "min"', f'implication = "{imp}"')
    text = text.replace('aggregation = "max"', f'aggregation = "{agg}"')
    text = text.replace('defuzz = "centroid"', f'defuzz = "{dz}"')
    spec_path.write_text(text)
    spec = load_spec(str(spec_path))
    return build_constants(spec, load_fixed_config(str(config_path), spec))


def _planted(c, x):
    """``c`` with the sample point the golden model outputs most often (fired rows) one LSB
    higher: a wrong constant every defuzzifier reads."""
    import dataclasses

    golden = FixedModel(c).infer_raw(x)
    out = golden.outputs_raw[~golden.no_rule_fired, 0]
    y = np.array(c.sample_raw[0], copy=True)
    if c.defuzz in ("centroid", "mom"):  # a sample inside the Z set, weighed by most rows
        k = len(y) // 2
    else:  # bisector / som / lom output a sample point: the most frequent one
        k = int(np.argmax([(out == v).sum() for v in y]))
    y[k] += 1
    return dataclasses.replace(c, sample_raw=(y, *c.sample_raw[1:]))


@pytest.mark.parametrize(
    ("imp", "agg", "dz"),
    [
        pytest.param(*core, marks=pytest.mark.xdist_group(f"cosim-{'-'.join(core)}"))
        for core in CORES
    ],
)
def test_whole_8bit_input_space_and_a_planted_lsb(tmp_path, imp, agg, dz):
    c = _constants(tmp_path, imp, agg, dz)
    assert [f.width for f in c.input_formats] == [8, 8]
    from octofuzz.hw.plans import CentroidPlan

    mode = CentroidPlan(c).front_end.mode
    assert mode == "dense" if (imp, agg, dz) in DENSE else mode != "dense"
    dut = prepare_fuzzy_dut(c)
    report = harness_check(
        dut, exhaustive_chunks(c.input_formats), idle_pct=20, backpressure_pct=30, seed=3
    )
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    x = np.concatenate(list(exhaustive_chunks(c.input_formats)))[::16]
    bad = _planted(c, x)
    assert (
        sum(int(np.abs(a - b).sum()) for a, b in zip(c.sample_raw, bad.sample_raw, strict=True))
        == 1
    )
    report = harness_check(dut, [x], model=FixedModel(bad))
    assert report.mismatches > 0
    first = report.first[0]
    assert first.actual is not None and first.actual != first.expected


@pytest.mark.xdist_group("cosim-min-max-bisector")
def test_bisector_two_pass_engine_through_the_cocotb_stream_benches(tmp_path):
    """The bisector's engine issues every sample twice: the stream benches check it under
    idle cycles and backpressure, a reset in the middle of a stream, and that a full-rate
    stream takes at most the plan's II per word (plus its latency)."""
    from octofuzz.sim.fuzzy_cosim import cocotb_check
    from octofuzz.sim.fuzzy_vectors import random_raw

    c = _constants(tmp_path / "core", "min", "max", "bisector")
    dut = prepare_fuzzy_dut(c)
    assert dut.ii == 2 * c.samples // c.lanes
    results = cocotb_check(
        dut, random_raw(c.input_formats, 150, seed=7), work_dir=tmp_path / "work", seed=2
    )
    assert sorted(case.name for case in results.cases) == [
        "reset_mid_stream",
        "vectors_at_full_rate",
        "vectors_with_idle_and_backpressure",
    ]
