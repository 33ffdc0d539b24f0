# SPDX-License-Identifier: MIT
"""RTL (emitted SystemVerilog, Verilator) == golden fixed-point model, bit for bit.

Both architectures. Production configs (paper-q = centroid, paper-q-wavg): the directed
set (Table 4's point, every set parameter +-1 LSB, range ends and beyond, zero, format
extremes) and 10^5 random pairs, under random idle cycles and backpressure. 8-bit configs
(paper-q8, paper-q8-wavg): the whole 65,536-pair input space, and the cocotb stream benches
(idle/backpressure, reset mid-stream, full rate at the documented initiation interval). A
spec with a gap between its sets exercises the no-rule-fired path. A planted one-LSB error
in a golden constant must be reported.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_cosim import (
    cocotb_check,
    harness_check,
    planted_constants,
    prepare_fuzzy_dut,
)
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks, random_raw
from octofuzz.sim.fuzzy_verify import directed_raw

pytestmark = pytest.mark.sim

CONFIGS = Path(__file__).resolve().parents[1] / "golden" / "configs"


def _constants(config: str, spec="paper"):
    spec = load_spec(spec)
    return spec, build_constants(spec, load_fixed_config(CONFIGS / f"{config}.toml", spec))


@pytest.mark.parametrize(
    "config",
    [
        pytest.param("paper-q8", marks=pytest.mark.xdist_group("cosim-q8")),
        pytest.param("paper-q8-wavg", marks=pytest.mark.xdist_group("cosim-q8-wavg")),
    ],
)
def test_whole_8bit_input_space(config):
    _, c = _constants(config)
    assert [f.width for f in c.input_formats] == [8, 8]
    dut = prepare_fuzzy_dut(c)
    report = harness_check(
        dut, exhaustive_chunks(c.input_formats), idle_pct=20, backpressure_pct=30, seed=3
    )
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)


@pytest.mark.parametrize(
    "config",
    [
        pytest.param("paper-q", marks=pytest.mark.xdist_group("cosim-q")),
        pytest.param("paper-q-wavg", marks=pytest.mark.xdist_group("cosim-q-wavg")),
    ],
)
def test_directed_and_random_at_production_width(config):
    spec, c = _constants(config)
    directed = directed_raw(spec, c)
    # Table 4's point (-3.2, 1.7 deg) in sQ5.6, rounded half-up by hand: -204.8 -> -205,
    # 108.8 -> 109; range ends +-30 deg = +-1920 and one LSB beyond; format extremes.
    assert [str(f) for f in c.input_formats] == ["sQ5.6", "sQ5.6"]
    assert directed[0].tolist() == [-205, 109]
    words = set(directed[:, 0].tolist())
    assert {0, 1920, 1921, -1920, -1921, 2047, -2048, -1600, -1280, 320} <= words
    x = np.concatenate([directed, random_raw(c.input_formats, 100_000, seed=11)])
    sat = FixedModel(c).infer_raw(x).input_saturated
    assert sat.any() and not sat.all()  # the saturation flags are exercised both ways
    dut = prepare_fuzzy_dut(c)
    chunks = [x[k : k + 32768] for k in range(0, len(x), 32768)]
    report = harness_check(dut, chunks, idle_pct=10, backpressure_pct=20, seed=5)
    assert report.count == len(x)
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)


def _cocotb_vectors(spec, c):
    directed = directed_raw(spec, c)
    pick = np.random.default_rng(7).choice(len(directed), 150, replace=False)
    return np.concatenate([directed[:1], directed[np.sort(pick)]])


@pytest.mark.parametrize(
    "config",
    [
        pytest.param("paper-q8", marks=pytest.mark.xdist_group("cosim-q8")),
        pytest.param("paper-q8-wavg", marks=pytest.mark.xdist_group("cosim-q8-wavg")),
    ],
)
def test_cocotb_stream_benches(config, tmp_path):
    spec, c = _constants(config)
    dut = prepare_fuzzy_dut(c)
    results = cocotb_check(dut, _cocotb_vectors(spec, c), work_dir=tmp_path, seed=2)
    assert sorted(case.name for case in results.cases) == [
        "reset_mid_stream",
        "vectors_at_full_rate",
        "vectors_with_idle_and_backpressure",
    ]


@pytest.mark.parametrize(
    "config",
    [
        pytest.param("paper-q8", marks=pytest.mark.xdist_group("cosim-q8")),
        pytest.param("paper-q8-wavg", marks=pytest.mark.xdist_group("cosim-q8-wavg")),
    ],
)
def test_planted_one_lsb_constant_is_reported(config):
    spec, c = _constants(config)
    bad = planted_constants(c)
    changed = [
        f
        for f in ("centroid_raw", "sample_raw")
        if getattr(c, f, None) is not None
        and any(np.any(a != b) for a, b in zip(getattr(c, f), getattr(bad, f), strict=True))
    ]
    assert len(changed) == 1
    field = changed[0]
    diff = sum(
        int(np.abs(a - b).sum())
        for a, b in zip(getattr(c, field), getattr(bad, field), strict=True)
    )
    assert diff == 1  # exactly one LSB of one constant
    # golden from the wrong constant, RTL (the build the other tests use) from the right one
    dut = prepare_fuzzy_dut(c)
    report = harness_check(dut, [directed_raw(spec, c)], model=FixedModel(bad))
    assert report.mismatches > 0
    first = report.first[0]
    assert first.actual is not None and first.actual != first.expected


GAP_SPEC = """
[fis]
name = "gap"
and = "min"
implication = "min"
aggregation = "max"
defuzz = "centroid"
resolution = 201

[[inputs]]
name = "a"
unit = "deg"
range = [-30, 30]
[inputs.sets]
N = ["triangle", -30, -20, -10]
P = ["triangle", 10, 20, 30]

[[inputs]]
name = "b"
unit = "deg"
range = [-30, 30]
[inputs.sets]
N = ["trapezoid", -30, -30, -20, -10]
P = ["trapezoid", 10, 20, 30, 30]

[[outputs]]
name = "y"
unit = "rpm"
range = [-100, 100]
[outputs.sets]
N = ["triangle", -100, -50, 0]
P = ["triangle", 0, 50, 100]

[rules]
columns = ["a", "b", "y"]
rows = [
  ["N", "N", "N"],
  ["N", "P", "P"],
  ["P", "N", "N"],
  ["P", "P", "P"],
]
"""


@pytest.mark.parametrize(
    "architecture",
    [
        pytest.param("centroid", marks=pytest.mark.xdist_group("cosim-gap-centroid")),
        pytest.param("wavg", marks=pytest.mark.xdist_group("cosim-gap-wavg")),
    ],
)
def test_no_rule_fired_path_on_a_spec_with_gaps(tmp_path, architecture):
    spec_path = tmp_path / "gap.toml"
    spec_path.write_text(GAP_SPEC)
    text = (CONFIGS / f"paper-q8{'-wavg' if architecture == 'wavg' else ''}.toml").read_text()
    cfg_path = tmp_path / "gap-q8.toml"
    cfg_path.write_text(text.replace('name = "paper-q8', 'name = "gap-q8'))
    spec = load_spec(spec_path)
    c = build_constants(spec, load_fixed_config(cfg_path, spec))
    x = np.concatenate(list(exhaustive_chunks(c.input_formats)))
    golden = FixedModel(c).infer_raw(x)
    # |a| < 10 deg fires nothing: 10 deg = 40 LSB in sQ5.2, so at least 79 * 256 pairs
    assert golden.no_rule_fired.sum() >= 79 * 256
    assert (golden.outputs_raw[golden.no_rule_fired] == 0).all()  # midpoint of [-100, 100]
    report = harness_check(prepare_fuzzy_dut(c), [x], idle_pct=10, backpressure_pct=10)
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)


def _octofuzz(*args):
    return subprocess.run(
        [sys.executable, "-m", "octofuzz", *args], capture_output=True, text=True, timeout=600
    )


@pytest.mark.xdist_group("cosim-q8-wavg")
def test_cli_cosim_passes_on_a_small_config():
    cfg = str(CONFIGS / "paper-q8-wavg.toml")
    out = _octofuzz("cosim", "--spec", "paper", "--fixed", cfg, "--count", "2000", "--seed", "4")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "mismatches   0" in out.stdout
    assert "random (2000, seed 4)" in out.stdout


@pytest.mark.xdist_group("cosim-q8-wavg")
def test_cli_cosim_reports_a_planted_bug_and_fails():
    cfg = str(CONFIGS / "paper-q8-wavg.toml")
    out = _octofuzz("cosim", "--spec", "paper", "--fixed", cfg, "--count", "100", "--plant-lsb")
    assert out.returncode == 1, out.stdout + out.stderr
    assert "first 10 mismatches:" in out.stdout
    lines = out.stdout.split("first 10 mismatches:")[1].strip().splitlines()
    listed = [ln for ln in lines if ln.lstrip().startswith("#")]
    assert len(listed) == 10 and all("expected" in ln and "actual" in ln for ln in listed)
    assert "waves" in out.stdout  # the window around the first one (octofuzz.sim.waves)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--count", "0"], "--count: 0: pair count must be in [1, 1000000000]"),
        (["--count", "5", "--exhaustive"], "--count and --exhaustive: give one of them"),
        (["--idle", "99"], "--idle: 99: percentage must be in [0, 95]"),
    ],
)
def test_cli_cosim_user_errors(args, message):
    cfg = str(CONFIGS / "paper-q8-wavg.toml")
    out = _octofuzz("cosim", "--spec", "paper", "--fixed", cfg, *args)
    assert out.returncode == 2
    assert out.stderr.strip().startswith("octofuzz: error: " + message)
    assert "Traceback" not in out.stderr
