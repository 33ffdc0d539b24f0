# SPDX-License-Identifier: MIT
"""``octofuzz spec check|convert``: validate a spec; convert MATLAB .fis <-> spec TOML."""

from __future__ import annotations

from octofuzz.options import output_file

__all__ = ["register", "run_check", "run_convert"]


def register(tree) -> None:
    tree.get(("spec",), help="Fuzzy spec tools (TOML and MATLAB .fis).")
    check = tree.add(("spec", "check"), help="Load and validate a spec; print a summary.")
    check.add_argument("spec", metavar="SPEC", help="spec file (.toml or .fis) or built-in name")
    check.set_defaults(func=run_check)
    convert = tree.add(
        ("spec", "convert"),
        help="Convert a spec: MATLAB .fis -> TOML, or TOML -> .fis (by the --out suffix).",
    )
    convert.add_argument("spec", metavar="SPEC", help="spec file (.toml or .fis) or built-in name")
    convert.add_argument(
        "--out",
        required=True,
        type=output_file,
        metavar="FILE",
        help="output file: .toml (spec TOML) or .fis (MATLAB)",
    )
    convert.set_defaults(func=run_convert)


def run_check(args) -> int:
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(args.spec)
    if spec.is_sugeno:
        methods = f"type=sugeno and={spec.and_method} or={spec.or_method} defuzz={spec.defuzz}"
    else:
        methods = (
            f"and={spec.and_method} or={spec.or_method} implication={spec.implication} "
            f"aggregation={spec.aggregation} defuzz={spec.defuzz} resolution={spec.resolution}"
        )
    print(
        f"{spec.source}: {spec.name}: {len(spec.inputs)} inputs, {len(spec.outputs)} outputs, "
        f"{len(spec.rules)} rules; {methods}"
    )
    for kind, variables in (("input", spec.inputs), ("output", spec.outputs)):
        for v in variables:
            label = f" ({v.label!r})" if v.label else ""
            print(
                f"  {kind} {v.name}{label} [{v.lo:g}, {v.hi:g}] {v.unit}: "
                f"{', '.join(v.set_names) or '(no sets)'}"
            )
    n_or = sum(r.connective == "or" for r in spec.rules)
    n_not = sum(any(r.negated) for r in spec.rules)
    n_w = sum(r.weight != 1.0 for r in spec.rules)
    if n_or or n_not or n_w:
        print(f"  rules: {n_or} OR, {n_not} with NOT, {n_w} weighted (not 1)")
    print(f"sha256 {spec.source_sha256}")
    return 0


def run_convert(args) -> int:
    from pathlib import Path

    from octofuzz.golden.atomic_write import write_text_atomic
    from octofuzz.golden.errors import UserError
    from octofuzz.golden.fis_matlab import dumps_fis
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.golden.spec_toml import dumps_spec

    spec = load_spec(args.spec)
    suffix = Path(args.out).suffix.lower()
    if suffix == ".toml":
        text = dumps_spec(
            spec,
            comment=f"Converted by `octofuzz spec convert` from {args.spec}\n"
            f"(sha256 {spec.source_sha256}).",
        )
    elif suffix == ".fis":
        text = dumps_fis(spec)
    else:
        raise UserError(
            f"--out {args.out}: unknown suffix {suffix or '(none)'!r} (use .toml or .fis)"
        )
    write_text_atomic(args.out, text)
    print(
        f"wrote {args.out}: {len(spec.inputs)} inputs, {len(spec.outputs)} outputs, "
        f"{len(spec.rules)} rules"
    )
    return 0
