# SPDX-License-Identifier: MIT
"""The realistic kerb generator (vision/realistic.py): reproducible, labels consistent
with the image geometry, every condition drawn."""

import cv2
import numpy as np
import pytest

from octofuzz.vision.evaluate import inside
from octofuzz.vision.realistic import draw_realistic_scene

W, H = 480, 270


@pytest.fixture(scope="module")
def scenes():
    return [draw_realistic_scene(5, i, W, H) for i in range(4)]


def test_reproducible(scenes):
    again = draw_realistic_scene(5, 0, W, H)
    assert np.array_equal(again.image, scenes[0].image) and again.label == scenes[0].label


def test_labels_are_in_image_pixels_and_consistent(scenes):
    for scene in scenes:
        assert scene.image.shape == (H, W, 3) and scene.image.dtype == np.uint8
        label = scene.label
        assert 0 <= label["angle_deg"] < 180
        blocks = label["blocks"]
        assert len(blocks) >= 3 and [b["index"] for b in blocks] == list(range(len(blocks)))
        for b in blocks:
            poly = np.array(b["polygon"])
            assert poly.shape[1] == 2 and len(poly) >= 3
            assert (poly >= 0).all() and (poly[:, 0] <= W).all() and (poly[:, 1] <= H).all()
            assert inside(b["center"], b["polygon"])
            assert b["visible"] >= 0.7 and b["colour"] in ("white", "black")
            want = (
                (0, f"paint_{b['colour']}")
                if b["worn"]
                else (
                    1 if b["colour"] == "white" else -1,
                    "keep",
                )
            )
            assert (b["class"], b["action"]) == want
        colours = [b["colour"] for b in blocks]
        assert all(a != c for a, c in zip(colours, colours[1:], strict=False))
        # consecutive blocks are neighbours along the axis, in the labelled direction
        a = np.deg2rad(label["angle_deg"])
        along = [np.dot(b["center"], (np.cos(a), np.sin(a))) for b in blocks]
        assert np.all(np.diff(along) > 0) or np.all(np.diff(along) < 0)
        if label["jpeg_quality"] is None:
            assert scene.jpeg is None
        else:
            assert 60 <= label["jpeg_quality"] <= 95
            decoded = cv2.imdecode(np.frombuffer(scene.jpeg, np.uint8), cv2.IMREAD_COLOR)
            assert np.array_equal(decoded, scene.image)


def test_painted_blocks_look_their_colour():
    scene = draw_realistic_scene(8, 1, W, H, erased={}, clean=True)
    gray = cv2.cvtColor(scene.image, cv2.COLOR_BGR2GRAY)
    for b in scene.label["blocks"]:
        mask = np.zeros(gray.shape, np.uint8)
        c = np.array(b["center"])
        shrunk = c + 0.5 * (np.array(b["polygon"]) - c)
        cv2.fillPoly(mask, [shrunk.round().astype(np.int32)], 1)
        level = np.median(gray[mask > 0])
        assert (level > 150) if b["colour"] == "white" else (level < 80), (b, level)


def test_forced_angle_and_worn_block():
    scene = draw_realistic_scene(3, 0, W, H, angle=90.0, erased={2: "full"}, clean=True)
    label = scene.label
    assert label["angle_deg"] == 90.0
    xs = [b["center"][0] for b in label["blocks"]]
    assert np.ptp(xs) < 0.2 * W  # the kerb runs top to bottom
    worn = [b["index"] for b in label["blocks"] if b["worn"]]
    assert worn == [2] and label["blocks"][2]["erased"] == "full"
    assert not label["grime"] and label["jpeg_quality"] is None and label["motion_blur_px"] == 0


@pytest.mark.slow
def test_conditions_are_drawn():
    labels = [draw_realistic_scene(13, i, 320, 180).label for i in range(24)]
    assert any(lab["motion_blur_px"] > 0 for lab in labels)
    assert any(lab["motion_blur_px"] == 0 for lab in labels)
    assert any(lab["grime"] for lab in labels) and not all(lab["grime"] for lab in labels)
    assert any(lab["jpeg_quality"] is None for lab in labels)
    assert any(lab["jpeg_quality"] is not None for lab in labels)
    assert any(lab["shadow"] != "none" for lab in labels)
    assert any(lab["objects"] for lab in labels)
    assert any(any(b["worn"] for b in lab["blocks"]) for lab in labels)
    assert len({int(lab["angle_deg"] // 45) for lab in labels}) >= 3
