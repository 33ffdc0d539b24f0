# SPDX-License-Identifier: MIT
"""Hopfield golden model throughput: vectorised integer batch vs the naive float loop.

``.venv/bin/python -m bench bench_hopfield``. Prints recalls per second for every
built-in network and both modes (all 3^N inputs for N <= 8, 20000 random for N = 16).
"""

from __future__ import annotations

import time

import numpy as np

from octofuzz.golden.hopfield import MODES, all_ternary_vectors, recall_batch_raw, recall_float
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.spec_source import builtin_names

__all__ = ["main"]


def _rate(fn, *args, **kwargs) -> float:
    """Calls of ``fn(*args, **kwargs)`` per second x the number of vectors in ``args[1]``."""
    t0 = time.perf_counter()
    fn(*args, **kwargs)
    return len(args[1]) / (time.perf_counter() - t0)


def _float_loop(spec, vectors, *, mode):
    return [recall_float(spec, v.tolist(), mode=mode) for v in vectors]


def main() -> int:
    print(f"{'network':<16} {'mode':<6} {'inputs':>7} {'batch int /s':>14} {'float loop /s':>14}")
    for name in builtin_names("hopfield"):
        spec = load_hopfield_spec(name)
        if spec.neurons <= 8:
            x = all_ternary_vectors(spec.neurons)
        else:
            x = np.random.default_rng(0).integers(-1, 2, size=(20000, spec.neurons))
        sample = x[:300]
        for mode in MODES:
            batch = _rate(recall_batch_raw, spec, x, mode=mode)
            loop = _rate(_float_loop, spec, sample, mode=mode)
            print(f"{name:<16} {mode:<6} {len(x):>7} {batch:>14.0f} {loop:>14.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
