# SPDX-License-Identifier: MIT
"""``octofuzz report vision --data DIR``: accuracy of both methods beside the paper's figures."""

from __future__ import annotations

from octofuzz.options import input_dir, integer, output_dir

__all__ = ["register", "run"]


def register(tree) -> None:
    p = tree.add(
        ("report", "vision"),
        help="vision front-end accuracy on a labelled set, beside the paper's 99 and 97 percent",
    )
    p.add_argument(
        "--data",
        required=True,
        type=input_dir,
        metavar="DIR",
        help="folder made by `octofuzz dataset curb` (images + labels.json)",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        default=None,
        metavar="DIR",
        help="report folder (default build/reports/vision/<data folder name>)",
    )
    p.add_argument("--method", choices=("gabor", "mexhat", "both"), default="both")
    p.add_argument(
        "--failures",
        type=integer(0, 1000, what="failure count"),
        default=8,
        metavar="N",
        help="the N worst images per method (most errors first), annotated as PNG in "
        "failures/<method>/ (default 8)",
    )
    p.add_argument(
        "--filter",
        choices=("float", "fixed"),
        default="float",
        help="Mexican hat: OpenCV float (default) or the bit-accurate integer model of the "
        "hardware core",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from octofuzz.golden.atomic_write import atomic_folder
    from octofuzz.progress import Progress
    from octofuzz.vision.params import DEFAULT_PARAMS, METHODS
    from octofuzz.vision.report import write_report

    out = Path(args.out) if args.out else Path("build/reports/vision") / Path(args.data).name
    methods = METHODS if args.method == "both" else (args.method,)
    params = DEFAULT_PARAMS.with_(mexhat_filter=args.filter)
    with atomic_folder(out, field="--out", owned=("report.json",)) as tmp:
        with Progress("report vision", 1) as bar:

            def step(k: int, total: int) -> None:
                bar.total = total
                bar(k)

            summary = write_report(
                args.data, tmp, methods, params, max_failures=args.failures, progress=step
            )
    print(f"{summary['images']} images from {args.data} (seed {summary['seed']})")
    head = f"{'method':8} {'intact@1st':>12} {'erased ok':>12} {'intact kept':>12}"
    print(head + "  (paper: 99 % / 97 %)")
    for m, v in summary["methods"].items():

        def pct(x):
            return "n/a" if x is None else f"{100 * x:.1f} %"

        print(
            f"{m:8} {pct(v['intact_first_iteration']):>12} {pct(v['erased_correct']):>12} "
            f"{pct(v['intact_kept']):>12}"
        )
    print(f"report: {out / 'report.md'}")
    return 0
