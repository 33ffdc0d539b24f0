# SPDX-License-Identifier: MIT
"""``octofuzz eval``: evaluate a spec with the float reference or a fixed-point config."""

from __future__ import annotations

import sys

from octofuzz.golden.errors import UserError
from octofuzz.options import assignment, input_file, output_file

__all__ = ["register", "run", "parse_at", "input_point"]


def register(tree) -> None:
    p = tree.add(
        ("eval",),
        help="Evaluate a fuzzy spec at given inputs: float reference, or the bit-accurate "
        "fixed-point model with --fixed.",
    )
    p.add_argument(
        "--spec",
        required=True,
        metavar="SPEC",
        help="spec file (.toml or MATLAB .fis) or built-in name (e.g. paper)",
    )
    p.add_argument(
        "--fixed",
        metavar="CONFIG",
        help="fixed-point config (path or built-in name): evaluate the integer model",
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "--input", type=input_file, metavar="CSV", help="CSV whose header names the spec's inputs"
    )
    src.add_argument(
        "--at",
        action="append",
        type=assignment(),
        metavar="NAME=VALUE",
        help="one input value (repeat for every input); prints a table",
    )
    p.add_argument(
        "--output",
        type=output_file,
        metavar="CSV",
        help="write the results as CSV (default with --input: standard output)",
    )
    p.add_argument(
        "--method",
        choices=("auto", "fast", "dense"),
        default="auto",
        help="float reference path: auto (default) or fast (the same: every spec has the fast "
        "path) or dense (naive sampling of every rule's implied set)",
    )
    p.add_argument(
        "--matlab",
        action="store_true",
        help="MATLAB evalfis semantics: 101 output points, discrete centroid, MATLAB's "
        "bisector and som/lom (float reference)",
    )
    p.set_defaults(func=run)


def input_point(spec, pairs, *, complete: bool = True) -> dict[str, float]:
    """``--at`` pairs ``[("dtheta", -3.2), ...]`` (:func:`octofuzz.options.assignment`) as a
    dict; an unknown or repeated input, or (``complete``) a missing one, is refused."""
    values: dict[str, float] = {}
    for name, value in pairs or ():
        if name not in spec.input_names:
            raise UserError(f"--at {name}: unknown input (inputs: {', '.join(spec.input_names)})")
        if name in values:
            raise UserError(f"--at {name}: input given twice")
        values[name] = value
    if complete:
        for name in spec.input_names:
            if name not in values:
                raise UserError(f"--at: no value for input {name} (give --at {name}=VALUE)")
    return values


def parse_at(spec, pairs):
    """``--at`` pairs -> float64 ``(1, n_inputs)`` in the spec's input order."""
    import numpy as np

    values = input_point(spec, pairs)
    return np.array([[values[n] for n in spec.input_names]], dtype=np.float64)


def _evaluate(spec, args, x):
    if args.matlab:
        if args.fixed is not None:
            raise UserError("--matlab: evaluates the float reference, not with --fixed")
        from octofuzz.golden.reference import evaluate_reference

        return evaluate_reference(spec, x, method=args.method, mode="matlab")
    if args.fixed is None:
        from octofuzz.golden.reference import evaluate_reference

        return evaluate_reference(spec, x, method=args.method)
    if args.method != "auto":
        raise UserError(
            f"--method {args.method}: chooses the float reference path, not with --fixed"
        )
    try:
        from octofuzz.golden.fixed import evaluate_fixed
    except ImportError as exc:
        raise UserError(
            f"--fixed {args.fixed}: the fixed-point model is not available ({exc})"
        ) from None
    return evaluate_fixed(spec, args.fixed, x)


def _print_table(spec, x, cols) -> None:
    units = {v.name: v.unit for v in (*spec.inputs, *spec.outputs)}
    rows = [("input", "value", "unit", "saturated")]
    for i, name in enumerate(spec.input_names):
        rows.append((name, f"{x[0, i]:g}", units[name], str(int(cols[f"{name}_saturated"][0]))))
    out_rows = [
        ("output", "value", "unit") + (("raw",) if f"{spec.output_names[0]}_raw" in cols else ())
    ]
    for name in spec.output_names:
        row = (name, f"{float(cols[name][0]):.6g}", units[name])
        if f"{name}_raw" in cols:
            row += (str(int(cols[f"{name}_raw"][0])),)
        out_rows.append(row)
    for table in (rows, out_rows):
        widths = [max(len(r[k]) for r in table) for k in range(len(table[0]))]
        for r in table:
            print(
                "  ".join(
                    c.rjust(w) if k == 1 else c.ljust(w)
                    for k, (c, w) in enumerate(zip(r, widths, strict=True))
                ).rstrip()
            )
        print()
    print(f"no_rule_fired  {int(cols['no_rule_fired'][0])}")


def run(args) -> int:
    from octofuzz.golden.csv_io import format_columns, read_columns, write_columns
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(args.spec)
    if args.at:
        x = parse_at(spec, args.at)
    else:
        x = read_columns(args.input, spec.input_names)
    cols = _evaluate(spec, args, x)
    if args.output:
        write_columns(args.output, cols)
    if args.at:
        _print_table(spec, x, cols)
    elif not args.output:
        sys.stdout.write(format_columns(cols))
    return 0
