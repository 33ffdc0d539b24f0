# SPDX-License-Identifier: MIT
"""Labelled synthetic curb photographs (``octofuzz dataset curb``).

Each image shows the vertical face of a curb painted in alternating white and
black blocks, between a sidewalk surface (top) and a road surface (bottom).
Scene draws (per image, reproducible from ``(seed, index)``):

- curb shape: ``straight`` (tilt up to 3 degrees), ``curved`` (parabolic sag of
  8-15 % of the height), ``angled`` (seen at an angle: perspective makes the band
  height and the block widths change linearly by 50-90 % across the image, tilt
  4-10 degrees). Block limits are vertical lines (vertical edges of the curb face
  stay vertical in a camera that is not rolled);
- surfaces: sidewalk ``concrete`` / ``grass`` / ``asphalt``, road ``asphalt`` / ``concrete``;
- lighting: ``shadow`` (a soft-edged half plane at 45-65 % light), ``low_contrast``
  (contrast 45-65 %), ``glare`` (an additive Gaussian highlight of 25-50 %);
- sensor: Gaussian blur (sigma 0.4-1.6 px at 640 columns) and Gaussian noise
  (sigma 0.5-3.5 % of full scale).

Ground truth, per block numbered left to right (only blocks at least 70 % visible
are labelled, and the scene is drawn so that a border block is either at least
70 % or at most 30 % visible): ``index``, ``x0``, ``x1`` (columns, x1 exclusive),
``y0``, ``y1`` (band rows at the block's centre), ``colour`` (what the block should
be), ``erased`` = ``none`` | ``partial`` (60-90 % of the paint worn off) |
``full``, ``wear`` (share of paint missing; intact blocks may be worn up to 20 %),
and the expected pipeline answer ``class`` (1 white, -1 black, 0 erased) and
``action`` (``keep`` / ``paint_white`` / ``paint_black``). 40 % of the images are
fully correct curbs; the others have 1 to 3 erased blocks, at least two intact
blocks apart, so that every triple of consecutive blocks holds at most one
erased block (the paper's partial vectors [0,-1,1], [1,0,1], [1,-1,0]).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from octofuzz.golden.atomic_write import write_bytes_atomic, write_text_atomic
from octofuzz.golden.errors import UserError
from octofuzz.vision.image_io import write_png

__all__ = [
    "GENERATOR_VERSION",
    "CurbScene",
    "draw_curb_scene",
    "generate_dataset",
    "load_labels",
]

GENERATOR_VERSION = 1
SHAPES = ("straight", "curved", "angled")
TOP_SURFACES = ("concrete", "grass", "asphalt")
ROAD_SURFACES = ("asphalt", "concrete")


@dataclass(frozen=True)
class CurbScene:
    """One generated photograph: uint8 BGR ``image`` and its ``label`` (a JSON-able dict);
    ``jpeg`` = the encoded file when the camera wrote a JPEG (``image`` is its decoding)."""

    image: np.ndarray
    label: dict
    jpeg: bytes | None = None


def _smooth_noise(rng, shape, sigma_px):
    n = rng.standard_normal(shape).astype(np.float32)
    n = cv2.GaussianBlur(n, (0, 0), sigma_px)
    s = n.std()
    return n / s if s > 0 else n


def _texture(rng, kind, h, w, scale):
    """Surface texture as float32 BGR (h, w, 3)."""
    fine = _smooth_noise(rng, (h, w), 0.7)
    blot = _smooth_noise(rng, (h, w), 18 * scale)
    if kind == "asphalt":
        base = rng.uniform(0.22, 0.35)
        g = base + 0.05 * fine + 0.02 * blot
        grains = rng.random((h, w)) < 0.01
        g = g + 0.12 * grains
        tint = np.array([1.04, 1.0, 0.97], np.float32)
    elif kind == "concrete":
        base = rng.uniform(0.55, 0.7)
        g = base + 0.02 * fine + 0.05 * blot
        tint = np.array([0.95, 1.0, 1.04], np.float32)
        period = int(w / rng.uniform(2.5, 4.0))
        slant = rng.uniform(-0.4, 0.4)
        yy, xx = np.mgrid[0:h, 0:w]
        phase = (xx + slant * yy) % period
        g = g - 0.15 * (phase < max(1, int(2 * scale)))
    else:  # grass
        base = rng.uniform(0.35, 0.5)
        clumps = _smooth_noise(rng, (h, w), 3 * scale)
        g = base + 0.08 * fine + 0.06 * clumps + 0.04 * blot
        tint = np.array([0.35, 1.0, 0.55], np.float32)
    g = np.asarray(g, np.float32)
    return g[..., None] * tint[None, None, :]


def _mask_with_fraction(rng, h, w, fraction, sigma_px):
    """Boolean (h, w) mask of a smooth random blob pattern covering ``fraction`` of it."""
    if fraction <= 0.0:
        return np.zeros((h, w), bool)
    if fraction >= 1.0:
        return np.ones((h, w), bool)
    field = _smooth_noise(rng, (h, w), sigma_px)
    return field > np.quantile(field, 1.0 - fraction)


def _block_limits(rng, width, w0, persp, tries=50):
    """Vertical block limits (float columns) and the labelled block range."""
    for _ in range(tries):
        x = -rng.uniform(0.0, 1.0) * w0 * persp(0.0)
        limits = [x]
        while limits[-1] < width:
            x = limits[-1]
            step = w0 * persp(x + 0.5 * w0 * persp(x))
            limits.append(x + step)
        first, last = limits[1] - limits[0], limits[-1] - limits[-2]
        vis_first = (limits[1] - 0.0) / first
        vis_last = (width - limits[-2]) / last
        if (0.3 < vis_first < 0.7) or (0.3 < vis_last < 0.7):
            continue
        lo = 0 if vis_first >= 0.7 else 1
        hi = len(limits) - 1 if vis_last >= 0.7 else len(limits) - 2
        if hi - lo >= 5:
            return np.array(limits), lo, hi
    raise RuntimeError("could not place curb blocks")  # never with the drawn ranges


def _choose_erased(rng, n_blocks):
    if rng.random() < 0.4:
        return []
    k = int(rng.integers(1, 4))
    chosen: list[int] = []
    for i in rng.permutation(n_blocks):
        if all(abs(int(i) - j) >= 3 for j in chosen):
            chosen.append(int(i))
        if len(chosen) == k:
            break
    return sorted(chosen)


def draw_curb_scene(
    seed: int,
    index: int,
    width: int = 640,
    height: int = 360,
    *,
    shape: str | None = None,
    lighting: tuple[str, ...] | None = None,
    erased: dict[int, str] | None = None,
) -> CurbScene:
    """Draw image ``index`` of the set made with ``seed`` (reproducible).

    ``shape``, ``lighting`` (a subset of shadow / low_contrast / glare) and ``erased``
    ({labelled block index: "partial" | "full"}) override the random draws (tests).
    """
    rng = np.random.default_rng([seed, index])
    scale = width / 640.0
    h, w = height, width
    drawn_shape = str(rng.choice(SHAPES))
    shape = drawn_shape if shape is None else shape
    if shape not in SHAPES:
        raise ValueError(f"shape {shape!r}: must be one of {', '.join(SHAPES)}")
    xs = np.arange(w, dtype=np.float64)

    if shape == "angled":
        p = rng.uniform(0.5, 0.9) * rng.choice([-1, 1])
        tilt = np.deg2rad(rng.uniform(4, 10) * rng.choice([-1, 1]))
    else:
        p = 0.0
        tilt = np.deg2rad(rng.uniform(-3, 3)) if shape == "straight" else 0.0

    def persp(x):
        return 1.0 + p * (np.asarray(x) / w - 0.5)

    half0 = h * rng.uniform(0.075, 0.105)
    y_mid = h * rng.uniform(0.42, 0.58)
    centre = y_mid + np.tan(tilt) * (xs - w / 2)
    if shape == "curved":
        sag = h * rng.uniform(0.08, 0.15) * rng.choice([-1, 1])
        centre = centre + sag * (((xs - w / 2) / (w / 2)) ** 2 - 0.5)
    half = half0 * persp(xs)
    y_top, y_bot = centre - half, centre + half

    w0 = w / rng.uniform(8.0, 11.5)
    limits, lo, hi = _block_limits(rng, w, w0, persp)
    first_colour = int(rng.choice([1, -1]))
    n_lab = hi - lo
    erased_lab = _choose_erased(rng, n_lab)
    if erased is not None:
        erased_lab = sorted(i for i in erased if 0 <= i < n_lab)

    top_kind = str(rng.choice(TOP_SURFACES))
    road_kind = str(rng.choice([k for k in ROAD_SURFACES if k != top_kind] or ROAD_SURFACES))
    top = _texture(rng, top_kind, h, w, scale)
    road = _texture(rng, road_kind, h, w, scale)
    bare_level = rng.uniform(0.45, 0.6)
    bare = (
        bare_level
        + 0.03 * _smooth_noise(rng, (h, w), 0.8)
        + 0.03 * _smooth_noise(rng, (h, w), 6 * scale)
    )[..., None] * np.ones(3, np.float32)

    yy = np.arange(h, dtype=np.float64)[:, None]
    in_band = np.clip(yy - y_top[None, :] + 0.5, 0, 1) * np.clip(y_bot[None, :] - yy + 0.5, 0, 1)
    below = np.clip(yy - y_bot[None, :] + 0.5, 0, 1)
    image = top * (1 - in_band - below)[..., None] + road * below[..., None]

    curb = bare.copy()
    blocks = []
    for k in range(len(limits) - 1):
        colour = first_colour if k % 2 == 0 else -first_colour
        xa, xb = max(0, int(round(limits[k]))), min(w, int(round(limits[k + 1])))
        if xb <= xa:
            continue
        labelled = lo <= k < hi
        li = k - lo
        if labelled and li in erased_lab:
            state = "partial" if rng.random() < 0.6 else "full"
            if erased is not None:
                state = erased[li]
            wear = 1.0 if state == "full" else float(rng.uniform(0.6, 0.9))
        else:
            state = "none"
            wear = float(rng.uniform(0.0, 0.2)) if rng.random() < 0.3 else 0.0
        level = rng.uniform(0.85, 0.95) if colour == 1 else rng.uniform(0.04, 0.12)
        paint = level + 0.02 * _smooth_noise(rng, (h, xb - xa), 0.8)
        # the wear fraction is drawn over the band rows only
        rows = slice(
            max(0, int(np.floor(y_top[xa:xb].min()))), int(np.ceil(y_bot[xa:xb].max())) + 1
        )
        sub = np.zeros((h, xb - xa), bool)
        sub[rows] = _mask_with_fraction(rng, sub[rows].shape[0], xb - xa, wear, 4 * scale)
        worn = sub
        seg = curb[:, xa:xb]
        seg[~worn] = paint[~worn][:, None]
        if labelled:
            xc = (xa + xb - 1) // 2
            blocks.append(
                {
                    "index": li,
                    "x0": xa,
                    "x1": xb,
                    "y0": int(round(y_top[xc])),
                    "y1": int(round(y_bot[xc])),
                    "colour": "white" if colour == 1 else "black",
                    "erased": state,
                    "wear": round(wear, 3),
                    "class": colour if state == "none" else 0,
                    "action": "keep"
                    if state == "none"
                    else ("paint_white" if colour == 1 else "paint_black"),
                }
            )
    image = image + curb * in_band[..., None]

    forced = lighting
    lighting = []

    def wants(name: str, p: float) -> bool:
        drawn = rng.random() < p
        return drawn if forced is None else name in forced

    gain = rng.uniform(0.85, 1.1)
    light = np.full((h, w), gain, np.float32)
    xx = np.arange(w, dtype=np.float64)[None, :]
    if wants("shadow", 0.35):
        lighting.append("shadow")
        ang = rng.uniform(0, np.pi)
        px, py = rng.uniform(0.25, 0.75) * w, rng.uniform(0.3, 0.7) * h
        dist = (xx - px) * np.cos(ang) + (yy - py) * np.sin(ang)
        soft = rng.uniform(2, 15) * scale
        depth = rng.uniform(0.45, 0.65)
        light = light * (depth + (1 - depth) / (1 + np.exp(-dist / soft))).astype(np.float32)
    image = image * light[..., None]
    if wants("low_contrast", 0.25):
        lighting.append("low_contrast")
        c = rng.uniform(0.45, 0.65)
        image = 0.5 + c * (image - 0.5)
    if wants("glare", 0.25):
        lighting.append("glare")
        gx = rng.uniform(0.1, 0.9) * w
        gy = float(np.interp(gx, xs, centre)) + rng.uniform(-1, 1) * half0
        s = h * rng.uniform(0.08, 0.2)
        amp = rng.uniform(0.25, 0.5)
        image = image + (amp * np.exp(-((xx - gx) ** 2 + (yy - gy) ** 2) / (2 * s * s)))[..., None]
    blur = float(rng.uniform(0.4, 1.6) * scale) if rng.random() < 0.6 else 0.0
    image = np.asarray(image, np.float32)
    if blur > 0:
        image = cv2.GaussianBlur(image, (0, 0), blur)
    noise = float(rng.uniform(0.005, 0.035))
    image = image + noise * rng.standard_normal(image.shape).astype(np.float32)
    image8 = np.clip(np.rint(image * 255.0), 0, 255).astype(np.uint8)

    label = {
        "shape": shape,
        "surfaces": {"sidewalk": top_kind, "road": road_kind},
        "lighting": lighting,
        "blur_sigma_px": round(blur, 3),
        "noise_sigma": round(noise, 4),
        "correct": not erased_lab,
        "blocks": blocks,
    }
    return CurbScene(image8, label)


def generate_dataset(
    out_dir: str | Path,
    *,
    count: int,
    seed: int,
    width: int = 640,
    height: int = 360,
    realistic: bool = False,
    progress=None,
) -> Path:
    """Write ``count`` images ``curb_NNNN.png`` (``.jpg`` where the realistic camera wrote a
    JPEG) and ``labels.json`` into ``out_dir``; ``progress(k)`` (optional) is called after
    image ``k`` (1-based)."""
    if count < 1:
        raise UserError(f"--count {count}: must be at least 1")
    if width < 160 or height < 90:
        raise UserError(f"--size {width}x{height}: must be at least 160x90")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    images = []
    if realistic:
        from octofuzz.vision.realistic import REALISTIC_VERSION, draw_realistic_scene
    for i in range(count):
        if realistic:
            scene = draw_realistic_scene(seed, i, width, height)
        else:
            scene = draw_curb_scene(seed, i, width, height)
        if scene.jpeg is not None:
            name = f"curb_{i:04d}.jpg"
            write_bytes_atomic(out / name, scene.jpeg)
        else:
            name = f"curb_{i:04d}.png"
            write_png(out / name, scene.image)
        images.append({"image": name, **scene.label})
        if progress is not None:
            progress(i + 1)
    labels = {
        "generator": "octofuzz dataset curb" + (" --realistic" if realistic else ""),
        "version": REALISTIC_VERSION if realistic else GENERATOR_VERSION,
        "realistic": realistic,
        "seed": seed,
        "count": count,
        "width": width,
        "height": height,
        "images": images,
    }
    path = out / "labels.json"
    write_text_atomic(path, json.dumps(labels, indent=1) + "\n")
    return path


COLOURS = ("white", "black")
_COORDS = ("x0", "x1", "y0", "y1")


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)


def _check_point(path, where, v):
    if not (isinstance(v, list) and len(v) == 2 and all(_number(c) for c in v)):
        raise UserError(f"{path}: {where}: must be [x, y] (two numbers)")
    if v[0] < 0 or v[1] < 0:
        raise UserError(f"{path}: {where}: negative coordinate {v} (image pixels start at 0)")


def _check_block(path, where: str, b, *, scored: bool) -> None:
    """One label block: colour known, coordinates numbers >= 0."""
    if not isinstance(b, dict):
        raise UserError(f"{path}: {where}: must be an object")
    if scored:
        if b.get("colour") not in COLOURS:
            raise UserError(
                f"{path}: {where}.colour: {b.get('colour')!r} is not one of {', '.join(COLOURS)}"
            )
        for key in ("class", "action", "erased"):
            if key not in b:
                raise UserError(f"{path}: {where}.{key}: missing")
    for key in _COORDS:
        if key in b:
            if not _number(b[key]):
                raise UserError(f"{path}: {where}.{key}: must be a number")
            if b[key] < 0:
                raise UserError(f"{path}: {where}.{key}: negative coordinate {b[key]}")
    if "center" in b:
        _check_point(path, f"{where}.center", b["center"])
    if "polygon" in b:
        poly = b["polygon"]
        if not isinstance(poly, list) or len(poly) < 3:
            raise UserError(f"{path}: {where}.polygon: must be a list of at least 3 points")
        for k, v in enumerate(poly):
            _check_point(path, f"{where}.polygon[{k}]", v)
    if scored and not (("x0" in b and "x1" in b) or ("center" in b and "polygon" in b)):
        raise UserError(f"{path}: {where}: needs x0/x1 or center/polygon")


def load_labels(data_dir: str | Path) -> dict:
    """``labels.json`` of a generated set; UserError naming the field if missing or malformed
    (an unknown colour, a negative or non-numeric coordinate, a missing key)."""
    path = Path(data_dir) / "labels.json"
    if not path.is_file():
        raise UserError(f"{path}: no such file (make one with `octofuzz dataset curb`)")
    try:
        labels = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise UserError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(labels, dict) or not isinstance(labels.get("images"), list):
        raise UserError(f"{path}: images: missing or not a list")
    for k, entry in enumerate(labels["images"]):
        if not isinstance(entry, dict) or "image" not in entry or "blocks" not in entry:
            raise UserError(f"{path}: images[{k}]: needs 'image' and 'blocks'")
        if (
            not isinstance(entry["image"], str)
            or "/" in entry["image"]
            or entry["image"]
            in (
                "",
                ".",
                "..",
            )
        ):
            raise UserError(f"{path}: images[{k}].image: must be a file name in the set's folder")
        for key in ("blocks", "border_blocks"):
            blocks = entry.get(key, [])
            if not isinstance(blocks, list):
                raise UserError(f"{path}: images[{k}].{key}: must be a list")
            for j, b in enumerate(blocks):
                _check_block(path, f"images[{k}].{key}[{j}]", b, scored=key == "blocks")
    return labels
