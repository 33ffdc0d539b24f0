# SPDX-License-Identifier: MIT
"""Sharded exhaustive cosimulation: pairs/s on ``local:1`` against ``local:2``, as a ratio.

For both architectures of the default paper configs (2 x 12-bit inputs): the wavg core's whole
2^24-pair space and the centroid core's first 2^21 pairs (8 shards of 2^18; the whole space
takes minutes per worker), each on a local pool of 1 and of 2 worker processes with a fresh
ledger in a temporary folder (:func:`octofuzz.sim.shards.run_sharded`, the code of ``octofuzz
cosim --exhaustive --cluster local:N``). Printed per run: wall time (pool start, the workers'
core emission and harness start included), pairs/s over that wall time, the harness rate per
worker (pairs / summed shard seconds), and the 2-worker / 1-worker wall-rate ratio. Harness
builds are cached (a first run compiles them).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim import shards as sh
from octofuzz.sim.backends import LocalPool
from octofuzz.sim.fuzzy_cosim import harness_executable, prepare_fuzzy_dut

ROOT = Path(__file__).resolve().parents[1]
#: (config, pairs checked)
RUNS = (("paper-q-wavg", 1 << 24), ("paper-q", 1 << 21))


def _run(c, name: str, hi: int, workers: int, folder: Path) -> dict:
    size = sh.shard_size(sh.exhaustive_count(c.input_formats))
    header = sh.ledger_header(
        c,
        spec_name="paper",
        config_name=name,
        size=size,
        plant_lsb=False,
        plant_at=None,
        idle_pct=0,
        backpressure_pct=0,
        seed=0,
    )
    ledger = sh.Ledger.open(folder / f"{name}-{workers}.jsonl", header)
    t0 = time.perf_counter()
    with LocalPool(workers) as pool:
        run = sh.run_sharded(c, backend=pool, ledger=ledger, lo=0, hi=hi)
    wall = time.perf_counter() - t0
    busy = sum(e["seconds"] for e in ledger.entries)
    return {
        "wall": wall,
        "rate": run.count / wall,
        "per_worker": run.count / busy,
        "mismatches": run.mismatches,
        "shards": run.shards_run,
        "size": size,
    }


def main() -> int:
    spec = load_spec("paper")
    print(
        f"{'config':14s} {'pairs':>10s} {'shards':>6s} {'workers':>7s} {'wall s':>8s} "
        f"{'pairs/s':>11s} {'per worker/s':>12s} {'ratio':>6s}"
    )
    status = 0
    for name, hi in RUNS:
        config = load_fixed_config(ROOT / "golden" / "configs" / f"{name}.toml", spec)
        c = build_constants(spec, config)
        harness_executable(prepare_fuzzy_dut(c))  # built before the clock starts
        with tempfile.TemporaryDirectory() as tmp:
            one = _run(c, name, hi, 1, Path(tmp))
            two = _run(c, name, hi, 2, Path(tmp))
        for workers, r in ((1, one), (2, two)):
            ratio = f"{two['rate'] / one['rate']:.2f}x" if workers == 2 else ""
            print(
                f"{name:14s} {hi:10d} {r['shards']:6d} {workers:7d} {r['wall']:8.1f} "
                f"{r['rate']:11,.0f} {r['per_worker']:12,.0f} {ratio:>6s}"
            )
            if r["mismatches"]:
                print(f"  {r['mismatches']} MISMATCHES", file=sys.stderr)
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
