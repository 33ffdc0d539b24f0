# SPDX-License-Identifier: MIT
"""Reading images for the front-end: one clear line for a bad file, never a traceback."""

from __future__ import annotations

import io
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

from golden.errors import UserError

__all__ = ["MAX_PIXELS", "read_bgr", "to_gray", "write_png"]

#: Largest image read (width * height): 40 Mpx is 120 MB as uint8 BGR, several times that
#: in the pipeline's float32 planes.
MAX_PIXELS = 40_000_000


def _check_claimed_size(path: Path, data: np.ndarray) -> None:
    """Refuse an image whose header claims more than :data:`MAX_PIXELS` before decoding it.

    Pillow reads only the header here (``Image.open`` is lazy); OpenCV has no header-only
    reader. A format Pillow does not know is left to OpenCV (whose own limit is 2^30 pixels).
    """
    try:
        with Image.open(io.BytesIO(data.tobytes())) as im:
            width, height = im.size
    except Image.DecompressionBombError:
        width = height = None
    except (OSError, ValueError, SyntaxError, Image.UnidentifiedImageError):
        return
    if width is None or width * height > MAX_PIXELS:
        if width is None:
            size = f"more than {2 * (Image.MAX_IMAGE_PIXELS or 0):,} pixels"
            need = ""
        else:
            size = f"{width}x{height}"
            need = f" ({width * height * 3 / 2**30:.1f} GiB as BGR)"
        raise UserError(
            f"{path}: image header claims {size}{need}; the limit is {MAX_PIXELS:,} pixels"
        )


def read_bgr(path: str | Path) -> np.ndarray:
    """The image at ``path`` as uint8 BGR (h, w, 3); UserError if missing or not an image."""
    p = Path(path)
    if not p.exists():
        raise UserError(f"{p}: no such file")
    if not p.is_file():
        raise UserError(f"{p}: not a file")
    try:
        data = np.fromfile(p, dtype=np.uint8)
    except OSError as exc:
        raise UserError(f"{p}: cannot read: {exc.strerror or exc}") from None
    if data.size == 0:
        raise UserError(f"{p}: empty file, not an image")
    _check_claimed_size(p, data)
    try:
        image = cv2.imdecode(data, cv2.IMREAD_COLOR)
    except cv2.error as exc:
        reason = str(exc).strip().splitlines()[-1][:120]
        raise UserError(f"{p}: OpenCV cannot decode it: {reason}") from None
    if image is None:
        raise UserError(f"{p}: not an image OpenCV can decode (PNG, JPEG, BMP, TIFF, ...)")
    if image.shape[0] < 16 or image.shape[1] < 16:
        raise UserError(f"{p}: image is {image.shape[1]}x{image.shape[0]}, need at least 16x16")
    return image


def to_gray(image_bgr: np.ndarray) -> np.ndarray:
    """Luma of a uint8 BGR (or grey) image as float32 in [0, 1] (the paper's "scaled double")."""
    if image_bgr.ndim == 3:
        gray = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2GRAY)
    else:
        gray = image_bgr
    return gray.astype(np.float32) / np.float32(255.0)


def write_png(path: str | Path, image_bgr: np.ndarray) -> Path:
    """Write a PNG atomically (temporary file, then rename)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    ok, buf = cv2.imencode(".png", image_bgr)
    if not ok:
        raise UserError(f"{p}: PNG encoding failed")
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_bytes(buf.tobytes())
    tmp.replace(p)
    return p
