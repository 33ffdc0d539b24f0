# SPDX-License-Identifier: MIT
"""Bit-exact loop: the fixed-point loop and the RTL-in-the-loop (Verilator) give identical
controller words at every step, same seed, with sensor noise on (one build, 1 s of flight)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from octofuzz.flight.closed_loop import ClosedLoopConfig, run_closed_loop
from octofuzz.flight.controllers import FuzzyFixedController
from octofuzz.flight.rtl import run_rtl_loop
from octofuzz.golden.spec_loader import load_spec

pytestmark = pytest.mark.sim

SPEC, FIXED = "paper-rate", "paper-q-wavg"


@pytest.mark.xdist_group("cosim-closed-loop")
def test_fixed_loop_equals_rtl_loop_bit_for_bit(tmp_path):
    cfg = dataclasses.replace(
        ClosedLoopConfig(), t_end_s=1.0, angle_noise_deg=0.05, rate_noise_deg_s=0.2
    )
    seed = 11
    ctrl = FuzzyFixedController(
        load_spec(SPEC), FIXED, rate_gain_s=cfg.rate_gain_s, input_gain=cfg.input_gain
    )
    fixed = run_closed_loop(ctrl, cfg, "step", seed=seed)
    rtl = run_rtl_loop(
        spec_name=SPEC,
        fixed_config=FIXED,
        disturbance="step",
        cfg=cfg,
        seed=seed,
        work_dir=tmp_path,
    )
    a = fixed.controller_log["raw_rows"]
    b = rtl.controller_log["raw_rows"]
    assert fixed.controller_log["raw_columns"] == rtl.controller_log["raw_columns"]
    assert a.shape == b.shape == (200, 1 + 2 + 8 + 2 + 1)
    mismatch = np.flatnonzero(np.any(a != b, axis=1))
    first = mismatch[0] if mismatch.size else 0
    assert mismatch.size == 0, f"steps {mismatch[:5]} differ: {a[first]} vs {b[first]}"
    # the run is not trivial: the words change from step to step, noise included
    assert len({tuple(r) for r in a[:, 3:11].astype(np.int64)}) > 50
    np.testing.assert_array_equal(fixed.theta_deg, rtl.theta_deg)
    np.testing.assert_array_equal(fixed.drpm, rtl.drpm)
