# SPDX-License-Identifier: MIT
"""Fixed (centroid architecture) minus float reference, max |error| per implication x
aggregation x defuzzifier on every input word of the tiny spec (docs/fixed-point.md,
"Other defuzzifiers"). ``python -m bench bench_sampled_defuzz``."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np


def main() -> int:
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from test_fixed_sampled import COMBOS, all_words, tiny_variant

    from octofuzz.golden.fixed import FixedModel
    from octofuzz.golden.reference import infer

    with tempfile.TemporaryDirectory() as tmp:
        for imp, agg, dz in COMBOS:
            folder = Path(tmp) / f"{imp}-{agg}-{dz}"
            spec, c = tiny_variant(folder, imp, agg, dz)
            x = all_words(c)
            fixed = FixedModel(c).infer_raw(x).outputs_raw[:, 0] * float(c.output_formats[0].lsb)
            ref = infer(spec, x * float(c.input_formats[0].lsb)).outputs[:, 0]
            err = np.abs(fixed - ref)
            print(
                f"{imp:4} {agg:3} {dz:8} max |err| {err.max():.4g}  p99 "
                f"{np.percentile(err, 99):.4g}  (aggregate bound {c.aggregate_bound})"
            )
    return 0
