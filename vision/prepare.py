# SPDX-License-Identifier: MIT
"""The paper's two preparation methods (section 4, Figure 7): edge/texture images.

- :func:`gabor_pca` (Figure 7-b): a Gabor filter bank (OpenCV ``getGaborKernel`` +
  ``filter2D``), local energy of each quadrature pair, reduced to one image by the
  first principal component (numpy SVD).
- :func:`mexican_hat` (Figure 7-c): the Mexican hat (negative, scale-normalised
  Laplacian of Gaussian) at dyadic scales, each at the full resolution of the
  image (a stationary, undecimated transform), combined as the RMS over scales.
  Hand-written because OpenCV has no Mexican-hat kernel and PyWavelets' ``mexh``
  is a continuous wavelet only (no stationary transform); the LoG is written as
  two separable passes (``cv2.sepFilter2D``), which is exact and fast.

:func:`mexican_hat_fixed` is the same transform computed by the integer model of the
hardware core (:mod:`octofuzz.golden.mexhat_fixed`), scaled to [0, 1] the same way.

All return float32 images of the input's size, scaled to [0, 1] (1st and 99.5th
percentiles), high where edges and texture are strong.
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np

from octofuzz.golden.mexhat_fixed import mexhat_constants, mexhat_fixed_raw, to_pixels_raw
from octofuzz.vision.params import DEFAULT_PARAMS, MEXHAT_FILTERS, VisionParams

__all__ = [
    "gabor_pca",
    "mexican_hat",
    "mexican_hat_fixed",
    "mexhat_sigmas",
    "prepare",
    "length_scale",
]


def length_scale(size_px: int) -> float:
    """Factor applied to every length parameter (the defaults are for an image whose longer
    side is 640 pixels)."""
    return size_px / 640.0


def _unit_range(image: np.ndarray) -> np.ndarray:
    lo, hi = np.percentile(image[::4, ::4], (1.0, 99.5))
    if hi - lo < 1e-9:
        return np.zeros_like(image, dtype=np.float32)
    return np.clip((image - lo) / (hi - lo), 0.0, 1.0).astype(np.float32)


def gabor_features(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """Gabor local energies, float32 (h, w, n_wavelengths * n_orientations)."""
    scale = length_scale(max(gray.shape))
    feats = []
    for wavelength in params.gabor_wavelengths_px:
        lam = max(wavelength * scale, 2.5)
        sigma = 0.56 * lam
        half = int(np.ceil(3.0 * sigma))
        size = (2 * half + 1, 2 * half + 1)
        for k in range(params.gabor_orientations):
            theta = np.pi * k / params.gabor_orientations
            even = cv2.getGaborKernel(size, sigma, theta, lam, params.gabor_gamma, 0.0, cv2.CV_32F)
            odd = cv2.getGaborKernel(
                size, sigma, theta, lam, params.gabor_gamma, np.pi / 2, cv2.CV_32F
            )
            even -= even.mean()  # zero DC: flat regions give no response
            norm = np.abs(even).sum()
            re = cv2.filter2D(gray, cv2.CV_32F, even / norm, borderType=cv2.BORDER_REFLECT)
            im = cv2.filter2D(gray, cv2.CV_32F, odd / norm, borderType=cv2.BORDER_REFLECT)
            energy = cv2.magnitude(re, im)
            feats.append(cv2.GaussianBlur(energy, (0, 0), params.gabor_energy_smooth * lam))
    return np.stack(feats, axis=-1)


def gabor_pca(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """Figure 7-b: Gabor energies projected on their first principal component."""
    feats = gabor_features(gray, params)
    h, w, n = feats.shape
    flat = feats.reshape(-1, n)
    mean = flat.mean(axis=0)
    std = flat.std(axis=0) + 1e-6
    rng = np.random.default_rng(params.pca_seed)
    take = min(params.pca_samples, flat.shape[0])
    sample = (flat[rng.choice(flat.shape[0], take, replace=False)] - mean) / std
    _, _, vt = np.linalg.svd(sample, full_matrices=False)
    axis = vt[0]
    if axis.sum() < 0:  # orient PC1 so that more energy means a higher value
        axis = -axis
    projected = ((flat - mean) / std) @ axis.astype(np.float32)
    return _unit_range(projected.reshape(h, w))


def _gaussian_1d(sigma: float, order: int) -> np.ndarray:
    half = int(np.ceil(4.0 * sigma))
    x = np.arange(-half, half + 1, dtype=np.float64)
    g = np.exp(-0.5 * (x / sigma) ** 2)
    g /= g.sum()
    if order == 2:
        g = g * (x**2 - sigma**2) / sigma**4
        g -= g.mean()  # a second derivative kernel sums to zero
    return g.astype(np.float32)


def mexhat_sigmas(
    shape: tuple[int, int], params: VisionParams = DEFAULT_PARAMS
) -> tuple[float, ...]:
    """The scales (pixels) of the Mexican hat on an image of ``shape`` (rows, columns)."""
    scale = length_scale(max(shape))
    return tuple(max(s * scale, 0.7) for s in params.mexhat_sigmas_px)


def mexican_hat(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """Figure 7-c: RMS over scales of the undecimated Mexican-hat transform."""
    if params.mexhat_filter == "fixed":
        return mexican_hat_fixed(gray, params)
    if params.mexhat_filter not in MEXHAT_FILTERS:
        raise ValueError(f"mexhat_filter {params.mexhat_filter!r}: must be 'float' or 'fixed'")
    acc = np.zeros(gray.shape, dtype=np.float32)
    sigmas = mexhat_sigmas(gray.shape, params)
    for sigma in sigmas:
        g0 = _gaussian_1d(sigma, 0)
        g2 = _gaussian_1d(sigma, 2)
        dxx = cv2.sepFilter2D(gray, cv2.CV_32F, g2, g0, borderType=cv2.BORDER_REFLECT)
        dyy = cv2.sepFilter2D(gray, cv2.CV_32F, g0, g2, borderType=cv2.BORDER_REFLECT)
        response = -(sigma**2) * (dxx + dyy)  # Mexican hat = -sigma^2 * LoG
        acc += response * response
    return _unit_range(np.sqrt(acc / len(sigmas)))


_constants = lru_cache(maxsize=8)(mexhat_constants)


def mexican_hat_fixed(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """The Mexican hat of the hardware core: integer magnitude M of the u8 image, in [0, 1].

    The scaling to [0, 1] (percentiles of the whole frame) is the software's part, as
    for the float filter; M is proportional to the RMS response (the factor drops out).
    """
    magnitude = mexhat_fixed_raw(to_pixels_raw(gray), _constants(mexhat_sigmas(gray.shape, params)))
    return _unit_range(magnitude.astype(np.float32))


def prepare(gray: np.ndarray, method: str, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """The prepared (edge/texture) image of ``method`` ("gabor" or "mexhat")."""
    if method == "gabor":
        return gabor_pca(gray, params)
    if method == "mexhat":
        return mexican_hat(gray, params)
    raise ValueError(f"method {method!r}: must be 'gabor' or 'mexhat'")
