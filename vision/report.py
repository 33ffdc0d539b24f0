# SPDX-License-Identifier: MIT
"""``octofuzz report vision``: both methods on a labelled set, beside the paper's figures.

Writes into the output folder: ``report.md`` (tables), ``report.json`` (the same
numbers), ``results-<method>.json`` (every pipeline JSON), ``confusion-<method>.png``
and the ``max_failures`` worst images per method (most errors first), annotated, in
``failures/<method>/<image stem>.png`` (prediction above the band, truth below it).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from octofuzz.golden.atomic_write import atomic_path
from octofuzz.golden.errors import UserError
from octofuzz.vision.annotate import annotate
from octofuzz.vision.dataset import load_labels
from octofuzz.vision.evaluate import CLASSES, MethodScore, score_image
from octofuzz.vision.image_io import read_bgr, write_png
from octofuzz.vision.params import DEFAULT_PARAMS, METHODS, VisionParams
from octofuzz.vision.pipeline import analyse_image

__all__ = ["PAPER", "evaluate_set", "write_report"]

MATCH_RULE_POLYGON = (
    "a predicted block matches a labelled block (at least 70 % inside the image) when each "
    "one's centre lies inside the other's polygon, one to one, nearest centres first; a "
    "prediction centred on a block less than 70 % visible is ignored, any other unmatched "
    "prediction is spurious."
)
MATCH_RULE_IOU = (
    "a predicted block matches a labelled block when their column ranges overlap with an "
    "intersection over union of at least 0.5, one to one, best first."
)

#: The paper's figures (section 4): correct patterns at the first iteration, erased samples.
PAPER = {"intact_first_iteration": 0.99, "erased_correct": 0.97}


def evaluate_set(
    data_dir: str | Path,
    methods=METHODS,
    params: VisionParams = DEFAULT_PARAMS,
    *,
    keep_failures: int = 0,
    progress=None,
):
    """Run every method on every labelled image: (labels, {method: MethodScore},
    {method: [result json]}, {method: [(score, annotated png)]}, seconds per method).
    The failures kept are the ``keep_failures`` images with the most errors (worst
    first; ties in set order), annotated after the run. ``progress(k, total)``
    (optional) is called after each (method, image)."""
    data = Path(data_dir)
    labels = load_labels(data)
    scores, results, failures, seconds = {}, {}, {}, {}
    images = {}
    for entry in labels["images"]:
        images[entry["image"]] = read_bgr(data / entry["image"])
    done, total = 0, len(methods) * len(labels["images"])
    for m in methods:
        ms = MethodScore(m)
        res = []
        t0 = time.perf_counter()
        for entry in labels["images"]:
            done += 1
            if progress is not None:
                progress(done, total)
            r = analyse_image(images[entry["image"]], m, params)
            js = r.to_json(entry["image"])
            ms.images.append(score_image(entry, js))
            res.append(js)
        seconds[m] = time.perf_counter() - t0
        worst = sorted(
            (k for k, s in enumerate(ms.images) if s.failed),
            key=lambda k: (-len(ms.images[k].errors), k),
        )[:keep_failures]
        fails = []
        for k in worst:
            entry = labels["images"][k]
            r = analyse_image(images[entry["image"]], m, params)
            fails.append((ms.images[k], annotate(images[entry["image"]], r, entry["blocks"])))
        scores[m], results[m], failures[m] = ms, res, fails
    return labels, scores, results, failures, seconds


#: Condition bins of the realistic set: (name, test on the label entry).
ANGLE_BINS = ((0, 30), (30, 60), (60, 90), (90, 120), (120, 150), (150, 180))
BLUR_BINS = ((0.0, 0.0), (0.0, 8.0), (8.0, 16.0), (16.0, 1e9))


def _realistic_conditions(e: dict) -> list[str]:
    a = float(e.get("angle_deg", 0.0)) % 180.0
    tags = [f"angle {lo}-{hi}" for lo, hi in ANGLE_BINS if lo <= a < hi]
    b = float(e.get("motion_blur_px", 0.0))
    if b <= 0:
        tags.append("no motion blur")
    else:
        tags += [
            f"motion blur {lo:g}-{hi:g} px" if hi < 1e9 else f"motion blur > {lo:g} px"
            for lo, hi in BLUR_BINS[1:]
            if lo < b <= hi
        ]
    q = e.get("jpeg_quality")
    tags.append("PNG" if q is None else ("JPEG q 60-79" if q < 80 else "JPEG q 80-95"))
    tags.append("grime" if e.get("grime") else "no grime")
    tags.append(f"shadow: {e.get('shadow', 'none')}")
    tags.append("objects beside" if e.get("objects") else "no objects")
    return tags


def _conditions(e: dict) -> list[str]:
    if "angle_deg" in e:
        return _realistic_conditions(e)
    return [e.get("shape", "?")] + (list(e.get("lighting", [])) or ["no lighting"])


def _by_condition(labels: dict, ms: MethodScore) -> dict:
    """{condition: {"images", "failed", "intact_blocks", "intact_kept", "worn_blocks",
    "worn_right"}}; an image counts under each of its conditions."""
    by_name = {e["image"]: e for e in labels["images"]}
    out: dict = {}
    if labels.get("realistic"):
        order = [f"angle {lo}-{hi}" for lo, hi in ANGLE_BINS] + [
            "no motion blur",
            "motion blur 0-8 px",
            "motion blur 8-16 px",
            "motion blur > 16 px",
            "PNG",
            "JPEG q 60-79",
            "JPEG q 80-95",
            "no grime",
            "grime",
            "shadow: none",
            "shadow: edge",
            "shadow: pole",
            "no objects",
            "objects beside",
        ]
    else:
        order = ["straight", "curved", "angled", "no lighting", "shadow", "low_contrast", "glare"]
    keys = ("images", "failed", "intact_blocks", "intact_kept", "worn_blocks", "worn_right")
    for c in order:
        out[c] = dict.fromkeys(keys, 0)
    for s in ms.images:
        for t in _conditions(by_name[s.image]):
            slot = out.setdefault(t, dict.fromkeys(keys, 0))
            slot["images"] += 1
            slot["failed"] += int(s.failed)
            slot["intact_blocks"] += s.intact_blocks
            slot["intact_kept"] += s.intact_kept
            slot["worn_blocks"] += s.erased
            slot["worn_right"] += s.erased_correct
    return {k: v for k, v in out.items() if v["images"]}


def _png_name(image: str) -> str:
    return Path(image).stem + ".png"


def _pct(v):
    return "n/a" if v is None else f"{100 * v:.1f} %"


def _ratio(num: int, den: int) -> str:
    return "-" if not den else f"{100 * num / den:.1f} % ({num}/{den})"


def _confusion_png(path: Path, method: str, conf: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [*CLASSES, "missed"]
    grid = [[conf.get((t, p), 0) for p in cols] for t in CLASSES]
    fig, ax = plt.subplots(figsize=(4.6, 3.6), dpi=110)
    ax.imshow(grid, cmap="Blues")
    for i, row in enumerate(grid):
        for j, v in enumerate(row):
            ax.text(
                j,
                i,
                str(v),
                ha="center",
                va="center",
                color="white" if v > max(map(max, grid)) / 2 else "black",
            )
    ax.set_xticks(range(4), ["1 white", "-1 black", "0 vague", "not found"])
    ax.set_yticks(range(3), ["1 white", "-1 black", "0 erased"])
    ax.set_xlabel("predicted class")
    ax.set_ylabel("true class")
    ax.set_title(f"blocks, method {method}")
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)


def write_report(
    data_dir: str | Path,
    out_dir: str | Path,
    methods=METHODS,
    params: VisionParams = DEFAULT_PARAMS,
    max_failures: int = 8,
    progress=None,
) -> dict:
    """Evaluate and write the report files; returns the summary dict (also report.json)."""
    labels, scores, results, failures, seconds = evaluate_set(
        data_dir, methods, params, keep_failures=max_failures, progress=progress
    )
    if not labels["images"]:
        raise UserError(f"{Path(data_dir) / 'labels.json'}: images: empty set")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = {
        "data": str(data_dir),
        "seed": labels.get("seed"),
        "realistic": bool(labels.get("realistic")),
        "images": len(labels["images"]),
        "size": [labels.get("width"), labels.get("height")],
        "paper": PAPER,
        "methods": {},
    }
    for m in methods:
        ms = scores[m]
        conf = ms.confusion()
        summary["methods"][m] = {
            "intact_first_iteration": ms.share("intact_first_iteration", "intact_patterns"),
            "intact_patterns": ms.total("intact_patterns"),
            "erased_correct": ms.share("erased_correct", "erased"),
            "erased_blocks": ms.total("erased"),
            "intact_kept": ms.share("intact_kept", "intact_blocks"),
            "intact_blocks": ms.total("intact_blocks"),
            "spurious_blocks": ms.total("spurious"),
            "failed_images": sum(s.failed for s in ms.images),
            "per_image": ms.image_shares(labels),
            "failed_by_condition": _by_condition(labels, ms),
            "confusion": {f"{t}->{p}": v for (t, p), v in sorted(conf.items(), key=str)},
            "seconds": round(seconds[m], 2),
        }
        (out / f"results-{m}.json").write_text(json.dumps(results[m], indent=1) + "\n")
        _confusion_png(out / f"confusion-{m}.png", m, conf)
        fdir = out / "failures" / m
        for old in fdir.glob("*.png") if fdir.exists() else []:
            old.unlink()
        for s, png in failures[m]:
            write_png(fdir / _png_name(s.image), png)
        summary["methods"][m]["failure_examples"] = [
            {"image": s.image, "annotated": _png_name(s.image), "errors": s.errors}
            for s, _ in failures[m]
        ]
    (out / "report.json").write_text(json.dumps(summary, indent=1) + "\n")
    (out / "report.md").write_text(_markdown(summary, scores))
    return summary


def _markdown(summary: dict, scores: dict) -> str:
    lines = [
        "# Vision front-end accuracy",
        "",
        f"Set `{summary['data']}`: {summary['images']} images "
        f"{summary['size'][0]}x{summary['size'][1]}, seed {summary['seed']}"
        + (" (realistic generator)." if summary.get("realistic") else "."),
        "",
        "Counting rule: " + (MATCH_RULE_POLYGON if summary.get("realistic") else MATCH_RULE_IOU),
        "Intact blocks kept = intact true blocks matched and kept; worn (erased) blocks right = "
        "worn true blocks matched and given the repaint action of their true colour; a true "
        "block with no match counts as wrong in both.",
        "",
        "| measure | paper | " + " | ".join(summary["methods"]) + " |",
        "| --- | --- | " + " | ".join("---" for _ in summary["methods"]) + " |",
    ]
    ms = summary["methods"]

    def row(name, key, paper, den):
        cells = [
            f"{_pct(v[key])} ({scores[m].total(key if key != 'intact_first_iteration' else key)}/"
            f"{v[den]})"
            for m, v in ms.items()
        ]
        return f"| {name} | {paper} | " + " | ".join(cells) + " |"

    lines.append(
        row(
            "intact patterns recognised at the 1st iteration",
            "intact_first_iteration",
            "99 %",
            "intact_patterns",
        )
    )
    lines.append(
        row("erased blocks given the right colour", "erased_correct", "97 %", "erased_blocks")
    )
    lines.append(row("intact blocks kept", "intact_kept", "-", "intact_blocks"))
    lines.append(
        "| spurious blocks | - | "
        + " | ".join(str(v["spurious_blocks"]) for v in ms.values())
        + " |"
    )
    lines.append(
        "| images with any error | - | "
        + " | ".join(f"{v['failed_images']}/{summary['images']}" for v in ms.values())
        + " |"
    )
    conds = list(next(iter(ms.values()))["failed_by_condition"])
    lines += [
        "",
        "By scene condition (an image counts under each of its conditions): intact blocks "
        "kept, worn blocks repainted in the right colour, images with any error:",
        "",
        "| condition | images | "
        + " | ".join(f"{m} kept | {m} worn right | {m} failed" for m in ms)
        + " |",
        "| --- | --- | " + " | ".join("--- | --- | ---" for _ in ms) + " |",
    ]
    for c in conds:
        cells = []
        for v in ms.values():
            d = v["failed_by_condition"][c]
            cells.append(
                f"{_ratio(d['intact_kept'], d['intact_blocks'])} | "
                f"{_ratio(d['worn_right'], d['worn_blocks'])} | {d['failed']}"
            )
        n = next(iter(ms.values()))["failed_by_condition"][c]["images"]
        lines.append(f"| {c} | {n} | " + " | ".join(cells) + " |")
    for m, v in ms.items():
        pi = v["per_image"]
        lines += [
            "",
            f"## {m}",
            "",
            f"Per image: {pi['correct_images_all_first_iteration']}/{pi['correct_images']} correct "
            f"curbs with every pattern recognised at the first iteration; "
            f"{pi['damaged_images_all_erased_right']}/{pi['damaged_images']} damaged curbs with "
            f"every erased block given the right colour. Run time {v['seconds']} s.",
            "",
            "| true \\ predicted | 1 | -1 | 0 | not found |",
            "| --- | --- | --- | --- | --- |",
        ]
        conf = scores[m].confusion()
        for t in CLASSES:
            lines.append(
                f"| {t} | "
                + " | ".join(str(conf.get((t, p), 0)) for p in (*CLASSES, "missed"))
                + " |"
            )
        lines += ["", f"![confusion](confusion-{m}.png)", "", "Failure examples:", ""]
        for f in v["failure_examples"]:
            lines.append(f"- `failures/{m}/{f['annotated']}`: " + "; ".join(f["errors"]))
    return "\n".join(lines) + "\n"
