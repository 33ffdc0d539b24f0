# SPDX-License-Identifier: MIT
"""``octofuzz cosim``: RTL of a spec + fixed config against golden/, bit for bit.

:func:`verify` emits the core of ``config`` (``hw/``), builds it with the batched Verilator
harness (:mod:`octofuzz.sim.harness`) and streams one of three vector sets through it:

- default (``count`` given, ``exhaustive`` False): the directed set (Table 4's point, every
  set parameter of every input with its +-1 LSB neighbours, range ends and beyond, zero,
  format extremes, crossed over inputs) plus ``count`` uniform random words (``seed``);
- ``exhaustive``: every combination of input words (2 ** total input width), split over
  ``jobs`` harness processes.

Every output word and flag is compared; :class:`~octofuzz.sim.fuzzy_cosim.CosimReport` holds the
count, the mismatch count and the first mismatches decoded (inputs, expected, actual).
``plant_lsb=True`` gives the golden model constants with one value off by one LSB
(:func:`octofuzz.sim.fuzzy_cosim.planted_constants`) while the RTL keeps the true ones (so no extra
simulator build): the run must then report mismatches (a check that cannot fail proves
nothing).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_cosim import (
    CosimReport,
    harness_check_sharded,
    planted_constants,
    prepare_fuzzy_dut,
)
from octofuzz.sim.fuzzy_vectors import (
    critical_values_raw,
    exhaustive_count,
    exhaustive_shard,
    random_raw,
    table4_raw,
)

__all__ = ["VerifyRun", "directed_raw", "verify"]


@dataclass
class VerifyRun:
    """What was checked and how it came out."""

    spec_name: str
    config_name: str
    architecture: str
    vector_set: str
    report: CosimReport
    planted: bool = False
    #: the emitted core and the model it was compared with, and ``rows(start, stop)``: the
    #: raw input rows of run indices ``[start, stop)`` (for :mod:`octofuzz.sim.waves`)
    dut: object = None
    model: FixedModel | None = None
    rows: Callable[[int, int], np.ndarray] | None = None
    total: int = 0


def directed_raw(spec, constants) -> np.ndarray:
    """Table 4's point followed by the critical-value cross product (unique rows)."""
    t4 = table4_raw(spec, constants.input_formats)
    crit = critical_values_raw(spec, constants.input_formats)
    return np.concatenate([t4, crit]) if len(t4) else crit


def _counted(shards, total: int, progress):
    """The shards, calling ``progress(done, total)`` after each chunk any of them yields."""
    lock = threading.Lock()
    done = [0]

    def count(shard):
        for start, x in shard:
            yield start, x
            with lock:
                done[0] += len(x)
                progress(done[0], total)

    return [count(shard) for shard in shards]


def _chunked(x: np.ndarray, start: int, chunk: int):
    for k in range(0, len(x), chunk):
        yield start + k, x[k : k + chunk]


def verify(
    spec_path,
    config_path,
    *,
    count: int = 100_000,
    exhaustive: bool = False,
    seed: int = 0,
    jobs: int | None = None,
    idle_pct: int = 0,
    backpressure_pct: int = 0,
    plant_lsb: bool = False,
    max_report: int = 10,
    progress=None,
) -> VerifyRun:
    """Cosimulate the RTL of ``config_path`` against golden/ (see the module docstring).

    ``progress(done, total)`` (optional) is called as input chunks go to the harness."""
    spec = load_spec(spec_path)
    config = load_fixed_config(config_path, spec)
    constants = build_constants(spec, config)
    model = FixedModel(planted_constants(constants) if plant_lsb else constants)
    dut = prepare_fuzzy_dut(constants)
    jobs = jobs or min(2, os.cpu_count() or 1)
    chunk = 1 << 15
    if exhaustive:
        total = exhaustive_count(constants.input_formats)
        shards = [
            exhaustive_shard(constants.input_formats, shard=k, shards=jobs, chunk=chunk)
            for k in range(jobs)
        ]
        vector_set = f"exhaustive ({total} input combinations)"

        def rows(a: int, b: int) -> np.ndarray:
            # chunks of one row: chunk k is row k of the enumeration
            fmts = constants.input_formats
            return np.concatenate(
                [next(exhaustive_shard(fmts, shard=k, chunk=1))[1] for k in range(a, b)]
            )
    else:
        directed = directed_raw(spec, constants)
        rand = random_raw(constants.input_formats, count, seed=seed)
        x = np.concatenate([directed, rand])
        # split into `jobs` contiguous parts, each its own harness process
        bounds = np.linspace(0, len(x), jobs + 1).astype(int)
        shards = [
            _chunked(x[a:b], int(a), chunk) for a, b in zip(bounds[:-1], bounds[1:], strict=True)
        ]
        vector_set = f"directed ({len(directed)}) + random ({count}, seed {seed})"
        total = len(x)

        def rows(a: int, b: int) -> np.ndarray:
            return x[a:b]

    if progress is not None:
        shards = _counted(shards, total, progress)
    report = harness_check_sharded(
        dut,
        shards,
        model=model,
        idle_pct=idle_pct,
        backpressure_pct=backpressure_pct,
        seed=seed + 1,
        max_report=max_report,
    )
    return VerifyRun(
        spec_name=spec.name,
        config_name=str(getattr(config, "name", config_path)),
        architecture=constants.architecture,
        vector_set=vector_set,
        report=report,
        planted=plant_lsb,
        dut=dut,
        model=model,
        rows=rows,
        total=total,
    )
