# SPDX-License-Identifier: MIT
"""``octofuzz dataset curb``, ``octofuzz vision`` and ``octofuzz report vision``."""

import json

import cv2
import pytest

from octofuzz.cli import main


@pytest.fixture(scope="module")
def tiny_set(tmp_path_factory):
    out = tmp_path_factory.mktemp("curbs")
    assert (
        main(
            [
                "dataset",
                "curb",
                "--count",
                "2",
                "--seed",
                "7",
                "--size",
                "320x180",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    return out


def test_dataset_writes_images_and_labels(tiny_set):
    labels = json.loads((tiny_set / "labels.json").read_text())
    assert labels["count"] == 2 and labels["seed"] == 7
    assert [e["image"] for e in labels["images"]] == ["curb_0000.png", "curb_0001.png"]
    for entry in labels["images"]:
        img = cv2.imread(str(tiny_set / entry["image"]))
        assert img.shape == (180, 320, 3)  # one size for the whole set
        for b in entry["blocks"]:
            assert {"index", "x0", "x1", "colour", "erased", "class", "action"} <= set(b)


def test_vision_prints_json_and_writes_png(tiny_set, tmp_path, capsys):
    image = tiny_set / "curb_0000.png"
    assert main(["vision", str(image), "--method", "mexhat", "--out", str(tmp_path)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["image"] == str(image) and doc["method"] == "mexhat"
    blocks = doc["blocks"]
    assert [b["index"] for b in blocks] == list(range(len(blocks)))
    assert all(a["x1"] <= b["x0"] for a, b in zip(blocks, blocks[1:], strict=False))
    for b in blocks:
        assert {"index", "x0", "x1", "class", "action", "iterations"} <= set(b)
        assert b["class"] in (1, -1, 0)
        assert b["action"] in ("keep", "paint_white", "paint_black")
    png = cv2.imread(doc["annotated"])
    assert png is not None and png.shape == (180, 320, 3)


@pytest.mark.parametrize(
    ("make", "reason"),
    [
        (None, "no such file"),
        (lambda p: p.write_text("not an image"), "not an image"),
        (lambda p: p.write_bytes(b""), "empty file"),
        (lambda p: p.mkdir(), "not a file"),
    ],
)
def test_vision_bad_file_is_one_line(tmp_path, capsys, make, reason):
    path = tmp_path / "bad.png"
    if make is not None:
        make(path)
    assert main(["vision", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"octofuzz: error: {path}: ") and reason in err
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_report_vision(tiny_set, tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["report", "vision", "--data", str(tiny_set), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "paper: 99 % / 97 %" in text
    summary = json.loads((out / "report.json").read_text())
    assert set(summary["methods"]) == {"gabor", "mexhat"}
    assert summary["paper"] == {"intact_first_iteration": 0.99, "erased_correct": 0.97}
    for m in ("gabor", "mexhat"):
        assert (out / f"confusion-{m}.png").stat().st_size > 0
        assert (out / f"results-{m}.json").exists()
    assert (
        "| intact patterns recognised at the 1st iteration | 99 % |"
        in (out / "report.md").read_text()
    )


def test_report_vision_missing_labels(tmp_path, capsys):
    assert main(["report", "vision", "--data", str(tmp_path)]) == 2
    assert "labels.json: no such file" in capsys.readouterr().err


@pytest.mark.slow
def test_report_vision_on_a_realistic_set(tmp_path, capsys):
    data = tmp_path / "real"
    argv = ["dataset", "curb", "--realistic", "--count", "3", "--seed", "4"]
    assert main([*argv, "--size", "320x180", "--out", str(data)]) == 0
    labels = json.loads((data / "labels.json").read_text())
    assert labels["realistic"] is True
    for entry in labels["images"]:
        suffix = ".png" if entry["jpeg_quality"] is None else ".jpg"
        assert entry["image"].endswith(suffix) and (data / entry["image"]).is_file()
    out = tmp_path / "rep"
    argv = ["report", "vision", "--data", str(data), "--out", str(out), "--method", "mexhat"]
    assert main([*argv, "--failures", "3"]) == 0
    capsys.readouterr()
    summary = json.loads((out / "report.json").read_text())
    m = summary["methods"]["mexhat"]
    conds = m["failed_by_condition"]
    assert sum(conds[c]["images"] for c in conds if c.startswith("angle ")) == 3
    assert (
        sum(conds[c]["images"] for c in ("PNG", "JPEG q 60-79", "JPEG q 80-95") if c in conds) == 3
    )
    failures = m["failure_examples"]
    assert len(failures) == min(3, m["failed_images"])
    errors = [len(f["errors"]) for f in failures]
    assert errors == sorted(errors, reverse=True)  # the worst first
    for f in failures:
        assert (out / "failures" / "mexhat" / f["annotated"]).stat().st_size > 0
    text = (out / "report.md").read_text()
    assert "Counting rule: a predicted block matches" in text and "| angle " in text
