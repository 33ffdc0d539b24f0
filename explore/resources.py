# SPDX-License-Identifier: MIT
"""Resource estimates of sweep points: :mod:`octofuzz.hw.estimate` (yosys ``synth_xilinx``,
cached by content) behind the ``estimate(config) -> dict`` call a sweep makes."""

from __future__ import annotations

from pathlib import Path

from octofuzz.golden.spec import FisSpec
from octofuzz.hw import estimate as hw_estimate

__all__ = ["ResourceEstimator"]


class ResourceEstimator:
    """``estimator(config)`` -> the core's estimated LUT/FF/DSP/BRAM, Fmax, latency and II.

    ``setup_key`` names the RTL generator's sources: sweep rows estimated by another version
    of hw/ are measured again instead of being reused. Plain data (spec, cache folder): it
    pickles, so a pool or Dask worker can run it (``explore --cluster``)."""

    def __init__(self, spec: FisSpec, *, cache_dir: Path):
        self.spec, self.cache_dir = spec, Path(cache_dir)
        self.setup_key = "rtl " + hw_estimate.source_digest()

    def __call__(self, config) -> dict:
        return hw_estimate.estimator(self.spec, cache_dir=self.cache_dir)(config)
