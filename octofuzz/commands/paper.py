# SPDX-License-Identifier: MIT
"""``octofuzz paper``: the paper's Table 4 beside the float engine's outputs."""

from __future__ import annotations

__all__ = ["register", "run"]


def register(tree) -> None:
    p = tree.add(
        ("paper",),
        help="Print Table 4 of the paper (rpm) beside the float engine's outputs at "
        "dtheta=-3.2 deg, dphi=1.7 deg, with the difference.",
    )
    p.add_argument(
        "--spec",
        default="paper",
        metavar="SPEC",
        help="spec with the paper's inputs and outputs (default: built-in paper)",
    )
    p.add_argument(
        "--variants",
        action="store_true",
        help="also evaluate every Figure-5 interpretation tried (docs/paper.md) and search "
        "Table 3-consistent shapes for the best fit (differential evolution)",
    )
    p.add_argument(
        "--budget",
        type=int,
        default=2000,
        metavar="N",
        help="engine evaluations each of the two --variants searches may spend "
        "(default 2000: about 85 s of CPU for both)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the --variants search")
    p.set_defaults(func=run)


def _table(rows: list[tuple[str, ...]]) -> str:
    widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    return "\n".join(
        "  ".join(
            c.ljust(w) if k == 0 else c.rjust(w)
            for k, (c, w) in enumerate(zip(r, widths, strict=True))
        ).rstrip()
        for r in rows
    )


def run(args) -> int:
    import math

    from octofuzz.golden.errors import SpecError
    from octofuzz.golden.paper_numbers import (
        FIGURE5_VARIANTS,
        RPM_TO_RAD_S,
        TABLE4_INPUT,
        TABLE4_RAD_S,
        TABLE4_RPM,
        table4_rows,
        variant_spec,
    )
    from octofuzz.golden.spec_loader import load_spec

    if args.variants:
        _check_search_options(args.budget, args.seed)
    spec = load_spec(args.spec)
    if spec.input_names != ("dtheta", "dphi") or set(spec.output_names) != set(TABLE4_RPM):
        raise SpecError(
            f"{args.spec}: spec: needs inputs dtheta, dphi and outputs "
            f"{', '.join(TABLE4_RPM)} to compare with Table 4"
        )
    rows = [("output", "paper rpm", "engine rpm", "diff rpm", "paper rad/s", "engine rad/s")]
    sq = 0.0
    for name, paper, engine in table4_rows(spec):
        rows.append(
            (
                name,
                f"{paper:g}",
                f"{engine:.3f}",
                f"{engine - paper:+.3f}",
                f"{TABLE4_RAD_S[name]:g}",
                f"{engine * RPM_TO_RAD_S:.4f}",
            )
        )
        sq += (engine - paper) ** 2
    print(
        f"Table 4 at dtheta = {TABLE4_INPUT[0]} deg, dphi = {TABLE4_INPUT[1]} deg; "
        f"spec {spec.source or args.spec}"
    )
    print(_table(rows))
    print(f"rms difference: {math.sqrt(sq / len(TABLE4_RPM)):.1f} rpm")
    if args.variants:
        print("\nFigure-5 interpretations (docs/paper.md):")
        vrows = [("variant", *spec.output_names, "rms diff")]
        for key in FIGURE5_VARIANTS:
            got = table4_rows(variant_spec(spec, key))
            rms = math.sqrt(sum((e - p) ** 2 for _, p, e in got) / len(got))
            vrows.append((key, *(f"{e:.2f}" for _, _, e in got), f"{rms:.1f}"))
        vrows.append(("paper", *(f"{TABLE4_RPM[n]:g}" for n in spec.output_names), ""))
        print(_table(vrows))
        for key, (what, _, _) in FIGURE5_VARIANTS.items():
            print(f"  {key}: {what}")
        _print_fit(spec, args.budget, args.seed)
    return 0


#: Largest --budget accepted: about 35 min of CPU per search.
MAX_BUDGET = 100_000


def _check_search_options(budget: int, seed: int) -> None:
    from octofuzz.golden.errors import UserError

    if not 1 <= budget <= MAX_BUDGET:
        raise UserError(f"--budget {budget}: must be between 1 and {MAX_BUDGET} evaluations")
    if seed < 0:
        raise UserError(f"--seed {seed}: must be >= 0")


def _print_fit(spec, budget: int, seed: int) -> None:
    from octofuzz.explore.paper_fit import fit_table4

    for family in ("inside", "exact"):
        _print_one_fit(fit_table4(spec, family=family, budget=budget, seed=seed))


_FAMILY_TEXT = {
    "inside": "every set's support inside its Table 3 range",
    "exact": "Table 3's ranges are the supports (NS, PS feet at their range ends)",
}


def _print_one_fit(fit) -> None:
    from octofuzz.explore.paper_fit import plausibility
    from octofuzz.golden.paper_numbers import table4_rows

    print(
        f"\nBest fit, {_FAMILY_TEXT[fit.family]} (differential evolution, "
        f"{fit.evaluations} evaluations, seed {fit.seed}): rms diff {fit.rms_rpm:.1f} rpm"
    )
    var = fit.spec.inputs[0]
    for name in ("NS", "Z", "PS"):
        fs = var.sets[var.set_index(name)]
        print(f"  {name} = {fs.shape}({', '.join(f'{v:.3f}' for v in fs.params)}) deg")
    got = [f"{name} {e:.2f}" for name, _, e in table4_rows(fit.spec)]
    print("  outputs (rpm): " + ", ".join(got))
    ok, facts = plausibility(fit.spec)
    print(f"  a plausible reading of Table 3: {'yes' if ok else 'no'}")
    for fact in facts:
        print(f"    {fact}")
