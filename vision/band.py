# SPDX-License-Identifier: MIT
"""Curb-band localisation: where, row-wise, the painted curb runs across the image.

The painted blocks make the prepared (edge/texture) image alternate along the
band: strong at every block limit, weak inside a block. A uniform texture
(asphalt, grass, concrete) gives a prepared image that is high but *even*
along a row. So the cue is the local standard deviation of the prepared image
along x (window ``band_window_frac`` of the width): in each sampled column the
band is the run of rows around the maximum where the cue stays above
``band_level`` of it. The centre line is fitted by a degree-2 polynomial
(straight, tilted, curved curbs) and the half height by a line (perspective),
each with outlier rejection.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy.ndimage import median_filter

from octofuzz.vision.params import DEFAULT_PARAMS, VisionParams

__all__ = [
    "Band",
    "band_cue",
    "locate_band",
    "refine_band",
    "band_lighting",
    "sample_band",
]


@dataclass(frozen=True)
class Band:
    """Band geometry in working-image pixels: ``centre(x)`` and ``half(x)`` polynomials
    (numpy ``polyval`` coefficients, highest power first)."""

    centre_coef: tuple[float, ...]
    half_coef: tuple[float, ...]

    def centre(self, x) -> np.ndarray:
        return np.polyval(self.centre_coef, np.asarray(x, dtype=np.float64))

    def half(self, x) -> np.ndarray:
        return np.maximum(np.polyval(self.half_coef, np.asarray(x, dtype=np.float64)), 1.0)

    def top(self, x) -> np.ndarray:
        return self.centre(x) - self.half(x)

    def bottom(self, x) -> np.ndarray:
        return self.centre(x) + self.half(x)


def band_cue(prepared: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """Local standard deviation of the prepared image along x, float32 (h, w)."""
    w = prepared.shape[1]
    win = max(3, int(round(params.band_window_frac * w)) | 1)
    kernel = (win, 3)
    mean = cv2.blur(prepared, kernel, borderType=cv2.BORDER_REFLECT)
    mean_sq = cv2.blur(prepared * prepared, kernel, borderType=cv2.BORDER_REFLECT)
    return np.sqrt(np.maximum(mean_sq - mean * mean, 0.0))


def _robust_polyfit(x, y, degree, rounds=3):
    """Least squares with 3-MAD outlier rejection (hand-written: ``numpy.polyfit`` has no
    rejection and ``cv2.fitLine`` fits lines only)."""
    keep = np.ones(len(x), bool)
    coef = np.polyfit(x, y, degree)
    for _ in range(rounds):
        r = y - np.polyval(coef, x)
        mad = np.median(np.abs(r[keep] - np.median(r[keep]))) * 1.4826
        new_keep = np.abs(r) <= max(3.0 * mad, 2.0)
        if new_keep.sum() <= degree + 2 or (new_keep == keep).all():
            break
        keep = new_keep
        coef = np.polyfit(x[keep], y[keep], degree)
    return coef


def locate_band(
    prepared: np.ndarray, params: VisionParams = DEFAULT_PARAMS, gray: np.ndarray | None = None
) -> Band:
    """Fit the band from the prepared image (working resolution); with ``gray``, refine
    its top and bottom on the intensity edges (:func:`refine_band`)."""
    h, w = prepared.shape
    cue = band_cue(prepared, params)
    cols = np.linspace(0, w - 1, params.band_columns).round().astype(int)
    min_h = params.band_min_height_frac * h
    xs, centres, halves = [], [], []
    for x in cols:
        c = cue[:, x]
        peak = int(np.argmax(c))
        base = float(np.median(c))
        thr = base + params.band_level * (float(c[peak]) - base)
        above = c >= thr
        top = peak
        while top > 0 and above[top - 1]:
            top -= 1
        bot = peak
        while bot < h - 1 and above[bot + 1]:
            bot += 1
        if bot - top + 1 < min_h:
            continue
        xs.append(float(x))
        centres.append(0.5 * (top + bot))
        halves.append(0.5 * (bot - top + 1))
    if len(xs) < 4:
        return Band((float(h) / 2,), (float(h) / 8,))
    xs_a, c_a, h_a = np.array(xs), np.array(centres), np.array(halves)
    degree = min(params.band_poly_degree, len(xs) - 2)
    centre_coef = _robust_polyfit(xs_a, c_a, degree)
    half_coef = _robust_polyfit(xs_a, h_a, 1)
    band = Band(tuple(float(v) for v in centre_coef), tuple(float(v) for v in half_coef))
    if gray is not None and params.band_refine > 0:
        band = refine_band(gray, band, params)
    return band


def refine_band(gray: np.ndarray, band: Band, params: VisionParams = DEFAULT_PARAMS) -> Band:
    """Move the band's top and bottom to the strongest horizontal intensity edge within
    ``band_refine`` half-heights of them, never closer than a quarter half-height to the
    centre line (edge strength = |d/dy| of the grey image averaged
    over a short run of columns; the sign alternates with the block colours), then refit."""
    h, w = gray.shape
    gy = np.abs(cv2.Sobel(gray, cv2.CV_32F, 0, 1, ksize=3))
    run = max(3, int(w / params.band_columns) | 1)
    gy = cv2.blur(gy, (run, 1), borderType=cv2.BORDER_REFLECT)
    cols = np.linspace(0, w - 1, params.band_columns).round().astype(int)
    xs, tops, bots = [], [], []
    for x in cols:
        c, hh = float(band.centre(x)), float(band.half(x))
        found = []
        r = params.band_refine * hh
        for lo_f, hi_f in (
            (c - hh - r, min(c - hh + r, c - 0.25 * hh)),
            (max(c + hh - r, c + 0.25 * hh), c + hh + r),
        ):
            lo = int(max(0, np.floor(lo_f)))
            hi = int(min(h - 1, np.ceil(hi_f)))
            if hi - lo < 2:
                break
            found.append(lo + int(np.argmax(gy[lo : hi + 1, x])))
        if len(found) == 2 and found[1] - found[0] >= params.band_min_height_frac * h:
            xs.append(float(x))
            tops.append(found[0] + 0.5)  # Sobel peak sits between the two rows
            bots.append(found[1] + 0.5)
    if len(xs) < 6:
        return band
    xs_a, t_a, b_a = np.array(xs), np.array(tops), np.array(bots)
    centre_coef = _robust_polyfit(xs_a, 0.5 * (t_a + b_a), len(band.centre_coef) - 1)
    half_coef = _robust_polyfit(xs_a, 0.5 * (b_a - t_a), 1)
    return Band(tuple(float(v) for v in centre_coef), tuple(float(v) for v in half_coef))


def sample_band(image: np.ndarray, band: Band, inner: float, rows: int) -> np.ndarray:
    """Rectified band: ``rows`` rows from ``centre - inner*half`` to ``centre + inner*half``
    in every column, float32 (rows, w), bilinear."""
    w = image.shape[1]
    x = np.arange(w, dtype=np.float64)
    t = np.linspace(-inner, inner, rows)[:, None]
    map_y = (band.centre(x)[None, :] + t * band.half(x)[None, :]).astype(np.float32)
    map_x = np.broadcast_to(x.astype(np.float32)[None, :], map_y.shape).copy()
    return cv2.remap(image, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def band_lighting(
    gray: np.ndarray,
    band: Band,
    params: VisionParams = DEFAULT_PARAMS,
    rows: np.ndarray | None = None,
):
    """Light on the band: ``(gain, glare)``; ``glare`` per column (w,), ``gain`` per column
    (w,), or per row and column (len(rows), w) for the band rows ``rows`` (offsets from
    the centre line in half-heights, as :func:`sample_band` samples them).

    Read from the surfaces just outside the band (``illum_near`` .. ``illum_far``
    half-heights from the centre line, above and below): their median per column.
    Glare is additive and local: the part of that median above its running median
    over ``glare_window_frac`` of the width (a blob narrower than the window stands
    out, a shadow's step does not). Shadows are multiplicative: ``gain`` = the
    glare-free median over its ``illum_ref_pct`` percentile, at most 1. Both are
    smoothed along x (sigma ``illum_smooth_px``); the band is then corrected as
    ``(band - glare) / gain``.

    A cast shadow's edge is straight but crosses the band at any angle: what the
    surface above the band shows at column ``x`` the surface below shows at ``x - L``.
    With ``illum_align`` each band row reads both sides along the shadow's direction,
    weighted by its distance to them: the lag ``L`` (at most ``illum_max_lag`` of the
    width) is the one that best correlates the two sides' log light, or 0 if that
    correlation is below ``illum_min_corr`` (not one shadow: the same column of both);
    without it the two sides are read in the same column.

    The two readings are combined by ``illum_combine``: "max" (the band is in shadow
    only where *both* sides are: a shadow crossing the band darkens both, a dark patch
    of one side's texture, a blotch of the pavement or an object, only one), or "mean"
    (weighted by the row's distance to each side). A shadow edge running along the kerb
    darkens one side and the band evenly along x, which the local normalisation of
    :func:`~octofuzz.vision.segment.normalise_band` absorbs.
    """
    h, w = gray.shape
    x = np.arange(w)
    centre, half = band.centre(x), band.half(x)
    sigma = params.illum_smooth_px * w / 640.0
    win = max(3, int(params.glare_window_frac * w) | 1)
    gains, glares = {}, []
    for sign in (-1.0, 1.0):
        t = np.linspace(params.illum_near, params.illum_far, 6)[:, None]
        ys = centre[None, :] + sign * t * half[None, :]
        inside = (ys >= 0) & (ys <= h - 1)
        if inside.mean() < 0.5 or not inside.any(axis=0).all():
            continue
        map_y = np.clip(ys, 0, h - 1).astype(np.float32)
        map_x = np.broadcast_to(x.astype(np.float32)[None, :], map_y.shape).copy()
        strip = cv2.remap(gray, map_x, map_y, cv2.INTER_LINEAR)
        med = np.nanmedian(np.where(inside, strip, np.nan), axis=0)
        med = _smooth_row(med, sigma)
        glare = np.zeros(w)
        if params.glare_correct:
            base = median_filter(med, size=win, mode="reflect")
            glare = np.maximum(med - base - params.glare_tolerance, 0.0)
        lit = med - glare
        ref = np.percentile(lit, params.illum_ref_pct)
        if ref <= 1e-3:
            continue
        gains[sign] = np.clip(lit / ref, 0.2, 1.0)
        glares.append(glare)
    if not gains:
        one = np.ones(w) if rows is None else np.ones((len(rows), w))
        return one, np.zeros(w)
    glare = np.mean(glares, axis=0)
    if len(gains) == 1 or not params.illum_align or rows is None:
        gain = _combine(list(gains.values()), params.illum_combine)
        return (gain if rows is None else np.broadcast_to(gain, (len(rows), w)).copy()), glare
    top, bot = gains[-1.0], gains[1.0]
    lag, corr = _shadow_lag(top, bot, int(params.illum_max_lag * w))
    if corr < params.illum_min_corr:  # the two sides' variations are not one shadow's
        lag = 0
    # row offset r (half-heights, + = below): the top line is at -T, the bottom one at +T
    t_mid = 0.5 * (params.illum_near + params.illum_far)
    r = np.asarray(rows, dtype=np.float64)[:, None]
    wb = np.clip((r + t_mid) / (2 * t_mid), 0.0, 1.0)  # weight of the bottom side
    xt = x[None, :] + lag * wb  # where the top line sees the light of (x, r)
    xb = x[None, :] - lag * (1 - wb)
    g_top, g_bot = np.interp(xt, x, top), np.interp(xb, x, bot)
    if params.illum_combine == "max":
        return np.maximum(g_top, g_bot), glare
    return _combine([g_top, g_bot], params.illum_combine, wb), glare


def _combine(gains: list, how: str, w_bottom=None) -> np.ndarray:
    """The light of the two sides (top first) combined: "max", or "mean" (weights
    ``1 - w_bottom`` and ``w_bottom``; equal without them)."""
    if how == "max":
        return np.max(gains, axis=0)
    if how != "mean":
        raise ValueError(f"illum_combine {how!r}: must be 'max' or 'mean'")
    if w_bottom is None or len(gains) == 1:
        return np.mean(gains, axis=0)
    return (1 - w_bottom) * gains[0] + w_bottom * gains[1]


def _shadow_lag(top: np.ndarray, bot: np.ndarray, max_lag: int) -> tuple[int, float]:
    """``(L, r)``: the lag ``L`` (columns) maximising the correlation ``r`` of
    ``log top(u)`` with ``log bot(u - L)`` over at least half of the width; (0, 0)
    when neither side varies (no shadow edge to align)."""
    a, b = np.log(top), np.log(bot)
    if max(a.std(), b.std()) < 0.05 or max_lag < 1:
        return 0, 0.0
    n = len(a)
    best, best_lag = -np.inf, 0
    for lag in range(-max_lag, max_lag + 1):
        # pairs (u, u - lag) inside [0, n)
        u0, u1 = max(0, lag), min(n, n + lag)
        if u1 - u0 < n // 2:
            continue
        x1, x2 = a[u0:u1], b[u0 - lag : u1 - lag]
        x1, x2 = x1 - x1.mean(), x2 - x2.mean()
        den = np.sqrt((x1 * x1).sum() * (x2 * x2).sum())
        c = (x1 * x2).sum() / den if den > 1e-12 else -np.inf
        if c > best:
            best, best_lag = c, lag
    return best_lag, float(best)


def _smooth_row(v: np.ndarray, sigma: float) -> np.ndarray:
    row = np.asarray(v, np.float32).reshape(1, -1)
    return cv2.GaussianBlur(row, (0, 0), sigmaX=sigma, borderType=cv2.BORDER_REFLECT)[0].astype(
        np.float64
    )
