# SPDX-License-Identifier: MIT
"""Orientation-free pipeline: axis search, strip geometry, and a kerb rotated by 90 degrees
through ``octofuzz vision``."""

import json

import cv2
import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.vision.dataset import draw_curb_scene
from octofuzz.vision.evaluate import match_blocks
from octofuzz.vision.image_io import to_gray
from octofuzz.vision.orient import Strip, find_axis, rectify
from octofuzz.vision.pipeline import analyse_image
from octofuzz.vision.realistic import draw_realistic_scene


def _angle_error(a, b):
    return abs((a - b + 90.0) % 180.0 - 90.0)


def test_strip_maps_pixels_by_its_affine():
    strip = Strip(90.0, (100.0, 10.0), 0.5, 64, 36)
    got = strip.to_image([(0, 0), (10, 0), (0, 4)])
    # along the strip = down the image, across it = towards -x
    assert np.allclose(got, [(100, 10), (100, 15), (98, 10)])
    image = np.arange(200 * 200, dtype=np.float32).reshape(200, 200)
    rect = rectify(image, strip)
    assert rect.shape == (36, 64)
    assert rect[4, 10] == pytest.approx(image[15, 98])


@pytest.mark.parametrize("angle", [0.0, 37.0, 90.0, 151.0])
def test_axis_search_finds_the_kerb(angle):
    scene = draw_realistic_scene(21, 2, 480, 270, angle=angle, clean=True)
    strip = find_axis(to_gray(scene.image))
    # the search is coarse where the band widens a lot (perspective); the band fitted in
    # the strip then gives the angle reported
    assert _angle_error(strip.angle_deg, angle) <= 6.0
    result = analyse_image(scene.image)
    assert _angle_error(result.angle_deg, angle) <= 1.5
    # the strip's centre line passes through the labelled blocks' centres
    a = np.deg2rad(strip.angle_deg)
    normal = np.array([-np.sin(a), np.cos(a)])
    mid = strip.to_image([(strip.width / 2, strip.height / 2)])[0]
    for b in scene.label["blocks"]:
        assert abs(np.dot(np.subtract(b["center"], mid), normal)) < scene.label["band_px"]


def _rotate_label(block, width):
    """Label block of an image rotated by 90 degrees counter-clockwise (np.rot90)."""

    def rot(x, y):
        return [y, width - x]

    x0, x1, y0, y1 = block["x0"], block["x1"], block["y0"], block["y1"]
    poly = [rot(x0, y0), rot(x1, y0), rot(x1, y1), rot(x0, y1)]
    return {**block, "polygon": poly, "center": rot((x0 + x1) / 2, (y0 + y1) / 2)}


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mexhat", "gabor"])
def test_vision_on_a_kerb_rotated_by_90_degrees(tmp_path, capsys, method):
    scene = draw_curb_scene(3, 0, 480, 270, shape="straight", lighting=(), erased={2: "full"})
    rotated = np.ascontiguousarray(np.rot90(scene.image))
    assert rotated.shape == (480, 270, 3)
    path = tmp_path / "kerb-90.png"
    cv2.imwrite(str(path), rotated)
    assert main(["vision", str(path), "--method", method, "--out", str(tmp_path)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert _angle_error(doc["angle_deg"], 90.0) <= 3.0
    truth = [_rotate_label(b, 480) for b in scene.label["blocks"]]
    got = doc["blocks"]
    for b in got:
        assert len(b["polygon"]) == 4 and all(0 <= v <= 480 for p in b["polygon"] for v in p)
    match = match_blocks(truth, got)
    assert len(match) == len(truth) and len(got) <= len(truth) + 2
    for i, t in enumerate(truth):
        g = got[match[i]]
        assert (g["class"], g["action"]) == (t["class"], t["action"]), (i, t, g)
    assert [t["action"] for t in truth].count("paint_" + truth[2]["colour"]) == 1
