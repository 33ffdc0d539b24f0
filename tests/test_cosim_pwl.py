# SPDX-License-Identifier: MIT
"""RTL with the pwl membership unit == golden fixed-point model, bit for bit.

A small spec with triangles, trapezoids, a gaussian and a gbell (2 inputs x 3 sets, 8-bit
inputs): the whole 65,536-pair input space through the wavg core (dense front end,
``build_front_end``) and the centroid core (dense folded front end), and a one-LSB error
planted in a pwl table (the gaussian's) that must be reported. The paper spec at 16-bit
inputs (``paper-q16``: sparse front end, centroid) on the directed set plus random pairs
(``octofuzz cosim --count 100000`` was measured with 0 mismatches, docs/hardware.md; here a
smaller count keeps make test short). The tiny spec's wavg core with pwl covers the sparse
wavg front end (``build_sparse_front_end``).
"""

from __future__ import annotations

import numpy as np
import pytest
from hw_fixtures import write_tiny
from pwl_fixtures import planted_pwl, write_mixed

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_cosim import harness_check, prepare_fuzzy_dut
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks, random_raw
from octofuzz.sim.fuzzy_verify import directed_raw

pytestmark = pytest.mark.sim


def _constants(spec_path, config_path):
    spec = load_spec(str(spec_path))
    return spec, build_constants(spec, load_fixed_config(str(config_path), spec))


@pytest.mark.xdist_group("cosim-pwl-wavg")
def test_pwl_wavg_whole_8bit_space_and_planted_lsb(tmp_path):
    spec, c = _constants(*write_mixed(tmp_path, arch="wavg"))
    assert c.membership_unit == "pwl"
    assert {t.exact for tables in c.membership_pwl for t in tables} == {True, False}
    dut = prepare_fuzzy_dut(c)
    report = harness_check(
        dut, exhaustive_chunks(c.input_formats), idle_pct=20, backpressure_pct=30, seed=3
    )
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    # golden from the planted pwl table, RTL (the same build) from the right one
    bad = planted_pwl(c)
    report = harness_check(dut, exhaustive_chunks(c.input_formats), model=FixedModel(bad))
    assert report.mismatches > 0
    first = report.first[0]
    assert first.actual is not None and first.actual != first.expected


@pytest.mark.xdist_group("cosim-pwl-centroid")
def test_pwl_centroid_whole_8bit_space(tmp_path):
    spec, c = _constants(*write_mixed(tmp_path, arch="centroid"))
    dut = prepare_fuzzy_dut(c)
    report = harness_check(
        dut, exhaustive_chunks(c.input_formats), idle_pct=20, backpressure_pct=30, seed=4
    )
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)


@pytest.mark.xdist_group("cosim-pwl-sparse")
def test_pwl_sparse_wavg_front_end_whole_8bit_space(tmp_path):
    spec_path, config_path = write_tiny(tmp_path, arch="wavg", input_fmt="sQ3.4")
    text = config_path.read_text().replace("[fixed]\n", '[fixed]\nmembership_unit = "pwl"\n')
    config_path.write_text(text)
    spec, c = _constants(spec_path, config_path)
    from octofuzz.hw.plans import WavgPlan

    assert c.membership_unit == "pwl" and WavgPlan(c).sparse is not None
    dut = prepare_fuzzy_dut(c)
    report = harness_check(
        dut, exhaustive_chunks(c.input_formats), idle_pct=10, backpressure_pct=20, seed=5
    )
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)


@pytest.mark.xdist_group("cosim-pwl-q16")
def test_paper_q16_directed_and_random():
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config("paper-q16", spec))
    assert c.membership_unit == "pwl" and [f.width for f in c.input_formats] == [16, 16]
    x = np.concatenate([directed_raw(spec, c), random_raw(c.input_formats, 3000, seed=12)])
    dut = prepare_fuzzy_dut(c)
    report = harness_check(dut, [x], idle_pct=10, backpressure_pct=20, seed=6)
    assert report.count == len(x)
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
