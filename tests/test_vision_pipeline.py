# SPDX-License-Identifier: MIT
"""The vision pipeline on a few generated curbs with known labels (both methods)."""

import numpy as np
import pytest

from octofuzz.vision.dataset import draw_curb_scene
from octofuzz.vision.evaluate import match_blocks, score_image
from octofuzz.vision.pipeline import analyse_image
from octofuzz.vision.prepare import gabor_pca, mexican_hat

SCENES = [
    # (seed, index, overrides)
    (3, 0, {"shape": "straight", "lighting": (), "erased": {2: "full", 5: "partial"}}),
    (4, 1, {"shape": "curved", "lighting": ("low_contrast",), "erased": {3: "partial"}}),
    (5, 2, {"shape": "angled", "lighting": (), "erased": {}}),
    (6, 3, {"shape": "straight", "lighting": ("shadow",), "erased": {1: "full"}}),
]


@pytest.fixture(scope="module")
def scenes():
    return [draw_curb_scene(s, i, 480, 270, **kw) for s, i, kw in SCENES]


def test_generator_is_reproducible_and_labelled(scenes):
    again = draw_curb_scene(SCENES[0][0], SCENES[0][1], 480, 270, **SCENES[0][2])
    assert np.array_equal(again.image, scenes[0].image)
    for scene in scenes:
        assert scene.image.shape == (270, 480, 3) and scene.image.dtype == np.uint8
        blocks = scene.label["blocks"]
        assert [b["index"] for b in blocks] == list(range(len(blocks)))
        assert all(b["x0"] < b["x1"] <= 480 for b in blocks)
        assert all(a["x1"] == b["x0"] for a, b in zip(blocks, blocks[1:], strict=False))
        colours = [b["colour"] for b in blocks]
        assert all(a != b for a, b in zip(colours, colours[1:], strict=False))  # alternating


def test_generator_overrides(scenes):
    label = scenes[0].label
    assert label["shape"] == "straight" and label["lighting"] == []
    erased = {b["index"]: b["erased"] for b in label["blocks"] if b["erased"] != "none"}
    assert erased == {2: "full", 5: "partial"}
    b2 = label["blocks"][2]
    assert b2["class"] == 0 and b2["action"] == "paint_" + b2["colour"]


@pytest.mark.slow
@pytest.mark.parametrize("method", ["mexhat", "gabor"])
def test_pipeline_matches_labels(scenes, method):
    for scene in scenes:
        result = analyse_image(scene.image, method)
        doc = result.to_json("scene.png")
        truth = scene.label["blocks"]
        got = doc["blocks"]
        assert [b["index"] for b in got] == list(range(len(got)))
        assert [b["x0"] for b in got] == sorted(b["x0"] for b in got)
        match = match_blocks(truth, got)
        assert len(match) == len(truth), (method, scene.label)
        for i, t in enumerate(truth):
            g = got[match[i]]
            if t["erased"] != "none":
                assert g["action"] == t["action"], (method, i, t, g)
                assert g["class"] == 0 and g["iterations"] > 1
        score = score_image({"image": "scene.png", **scene.label}, doc)
        assert score.erased_correct == score.erased


@pytest.mark.slow
def test_pipeline_exact_on_clean_straight_curb(scenes):
    scene = scenes[0]
    for method in ("mexhat", "gabor"):
        got = analyse_image(scene.image, method).to_json("x")["blocks"]
        truth = scene.label["blocks"]
        assert len(got) == len(truth)
        for t, g in zip(truth, got, strict=True):
            assert abs(g["x0"] - t["x0"]) <= 4 and abs(g["x1"] - t["x1"]) <= 4
            assert (g["class"], g["action"]) == (t["class"], t["action"])


def test_prepared_images_keep_resolution_and_range(scenes):
    gray = scenes[2].image.mean(axis=2).astype(np.float32) / 255
    for prep in (gabor_pca, mexican_hat):
        e = prep(gray)
        assert e.shape == gray.shape and e.dtype == np.float32
        assert 0.0 <= e.min() and e.max() <= 1.0
        # edge energy is higher on the band's block limits than on the plain road
        label = scenes[2].label["blocks"][2]
        yc = (label["y0"] + label["y1"]) // 2
        assert e[yc, label["x0"] - 2 : label["x0"] + 3].max() > 2 * np.median(e[-20:, :])
