# SPDX-License-Identifier: MIT
"""RTL == golden on the rule front end beyond plain min-AND (issue 17): prod AND (both
architectures), and specs with OR + NOT + weights (probor with prod AND on wavg, max with
min AND on centroid, probor with prod AND on centroid; each builds once), exhaustively over
the 8-bit input space, 0 mismatches; a planted one-LSB constant of the feature under test
(a membership word of a prod rule, a rule weight) must be reported."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel
from octofuzz.sim.fuzzy_cosim import harness_check, prepare_fuzzy_dut
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks
from tests.rule_ops_fixtures import PROD_SPEC, ops_constants, ops_spec

pytestmark = pytest.mark.sim


def _case(arch: str, and_method: str, or_method: str, prod_only: bool):
    if prod_only:
        spec = ops_spec(and_method, text=PROD_SPEC)
    else:
        spec = ops_spec(and_method, or_method)
    return ops_constants(spec, arch, g=6)


def _planted(c, prod_only: bool):
    """One LSB on the constant the feature reads: a weight (rule 2, 0.6 -> 154 + 1), or
    (prod AND) one membership word of input a, the first one (in address order, strictly
    between 0 and 1.0) whose change moves a golden output for some b."""
    if not prod_only:
        weights = c.weight_raw.copy()
        weights[1] += 1
        return dataclasses.replace(c, weight_raw=weights)
    good = FixedModel(c)
    b_words = np.arange(-128, 128, dtype=np.int64)
    for address in range(256):
        a_word = address - 256 if address >= 128 else address
        x = np.column_stack([np.full(256, a_word), b_words])
        for s in range(c.membership_rom[0].shape[1]):
            if not 0 < c.membership_rom[0][address, s] < c.one_membership:
                continue
            roms = [np.array(r, copy=True) for r in c.membership_rom]
            roms[0][address, s] += 1
            bad = dataclasses.replace(c, membership_rom=tuple(roms))
            if (FixedModel(bad).infer_raw(x).outputs_raw != good.infer_raw(x).outputs_raw).any():
                return bad
    raise AssertionError("no membership word moves an output")


@pytest.mark.parametrize(
    ("arch", "and_method", "or_method", "prod_only"),
    [
        # wavg prod AND + probor + NOT + weights and centroid min AND + max + NOT + weights
        # passed here in the first pass and are covered by the operator matrix
        # (wavg-prod-mixed, c-min-*-not / -weights in tests/test_fuzzy_matrix.py); this one
        # stays for its planted rule weight (the matrix plants output constants)
        # both connectives through the shared product (prod AND / probor), then the weight:
        # the folded front end's longest combination (4 stages)
        pytest.param("centroid", "prod", "probor", False, marks=pytest.mark.xdist_group("opp-c")),
        # prod AND alone on either architecture passed here and is covered by the operator
        # matrix (wavg-prod-plain, c-prod-*-plain in tests/test_fuzzy_matrix.py)
    ],
)
def test_rule_front_end_whole_8bit_space_and_planted_lsb(arch, and_method, or_method, prod_only):
    c = _case(arch, and_method, or_method, prod_only)
    assert [f.width for f in c.input_formats] == [8, 8]
    assert c.plain_rules == prod_only and c.and_method == and_method
    dut = prepare_fuzzy_dut(c)
    x = np.concatenate(list(exhaustive_chunks(c.input_formats)))
    report = harness_check(dut, [x], idle_pct=10, backpressure_pct=20, seed=9)
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    bad = _planted(c, prod_only)
    good_out = FixedModel(c).infer_raw(x).outputs_raw
    assert (FixedModel(bad).infer_raw(x).outputs_raw != good_out).any()
    report = harness_check(dut, [x], model=FixedModel(bad))
    assert report.mismatches > 0
    first = report.first[0]
    assert first.actual is not None and first.actual != first.expected


TIPPER_Q8 = """\
[fixed]
name = "tipper-q8"
architecture = "centroid"

[formats]
input = "uQ4.4"
membership = "uQ1.8"
strength = "uQ1.8"
output = "uQ5.3"

[accumulators]
numerator_bits = 32
denominator_bits = 16

[centroid]
samples = 64
lanes = 4
"""


@pytest.mark.xdist_group("cosim-tipper")
def test_matlab_tipper_fis_with_its_or_rule_goes_to_rtl_and_cosim(tmp_path):
    """MATLAB's own tipper.fis (rule 1: service poor OR food rancid, or = max) as a user
    would run it: `octofuzz rtl` (pyslang + verilator -Wall clean; its unsigned inputs
    start at 0) and `octofuzz cosim --exhaustive`, 0 mismatches."""
    import subprocess
    import sys
    from pathlib import Path

    fis = Path(__file__).resolve().parent / "data" / "fis" / "tipper.fis"
    cfg = tmp_path / "tipper-q8.toml"
    cfg.write_text(TIPPER_Q8)

    def octofuzz(*args):
        return subprocess.run(
            [sys.executable, "-m", "octofuzz", *args], capture_output=True, text=True, timeout=900
        )

    out = octofuzz("rtl", "--spec", str(fis), "--fixed", str(cfg), "--out", str(tmp_path / "rtl"))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "pyslang and verilator -Wall: clean" in out.stdout
    ledger = str(tmp_path / "ledger.jsonl")
    out = octofuzz(
        "cosim", "--spec", str(fis), "--fixed", str(cfg), "--exhaustive", "--ledger", ledger
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "compared     65536 vectors" in out.stdout and "mismatches   0" in out.stdout
