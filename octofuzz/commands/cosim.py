# SPDX-License-Identifier: MIT
"""``octofuzz cosim``: the RTL of a spec + fixed config against golden/, bit for bit."""

from __future__ import annotations

from pathlib import Path

from octofuzz.golden.errors import UserError
from octofuzz.options import JOBS, SEED, integer, output_dir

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


def run(args) -> int:
    from octofuzz.golden.fixed import load_fixed_config
    from octofuzz.golden.memory import require_memory
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.progress import Progress, announce
    from octofuzz.sim.fuzzy_verify import verify
    from octofuzz.sim.waves import capture, window_rows

    if args.exhaustive and args.count is not None:
        raise UserError("--count and --exhaustive: give one of them, not both")
    count = args.count if args.count is not None else 100_000
    if args.waves and (args.exhaustive or count > MAX_WAVES):
        raise UserError(
            f"--waves: a full VCD is for a short run: give --count N with N <= {MAX_WAVES} "
            "(a mismatch always leaves a VCD of its window)"
        )
    spec = load_spec(args.spec)
    config = load_fixed_config(args.fixed, spec)
    if args.exhaustive:
        bits = sum(f.width for f in config.input_formats)
        total = 2**bits
        announce(
            f"exhaustive cosimulation of 2^{bits} pairs",
            total / PAIRS_PER_S,
            yes=args.yes,
            field="--exhaustive",
        )
    else:
        total = count
        require_memory("--count", count * BYTES_PER_PAIR, f"{count:,} random pairs")
        announce(
            f"cosimulation of {count:,} pairs", count / PAIRS_PER_S, yes=args.yes, field="--count"
        )
    with Progress("cosim", total) as bar:
        run_ = verify(
            args.spec,
            args.fixed,
            count=count,
            exhaustive=args.exhaustive,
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
            cap = capture(
                run_.dut,
                run_.model,
                run_.rows(a, b),
                start=a,
                out_dir=args.waves_out,
                what="mismatch",
            )
            where = (
                f"#{cap.first_fail} at {cap.fail_time_ns} ns"
                if cap.first_fail is not None
                else "not reproduced"
            )
            print(f"waves        {cap.vcd} (vectors #{a}..#{b - 1}; first mismatch {where})")
            print(f"golden       {cap.csv}")
        return 1
    return 0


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
    p.add_argument("--seed", type=SEED, default=0, help="seed of the random vectors (default 0)")
    p.add_argument("--jobs", type=JOBS, default=None, help="harness processes (default 2)")
    percent = integer(0, 95, what="percentage")
    p.add_argument("--idle", type=percent, default=0, help="%% of cycles the source idles")
    p.add_argument("--backpressure", type=percent, default=0, help="%% of cycles the sink stalls")
    p.add_argument(
        "--plant-lsb",
        action="store_true",
        help="self-check: give golden/ one constant off by one LSB; must report mismatches",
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
