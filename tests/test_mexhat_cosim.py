# SPDX-License-Identifier: MIT
"""Mexican-hat video core RTL (Verilator) == golden integer model on whole frames.

One Verilator build (64x48, the default scales 1.5, 3, 6 px) shared by every test here:
three generated curb images plus one worst-case frame (a 0/255 checkerboard, the largest
responses) back to back with random idle input and output stalls.
"""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.sim import runner
from octofuzz.vision.mexhat_cosim import generated_frames, run_mexhat_cosim

WIDTH, HEIGHT = 64, 48
pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("cosim-mexhat")]


def _frames(count: int) -> np.ndarray:
    frames = generated_frames(count, WIDTH, HEIGHT, seed=5)
    yy, xx = np.mgrid[0:HEIGHT, 0:WIDTH]
    checker = (255 * ((yy // 2 + xx // 2) % 2)).astype(np.uint8)
    return np.concatenate([frames, checker[None]])


def test_whole_generated_frames_match_golden(tmp_path):
    frames = _frames(3)
    report = run_mexhat_cosim(frames, pause=0.2, work_dir=tmp_path)
    assert report["frames"] == 4 and report["pixels"] == 4 * WIDTH * HEIGHT
    assert report["mismatches"] == 0
    assert len({f.tobytes() for f in frames}) == 4  # four different frames


def test_bench_catches_a_core_that_differs_from_golden(tmp_path, monkeypatch):
    # the same RTL (scales 1.5, 3, 6) checked against the model of scales 1.5, 3, 5
    import octofuzz.vision.mexhat_cosim as cosim

    real = cosim.runner.run_cocotb

    def told_other_scales(**kwargs):
        kwargs["extra_env"] = {**kwargs["extra_env"], "OCTOFUZZ_MEXHAT_SIGMAS": "1.5,3,5"}
        return real(**kwargs)

    monkeypatch.setattr(cosim.runner, "run_cocotb", told_other_scales)
    with pytest.raises(runner.CocotbTestFailure, match="mismatches; first: frame 0"):
        run_mexhat_cosim(
            _frames(1)[:1], pause=0.0, testcase="whole_frames_match_golden", work_dir=tmp_path
        )
