# SPDX-License-Identifier: MIT
"""Kerb axis in any orientation, and the rectified strip along it.

Why a search on the band cue (and not the structure tensor, a Hough transform or a
PCA of a band mask): the kerb has two perpendicular families of strong edges -- its
two long sides and the block limits across it -- that carry about the same gradient
energy, so the structure tensor's dominant orientation is the axis or its normal
depending on the block size, and pavement joints, pavers and cast shadows add
straight edges of their own (Hough lines). A band mask needs the band first. The
cue the horizontal pipeline already trusts -- the local standard deviation of the
prepared image *along* the axis, high where the block limits alternate -- is
direction-selective by construction: rotated so that a candidate axis is horizontal,
its mean over the best row stands out only when the candidate is the kerb's axis.
Both prepared images are isotropic (the Mexican hat exactly, Gabor + PCA over four
orientations), so they are computed once and only rotated.

:func:`find_axis` searches [0, 180) degrees coarse to fine (``orient_coarse_deg``, then
two refinements by a third) on the prepared image reduced to ``orient_search_width`` columns and
returns a :class:`Strip`: the rectangle along the axis, centred on the band, that
:func:`rectify` samples into an image where the kerb runs horizontally (``work_width``
columns), on which the horizontal pipeline runs unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from octofuzz.vision.params import DEFAULT_PARAMS, VisionParams

__all__ = ["Strip", "axis_score", "find_axis", "rectify", "identity_strip"]


@dataclass(frozen=True)
class Strip:
    """Rectangle along the kerb axis in working-image pixels (``angle_deg`` in (-90, 90]:
    the strip runs left to right, or top to bottom when vertical).

    Strip pixel ``(x, y)`` (``width`` x ``height`` pixels, ``step`` working pixels each)
    is the working-image point ``origin + step * (x * axis + y * normal)`` with
    ``axis = (cos a, sin a)``, ``normal = (-sin a, cos a)``, ``a = angle_deg``
    (image coordinates, y down: 90 = the kerb runs top to bottom).
    """

    angle_deg: float
    origin: tuple[float, float]
    step: float
    width: int
    height: int

    def to_image(self, pts) -> np.ndarray:
        """Strip pixels (n, 2) -> working-image pixels (n, 2)."""
        p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        a = np.deg2rad(self.angle_deg)
        ax, ay = np.cos(a), np.sin(a)
        x = self.origin[0] + self.step * (p[:, 0] * ax - p[:, 1] * ay)
        y = self.origin[1] + self.step * (p[:, 0] * ay + p[:, 1] * ax)
        return np.stack([x, y], axis=1)


def identity_strip(shape) -> Strip:
    """The working image itself (the horizontal pipeline, no search)."""
    h, w = shape
    return Strip(0.0, (0.0, 0.0), 1.0, w, h)


def _rotated(image: np.ndarray, angle_deg: float):
    """``image`` rotated so that direction ``angle_deg`` is horizontal, on a canvas that
    holds all of it: (rotated, valid mask, 2x3 affine image -> canvas)."""
    h, w = image.shape
    m = cv2.getRotationMatrix2D((w / 2, h / 2), angle_deg, 1.0)
    cos, sin = abs(m[0, 0]), abs(m[0, 1])
    cw, ch = int(np.ceil(w * cos + h * sin)), int(np.ceil(w * sin + h * cos))
    m[0, 2] += cw / 2 - w / 2
    m[1, 2] += ch / 2 - h / 2
    rot = cv2.warpAffine(image, m, (cw, ch), flags=cv2.INTER_LINEAR, borderValue=0.0)
    mask = cv2.warpAffine(np.ones_like(image), m, (cw, ch), flags=cv2.INTER_NEAREST)
    return rot, mask, m


def axis_score(image: np.ndarray, angle_deg: float, params: VisionParams = DEFAULT_PARAMS):
    """(score, band row, band half-height, rotation affine): how strongly a band runs along
    ``angle_deg``. Score = best row mean of the along-axis local standard deviation of
    ``image`` (valid pixels only) minus the median row mean."""
    rot, mask, m = _rotated(image, angle_deg)
    h, w = image.shape
    win = max(3, int(round(params.band_window_frac * w)) | 1)
    k = (win, 3)
    s0 = cv2.blur(mask, k)
    s1 = cv2.blur(rot * mask, k)
    s2 = cv2.blur(rot * rot * mask, k)
    ok = (s0 > 0.6) & (mask > 0)
    safe = np.where(ok, s0, 1.0)
    mean = s1 / safe
    std = np.sqrt(np.maximum(s2 / safe - mean * mean, 0.0))
    n = ok.sum(axis=1)
    need = params.orient_min_run * min(h, w)
    row = np.where(n >= need, (std * ok).sum(axis=1) / np.maximum(n, 1), np.nan)
    if not np.isfinite(row).any():
        return -np.inf, 0.0, 1.0, m
    filled = np.where(np.isfinite(row), row, np.nanmin(row))
    sm = cv2.GaussianBlur(filled.reshape(-1, 1).astype(np.float32), (1, 0), 1.5).ravel()
    sm = np.where(np.isfinite(row), sm, -np.inf)
    base = float(np.nanmedian(row))
    # a short row (a corner of the rotated image) is a small sample: its mean can beat the
    # kerb's row by chance; its excess over the median is discounted by its length
    weight = (n / max(int(n.max()), 1)) ** params.orient_length_weight
    ok_row = np.isfinite(row)
    sm = np.where(ok_row, base + (np.where(ok_row, sm, base) - base) * weight, -np.inf)
    peak = int(np.argmax(sm))
    top = float(sm[peak])
    above = sm >= base + 0.5 * (top - base)
    a = b = peak
    while a > 0 and above[a - 1]:
        a -= 1
    while b < len(sm) - 1 and above[b + 1]:
        b += 1
    return top - base, float(peak), 0.5 * (b - a + 1), m


def find_axis(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> Strip:
    """The kerb's axis angle and the strip along it, from the grey working image."""
    h, w = gray.shape
    f = min(1.0, params.orient_search_width / w)
    size = (max(16, int(round(w * f))), max(16, int(round(h * f))))
    small = cv2.resize(gray, size, interpolation=cv2.INTER_AREA) if f < 1.0 else gray
    f = small.shape[1] / w
    step = params.orient_coarse_deg
    cands = np.arange(0.0, 180.0, step)
    best = None
    for _ in range(3):
        for a in cands:
            s = axis_score(small, float(a) % 180.0, params)
            if best is None or s[0] > best[1][0]:
                best = (float(a) % 180.0, s)
        step /= 3.0
        cands = best[0] + step * np.array([-2.0, -1.0, 1.0, 2.0])
    angle, (_, row, half, m) = best
    # band centre line: canvas row `row`; back to the working image
    inv = cv2.invertAffineTransform(m)
    p0 = inv @ np.array([0.0, row, 1.0])
    p0 = p0 / f
    return _strip_along(angle, p0, half / f, (h, w), params)


def _strip_along(angle, point, half, shape, params: VisionParams) -> Strip:
    """Strip of ``work_width`` columns along the axis through ``point``, over the part of
    the line whose band (``half`` working pixels each side) lies in the image."""
    h, w = shape
    if angle > 90.0:  # run left to right (top to bottom when vertical): blocks numbered so
        angle -= 180.0
    a = np.deg2rad(angle)
    ax, ay = np.cos(a), np.sin(a)
    nx, ny = -ay, ax
    # parameter range of the line point + t * axis inside the image shrunk by the band
    lo, hi = -np.inf, np.inf
    margin = abs(half) * params.strip_end_margin
    for p, d, size in ((point[0], ax, w), (point[1], ay, h)):
        pad = margin * abs(nx if size == w else ny)
        if abs(d) < 1e-9:
            continue
        t1, t2 = (pad - p) / d, (size - 1 - pad - p) / d
        lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
    if not np.isfinite(lo) or hi - lo < 16:
        lo, hi = -0.5 * max(h, w), 0.5 * max(h, w)
    length = hi - lo
    out_w = int(params.work_width) if params.work_width else int(round(length))
    out_h = int(round(out_w * params.strip_aspect))
    step = length / out_w
    start = (point[0] + lo * ax, point[1] + lo * ay)
    origin = (start[0] - 0.5 * out_h * step * nx, start[1] - 0.5 * out_h * step * ny)
    return Strip(float(angle), (float(origin[0]), float(origin[1])), float(step), out_w, out_h)


def rectify(image: np.ndarray, strip: Strip, *, fill: float | None = None) -> np.ndarray:
    """The strip of ``image`` (working resolution, float32), bilinear. Outside the image:
    the nearest border pixel, or ``fill`` (a reflection would draw a second kerb)."""
    a = np.deg2rad(strip.angle_deg)
    c, s = strip.step * np.cos(a), strip.step * np.sin(a)
    m = np.array([[c, -s, strip.origin[0]], [s, c, strip.origin[1]]])  # strip -> image
    return cv2.warpAffine(
        image,
        m,
        (strip.width, strip.height),
        flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
        borderMode=cv2.BORDER_REPLICATE if fill is None else cv2.BORDER_CONSTANT,
        borderValue=0.0 if fill is None else float(fill),
    )
