# SPDX-License-Identifier: MIT
"""Cosimulation of the Mexican-hat video core on whole generated images (sim/tb_mexhat.py).

:func:`generated_frames` draws curb photographs with the project's generator
(:func:`octofuzz.vision.dataset.draw_curb_scene`) and converts them to the u8 grey frames the
core takes; :func:`run_mexhat_cosim` emits the core and its AXI4-Stream video top, builds
them once with Verilator (cached by source content) and streams the frames through,
comparing every pixel with the integer model. ``python -m octofuzz.vision.mexhat_cosim`` is the long
run behind ``make cosim-mexhat``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from octofuzz.golden.mexhat_fixed import DEFAULT_SIGMAS_PX, mexhat_constants, to_pixels_raw
from octofuzz.hw.emit import emit_sv, write_text_atomic
from octofuzz.hw.mexhat import MexhatCore, render_axis_video_top
from octofuzz.sim import runner
from octofuzz.vision.dataset import draw_curb_scene
from octofuzz.vision.image_io import to_gray

__all__ = ["generated_frames", "emit_mexhat", "run_mexhat_cosim", "main"]

TOP = "octofuzz_mexhat_axis"
INNER = "octofuzz_mexhat"


def generated_frames(count: int, width: int, height: int, *, seed: int) -> np.ndarray:
    """``count`` generated curb images as u8 grey frames (count, height, width)."""
    frames = [
        to_pixels_raw(to_gray(draw_curb_scene(seed, i, width, height).image)) for i in range(count)
    ]
    return np.stack(frames).astype(np.uint8)


def emit_mexhat(out_dir, *, width: int, height: int, sigmas=DEFAULT_SIGMAS_PX) -> list[Path]:
    """The core (``octofuzz_mexhat.sv``) and its AXI4-Stream video top, into ``out_dir``."""
    core = MexhatCore(constants=mexhat_constants(sigmas), width=width, height=height)
    inner = emit_sv(core, name=INNER, out_dir=out_dir)
    top = write_text_atomic(
        Path(out_dir) / f"{TOP}.sv", render_axis_video_top(core, top=TOP, inner=INNER)
    )
    return [inner, top]


def run_mexhat_cosim(
    frames: np.ndarray,
    *,
    sigmas=DEFAULT_SIGMAS_PX,
    pause: float = 0.2,
    seed: int = 1,
    testcase=None,
    work_dir=None,
) -> dict:
    """Stream ``frames`` (u8, count x height x width) through the RTL; the bench's counts.

    Raises :class:`octofuzz.sim.runner.CocotbTestFailure` on any mismatch.
    """
    frames = np.asarray(frames, dtype=np.uint8)
    _, height, width = frames.shape
    with tempfile.TemporaryDirectory(prefix="octofuzz-mexhat-", dir=work_dir) as tmp:
        tmp = Path(tmp)
        sources = emit_mexhat(tmp, width=width, height=height, sigmas=sigmas)
        np.save(tmp / "frames.npy", frames)
        report = tmp / "report.json"
        runner.run_cocotb(
            name=f"mexhat-{width}x{height}",
            sources=sources,
            toplevel=TOP,
            test_module="octofuzz.sim.tb_mexhat",
            testcase=testcase,
            build_args=["--output-split", "20000"],
            extra_env={
                "OCTOFUZZ_MEXHAT_FRAMES": str(tmp / "frames.npy"),
                "OCTOFUZZ_MEXHAT_SIGMAS": ",".join(f"{s:g}" for s in sigmas),
                "OCTOFUZZ_MEXHAT_PAUSE": str(pause),
                "OCTOFUZZ_MEXHAT_REPORT": str(report),
                "OCTOFUZZ_TB_SEED": str(seed),
            },
        )
        return json.loads(report.read_text()) if report.is_file() else {}


def main(argv=None) -> int:
    """``python -m octofuzz.vision.mexhat_cosim --size 1280x720 --count 3``: the long whole-image
    run."""
    ap = argparse.ArgumentParser(prog="python -m octofuzz.vision.mexhat_cosim", description=__doc__)
    ap.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT (default 1280x720)")
    ap.add_argument("--count", type=int, default=3, help="generated images (default 3)")
    ap.add_argument("--seed", type=int, default=7, help="generator seed (default 7)")
    ap.add_argument("--pause", type=float, default=0.0, help="idle/stall probability (0)")
    args = ap.parse_args(argv)
    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        print(f"octofuzz: error: --size {args.size}: expected WIDTHxHEIGHT", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    frames = generated_frames(args.count, width, height, seed=args.seed)
    try:
        report = run_mexhat_cosim(
            frames, pause=args.pause, seed=args.seed, testcase="whole_frames_match_golden"
        )
    except runner.CocotbTestFailure as exc:
        print(f"mexhat cosim FAILED: {exc}", file=sys.stderr)
        return 1
    report["wall_seconds"] = round(time.monotonic() - t0, 1)
    report["seed"] = args.seed
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
