# SPDX-License-Identifier: MIT
"""``octofuzz quant``: fixed-point error against the float reference
(octofuzz.golden.fixed.quant)."""

from __future__ import annotations

from octofuzz.options import assignment, finite_float, integer

__all__ = ["register", "run"]


def run(args) -> int:
    from octofuzz.commands.eval import input_point
    from octofuzz.golden.fixed.quant import format_report, quant_errors
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(args.spec)
    point = input_point(spec, args.at) if args.at else None
    status = 0
    for i, config in enumerate(args.fixed):
        report = quant_errors(spec, config, points_per_input=args.grid, point=point)
        if i:
            print()
        print(format_report(report, args.bound))
        if args.bound is not None and report.worst_pct > args.bound:
            status = 1
    return status


def register(tree) -> None:
    parser = tree.add(
        ("quant",),
        help="quantisation error of a fixed-point config vs the "
        "float reference (max, RMS, 99.9th percentile per output)",
    )
    parser.add_argument("--spec", required=True, help="spec file or built-in name (e.g. paper)")
    parser.add_argument(
        "--fixed",
        required=True,
        action="append",
        metavar="CONFIG",
        help="fixed-point config file or built-in name; repeatable",
    )
    parser.add_argument(
        "--grid",
        type=integer(2, 100_000, what="points per input"),
        default=None,
        metavar="N",
        help="points per input range (default 601 for <= 2 inputs)",
    )
    parser.add_argument(
        "--at",
        action="append",
        type=assignment(),
        metavar="NAME=VALUE",
        help="the single point to report (default: Table 4's for paper)",
    )
    parser.add_argument(
        "--bound",
        type=finite_float(0.0, 100.0, unit="%"),
        default=None,
        metavar="PCT",
        help="exit 1 if any output's max |error| exceeds PCT %% of its range",
    )
    parser.set_defaults(func=run)
