# SPDX-License-Identifier: MIT
"""``octofuzz dataset curb``: a labelled set of synthetic painted-curb photographs."""

from __future__ import annotations

from pathlib import Path

from octofuzz.options import SEED, integer, output_dir, size_wxh

__all__ = ["register", "run_curb", "BYTES_PER_PIXEL", "MAX_COUNT"]

#: Memory one image takes while it is drawn (B per pixel): the float32 BGR image, its noise
#: (float64 before the cast), light/texture/mask planes and OpenCV's blur copies, rounded up.
BYTES_PER_PIXEL = 96
#: Most images one set holds (the 4-digit file names).
MAX_COUNT = 10_000
#: CPU seconds per 640x360 image measured here (`time octofuzz dataset curb --count 20`:
#: 3.1 s user), for the run-time estimate; scaled by the pixel count.
SECONDS_PER_VGA_IMAGE = 0.15


def register(tree) -> None:
    tree.get(("dataset",), help="generate labelled data sets")
    p = tree.add(
        ("dataset", "curb"),
        help="synthetic curb photographs with per-block ground truth (labels.json)",
    )
    p.add_argument(
        "--count",
        type=integer(1, MAX_COUNT, what="image count"),
        default=106,
        help="number of images (default 106)",
    )
    p.add_argument("--seed", type=SEED, default=1, help="random seed (default 1)")
    p.add_argument(
        "--out",
        type=output_dir,
        required=True,
        metavar="DIR",
        help="output folder, replaced whole (images and labels together) when the run succeeds",
    )
    p.add_argument(
        "--size",
        type=size_wxh(lo=90, hi=8192, bytes_per_pixel=BYTES_PER_PIXEL),
        default=(640, 360),
        metavar="WxH",
        help="image size, the same for every image (default 640x360, at least 160x90)",
    )
    p.add_argument(
        "--realistic",
        action="store_true",
        help="kerb at any angle and position, perspective, motion blur, grime, worn patches, "
        "cast shadows, objects beside it, JPEG, colour casts; polygon labels (docs/vision.md)",
    )
    p.add_argument("--yes", action="store_true", help="start a run estimated over 4 hours")
    p.set_defaults(func=run_curb)


def run_curb(args) -> int:
    from octofuzz.golden.atomic_write import atomic_folder
    from octofuzz.progress import Progress, announce
    from octofuzz.vision.dataset import generate_dataset

    w, h = args.size
    # the realistic generator measured about the same (60 images 640x360: 6.3 s user)
    seconds = args.count * SECONDS_PER_VGA_IMAGE * (w * h) / (640 * 360)
    announce(f"{args.count} images of {w}x{h}", seconds, yes=args.yes, field="--count")
    out = Path(args.out)
    with (
        atomic_folder(out, field="--out", owned=("labels.json",)) as tmp,
        Progress("dataset", args.count) as bar,
    ):
        generate_dataset(
            tmp,
            count=args.count,
            seed=args.seed,
            width=w,
            height=h,
            realistic=args.realistic,
            progress=bar,
        )
    kind = "realistic " if args.realistic else ""
    print(f"wrote {args.count} {kind}images {w}x{h} and {out / 'labels.json'}")
    return 0
