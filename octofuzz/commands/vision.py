# SPDX-License-Identifier: MIT
"""``octofuzz vision IMAGE``: curb blocks, their ternary class and the repaint decision."""

from __future__ import annotations

import json
from pathlib import Path

from octofuzz.options import input_file, integer, output_dir

__all__ = ["register", "run"]


def register(tree) -> None:
    p = tree.add(("vision",), help="find the curb blocks in an image and decide what to repaint")
    p.add_argument(
        "image",
        metavar="IMAGE",
        type=input_file,
        help="photograph of a painted curb (PNG, JPEG, ...)",
    )
    p.add_argument(
        "--method",
        choices=("gabor", "mexhat"),
        default="mexhat",
        help="preparation: Gabor+PCA (Fig. 7-b) or Mexican hat (Fig. 7-c); default mexhat",
    )
    p.add_argument(
        "--filter",
        choices=("float", "fixed"),
        default="float",
        help="Mexican hat: OpenCV float (default) or the bit-accurate integer model of the "
        "hardware core (docs/vision.md)",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        default=Path("build/vision"),
        metavar="DIR",
        help="folder for the annotated PNG, written whole (default build/vision; other "
        "images' files there are kept)",
    )
    p.add_argument(
        "--work-width",
        type=integer(0, 16384, what="working width"),
        default=None,
        metavar="PX",
        help="columns of the working image (default 640; 0 = full resolution)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from octofuzz.golden.errors import UserError
    from octofuzz.vision.annotate import annotate
    from octofuzz.vision.image_io import read_bgr, write_png
    from octofuzz.vision.params import DEFAULT_PARAMS
    from octofuzz.vision.pipeline import analyse_image

    params = DEFAULT_PARAMS
    if args.work_width is not None:
        if args.work_width < 0 or 0 < args.work_width < 64:
            raise UserError(f"--work-width {args.work_width}: must be 0 or at least 64")
        params = params.with_(work_width=args.work_width)
    if args.filter != "float":
        params = params.with_(mexhat_filter=args.filter)
    image = read_bgr(args.image)
    result = analyse_image(image, args.method, params)
    out = Path(args.out)
    png = write_png(out / f"{Path(args.image).stem}-{args.method}.png", annotate(image, result))
    doc = result.to_json(str(args.image))
    doc["annotated"] = str(png)
    print(json.dumps(doc, indent=1))
    return 0
