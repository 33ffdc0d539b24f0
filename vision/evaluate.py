# SPDX-License-Identifier: MIT
"""Accuracy of the front-end against a labelled set (the paper's 99 % / 97 % figures).

Predicted blocks are matched one-to-one to true blocks. With polygons on both sides
(the realistic set, :mod:`~octofuzz.vision.realistic`): a pair matches when each block's
``center`` lies inside the other's ``polygon``, nearest centres first; a prediction whose
centre lies in one of the label's ``border_blocks`` (less than 70 % visible, not
scored) is neither matched nor spurious. Without polygons (the horizontal set): by the
overlap of their column ranges (intersection over union >= ``MATCH_IOU``, best first).
Measures, per method:

- ``intact_first_iteration``: share of the *intact patterns* -- runs of three
  consecutive true blocks all intact -- whose three blocks were found as three
  consecutive predicted blocks (in either direction along the kerb) whose recall gave the
  true colours in exactly one
  iteration (the paper: "distinguish the correct patterns from the first
  iteration", 99 %);
- ``erased_correct``: share of erased blocks (partial or full) found and given
  the right repaint action, i.e. the right colour (the paper: 97 %);
- ``intact_kept``: share of intact blocks found and kept (no needless repaint);
- per image: share of correct curbs with every intact pattern recognised at the
  first iteration, and of curbs with erased blocks where every erased block got
  the right action;
- a confusion matrix of true class (1 white, -1 black, 0 erased) against the
  predicted class (1, -1, 0, or not found), plus the count of spurious blocks.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

__all__ = ["MATCH_IOU", "ImageScore", "MethodScore", "match_blocks", "score_image"]

MATCH_IOU = 0.5
CLASSES = (1, -1, 0)


def _iou(a: dict, b: dict) -> float:
    inter = min(a["x1"], b["x1"]) - max(a["x0"], b["x0"])
    if inter <= 0:
        return 0.0
    union = max(a["x1"], b["x1"]) - min(a["x0"], b["x0"])
    return inter / union


def inside(point, polygon) -> bool:
    """Whether ``point`` [x, y] lies inside (or on) ``polygon`` [[x, y], ...]."""
    poly = np.asarray(polygon, dtype=np.float32).reshape(-1, 1, 2)
    return cv2.pointPolygonTest(poly, (float(point[0]), float(point[1])), False) >= 0


def _polygon_pairs(truth, pred):
    """(-distance, i, j) for every mutually containing pair (larger = better)."""
    out = []
    for i, t in enumerate(truth):
        for j, p in enumerate(pred):
            if inside(p["center"], t["polygon"]) and inside(t["center"], p["polygon"]):
                d = float(np.hypot(*(np.subtract(t["center"], p["center"]))))
                out.append((-d, i, j))
    return out


def match_blocks(truth: list[dict], pred: list[dict]) -> dict[int, int]:
    """One-to-one map true block position -> predicted block position (module docstring)."""
    polygons = all("polygon" in b for b in (*truth, *pred)) and truth and pred
    if polygons:
        pairs = sorted(_polygon_pairs(truth, pred), reverse=True)
        limit = -np.inf
    else:
        pairs = sorted(
            ((_iou(t, p), i, j) for i, t in enumerate(truth) for j, p in enumerate(pred)),
            reverse=True,
        )
        limit = MATCH_IOU
    used_t, used_p, out = set(), set(), {}
    for iou, i, j in pairs:
        if iou < limit:
            break
        if i in used_t or j in used_p:
            continue
        used_t.add(i)
        used_p.add(j)
        out[i] = j
    return out


@dataclass
class ImageScore:
    """Counts for one image (see the module docstring)."""

    image: str
    intact_patterns: int = 0
    intact_first_iteration: int = 0
    erased: int = 0
    erased_correct: int = 0
    intact_blocks: int = 0
    intact_kept: int = 0
    spurious: int = 0
    confusion: dict = field(default_factory=dict)  # (true, pred) -> count; pred "missed"
    errors: list[str] = field(default_factory=list)

    @property
    def failed(self) -> bool:
        return bool(self.errors)


def score_image(label: dict, result: dict) -> ImageScore:
    """Score one pipeline JSON (``result``) against its label entry."""
    truth = label["blocks"]
    pred = result["blocks"]
    triples = {t["start"]: t for t in result.get("triples", [])}
    match = match_blocks(truth, pred)
    s = ImageScore(label["image"])
    matched = set(match.values())
    border = label.get("border_blocks", [])
    s.spurious = sum(
        1
        for j, p in enumerate(pred)
        if j not in matched
        and not ("center" in p and any(inside(p["center"], b["polygon"]) for b in border))
    )
    if s.spurious:
        s.errors.append(f"{s.spurious} spurious block(s)")
    for i, t in enumerate(truth):
        j = match.get(i)
        key = (t["class"], pred[j]["class"] if j is not None else "missed")
        s.confusion[key] = s.confusion.get(key, 0) + 1
        if t["erased"] == "none":
            s.intact_blocks += 1
            if j is not None and pred[j]["action"] == "keep":
                s.intact_kept += 1
            else:
                got = "not found" if j is None else pred[j]["action"]
                s.errors.append(f"block {i} ({t['colour']}, intact): {got}")
        else:
            s.erased += 1
            if j is not None and pred[j]["action"] == t["action"]:
                s.erased_correct += 1
            else:
                got = "not found" if j is None else pred[j]["action"]
                s.errors.append(f"block {i} ({t['colour']}, {t['erased']} erased): {got}")
    for i in range(len(truth) - 2):
        run = truth[i : i + 3]
        if any(b["erased"] != "none" for b in run):
            continue
        s.intact_patterns += 1
        js = [match.get(i + k) for k in range(3)]
        if None in js:
            continue
        want = [b["class"] for b in run]
        if js[1] == js[0] - 1 and js[2] == js[0] - 2:  # numbered the other way along the axis
            js, want = js[::-1], want[::-1]
        if js[1] != js[0] + 1 or js[2] != js[0] + 2:
            continue
        t = triples.get(js[0])
        if t is not None and t["state"] == want and t["iterations"] == 1 and t["converged"]:
            s.intact_first_iteration += 1
    return s


@dataclass
class MethodScore:
    """Totals over a set for one method."""

    method: str
    images: list[ImageScore] = field(default_factory=list)

    def total(self, name: str) -> int:
        return sum(getattr(s, name) for s in self.images)

    def share(self, num: str, den: str) -> float | None:
        d = self.total(den)
        return self.total(num) / d if d else None

    def image_shares(self, labels: dict) -> dict:
        by_name = {e["image"]: e for e in labels["images"]}
        correct = [s for s in self.images if by_name[s.image]["correct"]]
        damaged = [s for s in self.images if not by_name[s.image]["correct"]]
        ok_c = sum(s.intact_first_iteration == s.intact_patterns for s in correct)
        ok_d = sum(s.erased_correct == s.erased for s in damaged)
        return {
            "correct_images": len(correct),
            "correct_images_all_first_iteration": ok_c,
            "damaged_images": len(damaged),
            "damaged_images_all_erased_right": ok_d,
        }

    def confusion(self) -> dict:
        out: dict = {}
        for s in self.images:
            for k, v in s.confusion.items():
                out[k] = out.get(k, 0) + v
        return out
