# SPDX-License-Identifier: MIT
"""``octofuzz cosim``: the RTL of a spec + fixed config against golden/, bit for bit."""

from __future__ import annotations

import re
from pathlib import Path

from octofuzz.golden.errors import UserError
from octofuzz.options import JOBS, SEED, integer, output_dir, output_file

__all__ = ["register", "run", "PAIRS_PER_S", "BYTES_PER_PAIR", "MAX_COUNT"]

#: Input pairs per second of the harness on 2 cores (docs/cosim.md: 2^24 pairs x 2 configs
#: in 2 min 54 s), for the run-time estimate.
PAIRS_PER_S = 190_000
#: Memory per random pair held at once: the int64 inputs and the golden model's outputs,
#: flags and raw words (rounded up), for the check before allocating.
BYTES_PER_PAIR = 96
#: Most random pairs one run takes (about 1.5 h at PAIRS_PER_S).
MAX_COUNT = 10**9
#: Most vectors ``--waves`` traces (a full VCD grows by about 1 kB per vector).
MAX_WAVES = 20_000
#: Where the shard ledgers of ``--exhaustive`` / ``--range`` runs go unless ``--ledger``.
LEDGER_DIR = Path("build/cosim")


def _index_range(text: str) -> tuple[int, int]:
    """``START:STOP`` (decimal, ``_`` allowed) for argparse; bounds are checked in run()."""
    import argparse

    m = re.fullmatch(r"\s*([0-9_]{1,40})\s*:\s*([0-9_]{1,40})\s*", text)
    try:
        if not m:
            raise ValueError
        a, b = int(m.group(1).replace("_", "")), int(m.group(2).replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected START:STOP, pair numbers of the flattened input index"
        ) from None
    if a >= b:
        raise argparse.ArgumentTypeError(f"{text}: START must be below STOP (an empty range)")
    return a, b


_index_range.__name__ = "range"


def run(args) -> int:
    from octofuzz.golden.fixed import load_fixed_config
    from octofuzz.golden.memory import require_memory
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.progress import Progress, announce
    from octofuzz.sim.fuzzy_verify import verify
    from octofuzz.sim.waves import capture, window_rows

    if args.exhaustive and args.count is not None:
        raise UserError("--count and --exhaustive: give one of them, not both")
    if args.range is not None and (args.exhaustive or args.count is not None):
        raise UserError("--range: give it alone, not with --count or --exhaustive")
    sharded = args.exhaustive or args.range is not None
    for name, value in (("--cluster", args.cluster), ("--ledger", args.ledger)):
        if value is not None and not sharded:
            raise UserError(f"{name}: only for --exhaustive or --range runs")
    if args.plant_lsb_at is not None and not sharded:
        raise UserError("--plant-lsb-at: only for --exhaustive or --range runs")
    count = args.count if args.count is not None else 100_000
    if args.waves and (sharded or count > MAX_WAVES):
        raise UserError(
            f"--waves: a full VCD is for a short run: give --count N with N <= {MAX_WAVES} "
            "(a mismatch always leaves a VCD of its window)"
        )
    if sharded:
        return _run_sharded(args)
    load_fixed_config(args.fixed, load_spec(args.spec))
    require_memory("--count", count * BYTES_PER_PAIR, f"{count:,} random pairs")
    announce(f"cosimulation of {count:,} pairs", count / PAIRS_PER_S, yes=args.yes, field="--count")
    with Progress("cosim", count) as bar:
        run_ = verify(
            args.spec,
            args.fixed,
            count=count,
            seed=args.seed,
            jobs=args.jobs,
            idle_pct=args.idle,
            backpressure_pct=args.backpressure,
            plant_lsb=args.plant_lsb,
            progress=lambda k, n: (setattr(bar, "total", n), bar(k)),
        )
    rep = run_.report
    print(f"spec         {run_.spec_name}")
    print(f"fixed        {args.fixed} ({run_.architecture})")
    if run_.planted:
        print("golden       built from constants with ONE value off by one LSB (--plant-lsb)")
    print(f"vectors      {run_.vector_set}")
    print(f"stream       {args.idle}% idle cycles, {args.backpressure}% backpressure")
    print(f"compared     {rep.count} vectors, every output word and flag")
    print(f"mismatches   {rep.mismatches}")
    print(f"time         {rep.seconds:.1f} s, {rep.per_second:,.0f} pairs/s, {rep.cycles} cycles")
    if args.waves:
        cap = capture(
            run_.dut,
            run_.model,
            run_.rows(0, run_.total),
            start=0,
            out_dir=args.waves_out,
            what="full",
        )
        print(f"waves        {cap.vcd} ({cap.vectors} vectors), golden values: {cap.csv}")
    if rep.mismatches:
        print(f"first {len(rep.first)} mismatches:")
        for m in rep.first:
            print("  " + m.describe())
        index = rep.first[0].index if rep.first else -1
        if index >= 0:
            a, b = window_rows(run_.total, index)
            _mismatch_waves(run_.dut, run_.model, run_.rows(a, b), a, b, args.waves_out)
        return 1
    return 0


def _run_sharded(args) -> int:
    """``--exhaustive`` / ``--range``: shards of the flattened input index on a backend, with a
    ledger (octofuzz.sim.shards)."""
    import numpy as np

    from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.progress import Progress, announce
    from octofuzz.sim import shards as sh
    from octofuzz.sim.backends import open_backend, parse_cluster

    cluster = parse_cluster(args.cluster) if args.cluster is not None else None
    spec = load_spec(args.spec)
    config = load_fixed_config(args.fixed, spec)
    c = build_constants(spec, config)
    total = sh.exhaustive_count(c.input_formats)
    bits = sum(f.width for f in c.input_formats)
    lo, hi = (0, total) if args.range is None else args.range
    if hi > total:
        raise UserError(
            f"--range {lo}:{hi}: beyond the input space of {total:,} pairs "
            f"(2^{bits}: STOP at most {total})"
        )
    if args.plant_lsb_at is not None and not lo <= args.plant_lsb_at < hi:
        raise UserError(f"--plant-lsb-at {args.plant_lsb_at}: outside the range {lo}:{hi}")
    if args.plant_lsb and args.plant_lsb_at is not None:
        raise UserError("--plant-lsb and --plant-lsb-at: give one of them, not both")
    size = args.shard_size or sh.shard_size(total)
    header = sh.ledger_header(
        c,
        spec_name=spec.name,
        config_name=str(getattr(config, "name", args.fixed)),
        size=size,
        plant_lsb=args.plant_lsb,
        plant_at=args.plant_lsb_at,
        idle_pct=args.idle,
        backpressure_pct=args.backpressure,
        seed=args.seed,
    )
    backend = open_backend(cluster, default_workers=args.jobs or 2)
    with backend:
        path = args.ledger or sh.default_ledger_path(header, LEDGER_DIR)
        ledger = sh.Ledger.open(path, header, fresh=args.fresh)
        missing = sum(b - a for a, b in sh.plan_shards(lo, hi, size, ledger.done()))
        rate = PAIRS_PER_S * backend.workers / 2
        announce(
            f"cosimulation of {missing:,} pairs (2^{bits} space, {lo}:{hi}) on {backend.workers} "
            "workers",
            missing / rate,
            yes=args.yes,
            field="--range" if args.range is not None else "--exhaustive",
        )
        with Progress("cosim", max(missing, 1)) as bar:
            run_ = sh.run_sharded(
                c,
                backend=backend,
                ledger=ledger,
                lo=lo,
                hi=hi,
                plant_lsb=args.plant_lsb,
                plant_at=args.plant_lsb_at,
                idle_pct=args.idle,
                backpressure_pct=args.backpressure,
                seed=args.seed,
                progress=lambda done, todo, per_s: bar(done, f"{per_s:,.0f} pairs/s"),
            )
    where = str(cluster) if cluster is not None else f"local:{args.jobs or 2}"
    print(f"spec         {spec.name}")
    print(f"fixed        {args.fixed} ({c.architecture})")
    if args.plant_lsb:
        print("golden       built from constants with ONE value off by one LSB (--plant-lsb)")
    if args.plant_lsb_at is not None:
        print(f"golden       output 0 of pair #{args.plant_lsb_at} off by one LSB (--plant-lsb-at)")
    print(f"vectors      pairs {lo}:{hi} of the 2^{bits} = {total} input combinations")
    print(f"stream       {args.idle}% idle cycles, {args.backpressure}% backpressure")
    print(
        f"shards       {run_.shards_run} run now on {where} ({len(run_.workers)} worker "
        f"processes), {run_.shards_reused} from the ledger; {size} pairs per shard"
    )
    print(f"ledger       {run_.ledger}")
    print(f"compared     {run_.count} vectors, every output word and flag")
    print(f"mismatches   {run_.mismatches}")
    print(
        f"time         {run_.seconds:.1f} s for the {run_.pairs_run} pairs run now, "
        f"{run_.per_second:,.0f} pairs/s"
    )
    if not run_.mismatches:
        return 0
    print(f"first {len(run_.first)} mismatches:")
    for m in run_.first:
        print("  " + m["text"])
    if run_.first:
        from octofuzz.sim.fuzzy_cosim import planted_constants, prepare_fuzzy_dut
        from octofuzz.sim.waves import window_rows

        index = run_.first[0]["index"]
        model = FixedModel(planted_constants(c) if args.plant_lsb else c)
        if args.plant_lsb_at is not None:
            model = sh.planted_at(model, c.input_formats, args.plant_lsb_at)
        a, b = window_rows(total, index)
        rows = np.asarray(sh.exhaustive_rows(c.input_formats, a, b))
        _mismatch_waves(prepare_fuzzy_dut(c), model, rows, a, b, args.waves_out)
    return 1


def _mismatch_waves(dut, model, rows, a: int, b: int, out_dir) -> None:
    """Trace run indices ``[a, b)`` (``rows``) around a mismatch and print where the VCD and
    the CSV are (both the sampled and the sharded path)."""
    from octofuzz.sim.waves import capture

    cap = capture(dut, model, rows, start=a, out_dir=out_dir, what="mismatch")
    where = (
        f"#{cap.first_fail} at {cap.fail_time_ns} ns"
        if cap.first_fail is not None
        else "not reproduced"
    )
    print(f"waves        {cap.vcd} (vectors #{a}..#{b - 1}; first mismatch {where})")
    print(f"golden       {cap.csv}")


def register(tree) -> None:
    p = tree.add(
        ("cosim",),
        help="cosimulate the RTL (Verilator) against the golden fixed-point model, bit for bit",
    )
    p.add_argument("--spec", required=True, help="spec TOML/.fis or built-in name (e.g. paper)")
    p.add_argument("--fixed", required=True, help="fixed-point config TOML")
    p.add_argument(
        "--count",
        type=integer(1, MAX_COUNT, what="pair count"),
        default=None,
        help="random input pairs beside the directed set (default 100000)",
    )
    p.add_argument(
        "--exhaustive", action="store_true", help="every input combination of the config"
    )
    p.add_argument(
        "--range",
        type=_index_range,
        default=None,
        metavar="START:STOP",
        help="pairs START..STOP-1 of the flattened input index (input 0 most significant, "
        "each input from its minimum word; docs/cosim.md)",
    )
    p.add_argument(
        "--cluster",
        default=None,
        metavar="local:N|tcp://HOST:PORT",
        help="where --exhaustive / --range shards run: N local worker processes (default "
        "local:<--jobs>) or a Dask scheduler (pip install 'octofuzz[cluster]')",
    )
    p.add_argument(
        "--shard-size",
        type=integer(1, 1 << 30, what="shard size"),
        default=None,
        metavar="N",
        help="pairs per shard (default: the space / 64 as a power of two, 2^12..2^20)",
    )
    p.add_argument(
        "--ledger",
        type=output_file,
        default=None,
        metavar="FILE",
        help="finished shards, resumed by a rerun (default build/cosim/<config>-<key>"
        ".shards.jsonl, the key covering the config, settings and golden/ hw/ sim/ code)",
    )
    p.add_argument(
        "--fresh", action="store_true", help="discard the ledger's shards instead of resuming"
    )
    p.add_argument("--seed", type=SEED, default=0, help="seed of the random vectors (default 0)")
    p.add_argument(
        "--jobs",
        type=JOBS,
        default=None,
        help="harness processes; for --exhaustive / --range the local workers when no "
        "--cluster is given (default 2)",
    )
    percent = integer(0, 95, what="percentage")
    p.add_argument("--idle", type=percent, default=0, help="%% of cycles the source idles")
    p.add_argument("--backpressure", type=percent, default=0, help="%% of cycles the sink stalls")
    p.add_argument(
        "--plant-lsb",
        action="store_true",
        help="self-check: give golden/ one constant off by one LSB; must report mismatches",
    )
    p.add_argument(
        "--plant-lsb-at",
        type=integer(0, None, what="pair number"),
        default=None,
        metavar="N",
        help="self-check of --exhaustive / --range: golden/'s output 0 of pair N off by one "
        "LSB; must report exactly that pair",
    )
    p.add_argument(
        "--waves",
        action="store_true",
        help=f"also write a VCD of the whole run (at most {MAX_WAVES} vectors) and its golden CSV",
    )
    p.add_argument(
        "--waves-out",
        type=output_dir,
        default=Path("build/waves"),
        help="folder for the VCD + CSV files (--waves, and the window around a first mismatch; "
        "default build/waves)",
    )
    p.add_argument("--yes", action="store_true", help="start a run estimated over 4 hours")
    p.set_defaults(func=run)
