# SPDX-License-Identifier: MIT
"""Sugeno core (``hw/fuzzy_sugeno.py``) == golden (``golden/fixed/sugeno.py``), bit for bit.

Small specs (tests/sugeno_fixtures.py, 2 inputs x 3 sets, 8-bit inputs): zero order
wtaver, first order wtaver, first order wtsum, first order with an input that has no sets
(it feeds the linear levels only); every one of the 65,536 input pairs under
random idle cycles and backpressure, 0 mismatches; the same run against a golden model with
one constant off by one output LSB must report mismatches. One Verilator build per spec; the
CLI (``octofuzz rtl`` / ``octofuzz cosim``) reuses the first order one.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from sugeno_fixtures import write_sugeno

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_cosim import harness_check, planted_constants, prepare_fuzzy_dut
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks

pytestmark = pytest.mark.sim


def _constants(tmp_path, name):
    spec_path, cfg_path = write_sugeno(tmp_path, name)
    spec = load_spec(str(spec_path))
    return build_constants(spec, load_fixed_config(str(cfg_path), spec))


@pytest.mark.parametrize(
    "name",
    [
        # sug0 (zero order wtaver) passed here and is covered by the operator matrix's
        # Sugeno cores (tests/test_fuzzy_matrix.py); sug1's build is shared with the CLI test
        pytest.param("sug1", marks=pytest.mark.xdist_group("cosim-sug1")),
        pytest.param("sug1sum", marks=pytest.mark.xdist_group("cosim-sug1sum")),
        pytest.param("sug1b", marks=pytest.mark.xdist_group("cosim-sug1b")),
    ],
)
def test_exhaustive_8bit_and_a_planted_lsb_is_caught(tmp_path, name):
    c = _constants(tmp_path, name)
    x = np.concatenate(list(exhaustive_chunks(c.input_formats)))
    dut = prepare_fuzzy_dut(c)
    assert dut.ii == 1
    report = harness_check(dut, [x], idle_pct=10, backpressure_pct=10)
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    planted = FixedModel(planted_constants(c))
    assert not np.array_equal(
        planted.infer_raw(x).outputs_raw, FixedModel(c).infer_raw(x).outputs_raw
    )
    bad = harness_check(dut, [x], model=planted)
    assert bad.mismatches > 0 and bad.first


@pytest.mark.xdist_group("cosim-cart2")
def test_handwritten_fis_through_the_rtl():
    """tests/data/sugeno/cart2.fis (the team's hand-written MATLAB sugeno file, two outputs,
    one with rules that leave it out) with its 8-bit config: every input pair, 0 mismatches;
    a planted LSB is caught."""
    from pathlib import Path

    data = Path(__file__).resolve().parent / "data" / "sugeno"
    spec = load_spec(data / "cart2.fis")
    c = build_constants(spec, load_fixed_config(data / "cart2-q8.toml", spec))
    x = np.concatenate(list(exhaustive_chunks(c.input_formats)))
    dut = prepare_fuzzy_dut(c)
    report = harness_check(dut, [x], idle_pct=10, backpressure_pct=10, seed=3)
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    assert harness_check(dut, [x], model=FixedModel(planted_constants(c))).mismatches > 0


@pytest.mark.xdist_group("cosim-cart2-q12")
def test_handwritten_fis_at_production_width():
    """cart2.fis with 12-bit inputs (cart2-q12: 18-bit coefficients x 12-bit inputs, a 29-bit
    level accumulator, half-even rounding): the spec's critical values and 10^5 random words
    over the whole formats (half of them outside the input ranges), 0 mismatches; a planted
    LSB is caught."""
    from pathlib import Path

    from octofuzz.sim.fuzzy_vectors import random_raw
    from octofuzz.sim.fuzzy_verify import directed_raw

    data = Path(__file__).resolve().parent / "data" / "sugeno"
    spec = load_spec(data / "cart2.fis")
    c = build_constants(spec, load_fixed_config(data / "cart2-q12.toml", spec))
    assert c.linear_bits[0] == 29 and [f.width for f in c.input_formats] == [12, 12]
    x = np.concatenate([directed_raw(spec, c), random_raw(c.input_formats, 100_000, seed=17)])
    dut = prepare_fuzzy_dut(c)
    report = harness_check(dut, [x], idle_pct=10, backpressure_pct=10, seed=5)
    assert report.count == len(x)
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
    assert harness_check(dut, [x], model=FixedModel(planted_constants(c))).mismatches > 0


def _octofuzz(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "octofuzz", *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
    )


@pytest.mark.xdist_group("cosim-sug1")
def test_cli_rtl_and_cosim_on_a_sugeno_spec(tmp_path):
    spec_path, cfg_path = write_sugeno(tmp_path, "sug1")
    out = _octofuzz(
        "rtl", "--spec", str(spec_path), "--fixed", str(cfg_path), "--out", "rtl", cwd=tmp_path
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "(sugeno, latency" in out.stdout and "II 1 clk" in out.stdout
    manifest = json.loads((tmp_path / "rtl" / "manifest.json").read_text())
    assert "sugeno" in json.dumps(manifest)
    out = _octofuzz(
        "cosim", "--spec", str(spec_path), "--fixed", str(cfg_path), "--count", "3000", cwd=tmp_path
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "mismatches   0" in out.stdout and "(sugeno)" in out.stdout
