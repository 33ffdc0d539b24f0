# SPDX-License-Identifier: MIT
"""``report vision`` refuses malformed labels with one line naming the file and the field."""

import copy
import json

import pytest

from tests.bad_input import assert_refused

BLOCK = {
    "index": 0,
    "center": [50.0, 40.0],
    "polygon": [[30.0, 20.0], [70.0, 20.0], [70.0, 60.0], [30.0, 60.0]],
    "colour": "white",
    "worn": False,
    "erased": "none",
    "class": 1,
    "action": "keep",
}
GOOD = {
    "realistic": True,
    "seed": 1,
    "images": [
        {"image": "a.png", "blocks": [copy.deepcopy(BLOCK), {**copy.deepcopy(BLOCK), "index": 1}]}
    ],
}


def _with(path: str, value):
    labels = copy.deepcopy(GOOD)
    node = labels
    keys = path.split("/")
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    elif value is None:
        del node[last]
    else:
        node[last] = value
    return labels


CASES = [
    (
        "report-vision-unknown-colour",
        "images/0/blocks/1/colour",
        "red",
        "images[0].blocks[1].colour",
    ),
    (
        "report-vision-negative-polygon",
        "images/0/blocks/0/polygon/2",
        [70.0, -3.0],
        "images[0].blocks[0].polygon[2]",
    ),
    ("report-vision-negative-center", "images/0/blocks/1/center", [-1, 4], "blocks[1].center"),
    ("report-vision-negative-x0", "images/0/blocks/0/x0", -5, "images[0].blocks[0].x0"),
    ("report-vision-center-not-a-point", "images/0/blocks/0/center", [1], "blocks[0].center"),
    ("report-vision-missing-action", "images/0/blocks/0/action", None, "blocks[0].action"),
    ("report-vision-image-path", "images/0/image", "../x.png", "images[0].image"),
]


@pytest.mark.parametrize(("case", "path", "value", "field"), CASES, ids=[c[0] for c in CASES])
def test_report_vision_refuses_bad_labels(tmp_path, capsys, case, path, value, field):
    data = tmp_path / "set"
    data.mkdir()
    labels = data / "labels.json"
    labels.write_text(json.dumps(_with(path, value)))
    out = tmp_path / "report"
    line = assert_refused(
        ["report", "vision", "--data", data, "--out", out], field=field, capsys=capsys, keep=[data]
    )
    assert str(labels) in line
    assert not out.exists()
