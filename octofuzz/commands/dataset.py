# SPDX-License-Identifier: MIT
"""``octofuzz dataset curb``: a labelled set of synthetic painted-curb photographs."""

from __future__ import annotations

__all__ = ["register", "run_curb"]


def _size(text: str) -> tuple[int, int]:
    import argparse

    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected WIDTHxHEIGHT, e.g. 640x360") from None
    return w, h


def register(tree) -> None:
    tree.get(("dataset",), help="generate labelled data sets")
    p = tree.add(
        ("dataset", "curb"),
        help="synthetic curb photographs with per-block ground truth (labels.json)",
    )
    p.add_argument("--count", type=int, default=106, help="number of images (default 106)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument(
        "--size",
        type=_size,
        default=(640, 360),
        metavar="WxH",
        help="image size, the same for every image (default 640x360)",
    )
    p.add_argument(
        "--realistic",
        action="store_true",
        help="kerb at any angle and position, perspective, motion blur, grime, worn patches, "
        "cast shadows, objects beside it, JPEG, colour casts; polygon labels (docs/vision.md)",
    )
    p.set_defaults(func=run_curb)


def run_curb(args) -> int:
    from golden.vision.dataset import generate_dataset

    w, h = args.size
    path = generate_dataset(
        args.out, count=args.count, seed=args.seed, width=w, height=h, realistic=args.realistic
    )
    kind = "realistic " if args.realistic else ""
    print(f"wrote {args.count} {kind}images {w}x{h} and {path}")
    return 0
