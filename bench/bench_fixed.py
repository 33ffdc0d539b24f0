# SPDX-License-Identifier: MIT
"""Fixed model throughput on the whole input space of the default configs (``make bench``).

Every one of the 2**(2*12) = 16,777,216 input pairs of ``paper-q-wavg`` and ``paper-q``
goes through ``FixedModel.infer_raw`` (the fast path) in blocks; a SHA-256 of all raw outputs
and flags is printed so that two runs (or the cosim's golden side) can be compared.
Goal (issue 3): the full space in under 2 minutes for wavg.
"""

from __future__ import annotations

import hashlib
import time

import numpy as np

from octofuzz.golden.fixed import model_for
from octofuzz.golden.spec_loader import load_spec

__all__ = ["main", "run_space"]

BLOCK = 1 << 20


def run_space(spec, config) -> tuple[int, float, float, str]:
    """(pairs, wall s, CPU s, sha256 of outputs_raw + flags) over every pair of input words."""
    model = model_for(spec, config)
    fa, fb = model.constants.input_formats
    wa, wb = fa.width, fb.width
    total = 1 << (wa + wb)
    digest = hashlib.sha256()
    start, cpu = time.perf_counter(), time.process_time()
    for lo in range(0, total, BLOCK):
        idx = np.arange(lo, min(lo + BLOCK, total), dtype=np.int64)
        x = np.stack([fa.from_address(idx >> wb), fb.from_address(idx & ((1 << wb) - 1))], axis=1)
        res = model.infer_raw(x)
        digest.update(res.outputs_raw.tobytes())
        digest.update(np.packbits(res.input_saturated).tobytes())
        digest.update(np.packbits(res.no_rule_fired).tobytes())
    return total, time.perf_counter() - start, time.process_time() - cpu, digest.hexdigest()


def main() -> int:
    spec = load_spec("paper")
    model_for(spec, "paper-q")  # constants and tables built outside the timed loop
    model_for(spec, "paper-q-wavg")
    status = 0
    for config, goal in (("paper-q-wavg", 120.0), ("paper-q", None)):
        pairs, seconds, cpu, sha = run_space(spec, config)
        verdict = ""
        if goal is not None:
            ok = seconds < goal
            verdict = f"  goal < {goal:.0f} s wall: {'met' if ok else 'NOT met'}"
        print(
            f"fixed model {config:<13} {pairs} pairs in {seconds:6.1f} s wall "
            f"({pairs / seconds / 1e3:7.1f} k inferences/s), {cpu:6.1f} s CPU "
            f"({pairs / cpu / 1e3:7.1f} k/s){verdict}"
        )
        print(f"  sha256(outputs_raw, flags) = {sha}", flush=True)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
