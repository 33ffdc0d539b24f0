# SPDX-License-Identifier: MIT
"""octofuzz.golden.mexhat_fixed: the integer Mexican hat against a naive model and the float one."""

from __future__ import annotations

import json
import math

import cv2
import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.golden.mexhat_fixed import (
    isqrt_raw,
    mexhat_constants,
    mexhat_fixed_raw,
    to_pixels_raw,
)
from octofuzz.vision.dataset import draw_curb_scene
from octofuzz.vision.image_io import to_gray
from octofuzz.vision.params import DEFAULT_PARAMS
from octofuzz.vision.prepare import _gaussian_1d, mexican_hat

C = mexhat_constants()


def test_kernels_are_the_float_kernels_quantised():
    one = 1 << C.coef_frac_bits
    for sigma, a, b in zip(C.sigmas_px, C.a_raw, C.b_raw, strict=True):
        a, b = np.array(a), np.array(b)
        assert a.sum() == one and b.sum() == 0
        assert (a == a[::-1]).all() and (b == b[::-1]).all()
        # the float pipeline's own kernels (float32, prepare.py) as the reference
        g0 = _gaussian_1d(sigma, 0).astype(np.float64)
        mh = -(sigma**2) * _gaussian_1d(sigma, 2).astype(np.float64)
        assert len(g0) == len(a)
        c = len(a) // 2
        off = np.arange(len(a)) != c  # the centre tap carries the sum correction
        assert np.abs(a - g0 * one)[off].max() <= 0.5 + 1e-3
        assert np.abs(b - mh * one)[off].max() <= 0.5 + 1e-3
        assert abs(a[c] - g0[c] * one) <= len(a) / 2 and abs(b[c] - mh[c] * one) <= len(b) / 2
    assert C.halves == (6, 12, 24) and C.half == 24


def test_constants_refuse_a_bad_scale():
    with pytest.raises(ValueError, match=r"sigmas_px \(0.2,\): each must lie in \[0.5, 32\]"):
        mexhat_constants((0.2,))


def _naive(p: np.ndarray) -> np.ndarray:
    """Pixel by pixel, Python integers, replicated borders, math.isqrt."""
    h, w = p.shape

    def px(y, x):
        return int(p[min(max(y, 0), h - 1), min(max(x, 0), w - 1)])

    def rshift(v, s):
        return (v + (1 << (s - 1))) // (1 << s)

    out = np.zeros((h, w), dtype=np.int64)
    for y in range(h):
        for x in range(w):
            energy = 0
            for a, b in zip(C.a_raw, C.b_raw, strict=True):
                hs = len(a) // 2
                total = 0
                for dx in range(-hs, hs + 1):
                    xx = min(max(x + dx, 0), w - 1)
                    va = rshift(sum(a[dy + hs] * px(y + dy, xx) for dy in range(-hs, hs + 1)), 8)
                    vb = rshift(sum(b[dy + hs] * px(y + dy, xx) for dy in range(-hs, hs + 1)), 8)
                    total += b[dx + hs] * va + a[dx + hs] * vb
                energy += rshift(total, 12) ** 2
            out[y, x] = math.isqrt(energy)
    return out


@pytest.mark.slow
def test_integer_model_equals_the_naive_model():
    rng = np.random.default_rng(3)
    p = rng.integers(0, 256, size=(9, 11))
    p[:, :4] = 255  # a strong edge as well as noise
    assert (mexhat_fixed_raw(p, C) == _naive(p)).all()


def test_isqrt_is_floor_sqrt():
    rng = np.random.default_rng(0)
    top = (1 << C.energy_bits) - 1
    e = np.concatenate([[0, 1, 2, 3, 4, top], rng.integers(0, top, 5000)])
    k = rng.integers(0, 1 << (C.energy_bits // 2), 500)
    e = np.concatenate([e, k * k, np.maximum(k * k - 1, 0)])
    assert (isqrt_raw(e, C.energy_bits) == np.array([math.isqrt(int(v)) for v in e])).all()


def test_worst_case_images_stay_inside_the_declared_widths():
    yy, xx = np.mgrid[0:64, 0:64]
    for p in (255 * ((yy + xx) % 2), 255 * ((yy // 3 + xx // 3) % 2), 255 * (xx >= 32)):
        mag, r = mexhat_fixed_raw(p, C, responses=True)
        assert np.abs(r).max() < 1 << (C.response_bits - 1)
        assert mag.max() < 1 << C.magnitude_bits
        assert (r * r).sum(axis=0).max() < 1 << C.energy_bits


def test_flat_image_gives_zero():
    assert (mexhat_fixed_raw(np.full((20, 30), 200), C) == 0).all()


def test_pixels_round_half_up_and_clamp():
    g = np.array([[0.0, 1.0, 0.5 / 255, 0.49 / 255, 1.2, -0.1]])
    assert to_pixels_raw(g).tolist() == [[0, 255, 1, 0, 255, 0]]


def test_fixed_filter_follows_the_float_filter_inside_the_frame():
    # borders differ on purpose (replicated vs reflected), so compare the interior;
    # measured max 0.0045 of the [0, 1] range on this image
    gray = to_gray(draw_curb_scene(1, 0, 640, 360).image)
    fixed = mexican_hat(gray, DEFAULT_PARAMS.with_(mexhat_filter="fixed"))
    float_ = mexican_hat(gray, DEFAULT_PARAMS)
    inner = np.s_[30:-30, 30:-30]
    assert np.abs(fixed - float_)[inner].max() < 0.01
    assert np.abs(fixed - float_).max() > 0.0  # the two are different computations


@pytest.mark.slow
def test_vision_cli_runs_with_the_fixed_filter(tmp_path, capsys):
    img = tmp_path / "curb.png"
    cv2.imwrite(str(img), draw_curb_scene(3, 0, 640, 360).image)
    actions = {}
    for filt in ("float", "fixed"):
        assert main(["vision", str(img), "--filter", filt, "--out", str(tmp_path)]) == 0
        doc = json.loads(capsys.readouterr().out)
        actions[filt] = [(b["class"], b["action"]) for b in doc["blocks"]]
    assert actions["fixed"] == actions["float"] and len(actions["fixed"]) >= 6
