# SPDX-License-Identifier: MIT
"""The whole front-end: image -> prepared image -> kerb axis -> rectified strip -> band
-> blocks -> ternary -> decisions.

:func:`analyse_image` returns a :class:`VisionResult`; :meth:`VisionResult.to_json`
is the JSON printed by ``octofuzz vision``: blocks numbered along the kerb axis, each
with ``center`` [x, y] and ``polygon`` (4 corners [x, y]) in pixels of the *input*
image, plus ``x0`` / ``x1`` (where the block's limits cross the band's centre line,
columns, x1 exclusive) and ``y0`` / ``y1`` (the band's top and bottom rows at the
block's centre): for a kerb running left to right these are the block's columns and
rows. ``angle_deg`` is the kerb axis in [0, 180) degrees (image coordinates, y down).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from octofuzz.vision.band import Band, band_lighting, locate_band, sample_band
from octofuzz.vision.decide import TripleRecall, decide_blocks
from octofuzz.vision.image_io import to_gray
from octofuzz.vision.orient import Strip, find_axis, identity_strip, rectify
from octofuzz.vision.params import DEFAULT_PARAMS, METHODS, VisionParams
from octofuzz.vision.prepare import prepare
from octofuzz.vision.segment import find_limits, normalise_band, ternary_value

__all__ = ["VisionResult", "analyse_image", "working_image"]


@dataclass
class VisionResult:
    """Result of one image; ``blocks`` are dicts with the JSON keys."""

    method: str
    width: int
    height: int
    scale: tuple[float, float]  # input pixels per working pixel (x, y)
    strip: Strip  # the rectified strip along the kerb, in working pixels
    band: Band  # in strip pixels
    block_width_px: float  # in input pixels
    blocks: list[dict]
    triples: list[TripleRecall]
    prepared: np.ndarray = field(repr=False)  # rectified strip, float32 [0, 1]

    @property
    def angle_deg(self) -> float:
        """Kerb axis in the input image, [0, 180) degrees: the strip's angle plus the tilt
        of the band's fitted centre line in the strip (at its middle), in input pixels."""
        xm = 0.5 * self.strip.width
        ends = self.to_input(
            [
                (xm - 1.0, float(self.band.centre(xm - 1.0))),
                (xm + 1.0, float(self.band.centre(xm + 1.0))),
            ]
        )
        d = ends[1] - ends[0]
        return float(np.degrees(np.arctan2(d[1], d[0]))) % 180.0

    def to_input(self, pts) -> np.ndarray:
        """Strip pixels (n, 2) -> input-image pixels (n, 2)."""
        return self.strip.to_image(pts) * np.asarray(self.scale)[None, :]

    def to_json(self, image: str) -> dict:
        return {
            "image": image,
            "method": self.method,
            "width": self.width,
            "height": self.height,
            "angle_deg": round(self.angle_deg, 2),
            "block_width_px": round(self.block_width_px, 2),
            "blocks": self.blocks,
            "triples": [
                {
                    "start": t.start,
                    "vector": list(t.vector),
                    "state": list(t.state),
                    "iterations": t.iterations,
                    "converged": t.converged,
                }
                for t in self.triples
            ],
        }


def limit_profile(prepared_profile: np.ndarray, band_gray: np.ndarray, weight: float):
    """Edge evidence along the band: the prepared image's column profile blended with the
    magnitude of the grey band's column-mean derivative (each scaled to a maximum of 1),
    ``weight`` on the latter. Under motion blur along the kerb the prepared image peaks
    at block centres as much as at limits (the blurred square wave's second derivative);
    the derivative of the intensity still peaks at the limits only."""
    mean = band_gray.mean(axis=0).astype(np.float64)
    grad = np.abs(np.gradient(mean))
    p = prepared_profile.astype(np.float64)
    p = p / max(float(p.max()), 1e-12)
    g = grad / max(float(grad.max()), 1e-12)
    return (1.0 - weight) * p + weight * g


def working_image(gray: np.ndarray, params: VisionParams = DEFAULT_PARAMS) -> np.ndarray:
    """The grey image with its longer side reduced to ``work_width`` pixels (area
    averaging), or as is."""
    h, w = gray.shape
    if params.work_width and max(h, w) > params.work_width:
        f = params.work_width / max(h, w)
        size = (max(16, int(round(w * f))), max(16, int(round(h * f))))
        return cv2.resize(gray, size, interpolation=cv2.INTER_AREA)
    return gray


def analyse_image(
    image_bgr: np.ndarray, method: str = "mexhat", params: VisionParams = DEFAULT_PARAMS
) -> VisionResult:
    """Run the front-end on a uint8 BGR (or grey) image."""
    if method not in METHODS:
        raise ValueError(f"method {method!r}: must be one of {', '.join(METHODS)}")
    gray_full = to_gray(image_bgr)
    height, width = gray_full.shape
    gray = working_image(gray_full, params)
    sx = width / gray.shape[1]
    sy = height / gray.shape[0]
    prepared_full = prepare(gray, method, params)
    band_params = params
    if params.orient:
        strip = find_axis(gray, params)
        gray, prepared = rectify(gray, strip), rectify(prepared_full, strip, fill=0.0)
        band_params = params.with_(band_poly_degree=params.strip_poly_degree)
    else:
        strip, prepared = identity_strip(gray.shape), prepared_full
    cue = gray if params.orient and params.strip_band_cue == "grey" else prepared
    band = locate_band(cue, band_params, gray)
    rows = max(
        8, int(round(2 * params.band_inner * float(np.mean(band.half(np.arange(gray.shape[1]))))))
    )
    band_gray = sample_band(gray, band, params.band_inner, rows)
    band_prep = sample_band(prepared, band, params.band_inner, rows)
    profile = band_prep.mean(axis=0)
    if params.limit_grey_weight > 0:
        profile = limit_profile(profile, band_gray, params.limit_grey_weight)
    limits, bw = find_limits(profile, params)
    if params.illum_correct:
        offsets = np.linspace(-params.band_inner, params.band_inner, rows)
        gain, glare = band_lighting(gray, band, params, offsets)
        # a saturated pixel lost the glare added to it: do not subtract it again
        deglared = np.where(
            band_gray >= params.saturated, band_gray, band_gray - glare[None, :].astype(np.float32)
        )
        band_gray = deglared / gain.astype(np.float32)
    norm = normalise_band(band_gray, bw, params)

    classes = []
    for a, b in zip(limits[:-1], limits[1:], strict=True):
        m = int(round(params.block_margin * (b - a)))
        classes.append(ternary_value(norm[:, a + m : max(a + m + 1, b - m)], params))
    decisions, triples = decide_blocks(
        classes, spec=params.hopfield_spec, mode=params.hopfield_mode
    )

    scale = (sx, sy)
    bounds = np.array([width, height], dtype=np.float64)
    blocks = []
    for i, ((a, b), c, d) in enumerate(
        zip(zip(limits[:-1], limits[1:], strict=True), classes, decisions, strict=True)
    ):
        xc = 0.5 * (a + b - 1)
        strip_pts = [
            (xc, float(band.centre(xc))),  # centre
            (a, float(band.top(a))),  # polygon
            (b, float(band.top(b))),
            (b, float(band.bottom(b))),
            (a, float(band.bottom(a))),
            (a, float(band.centre(a))),  # limits on the centre line
            (b, float(band.centre(b))),
            (xc, float(band.top(xc))),  # top and bottom at the centre
            (xc, float(band.bottom(xc))),
        ]
        pts = strip.to_image(strip_pts) * np.asarray(scale)[None, :]
        inside = np.clip(pts, 0.0, bounds[None, :])
        xs_lim = sorted((pts[5, 0], pts[6, 0]))
        ys_band = sorted((pts[7, 1], pts[8, 1]))
        blocks.append(
            {
                "index": i,
                "x0": int(round(xs_lim[0])),
                "x1": int(round(xs_lim[1])),
                "y0": int(round(ys_band[0])),
                "y1": int(round(ys_band[1])),
                "center": [round(float(v), 1) for v in inside[0]],
                "polygon": [[round(float(x), 1), round(float(y), 1)] for x, y in inside[1:5]],
                "class": int(c),
                "action": d.action,
                "iterations": int(d.iterations),
            }
        )
    return VisionResult(
        method, width, height, scale, strip, band, bw * sx * strip.step, blocks, triples, prepared
    )
