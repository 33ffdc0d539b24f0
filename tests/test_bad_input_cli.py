# SPDX-License-Identifier: MIT
"""Bad-input table of rtl, synth, report (quant output, vision, closed-loop), vision,
dataset, sim, harvester, explore, cosim, hopfield and paper: every case exits 2 with one
line naming the field, and leaves every file already in the workspace byte-identical.

Spec, config, CSV and manifest *contents* are the readers' tables; here are the options,
paths, sizes and the files these commands read themselves (closed-loop config, labels,
images, sweep.csv). Ids start with the subcommand (``pytest --collect-only -q`` counts).
"""

import os
import struct
import zlib
from pathlib import Path

import pytest
from bad_input import assert_refused

SPEC_FIXED = ["--spec", "paper", "--fixed", "paper-q8-wavg"]
BIG = "100000x100000"


def _png(path: Path, w: int, h: int) -> None:
    """A tiny PNG whose header claims ``w x h`` (a decompression bomb's header)."""

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    data = chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 4)) + chunk(b"IEND", b"")
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + data)


@pytest.fixture(scope="module")
def ws(tmp_path_factory) -> Path:
    """A workspace with an earlier run's outputs and every kind of hostile path."""
    d = tmp_path_factory.mktemp("bad-input-cli")
    (d / "file.txt").write_text("an existing regular file\n")
    (d / "emptydir").mkdir()
    os.mkfifo(d / "fifo")
    (d / "dangling").symlink_to(d / "missing-target")
    (d / "link-to-fifo").symlink_to(d / "fifo")
    prev = d / "prev"  # an earlier good run (rtl-like): must survive every failed run
    prev.mkdir()
    (prev / "manifest.json").write_text('{"files": []}\n')
    (prev / "octofuzz_core.sv").write_text("module octofuzz_core; endmodule\n")
    (prev / "labels.json").write_text('{"images": []}\n')
    (prev / ".octofuzz-output").write_bytes(b"")  # written by an earlier octofuzz run
    foreign = d / "home"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("not octofuzz's\n")
    cfg = d / "cfg"
    cfg.mkdir()
    configs = {
        "dt0": "[plant]\ndt_s = 0\n",
        "dtinf": "[plant]\ndt_s = inf\n",
        "dtneg": "[plant]\ndt_s = -0.001\n",
        "noise_nan": "[loop]\nangle_noise_deg = nan\n",
        "rate_noise_neg": "[loop]\nrate_noise_deg_s = -1.0\n",
        "tend_neg": "[loop]\nt_end_s = -1.0\n",
        "tend_huge": "[loop]\nt_end_s = 1e300\n",
        "period_nan": "[loop]\ncontrol_period_s = nan\n",
        "period_odd": "[loop]\ncontrol_period_s = 0.0055\n",
        "gain_zero": "[loop]\ninput_gain = 0.0\n",
        "diverged_neg": "[loop]\ndiverged_deg = -5.0\n",
        "mass_neg": "[plant]\nframe_kg = -4.2\n",
        "mass_inf": "[plant]\nrotor_kg = inf\n",
        "arm_nan": "[disturbance]\narm_kg = nan\n",
        "step_big": "[disturbance]\nstep_dtheta_deg = 1e9\n",
        "arm_late": "[loop]\nt_end_s = 1.0\n[disturbance]\narm_start_s = 2.0\n",
        "unknown_key": "[plant]\nwingspan_m = 2.0\n",
        "unknown_section": "[rotor]\nkv = 1\n",
        "string_value": '[plant]\ndt_s = "fast"\n',
        "not_table": "loop = 3\n",
        "bad_toml": "[loop\nt_end_s = 1\n",
    }
    for name, text in configs.items():
        (cfg / f"{name}.toml").write_text(text)
    (cfg / "latin1.toml").write_bytes(b"[loop]\n# caf\xe9\n")
    _png(d / "bomb.png", 100_000, 100_000)
    _png(d / "bomb30k.png", 30_000, 30_000)
    (d / "empty.png").write_bytes(b"")
    (d / "text.png").write_text("not an image")
    (d / "tiny.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    data = d / "data"
    data.mkdir()
    (data / "labels.json").write_text("{not json")
    (d / "data-list").mkdir()
    (d / "data-list" / "labels.json").write_text("[1, 2]\n")
    (d / "data-entry").mkdir()
    (d / "data-entry" / "labels.json").write_text('{"images": [{"image": "a.png"}]}\n')
    n = 64
    mem = [1 if i % 2 == 0 else -1 for i in range(n)]
    (d / "h64.toml").write_text(
        f"[hopfield]\nname = 'h64'\nneurons = {n}\nmemories = [{mem}, {[-v for v in mem]}]\n"
        "max_iterations = 8\n"
    )
    for name, content in (
        ("dir", None),
        ("latin1", b"\xff\xfe,\xe9\n"),
        ("nul", b"a\0b\n"),
        ("other-sweep", b"input.frac,config\n3,x\n"),
    ):
        sweep = d / f"explore-{name}"
        sweep.mkdir()
        if content is None:
            (sweep / "sweep.csv").mkdir()
        else:
            (sweep / "sweep.csv").write_bytes(content)
    big = d / "explore-bigcell"
    big.mkdir()
    (big / "sweep.csv").write_text('"' + "x" * 200_000 + '"\n')
    return d


def P(ws: Path, text: str) -> str:
    return text.replace("{d}", str(ws))


# -- output folders: every command that writes one refuses the same hostile paths --------------

OUT_COMMANDS = {
    "rtl": (["rtl", *SPEC_FIXED, "--no-check", "--out"], "--out"),
    "synth": (["synth", *SPEC_FIXED, "--out"], "--out"),
    "dataset": (["dataset", "curb", "--count", "1", "--out"], "--out"),
    "report-quant": (["report", "quant", *SPEC_FIXED, "--no-synth", "--out"], "--out"),
    "report-vision": (["report", "vision", "--data", "{d}/data", "--out"], "--out"),
    "report-closed-loop": (["report", "closed-loop", "--no-rtl", "--out"], "--out"),
    "sim": (
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--out"],
        "--out",
    ),
    "harvester": (["harvester", "--plot"], "--plot"),
    "vision": (["vision", "{d}/text.png", "--out"], "--out"),
    "explore": (["explore", "--spec", "paper", "--vary", "input.width=8", "--out"], "--out"),
}
HOSTILE_FOLDERS = {
    "regular-file": "{d}/file.txt",
    "fifo": "{d}/fifo",
    "symlink-to-fifo": "{d}/link-to-fifo",
    "dangling-symlink": "{d}/dangling",
    "device": "/dev/null",
    "under-a-file": "{d}/file.txt/sub",
    "empty-path": "",
}
FOREIGN = (
    "rtl",
    "synth",
    "dataset",
    "report-quant",
    "report-vision",
    "report-closed-loop",
    "sim",
    "harvester",
)

CASES = []
for cmd, (argv, field) in OUT_COMMANDS.items():
    for kind, path in HOSTILE_FOLDERS.items():
        CASES.append(pytest.param([*argv, path], field, id=f"{cmd}-out-{kind}"))
    if cmd in FOREIGN:
        CASES.append(pytest.param([*argv, "{d}/home"], field, id=f"{cmd}-out-foreign-folder"))

# explore/report quant caches are folders too
for cmd, argv in (
    ("explore", ["explore", "--spec", "paper", "--vary", "input.width=8"]),
    ("report-quant", ["report", "quant", *SPEC_FIXED]),
):
    for kind in ("regular-file", "fifo", "device"):
        CASES.append(
            pytest.param(
                [*argv, "--cache", HOSTILE_FOLDERS[kind]], "--cache", id=f"{cmd}-cache-{kind}"
            )
        )

# -- numbers ------------------------------------------------------------------------------------

NUMBER_CASES = [
    # (id, argv, field)
    ("synth-jobs-negative", ["synth", *SPEC_FIXED, "--jobs=-1"], "--jobs"),
    ("synth-jobs-zero", ["synth", *SPEC_FIXED, "--jobs", "0"], "--jobs"),
    ("synth-jobs-huge", ["synth", *SPEC_FIXED, "--jobs", "100000"], "--jobs"),
    ("synth-jobs-text", ["synth", *SPEC_FIXED, "--jobs", "two"], "--jobs"),
    ("synth-jobs-float", ["synth", *SPEC_FIXED, "--jobs", "1.5"], "--jobs"),
    ("cosim-jobs-negative", ["cosim", *SPEC_FIXED, "--jobs=-1"], "--jobs"),
    ("cosim-jobs-zero", ["cosim", *SPEC_FIXED, "--jobs", "0"], "--jobs"),
    ("cosim-seed-negative", ["cosim", *SPEC_FIXED, "--seed=-1"], "--seed"),
    ("cosim-seed-huge", ["cosim", *SPEC_FIXED, "--seed", str(2**64)], "--seed"),
    ("cosim-seed-nan", ["cosim", *SPEC_FIXED, "--seed", "nan"], "--seed"),
    ("cosim-count-zero", ["cosim", *SPEC_FIXED, "--count", "0"], "--count"),
    ("cosim-count-negative", ["cosim", *SPEC_FIXED, "--count=-5"], "--count"),
    ("cosim-count-float", ["cosim", *SPEC_FIXED, "--count", "1e3"], "--count"),
    ("cosim-count-nan", ["cosim", *SPEC_FIXED, "--count", "nan"], "--count"),
    ("cosim-count-huge", ["cosim", *SPEC_FIXED, "--count", str(10**10)], "--count"),
    (
        "cosim-count-and-exhaustive",
        ["cosim", *SPEC_FIXED, "--count", "5", "--exhaustive"],
        "--count",
    ),
    ("cosim-idle-over", ["cosim", *SPEC_FIXED, "--idle", "99"], "--idle"),
    ("cosim-idle-negative", ["cosim", *SPEC_FIXED, "--idle=-1"], "--idle"),
    ("cosim-backpressure-over", ["cosim", *SPEC_FIXED, "--backpressure", "96"], "--backpressure"),
    ("cosim-backpressure-text", ["cosim", *SPEC_FIXED, "--backpressure", "lots"], "--backpressure"),
    (
        "cosim-spec-missing",
        ["cosim", "--spec", "{d}/nope.toml", "--fixed", "paper-q8-wavg"],
        "nope.toml",
    ),
    ("cosim-fixed-missing", ["cosim", "--spec", "paper", "--fixed", "{d}/nope.toml"], "nope.toml"),
    ("dataset-seed-negative", ["dataset", "curb", "--out", "{d}/ds", "--seed=-1"], "--seed"),
    ("dataset-seed-huge", ["dataset", "curb", "--out", "{d}/ds", "--seed", str(2**32)], "--seed"),
    ("dataset-seed-float", ["dataset", "curb", "--out", "{d}/ds", "--seed", "1.5"], "--seed"),
    ("dataset-seed-nan", ["dataset", "curb", "--out", "{d}/ds", "--seed", "nan"], "--seed"),
    ("dataset-count-zero", ["dataset", "curb", "--out", "{d}/ds", "--count", "0"], "--count"),
    ("dataset-count-negative", ["dataset", "curb", "--out", "{d}/ds", "--count=-3"], "--count"),
    ("dataset-count-huge", ["dataset", "curb", "--out", "{d}/ds", "--count", "10001"], "--count"),
    ("dataset-count-text", ["dataset", "curb", "--out", "{d}/ds", "--count", "many"], "--count"),
    ("dataset-size-huge", ["dataset", "curb", "--out", "{d}/prev", "--size", BIG], "--size"),
    (
        "dataset-size-over-range",
        ["dataset", "curb", "--out", "{d}/prev", "--size", "9000x100"],
        "--size",
    ),
    ("dataset-size-tiny", ["dataset", "curb", "--out", "{d}/ds", "--size", "10x10"], "--size"),
    ("dataset-size-one-number", ["dataset", "curb", "--out", "{d}/ds", "--size", "640"], "--size"),
    ("dataset-size-text", ["dataset", "curb", "--out", "{d}/ds", "--size", "axb"], "--size"),
    ("dataset-size-three", ["dataset", "curb", "--out", "{d}/ds", "--size", "640x360x3"], "--size"),
    ("dataset-size-zero", ["dataset", "curb", "--out", "{d}/ds", "--size", "0x0"], "--size"),
    ("dataset-size-negative", ["dataset", "curb", "--out", "{d}/ds", "--size=-640x360"], "--size"),
    ("dataset-size-float", ["dataset", "curb", "--out", "{d}/ds", "--size", "640.5x360"], "--size"),
    (
        "dataset-size-narrow",
        ["dataset", "curb", "--out", "{d}/prev", "--size", "100x300"],
        "--size",
    ),
    (
        "sim-t-end-nan",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "nan"],
        "--t-end",
    ),
    (
        "sim-t-end-inf",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "inf"],
        "--t-end",
    ),
    (
        "sim-t-end-huge",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "1e300"],
        "--t-end",
    ),
    (
        "sim-t-end-over-an-hour",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "3601"],
        "--t-end",
    ),
    (
        "sim-t-end-zero",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "0"],
        "--t-end",
    ),
    (
        "sim-t-end-negative",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end=-1"],
        "--t-end",
    ),
    (
        "sim-t-end-text",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--t-end", "long"],
        "--t-end",
    ),
    (
        "sim-t-end-before-onset",
        [
            "sim",
            "closed-loop",
            "--controller",
            "pid",
            "--disturbance",
            "arm",
            "--t-end",
            "0.3",
            "--out",
            "{d}/prev",
        ],
        "--t-end",
    ),
    (
        "sim-seed-negative",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--seed=-1"],
        "--seed",
    ),
    (
        "sim-seed-float",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "step", "--seed", "0.5"],
        "--seed",
    ),
    (
        "sim-controller-unknown",
        ["sim", "closed-loop", "--controller", "lqr", "--disturbance", "step"],
        "--controller",
    ),
    (
        "sim-disturbance-unknown",
        ["sim", "closed-loop", "--controller", "pid", "--disturbance", "gust"],
        "--disturbance",
    ),
    ("sim-controller-missing", ["sim", "closed-loop", "--disturbance", "step"], "--controller"),
    (
        "report-closed-loop-t-end-nan",
        ["report", "closed-loop", "--no-rtl", "--t-end", "nan", "--out", "{d}/prev"],
        "--t-end",
    ),
    (
        "report-closed-loop-t-end-before-onset",
        ["report", "closed-loop", "--no-rtl", "--t-end", "0.2", "--out", "{d}/prev"],
        "--t-end",
    ),
    ("report-closed-loop-seed-negative", ["report", "closed-loop", "--seed=-1"], "--seed"),
    ("harvester-turns-zero", ["harvester", "--turns", "0"], "--turns"),
    ("harvester-turns-negative", ["harvester", "--turns=-3"], "--turns"),
    ("harvester-turns-float", ["harvester", "--turns", "4.5"], "--turns"),
    ("harvester-turns-exp", ["harvester", "--turns", "1e3"], "--turns"),
    ("harvester-turns-huge", ["harvester", "--turns", str(10**8)], "--turns"),
    ("harvester-turns-digits", ["harvester", "--turns", "9" * 5000], "--turns"),
    ("harvester-turns-text", ["harvester", "--turns", "many"], "--turns"),
    ("harvester-field-nan", ["harvester", "--field-uT", "nan"], "--field-uT"),
    ("harvester-field-inf", ["harvester", "--field-uT", "inf"], "--field-uT"),
    ("harvester-field-negative", ["harvester", "--field-uT=-1"], "--field-uT"),
    ("harvester-field-zero", ["harvester", "--field-uT", "0"], "--field-uT"),
    ("harvester-field-huge", ["harvester", "--field-uT", "1e7"], "--field-uT"),
    ("harvester-field-saturating", ["harvester", "--field-uT", "1e6"], "--field-uT"),
    ("harvester-field-text", ["harvester", "--field-uT", "strong"], "--field-uT"),
    ("harvester-spec-missing", ["harvester", "--spec", "{d}/nope.toml"], "nope.toml"),
    ("harvester-spec-folder", ["harvester", "--spec", "{d}/emptydir"], "emptydir"),
    ("vision-work-width-negative", ["vision", "{d}/text.png", "--work-width=-1"], "--work-width"),
    ("vision-work-width-small", ["vision", "{d}/text.png", "--work-width", "10"], "--work-width"),
    (
        "vision-work-width-huge",
        ["vision", "{d}/text.png", "--work-width", "100000"],
        "--work-width",
    ),
    ("vision-work-width-text", ["vision", "{d}/text.png", "--work-width", "wide"], "--work-width"),
    ("vision-method-unknown", ["vision", "{d}/text.png", "--method", "sobel"], "--method"),
    (
        "report-vision-failures-negative",
        ["report", "vision", "--data", "{d}/data", "--failures=-1"],
        "--failures",
    ),
    (
        "report-vision-failures-huge",
        ["report", "vision", "--data", "{d}/data", "--failures", "1001"],
        "--failures",
    ),
    (
        "report-vision-failures-text",
        ["report", "vision", "--data", "{d}/data", "--failures", "x"],
        "--failures",
    ),
    (
        "report-vision-method-unknown",
        ["report", "vision", "--data", "{d}/data", "--method", "all"],
        "--method",
    ),
    ("report-quant-grid-one", ["report", "quant", *SPEC_FIXED, "--grid", "1"], "--grid"),
    ("report-quant-grid-zero", ["report", "quant", *SPEC_FIXED, "--grid", "0"], "--grid"),
    ("report-quant-grid-negative", ["report", "quant", *SPEC_FIXED, "--grid=-5"], "--grid"),
    (
        "report-quant-grid-memory",
        ["report", "quant", *SPEC_FIXED, "--no-synth", "--grid", "100000", "--out", "{d}/prev"],
        "--grid",
    ),
    ("report-quant-grid-over", ["report", "quant", *SPEC_FIXED, "--grid", "100001"], "--grid"),
    ("report-quant-grid-nan", ["report", "quant", *SPEC_FIXED, "--grid", "nan"], "--grid"),
    ("report-quant-grid-float", ["report", "quant", *SPEC_FIXED, "--grid", "60.5"], "--grid"),
    (
        "report-quant-hopfield-64",
        [
            "report",
            "quant",
            *SPEC_FIXED,
            "--no-synth",
            "--grid",
            "5",
            "--hopfield",
            "{d}/h64.toml",
            "--out",
            "{d}/prev",
        ],
        "--hopfield",
    ),
    (
        "report-quant-hopfield-missing",
        [
            "report",
            "quant",
            *SPEC_FIXED,
            "--no-synth",
            "--hopfield",
            "{d}/nope.toml",
            "--out",
            "{d}/prev",
        ],
        "nope.toml",
    ),
    (
        "report-quant-same-config-twice",
        [
            "report",
            "quant",
            *SPEC_FIXED,
            "--fixed",
            "paper-q8-wavg",
            "--no-synth",
            "--out",
            "{d}/prev",
        ],
        "--fixed",
    ),
    (
        "report-quant-fixed-missing",
        ["report", "quant", "--spec", "paper", "--no-synth", "--fixed", "{d}/nope.toml"],
        "nope.toml",
    ),
    (
        "explore-grid-one",
        ["explore", "--spec", "paper", "--vary", "input.width=8", "--grid", "1"],
        "--grid",
    ),
    (
        "explore-grid-memory",
        [
            "explore",
            "--spec",
            "paper",
            "--vary",
            "input.width=8",
            "--grid",
            "100000",
            "--out",
            "{d}/ex",
        ],
        "--grid",
    ),
    (
        "explore-grid-text",
        ["explore", "--spec", "paper", "--vary", "input.width=8", "--grid", "fine"],
        "--grid",
    ),
    (
        "explore-screen-negative",
        ["explore", "--spec", "paper", "--vary", "input.width=8", "--screen=-1"],
        "--screen",
    ),
    (
        "explore-vary-width-huge",
        ["explore", "--spec", "paper", "--vary", "output.width=1000000000000", "--out", "{d}/ex"],
        "output.width",
    ),
    (
        "explore-vary-range-huge",
        ["explore", "--spec", "paper", "--vary", "output.width=1:1000000000000", "--out", "{d}/ex"],
        "output.width",
    ),
    (
        "explore-vary-digits",
        ["explore", "--spec", "paper", "--vary", "input.width=" + "9" * 5000, "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-width-zero",
        ["explore", "--spec", "paper", "--vary", "input.width=0:4", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-frac-negative",
        ["explore", "--spec", "paper", "--vary", "input.frac=-1,2", "--out", "{d}/ex"],
        "input.frac",
    ),
    (
        "explore-vary-samples-one",
        ["explore", "--spec", "paper", "--vary", "samples=1", "--out", "{d}/ex"],
        "samples",
    ),
    (
        "explore-vary-samples-huge",
        ["explore", "--spec", "paper", "--vary", "samples=1000000000", "--out", "{d}/ex"],
        "samples",
    ),
    (
        "explore-vary-step-zero",
        ["explore", "--spec", "paper", "--vary", "input.width=8:12:0", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-reversed",
        ["explore", "--spec", "paper", "--vary", "input.width=12:8", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-text",
        ["explore", "--spec", "paper", "--vary", "input.width=wide", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-unknown",
        ["explore", "--spec", "paper", "--vary", "colour.width=8", "--out", "{d}/ex"],
        "colour.width",
    ),
    (
        "explore-vary-no-equals",
        ["explore", "--spec", "paper", "--vary", "input.width", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-repeated-value",
        ["explore", "--spec", "paper", "--vary", "input.width=8,8", "--out", "{d}/ex"],
        "input.width",
    ),
    (
        "explore-vary-twice",
        [
            "explore",
            "--spec",
            "paper",
            "--vary",
            "input.width=8",
            "--vary",
            "input.width=9",
            "--out",
            "{d}/ex",
        ],
        "--vary",
    ),
    (
        "explore-vary-rounding-unknown",
        ["explore", "--spec", "paper", "--vary", "rounding=banker", "--out", "{d}/ex"],
        "rounding",
    ),
    ("explore-vary-none", ["explore", "--spec", "paper", "--out", "{d}/ex"], "--vary"),
    (
        "explore-million-configs",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--vary",
            "input.width=2:64",
            "--vary",
            "output.width=2:64",
            "--vary",
            "membership.width=2:64",
            "--out",
            "{d}/ex",
        ],
        "--vary",
    ),
    (
        "explore-too-many-configs",
        [
            "explore",
            "--spec",
            "paper",
            "--vary",
            "input.width=1:64",
            "--vary",
            "output.width=1:64",
            "--vary",
            "membership.width=1:64",
            "--vary",
            "strength.width=1:64",
            "--out",
            "{d}/ex",
        ],
        "--vary",
    ),
    (
        "explore-budget-nan",
        ["explore", "--spec", "paper", "--budget", "nanrpm", "--out", "{d}/ex"],
        "--budget",
    ),
    (
        "explore-budget-negative",
        ["explore", "--spec", "paper", "--budget=-1rpm", "--out", "{d}/ex"],
        "--budget",
    ),
    (
        "explore-budget-no-unit",
        ["explore", "--spec", "paper", "--budget", "1", "--out", "{d}/ex"],
        "--budget",
    ),
    (
        "explore-budget-no-synth",
        ["explore", "--spec", "paper", "--budget", "1rpm", "--no-synth", "--out", "{d}/ex"],
        "--budget",
    ),
    (
        "explore-write-folder",
        ["explore", "--spec", "paper", "--budget", "1rpm", "--write", "{d}/emptydir"],
        "--write",
    ),
    (
        "explore-write-under-file",
        ["explore", "--spec", "paper", "--budget", "1rpm", "--write", "{d}/file.txt/x.toml"],
        "--write",
    ),
    (
        "explore-write-dangling",
        ["explore", "--spec", "paper", "--budget", "1rpm", "--write", "{d}/dangling"],
        "--write",
    ),
    (
        "explore-base-missing",
        [
            "explore",
            "--spec",
            "paper",
            "--base",
            "{d}/nope.toml",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/ex",
        ],
        "nope.toml",
    ),
    (
        "explore-resume-folder-csv",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--grid",
            "5",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/explore-dir",
        ],
        "sweep.csv",
    ),
    (
        "explore-resume-latin1-csv",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--grid",
            "5",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/explore-latin1",
        ],
        "sweep.csv",
    ),
    (
        "explore-resume-nul-csv",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--grid",
            "5",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/explore-nul",
        ],
        "sweep.csv",
    ),
    (
        "explore-resume-other-sweep",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--grid",
            "5",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/explore-other-sweep",
        ],
        "sweep.csv",
    ),
    (
        "explore-resume-huge-cell",
        [
            "explore",
            "--spec",
            "paper",
            "--no-synth",
            "--grid",
            "5",
            "--vary",
            "input.width=8",
            "--out",
            "{d}/explore-bigcell",
        ],
        "sweep.csv",
    ),
    (
        "rtl-spec-missing",
        ["rtl", "--spec", "{d}/nope.toml", "--fixed", "paper-q8-wavg", "--out", "{d}/prev"],
        "nope.toml",
    ),
    (
        "rtl-spec-folder",
        ["rtl", "--spec", "{d}/emptydir", "--fixed", "paper-q8-wavg", "--out", "{d}/prev"],
        "emptydir",
    ),
    (
        "rtl-fixed-missing",
        ["rtl", "--spec", "paper", "--fixed", "{d}/nope.toml", "--out", "{d}/prev"],
        "nope.toml",
    ),
    (
        "rtl-fixed-folder",
        ["rtl", "--spec", "paper", "--fixed", "{d}/emptydir", "--out", "{d}/prev"],
        "emptydir",
    ),
    (
        "rtl-fixed-unknown-builtin",
        ["rtl", "--spec", "paper", "--fixed", "paper-q99", "--out", "{d}/prev"],
        "paper-q99",
    ),
    (
        "rtl-hopfield-missing",
        ["rtl", *SPEC_FIXED, "--hopfield", "{d}/nope.toml", "--out", "{d}/prev"],
        "nope.toml",
    ),
    ("rtl-fixed-required", ["rtl", "--spec", "paper", "--out", "{d}/prev"], "--fixed"),
    ("rtl-spec-required", ["rtl", "--fixed", "paper-q8-wavg", "--out", "{d}/prev"], "--spec"),
    (
        "synth-spec-missing",
        ["synth", "--spec", "{d}/nope.toml", "--fixed", "paper-q8-wavg", "--out", "{d}/prev"],
        "nope.toml",
    ),
    (
        "synth-fixed-missing",
        ["synth", "--spec", "paper", "--fixed", "{d}/nope.toml", "--out", "{d}/prev"],
        "nope.toml",
    ),
    (
        "synth-hopfield-missing",
        ["synth", *SPEC_FIXED, "--hopfield", "{d}/nope.toml", "--out", "{d}/prev"],
        "nope.toml",
    ),
    ("synth-unknown-option", ["synth", *SPEC_FIXED, "--vivado"], "--vivado"),
    ("hopfield-input-short", ["hopfield", "--input", "1,1"], "--input"),
    ("hopfield-input-long", ["hopfield", "--input", "1,1,1,1"], "--input"),
    ("hopfield-input-two", ["hopfield", "--input", "1,2,1"], "--input"),
    ("hopfield-input-text", ["hopfield", "--input", "white,black,white"], "--input"),
    ("hopfield-input-empty", ["hopfield", "--input", ""], "--input"),
    ("hopfield-input-gap", ["hopfield", "--input", "1,,1"], "--input"),
    ("hopfield-input-float", ["hopfield", "--input", "1,0.5,-1"], "--input"),
    ("hopfield-input-nan", ["hopfield", "--input", "nan,1,1"], "--input"),
    ("hopfield-input-missing", ["hopfield"], "--input"),
    ("hopfield-mode-unknown", ["hopfield", "--input", "1,0,1", "--mode", "random"], "--mode"),
    (
        "hopfield-spec-missing",
        ["hopfield", "--spec", "{d}/nope.toml", "--input", "1,0,1"],
        "nope.toml",
    ),
    (
        "hopfield-spec-folder",
        ["hopfield", "--spec", "{d}/emptydir", "--input", "1,0,1"],
        "emptydir",
    ),
    (
        "hopfield-64-input-short",
        ["hopfield", "--spec", "{d}/h64.toml", "--input", "1,0,1"],
        "--input",
    ),
    ("paper-spec-missing", ["paper", "--spec", "{d}/nope.toml"], "nope.toml"),
    ("paper-spec-folder", ["paper", "--spec", "{d}/emptydir"], "emptydir"),
    ("paper-spec-unknown-builtin", ["paper", "--spec", "paper-v9"], "paper-v9"),
    ("paper-spec-other-inputs", ["paper", "--spec", "{d}/h64.toml"], "h64.toml"),
    ("paper-unknown-option", ["paper", "--table", "5"], "--table"),
    ("octofuzz-unknown-command", ["frobnicate"], "frobnicate"),
    ("octofuzz-unknown-option", ["--colour"], "--colour"),
]
CASES += [pytest.param(argv, field, id=name) for name, argv, field in NUMBER_CASES]

# -- files these commands read themselves ---------------------------------------------------------

for name in (
    "dt0",
    "dtinf",
    "dtneg",
    "noise_nan",
    "rate_noise_neg",
    "tend_neg",
    "tend_huge",
    "period_nan",
    "period_odd",
    "gain_zero",
    "diverged_neg",
    "mass_neg",
    "mass_inf",
    "arm_nan",
    "step_big",
    "unknown_key",
    "unknown_section",
    "string_value",
    "not_table",
    "bad_toml",
    "latin1",
):
    CASES.append(
        pytest.param(
            [
                "sim",
                "closed-loop",
                "--controller",
                "pid",
                "--disturbance",
                "step",
                "--config",
                f"{{d}}/cfg/{name}.toml",
                "--out",
                "{d}/prev",
            ],
            f"{name}.toml",
            id=f"sim-config-{name}",
        )
    )
CASES.append(
    pytest.param(
        [
            "sim",
            "closed-loop",
            "--controller",
            "pid",
            "--disturbance",
            "arm",
            "--config",
            "{d}/cfg/arm_late.toml",
        ],
        "loop.t_end_s",
        id="sim-config-ends-before-onset",
    )
)
for name in ("dt0", "noise_nan", "bad_toml"):
    CASES.append(
        pytest.param(
            [
                "report",
                "closed-loop",
                "--no-rtl",
                "--config",
                f"{{d}}/cfg/{name}.toml",
                "--out",
                "{d}/prev",
            ],
            f"{name}.toml",
            id=f"report-closed-loop-config-{name}",
        )
    )
for kind, path in (
    ("missing", "{d}/cfg/nope.toml"),
    ("folder", "{d}/emptydir"),
    ("fifo-dir", "{d}/dangling"),
):
    CASES.append(
        pytest.param(
            [
                "sim",
                "closed-loop",
                "--controller",
                "pid",
                "--disturbance",
                "step",
                "--config",
                path,
            ],
            "--config",
            id=f"sim-config-path-{kind}",
        )
    )

for kind, path, field in (
    ("missing", "{d}/nope.png", "nope.png"),
    ("folder", "{d}/emptydir", "emptydir"),
    ("empty", "{d}/empty.png", "empty.png"),
    ("text", "{d}/text.png", "text.png"),
    ("signature-only", "{d}/tiny.png", "tiny.png"),
    ("bomb-100000", "{d}/bomb.png", "bomb.png"),
    ("bomb-30000", "{d}/bomb30k.png", "bomb30k.png"),
    ("dangling", "{d}/dangling", "dangling"),
):
    CASES.append(
        pytest.param(["vision", path, "--out", "{d}/prev"], field, id=f"vision-image-{kind}")
    )

for kind, path, field in (
    ("missing", "{d}/nope", "nope"),
    ("regular-file", "{d}/file.txt", "file.txt"),
    ("no-labels", "{d}/emptydir", "labels.json"),
    ("labels-not-json", "{d}/data", "labels.json"),
    ("labels-a-list", "{d}/data-list", "labels.json"),
    ("labels-entry-incomplete", "{d}/data-entry", "images[0]"),
):
    CASES.append(
        pytest.param(
            ["report", "vision", "--data", path, "--out", "{d}/prev"],
            field,
            id=f"report-vision-data-{kind}",
        )
    )


@pytest.mark.parametrize("argv, field", CASES)
def test_refused(argv, field, ws, capsys):
    argv = [P(ws, a) for a in argv]
    assert_refused(argv, field=P(ws, field), capsys=capsys, keep=[ws])
