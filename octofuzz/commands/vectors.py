# SPDX-License-Identifier: MIT
"""``octofuzz vectors``: export board bring-up vectors; ``octofuzz vectors verify DIR``."""

from __future__ import annotations

import sys
from pathlib import Path

from octofuzz.golden.errors import UserError
from octofuzz.golden.vectors import (
    MAX_VECTORS,
    VectorParams,
    generate,
    verify_vector_set,
    write_vector_set,
)
from octofuzz.options import SEED, input_dir, integer, output_dir

__all__ = ["register", "run", "run_verify", "DEFAULT_COUNT"]

#: Vectors in a random set when neither --count nor --exhaustive is given.
DEFAULT_COUNT = 1024


def run(args) -> int:
    if args.hopfield and (args.spec or args.fixed):
        raise UserError("--hopfield: give either --hopfield SPEC or --spec S --fixed F, not both")
    selection = "exhaustive" if args.exhaustive else "random"
    count = 0 if args.exhaustive else (args.count or DEFAULT_COUNT)
    if args.hopfield:
        if args.count is None and not args.exhaustive:
            selection, count = "exhaustive", 0  # 2 * 3^N vectors: small for the paper's N = 3
        params = VectorParams("hopfield", args.hopfield, "", selection, count, args.seed)
    else:
        if not args.spec or not args.fixed:
            raise UserError("vectors: give --spec S --fixed F (fuzzy) or --hopfield SPEC")
        params = VectorParams("fuzzy", args.spec, args.fixed, selection, count, args.seed)
    if args.out is None:
        raise UserError("--out: missing (the folder to write the vector set into)")
    from octofuzz.golden.atomic_write import atomic_folder
    from octofuzz.golden.vectors import MANIFEST

    vs = generate(params)
    out = Path(args.out)
    # the set is written whole into a temporary sibling and swapped in: a failed run keeps
    # the earlier set (its manifest still matching its files)
    with atomic_folder(out, field="--out", owned=(MANIFEST,)) as tmp:
        write_vector_set(vs, tmp)
    print(
        f"wrote {vs.count} vectors of set {vs.name} ({params.kind}, {selection}, seed "
        f"{params.seed}): input words {vs.input_layout.width} bits, expected words "
        f"{vs.expected_layout.width} bits -> {out}/ (manifest.json + 7 files)"
    )
    return 0


def run_verify(args) -> int:
    report = verify_vector_set(args.dir, spec=args.spec, config=args.fixed)
    if report.ok:
        print(report.summary())
        return 0
    for problem in report.problems:
        print(f"octofuzz: error: {problem}", file=sys.stderr)
    return 2


def run_ps(args) -> int:
    from octofuzz.hw.ps_binding import write_ps_headers

    try:
        paths = write_ps_headers(args.dir, args.out)
    except OSError as exc:
        raise UserError(f"{args.out}: --out: cannot write: {exc.strerror or exc}") from None
    print(
        f"wrote {paths['regs']} and {paths['binding']}; build the PS program with "
        f"-I {args.dir} -I {args.out} -I vectors/ps (see docs/bring-up.md)"
    )
    return 0


def run_selftest(args) -> int:
    from octofuzz.hw.selftest import selftest_for_set

    try:
        paths = selftest_for_set(args.dir, args.out)
    except OSError as exc:
        raise UserError(f"{args.out}: --out: cannot write: {exc.strerror or exc}") from None
    print(
        f"wrote {paths['top']} (Vivado top), {paths['inner']}, {paths['header']}, "
        f"{paths['markdown']}"
    )
    return 0


def register(tree) -> None:
    parser = tree.add(
        ("vectors",),
        help="export test vectors (.mem, .coe, C header, CSV, .npz + SHA-256 manifest) "
        "computed by the golden model, for board bring-up",
    )
    parser.add_argument("--spec", help="fuzzy spec TOML/.fis or built-in name (e.g. paper)")
    parser.add_argument("--fixed", help="fixed-point config TOML or built-in name")
    parser.add_argument(
        "--hopfield", metavar="SPEC", help="Hopfield spec instead (e.g. hopfield-paper)"
    )
    parser.add_argument(
        "--out", type=output_dir, help="output folder, replaced whole when the run succeeds"
    )
    amount = parser.add_mutually_exclusive_group()
    amount.add_argument(
        "--count",
        type=integer(1, MAX_VECTORS, what="vector count"),
        help=f"number of vectors (default {DEFAULT_COUNT}; Hopfield default: --exhaustive)",
    )
    amount.add_argument(
        "--exhaustive", action="store_true", help="every input combination (at most 2^20)"
    )
    parser.add_argument("--seed", type=SEED, default=1, help="random seed (default 1)")
    parser.set_defaults(func=run)

    verify = tree.add(
        ("vectors", "verify"),
        help="re-check a vector folder: SHA-256 of every file, identity, golden/ recomputation",
    )
    verify.add_argument("dir", type=input_dir, metavar="DIR", help="folder holding manifest.json")
    verify.add_argument("--spec", help="load the spec from here instead of the manifest's source")
    verify.add_argument(
        "--fixed", help="load the config from here instead of the manifest's source"
    )
    verify.set_defaults(func=run_verify)

    ps = tree.add(
        ("vectors", "ps"),
        help="write octofuzz_regs.h + octofuzz_ps_binding.h for the PS test program (fuzzy set)",
    )
    ps.add_argument(
        "dir", type=input_dir, metavar="DIR", help="fuzzy vector set folder (manifest.json)"
    )
    ps.add_argument("--out", required=True, type=output_dir, help="folder for the two headers")
    ps.set_defaults(func=run_ps)

    selftest = tree.add(
        ("vectors", "selftest"),
        help="write the self-test wrapper RTL (core + ROMs from DIR's .mem files + AXI4-Lite)",
    )
    selftest.add_argument(
        "dir", type=input_dir, metavar="DIR", help="vector set folder (manifest.json)"
    )
    selftest.add_argument(
        "--out", required=True, type=output_dir, help="folder for the .sv files and header"
    )
    selftest.set_defaults(func=run_selftest)
