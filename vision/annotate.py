# SPDX-License-Identifier: MIT
"""Annotated PNG of a pipeline result: band, block limits, classes, blocks to repaint.

Drawn on the input image: the band's top and bottom (yellow), every block limit
(red), each block's class above the band (``W`` = 1, ``B`` = -1, ``?`` = 0) with
its iteration count, and a thick frame around every block to repaint (magenta
for ``paint_white``, cyan for ``paint_black``, with ``->W`` / ``->B``). With
``truth`` (label blocks) the true class and action are written below the band,
green where the prediction is right, red where it is wrong or missing.
"""

from __future__ import annotations

import cv2
import numpy as np

from octofuzz.vision.evaluate import match_blocks
from octofuzz.vision.pipeline import VisionResult

__all__ = ["annotate"]

_LETTER = {1: "W", -1: "B", 0: "?"}
_PAINT = {"paint_white": ((255, 0, 255), "->W"), "paint_black": ((255, 255, 0), "->B")}


def _text(img, s, org, scale, colour, thick):
    cv2.putText(img, s, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), thick + 2, cv2.LINE_AA)
    cv2.putText(img, s, org, cv2.FONT_HERSHEY_SIMPLEX, scale, colour, thick, cv2.LINE_AA)


def _poly(b: dict) -> np.ndarray:
    if "polygon" in b:
        return np.asarray(b["polygon"], dtype=np.float64)
    return np.array(
        [[b["x0"], b["y0"]], [b["x1"], b["y0"]], [b["x1"], b["y1"]], [b["x0"], b["y1"]]]
    )


def annotate(image_bgr: np.ndarray, result: VisionResult, truth: list[dict] | None = None):
    """A new uint8 BGR image with the annotations (input unchanged)."""
    img = image_bgr.copy() if image_bgr.ndim == 3 else cv2.cvtColor(image_bgr, cv2.COLOR_GRAY2BGR)
    h, w = img.shape[:2]
    scale = max(w, h) / 640.0
    thick = max(1, int(round(scale)))
    font = 0.45 * scale
    xs = np.arange(0, result.prepared.shape[1], dtype=np.float64)
    for curve in (result.band.top(xs), result.band.bottom(xs)):
        pts = result.to_input(np.stack([xs, curve], 1))
        cv2.polylines(img, [pts.round().astype(np.int32)], False, (0, 255, 255), thick, cv2.LINE_AA)
    # unit normal of the strip in the image, pointing from the band's top to its bottom
    a = np.deg2rad(result.strip.angle_deg)
    normal = np.array([-np.sin(a), np.cos(a)])
    pad = 16 * scale
    for b in result.blocks:
        poly = _poly(b)
        for e in ((0, 3), (1, 2)):  # the two limits, a little past the band
            p, q = poly[e[0]], poly[e[1]]
            u = (q - p) / max(np.hypot(*(q - p)), 1e-9)
            cv2.line(
                img,
                tuple(int(v) for v in (p - 0.4 * pad * u).round()),
                tuple(int(v) for v in (q + 0.4 * pad * u).round()),
                (0, 0, 255),
                thick,
            )
        c = np.asarray(b["center"] if "center" in b else poly.mean(0))
        top = 0.5 * (poly[0] + poly[1])
        at = top - pad * normal - np.array([9 * scale, 0])
        label = f"{_LETTER[b['class']]}{b['iterations']}"
        _text(img, label, tuple(int(v) for v in at), font, (255, 255, 255), thick)
        if b["action"] in _PAINT:
            colour, tag = _PAINT[b["action"]]
            shrunk = c + 0.85 * (poly - c)
            cv2.polylines(img, [shrunk.round().astype(np.int32)], True, colour, 3 * thick)
            at2 = top - 2.1 * pad * normal - np.array([12 * scale, 0])
            _text(img, tag, tuple(int(v) for v in at2), font, colour, thick)
    if truth is not None:
        match = match_blocks(truth, result.blocks)
        for i, t in enumerate(truth):
            j = match.get(i)
            ok = j is not None and result.blocks[j]["action"] == t["action"]
            colour = (0, 200, 0) if ok else (0, 0, 255)
            tag = _LETTER[t["class"]] + ("" if t["action"] == "keep" else _PAINT[t["action"]][1])
            poly = _poly(t)
            if "polygon" in t:  # bottom side: the two corners farthest along the normal
                proj = poly @ normal
                bottom = poly[np.argsort(proj)[-2:]]
            else:
                bottom = poly[2:4]
            mid = bottom.mean(0)
            off = 0.35 * pad * normal
            cv2.line(
                img,
                tuple(int(v) for v in (bottom[0] + off).round()),
                tuple(int(v) for v in (bottom[1] + off).round()),
                colour,
                thick,
            )
            at = mid + 1.4 * pad * normal - np.array([12 * scale, -5 * scale])
            _text(img, tag, tuple(int(v) for v in at), font, colour, thick)
    return img
