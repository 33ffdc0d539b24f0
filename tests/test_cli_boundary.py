# SPDX-License-Identifier: MIT
"""octofuzz/cli.py's error boundary (exit 2 / 70 / 130, one line, traceback only with
--debug) and outputs kept whole when a run fails or is interrupted."""

import argparse
import csv
import errno
import io
from pathlib import Path

import pytest

from octofuzz import cli
from octofuzz.golden.errors import UserError


def _parser_running(run):
    def build():
        root = argparse.ArgumentParser(prog="octofuzz")
        root.add_argument("--debug", action="store_true")
        cli.CommandTree(root).add(("boom",), help="test").set_defaults(func=run)
        return root

    return build


def _raise(exc):
    def run(args):
        raise exc

    return run


@pytest.mark.parametrize(
    "exc, line",
    [
        (UserError("x.toml: a.b: bad"), "octofuzz: error: x.toml: a.b: bad"),
        (
            FileNotFoundError(errno.ENOENT, "No such file or directory", "in.csv"),
            "octofuzz: error: in.csv: No such file or directory",
        ),
        (
            PermissionError(errno.EACCES, "Permission denied", "/root/x", None, "/y"),
            "octofuzz: error: /root/x -> /y: Permission denied",
        ),
        (MemoryError(), "octofuzz: error: memory: the machine ran out of memory"),
        (
            UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"),
            "octofuzz: error: input: not UTF-8 text (invalid start byte at byte 0)",
        ),
    ],
)
def test_expected_errors_exit_2_in_one_line(monkeypatch, capsys, exc, line):
    monkeypatch.setattr(cli, "build_parser", _parser_running(_raise(exc)))
    assert cli.main(["boom"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(line), err


def test_ctrl_c_exits_130(monkeypatch, capsys):
    monkeypatch.setattr(cli, "build_parser", _parser_running(_raise(KeyboardInterrupt())))
    assert cli.main(["boom"]) == 130
    assert capsys.readouterr().err.count("\n") == 1


def test_bug_is_one_line_exit_70_traceback_only_with_debug(monkeypatch, capsys):
    monkeypatch.setattr(cli, "build_parser", _parser_running(_raise(ZeroDivisionError("oops"))))
    monkeypatch.delenv("OCTOFUZZ_DEBUG", raising=False)
    assert cli.main(["boom"]) == 70
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("octofuzz: internal error: ZeroDivisionError: oops") and "report" in err
    assert cli.main(["boom", "--debug"]) == 70
    assert "Traceback" in capsys.readouterr().err
    monkeypatch.setenv("OCTOFUZZ_DEBUG", "1")
    assert cli.main(["boom"]) == 70
    assert "Traceback" in capsys.readouterr().err


class _FullDisk(io.StringIO):
    def write(self, text):
        raise OSError(errno.ENOSPC, "No space left on device")


def test_stdout_on_a_full_disk(monkeypatch, capsys):
    monkeypatch.setattr(cli, "build_parser", _parser_running(lambda args: print("x") or 0))
    monkeypatch.setattr("sys.stdout", _FullDisk())
    assert cli.main(["boom"]) == 2
    assert capsys.readouterr().err == (
        "octofuzz: error: standard output: No space left on device\n"
    )


@pytest.mark.sim
def test_failed_rtl_run_keeps_the_earlier_good_run(tmp_path, capsys):
    out = tmp_path / "rtl"
    argv = ["rtl", "--spec", "paper", "--fixed", "paper-q8-wavg", "--no-check", "--out", str(out)]
    assert cli.main(argv) == 0
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert Path("vivado/project.tcl") in before  # the tree has a subfolder too
    bad = tmp_path / "bad.toml"
    bad.write_text('[fixed]\nname = "x"\narchitecture = "wavg"\n[formats]\ninput = "sQ99.0"\n')
    assert cli.main([*argv[:4], str(bad), *argv[5:]]) == 2
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [".rtl.lock", "bad.toml", "rtl"]


def test_interrupted_dataset_keeps_old_images_with_their_labels(tmp_path, monkeypatch, capsys):
    from octofuzz.vision import dataset

    out = tmp_path / "ds"
    assert cli.main(["dataset", "curb", "--count", "2", "--size", "160x90", "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    real = dataset.draw_curb_scene

    def interrupted(seed, i, w, h):
        if i == 1:
            raise KeyboardInterrupt
        return real(seed, i, w, h)

    monkeypatch.setattr(dataset, "draw_curb_scene", interrupted)
    argv = ["dataset", "curb", "--count", "2", "--seed", "7", "--size", "160x90", "--out", str(out)]
    assert cli.main(argv) == 130
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def _sweep(out, capsys) -> int:
    argv = [
        "explore",
        "--spec",
        "paper",
        "--no-synth",
        "--grid",
        "5",
        "--vary",
        "input.width=8,9",
        "--out",
        str(out),
    ]
    return cli.main(argv)


def test_resume_remeasures_a_truncated_and_a_nan_row(tmp_path, capsys):
    out = tmp_path / "ex"
    assert _sweep(out, capsys) == 0
    path = out / "sweep.csv"
    text = path.read_text()
    rows = list(csv.DictReader(io.StringIO(text)))
    good = {r["input.width"]: r for r in rows}
    header, first, second = text.splitlines()
    nan_first = first.split(",")
    col = header.split(",").index("worst_rms_pct")
    nan_first[col] = "nan"
    path.write_text("\n".join([header, ",".join(nan_first), second[: len(second) // 2]]))
    assert _sweep(out, capsys) == 0
    again = {r["input.width"]: r for r in csv.DictReader(path.open())}
    assert set(again) == {"8", "9"}
    for w in ("8", "9"):
        assert again[w]["worst_rms_pct"] == good[w]["worst_rms_pct"] != "nan"
    assert "nan" not in (out / "sweep.md").read_text()
