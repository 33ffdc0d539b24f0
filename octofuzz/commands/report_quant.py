# SPDX-License-Identifier: MIT
"""``octofuzz report quant``: quantisation-error report (HTML + PNGs + Markdown)."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

from octofuzz.options import integer, output_dir

__all__ = ["register", "run"]


def register(tree) -> None:
    p = tree.add(
        ("report", "quant"),
        help="quantisation-error report of fixed-point configs "
        "against the float reference: tables, heatmaps, histograms, surfaces, "
        "resources, Hopfield check (one HTML page)",
    )
    p.add_argument("--spec", required=True, help="fuzzy spec: TOML/.fis path or built-in name")
    p.add_argument(
        "--fixed",
        action="append",
        required=True,
        metavar="CONFIG",
        help="fixed-point config file or built-in name (repeatable)",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        default=Path("build/reports/quant"),
        help="output folder, replaced whole when the report is done (default build/reports/quant)",
    )
    p.add_argument(
        "--grid",
        type=integer(2, 100_000, what="grid"),
        default=601,
        metavar="N",
        help="points per input range (default 601)",
    )
    p.add_argument(
        "--each-output",
        action="store_true",
        help="also a heatmap and surfaces for every output (default: worst only)",
    )
    p.add_argument(
        "--hopfield",
        action="append",
        default=None,
        metavar="HSPEC",
        help="Hopfield spec(s) to check (default hopfield-paper; 'none' for none)",
    )
    p.add_argument(
        "--no-synth", action="store_true", help="skip the resource estimates (yosys synth_xilinx)"
    )
    p.add_argument(
        "--cache",
        type=output_dir,
        default=Path("build/cache/estimates"),
        help="resource-estimate cache folder (default build/cache/estimates)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from octofuzz.progress import Progress

    with Progress("report quant", 1) as bar:  # erased however the run ends
        return _run(args, bar)


def _run(args, bar) -> int:
    from octofuzz.explore.quant_report import build_quant_report, write_quant_report
    from octofuzz.explore.quant_report.hopfield_check import MAX_EXHAUSTIVE_NEURONS
    from octofuzz.golden.atomic_write import atomic_folder, check_folder_replaceable
    from octofuzz.golden.errors import UserError
    from octofuzz.golden.fixed import load_fixed_config
    from octofuzz.golden.hopfield_spec import load_hopfield_spec
    from octofuzz.golden.memory import require_grid_memory
    from octofuzz.golden.spec_loader import load_spec

    check_folder_replaceable(args.out, field="--out", owned=("report.json",))
    spec = load_spec(args.spec)
    require_grid_memory("--grid", args.grid, len(spec.inputs), len(spec.outputs))
    configs = [(arg, load_fixed_config(arg, spec)) for arg in args.fixed]
    names = [c.name for _, c in configs]
    if len(set(names)) != len(names):
        raise UserError(
            "--fixed: two configs have the same [fixed] name; the report keys figures by name"
        )
    hop_args = args.hopfield if args.hopfield is not None else ["hopfield-paper"]
    hspecs = [load_hopfield_spec(h) for h in hop_args if h != "none"]
    for h, hs in zip([a for a in hop_args if a != "none"], hspecs, strict=True):
        if hs.neurons > MAX_EXHAUSTIVE_NEURONS:
            raise UserError(
                f"--hopfield {h}: {hs.neurons} neurons; the report checks every one of the "
                f"3^N inputs, at most N = {MAX_EXHAUSTIVE_NEURONS} (check it with "
                "octofuzz hopfield / octofuzz vectors --hopfield instead)"
            )
    bar.total = (0 if args.no_synth else len(configs)) + 2
    step = 0
    resources = None
    if not args.no_synth:
        from octofuzz.hw.estimate import estimate_core

        resources = {}
        for arg, config in configs:
            bar(step, f"estimate {config.name}")
            step += 1
            print(
                f"resource estimate of {config.name} ({arg}): yosys synth_xilinx "
                "(cached in " + args.cache + ")",
                file=sys.stderr,
                flush=True,
            )
            resources[config.name] = estimate_core(spec, config, cache_dir=args.cache)
    parts = ["octofuzz", "report", "quant", "--spec", args.spec]
    for arg in args.fixed:
        parts += ["--fixed", arg]
    parts += ["--out", str(args.out), "--grid", str(args.grid)]
    parts += ["--each-output"] if args.each_output else []
    for h in hop_args:
        parts += ["--hopfield", h]
    parts += ["--no-synth"] if args.no_synth else []
    bar(step, "errors against the float reference")
    step += 1
    data = build_quant_report(
        spec,
        configs,
        grid=args.grid,
        each_output=args.each_output,
        resources=resources,
        hopfield_specs=hspecs,
        command=shlex.join(parts),
    )
    bar(step, "writing the report")
    out = Path(args.out)
    with atomic_folder(out, field="--out", owned=("report.json",)) as tmp:
        paths = {k: out / p.relative_to(tmp) for k, p in write_quant_report(data, tmp).items()}
    for s in data.sections:
        print(
            f"{s.config.name:<20} {s.config.architecture:<9} worst max |error| "
            f"{s.quant.worst_pct:.3f} % of range ({s.worst_output})"
        )
    for h, agreements in data.hopfield:
        for a in agreements:
            print(f"hopfield {h.name} {a.mode}: {a.agree}/{a.vectors} integer == float")
    print(f"wrote {paths['html']} (+ {paths['markdown'].name}, {paths['json'].name}, PNGs)")
    bad = [a for _, ags in data.hopfield for a in ags if not a.all_agree]
    return 1 if bad else 0
