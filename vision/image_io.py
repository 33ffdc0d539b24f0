# SPDX-License-Identifier: MIT
"""Reading images for the front-end: one clear line for a bad file, never a traceback."""

from __future__ import annotations

import contextlib
import io
import os
import struct
import warnings
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

from octofuzz.golden.atomic_write import write_bytes_atomic
from octofuzz.golden.errors import UserError
from octofuzz.golden.memory import require_memory

#: Bytes per pixel the front-end holds for one image (uint8 BGR, float32 grey, filter
#: planes and their float32 copies), for the memory check before decoding.
BYTES_PER_PIXEL = 64

__all__ = ["read_bgr", "to_gray", "write_png"]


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
        with _quiet_stderr():
            image = cv2.imdecode(data, cv2.IMREAD_COLOR)
    except cv2.error as exc:
        reason = str(exc).strip().splitlines()[-1] if str(exc).strip() else "decoder error"
        if "CV_IO_MAX_IMAGE_PIXELS" in reason:
            reason = "more pixels than OpenCV decodes (2^30)"
        raise UserError(f"{p}: cannot decode: {reason}") from None
    if image is None:
        raise UserError(f"{p}: not an image OpenCV can decode (PNG, JPEG, BMP, TIFF, ...)")
    if image.shape[0] < 16 or image.shape[1] < 16:
        raise UserError(f"{p}: image is {image.shape[1]}x{image.shape[0]}, need at least 16x16")
    return image


def _check_claimed_size(p: Path, data: np.ndarray) -> None:
    """The size the header claims, refused before decoding if the image would not fit in
    memory. Pillow reads only the header here (``Image.open`` is lazy; OpenCV has no
    header-only reader), for every format it knows; others are left to OpenCV."""
    try:
        with warnings.catch_warnings():  # the memory check below is the one that decides
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(data.tobytes())) as im:
                w, h = im.size
    except Image.DecompressionBombError:
        raise UserError(
            f"{p}: image header claims more than {2 * (Image.MAX_IMAGE_PIXELS or 0):,} pixels"
        ) from None
    except (OSError, ValueError, SyntaxError, struct.error):
        return  # not a format Pillow reads (or a broken header): OpenCV decides
    require_memory(f"{p}", float(w) * h * BYTES_PER_PIXEL, f"a {w}x{h} image")


@contextlib.contextmanager
def _quiet_stderr():
    """Silence file descriptor 2 while a C decoder runs: libpng prints its own warnings
    there, beside the one-line error this module raises."""
    try:
        saved = os.dup(2)
    except OSError:
        yield
        return
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
        os.close(devnull)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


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
    ok, buf = cv2.imencode(".png", image_bgr)
    if not ok:
        raise UserError(f"{p}: PNG encoding failed")
    return write_bytes_atomic(p, buf.tobytes())
