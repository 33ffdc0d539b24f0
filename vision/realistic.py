# SPDX-License-Identifier: MIT
"""Realistic synthetic kerb photographs (``octofuzz dataset curb --realistic``).

The kerb is drawn flat in its own frame (``u`` along the kerb axis, ``v`` across it,
pixels; the band is ``|v| <= band/2``, sidewalk above, road below), then mapped into
the image by a homography ``H = T R S P``:

- ``P`` perspective of a camera above and to the side: foreshortening along the axis
  (``w = 1 + k u``, the scale changes by a factor up to about 1.9 from one end of
  the visible kerb to the other) and a shear ``x += s v`` (block limits slanted by up
  to 12 degrees, as the vertical edges of the kerb face are for a camera off to the side);
- ``S`` scale (band height 10-16 % of the image's smaller side, block length 1.1-1.6
  band heights), ``R`` rotation to any axis angle in [0, 180) degrees, ``T`` position
  (the axis passes within 22 % of the smaller side of the image centre).

In the kerb frame: two faces (the top face lit, the vertical face 82-95 % of it, a dark
arris line between), alternating white / black blocks, bare concrete where paint is
worn (intact blocks up to 20 % in blobs; *worn* blocks 60-90 % or fully), grime
(smudges that darken 5-30 % of the paint by 20-50 %; images tagged ``grime``),
stains (small dark spots), objects on the pavement beside the kerb (litter, leaves,
stones, a drain grate: light, dark and coloured). In the image: cast shadows (a soft
half plane or the shadow of a pole across the kerb, 45-70 % light), colour cast (per
channel gain 0.85-1.15), defocus, motion blur (a line kernel of 0-24 px at 640
columns, any direction; none in 30 % of the images), sensor noise and JPEG at camera
qualities (60-95; 25 % of the images stay PNG).

Labels (per block, in image pixels of the written image): ``center`` [x, y] (centroid
of the visible part), ``polygon`` (the visible part, clipped to the image, 3 to 8
vertices), ``colour`` (white/black: what the block should be), ``worn`` (needs
repainting), ``erased`` (none/partial/full), ``wear``, ``visible`` (share of the block
inside the image), and the expected pipeline answer ``class`` / ``action``. Blocks at
least 70 % visible are in ``blocks`` (numbered along the axis); the others that touch
the image are in ``border_blocks`` (polygons only: a prediction on one of them is
neither scored nor spurious).
"""

from __future__ import annotations

import cv2
import numpy as np

from octofuzz.vision.dataset import CurbScene, _choose_erased, _mask_with_fraction, _smooth_noise

__all__ = ["REALISTIC_VERSION", "draw_realistic_scene", "block_polygons"]

REALISTIC_VERSION = 1
SIDEWALKS = ("concrete", "pavers", "asphalt", "grass")
ROADS = ("asphalt", "concrete")
VISIBLE_MIN = 0.7


def _surface(rng, kind: str, h: int, w: int, scale: float) -> np.ndarray:
    """Ground texture as float32 BGR (h, w, 3), values about 0.2-0.7."""
    fine = _smooth_noise(rng, (h, w), 0.7)
    blot = _smooth_noise(rng, (h, w), 18 * scale)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    if kind == "asphalt":
        g = rng.uniform(0.2, 0.36) + 0.05 * fine + 0.03 * blot
        g = g + 0.12 * (rng.random((h, w)) < 0.01)
        tint = np.array([1.04, 1.0, 0.97], np.float32)
    elif kind == "concrete":
        g = rng.uniform(0.5, 0.7) + 0.02 * fine + 0.05 * blot
        period = max(8.0, rng.uniform(60, 140) * scale)
        joints = ((xx + rng.uniform(-0.4, 0.4) * yy) % period) < max(1.0, 2 * scale)
        g = g - 0.15 * joints
        tint = np.array([0.95, 1.0, 1.04], np.float32)
    elif kind == "pavers":
        g = rng.uniform(0.4, 0.6) + 0.03 * fine + 0.04 * blot
        p = max(6.0, rng.uniform(14, 26) * scale)
        odd = (np.floor(yy / p) % 2) * 0.5 * p
        gaps = ((xx + odd) % (2 * p) < max(1.0, 1.5 * scale)) | (yy % p < max(1.0, 1.5 * scale))
        g = g - 0.18 * gaps
        tint = (
            np.array([0.8, 0.9, 1.1], np.float32) if rng.random() < 0.5 else np.ones(3, np.float32)
        )
    else:  # grass
        clumps = _smooth_noise(rng, (h, w), 3 * scale)
        g = rng.uniform(0.32, 0.5) + 0.08 * fine + 0.06 * clumps + 0.04 * blot
        tint = np.array([0.35, 1.0, 0.55], np.float32)
    return np.asarray(g, np.float32)[..., None] * tint[None, None, :]


def _homography(rng, w: int, h: int, band: float, span: float):
    """Kerb frame -> image homography, axis angle (degrees, [0, 180)) and its draws."""
    angle = float(rng.uniform(0.0, 180.0))
    k = rng.uniform(-0.3, 0.3) / span  # foreshortening per pixel along u
    shear = float(np.tan(np.deg2rad(rng.uniform(-12, 12))))
    p = np.array([[1.0, shear, 0.0], [0.0, 1.0, 0.0], [k, 0.0, 1.0]])
    a = np.deg2rad(angle)
    r = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    off = rng.uniform(-0.22, 0.22) * min(w, h)
    cx, cy = w / 2 - off * np.sin(a), h / 2 + off * np.cos(a)
    cx += rng.uniform(-0.1, 0.1) * w * abs(np.cos(a))  # slide along the axis a little
    t = np.array([[1.0, 0.0, cx], [0.0, 1.0, cy], [0.0, 0.0, 1.0]])
    return t @ r @ p, angle, {"foreshortening": round(float(k * span), 3), "shear": shear}


def _apply(hm: np.ndarray, pts: np.ndarray) -> np.ndarray:
    q = np.c_[pts, np.ones(len(pts))] @ hm.T
    return q[:, :2] / q[:, 2:3]


def block_polygons(hm, limits, half_band):
    """Image quadrilaterals (4, 2) of the blocks between consecutive ``limits`` (u)."""
    quads = []
    for ua, ub in zip(limits[:-1], limits[1:], strict=True):
        corners = np.array(
            [[ua, -half_band], [ub, -half_band], [ub, half_band], [ua, half_band]], float
        )
        quads.append(_apply(hm, corners))
    return quads


def _clip_to_image(quad: np.ndarray, w: int, h: int):
    """(visible polygon (n, 2) or None, visible share of the quad's area)."""
    area = abs(cv2.contourArea(quad.astype(np.float32)))
    rect = np.array([[0, 0], [w, 0], [w, h], [0, h]], np.float32)
    inter, poly = cv2.intersectConvexConvex(quad.astype(np.float32), rect)
    if poly is None or inter <= 0 or area <= 0:
        return None, 0.0
    return poly.reshape(-1, 2).astype(np.float64), float(inter / area)


def _objects(rng, canvas, v_of_row, half_band, scale):
    """Objects on the ground beside the kerb (never on the band), drawn in place."""
    hc, wc = canvas.shape[:2]
    n = int(rng.integers(0, 7))
    kinds = []
    for _ in range(n):
        kind = str(rng.choice(["litter", "leaf", "stone", "grate", "bottle"]))
        side = rng.choice([-1, 1])
        size = rng.uniform(0.25, 0.9) * half_band * 2
        gap = rng.uniform(0.15, 1.2) * half_band
        v = side * (half_band + gap + size / 2)
        row = int(np.argmin(np.abs(v_of_row - v)))
        col = int(rng.integers(0, wc))
        colour = {
            "litter": rng.choice([0.95, 0.9, 0.1]) * np.ones(3),
            "leaf": np.array([0.1, rng.uniform(0.3, 0.5), rng.uniform(0.4, 0.6)]),
            "stone": rng.uniform(0.3, 0.7) * np.ones(3),
            "grate": np.array([0.08, 0.08, 0.1]),
            "bottle": np.array(
                [rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9)]
            ),
        }[kind]
        ax = (int(size * rng.uniform(0.4, 1.0) / 2), int(size * rng.uniform(0.3, 0.6) / 2))
        mask = np.zeros((hc, wc), np.uint8)
        if kind in ("grate", "litter"):
            box = cv2.boxPoints(((col, row), (2 * ax[0], 2 * ax[1]), rng.uniform(0, 180)))
            cv2.fillConvexPoly(mask, box.astype(np.int32), 1)
        else:
            cv2.ellipse(mask, (col, row), ax, rng.uniform(0, 180), 0, 360, 1, -1)
        band_rows = np.abs(v_of_row) <= half_band * 1.05
        mask[band_rows] = 0
        m = mask.astype(bool)
        if kind == "grate":  # bars
            bars = (np.arange(wc)[None, :] // max(2, int(3 * scale))) % 2 == 0
            m_dark = m & bars
            canvas[m] = 0.35
            canvas[m_dark] = colour
        else:
            canvas[m] = colour * (1 + 0.05 * rng.standard_normal((int(m.sum()), 1)))
        kinds.append(kind)
    return kinds


def _motion_kernel(length: float, direction_deg: float) -> np.ndarray:
    size = int(np.ceil(length)) | 1
    k = np.zeros((size, size), np.float32)
    c = size // 2
    d = np.deg2rad(direction_deg)
    for t in np.linspace(-length / 2, length / 2, 4 * size):
        x, y = c + t * np.cos(d), c + t * np.sin(d)
        xi, yi = int(round(x)), int(round(y))
        if 0 <= xi < size and 0 <= yi < size:
            k[yi, xi] += 1
    return k / k.sum()


def draw_realistic_scene(
    seed: int,
    index: int,
    width: int = 640,
    height: int = 360,
    *,
    angle: float | None = None,
    erased: dict[int, str] | None = None,
    clean: bool = False,
) -> CurbScene:
    """Image ``index`` of the realistic set made with ``seed`` (reproducible).

    ``angle`` (degrees) forces the kerb axis; ``erased`` ({labelled block: "partial" |
    "full"}) forces the worn blocks; ``clean`` turns off blur, grime, shadows, objects,
    JPEG and colour cast (tests). ``label["jpeg_quality"]`` is None for a PNG image.
    """
    rng = np.random.default_rng([seed, index, 0x5EA1])
    w, h = width, height
    scale = min(w, h) / 360.0
    band = min(w, h) * rng.uniform(0.10, 0.16)
    block = band * rng.uniform(1.1, 1.6)
    span = 0.5 * float(np.hypot(w, h))
    hm, drawn_angle, persp = _homography(rng, w, h, band, span)
    if angle is not None:  # rotate the drawn scene about the image centre
        c = np.array([[1, 0, w / 2], [0, 1, h / 2], [0, 0, 1]], float)
        d = np.deg2rad(angle - drawn_angle)
        rot = np.array([[np.cos(d), -np.sin(d), 0], [np.sin(d), np.cos(d), 0], [0, 0, 1]])
        hm = c @ rot @ np.linalg.inv(c) @ hm
        drawn_angle = float(angle) % 180.0
    hinv = np.linalg.inv(hm)

    # kerb-frame canvas covering the whole image
    corners = _apply(hinv, np.array([[0, 0], [w, 0], [w, h], [0, h]], float))
    u0, v0 = np.floor(corners.min(axis=0)) - 8
    u1, v1 = np.ceil(corners.max(axis=0)) + 8
    wc, hc = int(u1 - u0), int(v1 - v0)
    if wc * hc > 40 * w * h:  # extreme foreshortening: never with the drawn ranges
        raise RuntimeError("kerb canvas too large")
    vs = v0 + np.arange(hc, dtype=np.float64)
    half = band / 2

    side = str(rng.choice(SIDEWALKS))
    road = str(rng.choice([k for k in ROADS if k != side] or ROADS))
    split_row = int(np.searchsorted(vs, half, side="right"))  # first row below the band
    canvas = np.empty((hc, wc, 3), np.float32)
    canvas[:split_row] = _surface(rng, side, max(split_row, 1), wc, scale)[:split_row]
    canvas[split_row:] = _surface(rng, road, max(hc - split_row, 1), wc, scale)[: hc - split_row]

    # blocks along u: limits every `block`, phase drawn
    phase = rng.uniform(0, block)
    k0 = int(np.floor((u0 - phase) / block)) - 1
    k1 = int(np.ceil((u1 - phase) / block)) + 1
    limits = phase + block * np.arange(k0, k1 + 1)
    quads = block_polygons(hm, limits, half)
    clipped = [_clip_to_image(q, w, h) for q in quads]
    labelled = [i for i, (_, vis) in enumerate(clipped) if vis >= VISIBLE_MIN]
    lo, hi = (labelled[0], labelled[-1] + 1) if labelled else (0, 0)
    n_lab = hi - lo
    erased_lab = _choose_erased(rng, n_lab)
    if erased is not None:
        erased_lab = sorted(i for i in erased if 0 <= i < n_lab)
    first_colour = int(rng.choice([1, -1]))
    grime = bool(rng.random() < 0.45) and not clean

    band_rows = np.flatnonzero(np.abs(vs) <= half)
    r0, r1 = int(band_rows[0]), int(band_rows[-1]) + 1
    nb = r1 - r0
    bare = rng.uniform(0.45, 0.6) + 0.03 * _smooth_noise(rng, (nb, wc), 0.8)
    bare = bare + 0.04 * _smooth_noise(rng, (nb, wc), 6 * scale)
    kerb = np.repeat(bare[..., None], 3, axis=2).astype(np.float32)
    blocks_out, border = [], []
    for k in range(len(limits) - 1):
        colour = first_colour if k % 2 == 0 else -first_colour
        ca = int(np.clip(np.floor(limits[k] - u0), 0, wc))
        cb = int(np.clip(np.floor(limits[k + 1] - u0), 0, wc))
        li = k - lo
        is_lab = lo <= k < hi
        if is_lab and li in erased_lab:
            state = erased.get(li, "full") if erased is not None else None
            state = state or ("partial" if rng.random() < 0.6 else "full")
            wear = 1.0 if state == "full" else float(rng.uniform(0.6, 0.9))
        else:
            state = "none"
            wear = float(rng.uniform(0.0, 0.2)) if rng.random() < 0.35 else 0.0
        if cb > ca:
            level = rng.uniform(0.84, 0.95) if colour == 1 else rng.uniform(0.04, 0.12)
            paint = level + 0.02 * _smooth_noise(rng, (nb, cb - ca), 0.8)
            if grime:
                dirt = _mask_with_fraction(rng, nb, cb - ca, rng.uniform(0.05, 0.3), 5 * scale)
                paint = np.where(dirt, paint * rng.uniform(0.5, 0.8), paint)
                if colour == 1:
                    paint = paint * rng.uniform(0.85, 1.0)
            worn = _mask_with_fraction(rng, nb, cb - ca, wear, 4 * scale)
            seg = kerb[:, ca:cb]
            seg[~worn] = paint[~worn][:, None]
        poly, vis = clipped[k]
        if poly is None:
            continue
        entry = {
            "polygon": [[round(float(x), 1), round(float(y), 1)] for x, y in poly],
        }
        if not is_lab:
            border.append(entry)
            continue
        m = cv2.moments(poly.astype(np.float32))
        centre = [m["m10"] / m["m00"], m["m01"] / m["m00"]] if m["m00"] else poly.mean(0).tolist()
        worn_flag = state != "none"
        blocks_out.append(
            {
                "index": li,
                "center": [round(float(centre[0]), 1), round(float(centre[1]), 1)],
                **entry,
                "colour": "white" if colour == 1 else "black",
                "worn": worn_flag,
                "erased": state,
                "wear": round(wear, 3),
                "visible": round(vis, 3),
                "class": 0 if worn_flag else colour,
                "action": ("paint_white" if colour == 1 else "paint_black")
                if worn_flag
                else "keep",
            }
        )
    # faces: top face lit, vertical face darker, a dark arris between
    split = rng.uniform(0.35, 0.6)
    face_rows = np.arange(nb) >= int(split * nb)
    kerb[face_rows] *= rng.uniform(0.82, 0.95)
    arris = int(split * nb)
    kerb[max(0, arris - 1) : arris + 1] *= 0.8
    if grime and not clean:  # stains: small dark spots anywhere on the kerb
        spots = rng.random((nb, wc)) < 0.002
        spots = cv2.dilate(spots.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        kerb[spots] *= 0.4
    canvas[r0:r1] = kerb
    objects = [] if clean else _objects(rng, canvas, vs, half, scale)

    image = cv2.warpPerspective(
        canvas,
        np.array([[1, 0, -u0], [0, 1, -v0], [0, 0, 1]], float) @ hinv,
        (w, h),
        flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
        borderMode=cv2.BORDER_REFLECT,
    )
    image = _finish(rng, image, w, h, scale, hm, clean)
    image8, fields, jpeg = image
    label = {
        "angle_deg": round(drawn_angle % 180.0, 2),
        "perspective": persp,
        "band_px": round(float(band), 1),
        "block_px": round(float(block), 1),
        "surfaces": {"sidewalk": side, "road": road},
        **fields,
        "grime": grime,
        "objects": objects,
        "correct": not erased_lab,
        "blocks": blocks_out,
        "border_blocks": border,
    }
    return CurbScene(image8, label, jpeg)


def _finish(rng, image, w, h, scale, hm, clean):
    """Lighting, optics and camera: (uint8 BGR image, label fields, JPEG bytes or None)."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    light = np.full((h, w), rng.uniform(0.85, 1.1), np.float32)
    shadow = "none"
    if not clean and rng.random() < 0.4:
        depth = rng.uniform(0.45, 0.7)
        soft = rng.uniform(2, 12) * scale
        ang = rng.uniform(0, np.pi)
        px, py = rng.uniform(0.2, 0.8) * w, rng.uniform(0.2, 0.8) * h
        dist = (xx - px) * np.cos(ang) + (yy - py) * np.sin(ang)
        if rng.random() < 0.5:
            shadow = "edge"
            s = 1 / (1 + np.exp(-dist / soft))
        else:
            shadow = "pole"
            width_px = rng.uniform(8, 30) * scale
            s = 1 - np.exp(-((np.abs(dist) / width_px) ** 4))
        light = light * (depth + (1 - depth) * s).astype(np.float32)
    image = image * light[..., None]
    cast = np.ones(3)
    if not clean:
        cast = rng.uniform(0.85, 1.15, 3)
        image = image * cast[None, None, :].astype(np.float32)
    defocus = float(rng.uniform(0.3, 1.2) * scale)
    image = cv2.GaussianBlur(image, (0, 0), defocus)
    blur_len, blur_dir = 0.0, 0.0
    if not clean and rng.random() < 0.7:
        blur_len = float(rng.uniform(2, 24) * min(w, h) / 360.0)
        blur_dir = float(rng.uniform(0, 180))
        image = cv2.filter2D(image, -1, _motion_kernel(blur_len, blur_dir))
    noise = float(rng.uniform(0.005, 0.03))
    image = image + noise * rng.standard_normal(image.shape).astype(np.float32)
    image8 = np.clip(np.rint(image * 255.0), 0, 255).astype(np.uint8)
    quality, jpeg = None, None
    if not clean and rng.random() < 0.75:
        quality = int(rng.integers(60, 96))
        _, buf = cv2.imencode(".jpg", image8, [cv2.IMWRITE_JPEG_QUALITY, quality])
        jpeg = buf.tobytes()
        image8 = cv2.imdecode(buf, cv2.IMREAD_COLOR)
    fields = {
        "shadow": shadow,
        "colour_cast": [round(float(c), 3) for c in cast],
        "defocus_sigma_px": round(defocus, 2),
        "motion_blur_px": round(blur_len, 1),
        "motion_blur_dir_deg": round(blur_dir, 1),
        "noise_sigma": round(noise, 4),
        "jpeg_quality": quality,
    }
    return image8, fields, jpeg
