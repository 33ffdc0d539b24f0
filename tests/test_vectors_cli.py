# SPDX-License-Identifier: MIT
"""``octofuzz vectors`` command line: output, defaults, one-line refusals; the committed
sets under vectors/ still verify against golden/."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from octofuzz.cli import main
from octofuzz.golden.vectors import verify_vector_set

ROOT = Path(__file__).resolve().parents[1]


def test_fuzzy_set_written_with_count_and_seed(tmp_path, capsys):
    out = tmp_path / "v"
    code = main(
        [
            "vectors",
            "--spec",
            "paper",
            "--fixed",
            "paper-q-wavg",
            "--out",
            str(out),
            "--count",
            "30",
            "--seed",
            "9",
        ]
    )
    assert code == 0
    assert "wrote 30 vectors of set paper-q-wavg (fuzzy, random, seed 9)" in capsys.readouterr().out
    manifest = json.loads((out / "manifest.json").read_text())
    assert (manifest["count"], manifest["seed"], manifest["selection"]) == (30, 9, "random")
    assert len((out / "expected.mem").read_text().splitlines()) == 31
    assert main(["vectors", "verify", str(out)]) == 0


def test_hopfield_default_is_exhaustive(tmp_path, capsys):
    out = tmp_path / "h"
    assert main(["vectors", "--hopfield", "hopfield-paper", "--out", str(out)]) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["selection"] == "exhaustive" and manifest["count"] == 2 * 3**3
    assert manifest["config"] is None and manifest["spec"]["source"] == "builtin:hopfield-paper"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--spec", "paper", "--out", "X"],
            "vectors: give --spec S --fixed F (fuzzy) or --hopfield SPEC",
        ),
        (
            ["--hopfield", "hopfield-paper", "--spec", "paper", "--out", "X"],
            "--hopfield: give either --hopfield SPEC or --spec S --fixed F, not both",
        ),
        (
            ["--spec", "paper", "--fixed", "paper-q", "--count", "0", "--out", "X"],
            "--count: 0: vector count must be in [1, 1048576]",
        ),
        (
            ["--spec", "paper", "--fixed", "paper-q"],
            "--out: missing (the folder to write the vector set into)",
        ),
        (
            ["--spec", "paper", "--fixed", "paper-q", "--exhaustive", "--out", "X"],
            "--exhaustive: 16,777,216 vectors is more than the 1,048,576 a set may hold",
        ),
        (["--spec", "paper", "--fixed", "nosuch.toml", "--out", "X"], "nosuch.toml"),
    ],
)
def test_bad_arguments_give_one_line_and_exit_2(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(["vectors", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("octofuzz: error: ") and err.count("\n") == 1
    assert message in err
    assert not (tmp_path / "X").exists()  # nothing written


def test_out_that_is_a_file_gives_one_line(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x")
    argv = ["vectors", "--hopfield", "hopfield-paper", "--out", str(target)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"octofuzz: error: --out: {target}: is a regular file, not a folder")
    assert err.count("\n") == 1 and target.read_text() == "x"


def test_ps_headers_refuse_a_hopfield_set(tmp_path, capsys):
    out = tmp_path / "h"
    assert main(["vectors", "--hopfield", "hopfield-paper", "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["vectors", "ps", str(out), "--out", str(tmp_path / "ps")]) == 2
    err = capsys.readouterr().err
    assert "the PS program drives the fuzzy AXI4-Lite core" in err and err.count("\n") == 1


@pytest.mark.parametrize("name", ["paper-q", "hopfield-paper"])
def test_committed_sets_verify(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    report = verify_vector_set(Path("vectors") / name)
    assert report.problems == [], (
        "vectors/" + name + " is stale: regenerate it with the command in vectors/README.md"
    )
    assert report.recomputed == report.count > 0


def test_vector_set_is_written_whole_and_a_foreign_folder_is_refused(tmp_path, capsys):
    from bad_input import assert_refused, run_cli

    out = tmp_path / "set"
    args = ["vectors", "--spec", "paper", "--fixed", "paper-q", "--count", "8", "--out", out]
    assert run_cli([*args, "--seed", "1"], capsys)[0] == 0
    first = (out / "manifest.json").read_bytes()
    assert run_cli([*args, "--seed", "2"], capsys)[0] == 0  # an earlier set is replaced whole
    assert (out / "manifest.json").read_bytes() != first
    assert run_cli(["vectors", "verify", out], capsys)[0] == 0
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("not a vector set")
    assert_refused([*args[:-1], mine], field="--out", capsys=capsys, keep=[tmp_path])
