# SPDX-License-Identifier: MIT
"""vision/image_io.py: an image header's claimed size is refused before decoding."""

from __future__ import annotations

import struct
import zlib

import cv2
import numpy as np
import pytest

from octofuzz.golden.errors import UserError
from octofuzz.vision.image_io import read_bgr


def _png_claiming(width: int, height: int) -> bytes:
    """A tiny PNG whose IHDR claims ``width`` x ``height`` (no pixel data to speak of)."""

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(b""))
        + chunk(b"IEND", b"")
    )


def test_a_tiny_png_claiming_100000_squared_is_refused_before_decoding(tmp_path):
    path = tmp_path / "huge.png"
    path.write_bytes(_png_claiming(100_000, 100_000))
    assert path.stat().st_size < 80
    with pytest.raises(UserError) as err:
        read_bgr(path)
    assert str(err.value) == f"{path}: image header claims more than 178,956,970 pixels"


def test_a_claimed_size_beyond_the_memory_is_refused_naming_it(tmp_path, monkeypatch):
    import octofuzz.golden.memory

    monkeypatch.setattr(octofuzz.golden.memory, "available_bytes", lambda: 1 << 30)
    path = tmp_path / "big.png"
    path.write_bytes(_png_claiming(8000, 8000))
    with pytest.raises(UserError) as err:
        read_bgr(path)
    message = str(err.value)
    assert message.startswith(f"{path}: needs about 3.8 GiB of memory (a 8000x8000 image)")


def test_a_huge_bmp_header_is_refused_too(tmp_path):
    """Not only PNG: a 54-byte BMP header claiming 50000 x 50000 pixels."""
    header = b"BM" + struct.pack("<IHHI", 54, 0, 0, 54)
    header += struct.pack("<IiiHHIIiiII", 40, 50_000, 50_000, 1, 24, 0, 0, 2835, 2835, 0, 0)
    path = tmp_path / "huge.bmp"
    path.write_bytes(header)
    with pytest.raises(UserError, match=r"huge\.bmp: .*(pixels|memory)"):
        read_bgr(path)


def test_an_ordinary_image_still_reads(tmp_path):
    image = np.zeros((20, 30, 3), dtype=np.uint8)
    image[5:10, 5:25] = (0, 200, 255)
    path = tmp_path / "ok.png"
    assert cv2.imwrite(str(path), image)
    assert np.array_equal(read_bgr(path), image)
