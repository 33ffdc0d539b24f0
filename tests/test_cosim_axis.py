# SPDX-License-Identifier: MIT
"""The AXI4-Stream tops (thin top + emitted stream block, as ``make rtl`` writes them) driven
by cocotbext-axi AxiStreamSource / AxiStreamSink: every output and flag equal to golden/ at
full rate and under random pauses on both sides, tlast kept, the full-rate trace (N beats in,
N results out in (N - 1) * II + latency + 1 clocks), no combinational ready path.
One simulator build per top; every bench of sim/tb_axis_fuzzy.py runs in it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.axis_cosim import run_axis_cosim
from octofuzz.sim.fuzzy_verify import directed_raw

pytestmark = pytest.mark.sim

ROOT = Path(__file__).resolve().parents[1]
BENCHES = ["full_rate_trace", "random_pauses_both_sides", "tready_toggling_inside_a_clock"]


def vectors(config: Path, count: int, seed: int) -> np.ndarray:
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(config, spec))
    d = directed_raw(spec, c)
    lo = [f.min_raw for f in c.input_formats]
    hi = [f.max_raw for f in c.input_formats]
    corners = [[hi[0], lo[1]], [lo[0], hi[1]], [0, 0]]  # saturation on both inputs, zero
    rng = np.random.default_rng(seed)
    return np.concatenate([d[:1], corners, d[rng.choice(len(d), count - 4)]])


@pytest.mark.parametrize(
    ("config", "count", "ii", "latency"),
    [
        # one result per clock: 200 beats, 200 results in 199 + 30 + 1 clocks
        pytest.param("paper-q-wavg", 200, 1, 30, marks=pytest.mark.xdist_group("cosim-axis-w")),
        # one result per II = 64 clocks, latency 99 + 2 (the two skid buffers)
        pytest.param("paper-q", 24, 64, 101, marks=pytest.mark.xdist_group("cosim-axis-c")),
    ],
)
def test_axis_top(tmp_path, config, count, ii, latency):
    cfg = ROOT / "golden" / "configs" / f"{config}.toml"
    x = vectors(cfg, count, seed=21)
    results, trace = run_axis_cosim("paper", cfg, x, work_dir=tmp_path)
    assert sorted(c.name for c in results.cases) == BENCHES
    assert trace["n"] == count and trace["mismatches"] == 0
    assert trace["output_gaps"] == [ii]
    if ii == 1:
        assert trace["input_gaps"] == [1]
    assert trace["first_result_after_clocks"] == latency
    assert trace["clocks_first_input_to_last_result"] == (count - 1) * ii + latency + 1
