# SPDX-License-Identifier: MIT
"""Block limits along the curb band and the ternary value of each block (Figure 8).

Limits: the prepared image, averaged over the rows of the rectified band, peaks at
every vertical limit between two blocks. The limits are the chain of peaks with
the most evidence whose spacing changes slowly (see :func:`find_limits`), so worn
patches inside a block, which give peaks at random spacings, do not cut it.

Ternary value (Figure 8): intensities are first normalised between the local
black and white levels of the band (so that shadow, glare and low contrast do not
move the thresholds); then a pixel counts as black at or below ``black_max``, white
at or above ``white_min``; a block whose pixels are in majority white is 1, in
majority black -1, otherwise 0 (vague or partially erased).
"""

from __future__ import annotations

import cv2
import numpy as np

from octofuzz.vision.params import DEFAULT_PARAMS, VisionParams

__all__ = [
    "find_limits",
    "normalise_band",
    "ternary_value",
]


def _smooth(profile: np.ndarray, sigma: float) -> np.ndarray:
    if sigma < 0.3:
        return profile.astype(np.float64)
    p = profile.astype(np.float32).reshape(1, -1)
    return cv2.GaussianBlur(p, (0, 0), sigmaX=sigma, borderType=cv2.BORDER_REFLECT)[0].astype(
        np.float64
    )


def find_limits(
    profile: np.ndarray, params: VisionParams = DEFAULT_PARAMS
) -> tuple[list[int], float]:
    """Block limits (columns; the first is 0, the last ``len(profile)``) and the block width.

    Segment ``k`` is ``[limits[k], limits[k+1])``. The interior limits are the chain of
    columns that maximises the summed edge evidence (the profile scaled so that its
    ``limit_baseline_pct`` percentile is 0 and its maximum 1, minus ``limit_cost``) under
    the constraint that each gap is within ``min_block_frac`` .. ``max_block_frac`` of
    the width and differs from the previous gap by at most a factor ``gap_ratio``
    (perspective makes the blocks shrink slowly, never jump): a dynamic programme over
    (column, gap) with gaps on a geometric grid. Hand-written: neither OpenCV nor
    scipy (``find_peaks`` only bounds a fixed minimum distance) finds a chain of peaks
    whose spacing may drift but not jump. Each change of gap costs ``gap_change_cost``
    x (its log ratio / log ``gap_ratio``) ^ ``gap_change_power``: without it, two weak
    limits (a worn block's: bare concrete against its neighbours) can be traded for one
    limit where there is no edge, the gaps growing then shrinking at the hard bound (two
    blocks merged), which a regular chain would not pay. Border segments narrower than
    ``edge_block_min`` of their neighbour are dropped.
    """
    n = len(profile)
    p = _smooth(profile, params.limit_smooth_px * n / 640.0)
    base = np.percentile(p, params.limit_baseline_pct)
    evidence = (p - base) / max(float(p.max() - base), 1e-12) - params.limit_cost
    g_min = max(3.0, params.min_block_frac * n)
    g_max = max(g_min * 1.5, params.max_block_frac * n)
    r = 1.02
    gaps = g_min * r ** np.arange(int(np.log(g_max / g_min) / np.log(r)) + 1)
    gi = np.rint(gaps).astype(int)
    n_g = len(gaps)
    reach = max(1, int(round(np.log(params.gap_ratio) / np.log(r))))
    # window of compatible previous gaps for each gap bin: (n_g, 2*reach+1), clipped
    win = np.clip(np.arange(n_g)[:, None] + np.arange(-reach, reach + 1)[None, :], 0, n_g - 1)
    # a soft cost on every change of gap: perspective changes it slowly and steadily
    steps = np.abs(np.arange(-reach, reach + 1)) / reach
    change_cost = params.gap_change_cost * steps**params.gap_change_power
    neg = -1e18
    score = np.full((n, n_g), neg)
    back_pos = np.full((n, n_g), -1, dtype=np.int64)
    back_gap = np.full((n, n_g), -1, dtype=np.int64)
    # a first limit at column i may follow the left border at any gap >= i
    for k in range(n_g):
        first = np.arange(1, min(n - 1, gi[k] + 1))
        score[first, k] = evidence[first]
    for i in range(1, n - 1):
        row = score[i]
        if row.max() <= neg / 2:
            continue
        cand = row[win] - change_cost[None, :]  # (n_g, 2*reach+1)
        best_j = cand.argmax(axis=1)
        best = cand[np.arange(n_g), best_j]
        nxt = i + gi
        ok = (nxt < n - 1) & (best > neg / 2)
        ks = np.flatnonzero(ok)  # one target (j, k) per gap bin k: no index collides
        js = nxt[ks]
        vals = best[ks] + evidence[js]
        better = vals > score[js, ks]
        ks, js = ks[better], js[better]
        score[js, ks] = vals[better]
        back_pos[js, ks] = i
        back_gap[js, ks] = win[ks, best_j[ks]]
    # the last limit must be followed by the right border within its gap
    end_ok = (n - np.arange(n))[:, None] <= np.ceil(gaps * params.gap_ratio)[None, :]
    final = np.where(end_ok, score, neg)
    if final.max() <= neg / 2:
        return [0, n], float(n)
    j, k = np.unravel_index(int(np.argmax(final)), final.shape)
    chain = []
    while j >= 0:
        chain.append(int(j))
        j, k = back_pos[j, k], back_gap[j, k]
    chain.reverse()
    limits = [0, *chain, n]
    widths = np.diff(limits)
    width = float(np.median(widths[1:-1])) if len(widths) > 2 else float(n)
    if len(limits) > 2 and limits[1] - limits[0] < params.edge_block_min * (limits[2] - limits[1]):
        limits = limits[1:]
    if len(limits) > 2 and limits[-1] - limits[-2] < params.edge_block_min * (
        limits[-2] - limits[-3]
    ):
        limits = limits[:-1]
    return limits, width


def normalise_band(
    band_gray: np.ndarray, width: float, params: VisionParams = DEFAULT_PARAMS
) -> np.ndarray:
    """Band intensities rescaled so the local black level is 0 and the white level 1.

    Levels are percentiles ``norm_percentiles`` of the band over a sliding window of
    ``norm_window_blocks`` block widths; where the local span is below
    ``min_contrast`` the band-wide levels are used. Where the window is cut by an end of
    the strip, its span (white level minus black level) is at least ``norm_end_span``
    of the band-wide span: the window is sized by the median block width, and under
    perspective the blocks at the near end are wider, so a worn block there may have
    only its black neighbour in its cut window, whose white level is then the worn
    block's own bare concrete (read as white); inside the strip the window holds an
    intact white block on at least one side. Output float32,
    clipped to [0, 1].
    """
    rows, n = band_gray.shape
    plo, phi = params.norm_percentiles
    g_lo, g_hi = np.percentile(band_gray, (plo, phi))
    step = max(1, int(width / 4))
    centres = np.arange(0, n, step)
    half = max(2, int(params.norm_window_blocks * width / 2))
    lows, highs = [], []
    for c in centres:
        win = band_gray[:, max(0, c - half) : min(n, c + half + 1)]
        lo, hi = np.percentile(win, (plo, phi))
        if hi - lo < params.min_contrast:
            lo, hi = g_lo, g_hi
        cut = c - half < 0 or c + half + 1 > n
        if cut and hi - lo < params.norm_end_span * (g_hi - g_lo):
            hi = lo + params.norm_end_span * (g_hi - g_lo)
        lows.append(lo)
        highs.append(hi)
    x = np.arange(n)
    lo_x = np.interp(x, centres, lows)
    hi_x = np.interp(x, centres, highs)
    span = np.maximum(hi_x - lo_x, 1e-3)
    return np.clip((band_gray - lo_x[None, :]) / span[None, :], 0.0, 1.0).astype(np.float32)


def ternary_value(pixels: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> int:
    """Figure 8's majority heuristic on a block's pixels (values in [0, 1], 1 = white).

    1 if more than ``majority`` of the pixels are >= ``white_min``, -1 if more than
    ``majority`` are <= ``black_max``, else 0.
    """
    v = np.asarray(pixels, dtype=np.float64).ravel()
    if v.size == 0:
        return 0
    white = np.count_nonzero(v >= params.white_min) / v.size
    black = np.count_nonzero(v <= params.black_max) / v.size
    if white > params.majority:
        return 1
    if black > params.majority:
        return -1
    return 0
