# SPDX-License-Identifier: MIT
"""Cosimulation throughput: plain per-vector cocotb against the batched C++ harness.

For both architectures of the default paper configs (12-bit inputs): N random pairs through

- cocotb (:mod:`octofuzz.sim.tb_stream_vectors`, test ``vectors_at_full_rate``: one Python write and
  read per vector and per cycle, Verilator VPI), and
- the Verilator C++ harness (:mod:`octofuzz.sim.harness`, binary records over a pipe, golden model
  computed concurrently),

printing vectors per second (wall and per CPU second of the simulator) and the projected
time of the whole 2^24-pair space. Builds are cached (first run compiles).
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
from pathlib import Path

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_cosim import (
    cocotb_check,
    expected_payload,
    harness_executable,
    prepare_fuzzy_dut,
)
from octofuzz.sim.fuzzy_vectors import exhaustive_count, random_raw
from octofuzz.sim.harness import run_stream_harness

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ("paper-q-wavg", "paper-q")
COCOTB_VECTORS = 2000
HARNESS_VECTORS = 1 << 18


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main() -> int:
    spec = load_spec("paper")
    print(
        f"{'config':14s} {'path':8s} {'vectors':>8s} {'wall s':>8s} {'vec/s':>10s} "
        f"{'sim cpu s':>9s} {'vec/cpu-s':>10s} {'2^24 projected':>15s}"
    )
    for name in CONFIGS:
        c = build_constants(
            spec, load_fixed_config(ROOT / "golden" / "configs" / f"{name}.toml", spec)
        )
        dut = prepare_fuzzy_dut(c)
        total = exhaustive_count(c.input_formats)
        # --- plain cocotb, one vector per Python transaction
        x = random_raw(c.input_formats, COCOTB_VECTORS, seed=1)
        with tempfile.TemporaryDirectory() as tmp:
            cocotb_check(dut, x[:10], work_dir=Path(tmp), testcase="vectors_at_full_rate")
            cpu0 = _children_cpu()
            res = cocotb_check(dut, x, work_dir=Path(tmp), testcase="vectors_at_full_rate")
            cpu = _children_cpu() - cpu0
        real = res.cases[0].real_time_s
        rate = COCOTB_VECTORS / real
        print(
            f"{name:14s} {'cocotb':8s} {COCOTB_VECTORS:8d} {real:8.2f} {rate:10,.0f} "
            f"{cpu:9.2f} {COCOTB_VECTORS / cpu:10,.0f} {total / rate / 60:13.1f} min"
        )
        # --- batched harness
        exe = harness_executable(dut)
        x = random_raw(c.input_formats, HARNESS_VECTORS, seed=2)
        model = FixedModel(c)
        inp = dut.in_layout.pack_records({n: x[:, i] for i, n in enumerate(c.input_names)})
        exp = expected_payload(dut, model.infer_raw(x))
        cpu0, t0 = _children_cpu(), time.perf_counter()
        hres = run_stream_harness(exe, [(inp, exp)])
        wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
        if hres.mismatches:
            print(f"  {hres.mismatches} MISMATCHES", file=sys.stderr)
            return 1
        rate = HARNESS_VECTORS / wall
        print(
            f"{name:14s} {'harness':8s} {HARNESS_VECTORS:8d} {wall:8.2f} {rate:10,.0f} "
            f"{cpu:9.2f} {HARNESS_VECTORS / cpu:10,.0f} {total / rate / 60:13.1f} min"
        )
        t0 = time.process_time()
        model.infer_raw(x)
        g = time.process_time() - t0
        print(
            f"{name:14s} {'golden':8s} {HARNESS_VECTORS:8d} {'':8s} {'':10s} "
            f"{g:9.2f} {HARNESS_VECTORS / g:10,.0f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
