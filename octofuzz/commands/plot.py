# SPDX-License-Identifier: MIT
"""``octofuzz plot surface``: a control surface (Figure 6) as PNG."""

from __future__ import annotations

from octofuzz.options import assignment, integer, output_file

__all__ = ["register", "run_surface"]


def register(tree) -> None:
    tree.get(("plot",), help="Plots of a fuzzy spec.")
    p = tree.add(
        ("plot", "surface"),
        help="3D surface of one output of the float engine over two inputs (Figure 6).",
    )
    p.add_argument("--spec", required=True, metavar="SPEC", help="spec file or built-in name")
    p.add_argument("--output", required=True, metavar="NAME", help="output variable to plot")
    p.add_argument(
        "--out", required=True, type=output_file, metavar="FILE.png", help="PNG file to write"
    )
    p.add_argument("--x", metavar="INPUT", help="input on the x axis (default: the first)")
    p.add_argument("--y", metavar="INPUT", help="input on the y axis (default: the second)")
    p.add_argument(
        "--at",
        action="append",
        type=assignment(),
        default=[],
        metavar="NAME=VALUE",
        help="value of another input (default: middle of its range)",
    )
    p.add_argument(
        "--points",
        type=integer(2, 1001, what="grid points per axis"),
        default=61,
        help="grid points per axis, 2..1001 (default 61)",
    )
    p.set_defaults(func=run_surface)


def run_surface(args) -> int:
    from octofuzz.commands.eval import input_point
    from octofuzz.explore.surface import control_surface, plot_surface
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(args.spec)
    fixed = input_point(spec, args.at, complete=False)
    surface = control_surface(
        spec, args.output, x_name=args.x, y_name=args.y, points=args.points, fixed=fixed
    )
    plot_surface(surface, args.out, title=f"{spec.name}: {args.output}")
    print(
        f"wrote {args.out}: {args.output} over {surface.x_name}, {surface.y_name} "
        f"({args.points}x{len(surface.y)} points, {surface.z.min():.4g} .. "
        f"{surface.z.max():.4g})"
    )
    return 0
