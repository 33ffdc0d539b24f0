# SPDX-License-Identifier: MIT
"""Bit-accurate integer model of the Mexican-hat front end (the contract of hw/mexhat.py).

The float filter (:func:`octofuzz.vision.prepare.mexican_hat`) computes, per scale sigma,
``-sigma^2 (g2(x) g0(y) + g0(x) g2(y))`` (the scale-normalised Laplacian of Gaussian as a sum
of two separable products) and the RMS over scales. This model does the same on integers:
u8 pixels, kernels quantised once by :func:`mexhat_constants`, exact integer sums, two
round-half-up shifts, the sum of squares and its integer square root. Every operation, width
and rounding is listed in docs/vision.md ("Integer Mexican hat"). Integer-only numpy;
every width is a sound worst-case bound, so nothing saturates (and int32 holds every word of
the default scales; int64 is used when a word could be wider).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "MexhatConstants",
    "mexhat_constants",
    "mexhat_fixed_raw",
    "isqrt_raw",
    "to_pixels_raw",
    "DEFAULT_SIGMAS_PX",
    "COEF_FRAC_BITS",
    "VERTICAL_SHIFT",
    "HORIZONTAL_SHIFT",
]

#: Scales of the 640-column working image (``VisionParams.mexhat_sigmas_px``).
DEFAULT_SIGMAS_PX = (1.5, 3.0, 6.0)
#: Fractional bits of every kernel coefficient (``a`` sums to ``2**COEF_FRAC_BITS``).
COEF_FRAC_BITS = 12
#: Round-half-up right shift after the vertical pass (keeps 4 fraction bits of a grey level).
VERTICAL_SHIFT = 8
#: Round-half-up right shift after the horizontal pass (response in 1/16 grey levels).
HORIZONTAL_SHIFT = 12


def _bits_signed(bound: int) -> int:
    """Width of a signed word holding every value in ``[-bound, bound]`` (sign included)."""
    return max(1, int(bound)).bit_length() + 1


def _bits_unsigned(bound: int) -> int:
    return max(1, int(bound).bit_length())


def _float_kernels(sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """The float pipeline's 1-D kernels: g0 (sum 1) and -sigma^2 * g2 (sum 0), offsets -h..h."""
    half = int(np.ceil(4.0 * sigma))
    x = np.arange(-half, half + 1, dtype=np.float64)
    g0 = np.exp(-0.5 * (x / sigma) ** 2)
    g0 /= g0.sum()
    g2 = g0 * (x**2 - sigma**2) / sigma**4
    g2 -= g2.mean()
    return g0, -(sigma**2) * g2


def _quantise(kernel: np.ndarray, total: int, frac_bits: int) -> np.ndarray:
    """round-half-up(k * 2**F) on the magnitude, centre tap moved so the taps sum to ``total``."""
    q = (np.sign(kernel) * np.floor(np.abs(kernel) * 2.0**frac_bits + 0.5)).astype(np.int64)
    c = len(q) // 2
    q[c] += total - int(q.sum())
    return q


def _trim(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop the zero tail taps both kernels share (symmetric, so trim both ends alike)."""
    nz = np.flatnonzero((a != 0) | (b != 0))
    c = len(a) // 2
    half = int(max(abs(nz - c).max(), 0))
    return a[c - half : c + half + 1], b[c - half : c + half + 1]


@dataclass(frozen=True)
class MexhatConstants:
    """Everything the integer model and the RTL share (computed once, here).

    ``a_raw[s]`` / ``b_raw[s]``: the 1-D kernels of scale ``s`` (offsets ``-h_s..h_s``),
    ``a`` = Gaussian g0 (sum ``2**F``), ``b`` = ``-sigma^2 g2`` (sum 0), both symmetric,
    sQ1.F coefficients. ``half`` = largest ``h_s`` (the window is ``2 half + 1`` rows and
    columns); ``*_bits`` are the worst-case widths of each word (signed, sign included,
    except the unsigned pixel, energy and magnitude).
    """

    sigmas_px: tuple[float, ...]
    a_raw: tuple[tuple[int, ...], ...]
    b_raw: tuple[tuple[int, ...], ...]
    half: int
    coef_frac_bits: int
    vertical_shift: int
    horizontal_shift: int
    coef_bits: int
    vertical_bits: int  # va / vb before the shift
    vertical_out_bits: int  # va' / vb' after the shift
    horizontal_bits: int  # h before the shift
    response_bits: int  # r
    energy_bits: int  # E (unsigned)
    magnitude_bits: int  # M (unsigned)

    @property
    def halves(self) -> tuple[int, ...]:
        return tuple(len(a) // 2 for a in self.a_raw)


def mexhat_constants(
    sigmas_px=DEFAULT_SIGMAS_PX,
    *,
    coef_frac_bits: int = COEF_FRAC_BITS,
    vertical_shift: int = VERTICAL_SHIFT,
    horizontal_shift: int = HORIZONTAL_SHIFT,
) -> MexhatConstants:
    """Quantised kernels and worst-case widths for the scales ``sigmas_px`` (pixels)."""
    sigmas = tuple(float(s) for s in sigmas_px)
    if not sigmas or any(not (0.5 <= s <= 32.0) for s in sigmas):
        raise ValueError(f"sigmas_px {sigmas_px!r}: each must lie in [0.5, 32] pixels")
    one = 1 << coef_frac_bits
    a_all, b_all = [], []
    for s in sigmas:
        g0, mh = _float_kernels(s)
        a, b = _trim(_quantise(g0, one, coef_frac_bits), _quantise(mh, 0, coef_frac_bits))
        a_all.append(tuple(int(v) for v in a))
        b_all.append(tuple(int(v) for v in b))
    half = max(len(a) // 2 for a in a_all)
    coef_bound = max(max(abs(v) for v in k) for k in (*a_all, *b_all))
    # bounds: pixel in [0, 255]; a vertical sum is at most 255 * sum|k|, and so on
    v_bound = max(255 * sum(abs(v) for v in k) for k in (*a_all, *b_all))
    rv = 1 << (vertical_shift - 1)
    vo_bound = (v_bound + rv) >> vertical_shift
    h_bound = max(
        vo_bound * (sum(abs(v) for v in a) + sum(abs(v) for v in b))
        for a, b in zip(a_all, b_all, strict=True)
    )
    r_bound = (h_bound + (1 << (horizontal_shift - 1))) >> horizontal_shift
    e_bound = len(sigmas) * r_bound * r_bound
    return MexhatConstants(
        sigmas_px=sigmas,
        a_raw=tuple(a_all),
        b_raw=tuple(b_all),
        half=half,
        coef_frac_bits=coef_frac_bits,
        vertical_shift=vertical_shift,
        horizontal_shift=horizontal_shift,
        coef_bits=_bits_signed(coef_bound),
        vertical_bits=_bits_signed(v_bound + rv),
        vertical_out_bits=_bits_signed(vo_bound),
        horizontal_bits=_bits_signed(h_bound + (1 << (horizontal_shift - 1))),
        response_bits=_bits_signed(r_bound),
        energy_bits=_bits_unsigned(e_bound),
        magnitude_bits=_bits_unsigned(int(np.floor(np.sqrt(e_bound)))),
    )


def to_pixels_raw(gray: np.ndarray) -> np.ndarray:
    """A float grey image in [0, 1] as u8 pixels: ``clamp(floor(255 g + 1/2), 0, 255)``."""
    return np.clip(np.floor(np.asarray(gray, dtype=np.float64) * 255.0 + 0.5), 0, 255).astype(
        np.int64
    )


def _correlate_rows(img: np.ndarray, kernel, axis: int) -> np.ndarray:
    """Exact integer sum of ``kernel[d] * img[clamp(i + d)]`` along ``axis`` (replicate).

    The kernel is symmetric: mirrored taps are added first (as the RTL's pre-adders do).
    """
    half = len(kernel) // 2
    pad = [(0, 0), (0, 0)]
    pad[axis] = (half, half)
    padded = np.pad(img, pad, mode="edge")
    n = img.shape[axis]

    def shifted(k):
        sl = [slice(None), slice(None)]
        sl[axis] = slice(k, k + n)
        return padded[tuple(sl)]

    out = int(kernel[half]) * shifted(half)
    for d in range(1, half + 1):
        coef = int(kernel[half + d])
        if coef:
            out += coef * (shifted(half + d) + shifted(half - d))
    return out


def _round_shift(value: np.ndarray, shift: int) -> np.ndarray:
    """floor(v / 2**shift + 1/2): round half up (toward +inf), arithmetic shift."""
    return (value + (1 << (shift - 1))) >> shift


def isqrt_raw(energy: np.ndarray, bits: int) -> np.ndarray:
    """floor(sqrt(E)) of unsigned ``bits``-bit words, digit by digit (as the RTL does)."""
    e = np.asarray(energy, dtype=np.int64)
    root = np.zeros_like(e)
    rem = np.zeros_like(e)
    for i in reversed(range((bits + 1) // 2)):
        rem = (rem << 2) | ((e >> (2 * i)) & 3)
        trial = (root << 2) | 1
        take = rem >= trial
        rem = np.where(take, rem - trial, rem)
        root = (root << 1) | take.astype(np.int64)
    return root


def mexhat_fixed_raw(
    pixels_raw: np.ndarray, constants: MexhatConstants, *, responses: bool = False
):
    """Integer Mexican hat of u8 ``pixels_raw`` (h, w): the magnitude M (h, w) int64.

    With ``responses=True`` also the per-scale responses ``r`` (scales, h, w).
    """
    p = np.asarray(pixels_raw)
    if p.ndim != 2 or p.min(initial=0) < 0 or p.max(initial=0) > 255:
        raise ValueError("pixels_raw: must be a 2-D array of integers in [0, 255]")
    c = constants
    # int32 when every word (bounds in the constants) fits, else int64: same values
    widest = max(c.vertical_bits, c.horizontal_bits, c.energy_bits + 1)
    p = p.astype(np.int32 if widest <= 31 else np.int64)
    energy = np.zeros(p.shape, dtype=p.dtype)
    rs = []
    for a, b in zip(c.a_raw, c.b_raw, strict=True):
        va = _round_shift(_correlate_rows(p, a, axis=0), c.vertical_shift)
        vb = _round_shift(_correlate_rows(p, b, axis=0), c.vertical_shift)
        h = _correlate_rows(va, b, axis=1) + _correlate_rows(vb, a, axis=1)
        r = _round_shift(h, c.horizontal_shift)
        energy += r * r
        rs.append(r)
    magnitude = isqrt_raw(energy, c.energy_bits)
    if responses:
        return magnitude, np.stack(rs).astype(np.int64)
    return magnitude
