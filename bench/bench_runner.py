# SPDX-License-Identifier: MIT
"""The cocotb build cache of :mod:`octofuzz.sim.runner`: a cached re-run beside the build it skips.

``.venv/bin/python -m bench bench_runner``. On the toy stream adder, in a fresh build root:

- ``cold``: first ``run_cocotb`` (cocotb runtime + Verilator model compiled, then run),
- ``rebuild``: another design (``plant_lsb=1``, new build key; the runtime cache is warm),
- ``cached``: the first design again, one test case (no compile; the peer is ``rebuild``),

printing wall seconds of each and ``cached / rebuild`` as a ratio (the time left once the
compile is skipped). The functional check (the executable is not rebuilt) stays in
``tests/test_sim_runner.py``; this used to be a ``< 30 s`` assertion there.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from octofuzz.hw.emit import emit_sv
from octofuzz.sim import runner
from octofuzz.sim.toy_adder import StreamAdder

__all__ = ["main"]


def _timed_run(root: Path, sv: Path, **kwargs) -> float:
    t0 = time.perf_counter()
    runner.run_cocotb(
        name="toy-adder",
        sources=[sv],
        toplevel="toy_adder",
        test_module="octofuzz.sim.tb_toy_adder",
        build_root=root / "sim",
        **kwargs,
    )
    return time.perf_counter() - t0


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        svs = {
            lsb: emit_sv(
                StreamAdder(width=8, plant_lsb=lsb), name="toy_adder", out_dir=root / f"rtl{lsb}"
            )
            for lsb in (0, 1)
        }
        cold = _timed_run(root, svs[0])
        # plant_lsb=1 makes the adder wrong on purpose: only its build time matters here
        rebuild = _timed_run(root, svs[1], testcase="reset_mid_stream", check=False)
        cached = _timed_run(root, svs[0], testcase="reset_mid_stream")
    print(f"{'run':<10} {'wall s':>8}")
    print(f"{'cold':<10} {cold:8.2f}")
    print(f"{'rebuild':<10} {rebuild:8.2f}")
    print(f"{'cached':<10} {cached:8.2f}")
    print(f"cached / rebuild = {cached / rebuild:.3f} (cached / cold = {cached / cold:.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
