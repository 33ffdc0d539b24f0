# SPDX-License-Identifier: MIT
"""octofuzz/options.py: value types refuse bad values with a reason; argparse errors are one
line ``octofuzz: error: <option>: <reason>``."""

import argparse
import os

import pytest

from octofuzz import options
from octofuzz.golden import memory


def _parser(**kwargs):
    p = options.Parser(prog="octofuzz")
    p.add_argument("--x", **kwargs)
    return p


def _fails(p, argv, capsys) -> str:
    with pytest.raises(SystemExit) as exc:
        p.parse_args(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


@pytest.mark.parametrize(
    "text, reason",
    [
        ("nan", "finite"),
        ("inf", "finite"),
        ("-inf", "finite"),
        ("1e999", "finite"),
        ("abc", "not a number"),
        ("-0.5", "in [0, 10]"),
        ("10.5", "in [0, 10]"),
    ],
)
def test_finite_float_refuses(text, reason, capsys):
    err = _fails(_parser(type=options.finite_float(0, 10)), [f"--x={text}"], capsys)
    assert err.startswith("octofuzz: error: --x: ") and reason in err


def test_finite_float_open_end_and_accepts():
    t = options.finite_float(0, 1, lo_open=True)
    assert t("1") == 1.0 and t("1e-9") == 1e-9
    with pytest.raises(argparse.ArgumentTypeError, match=r"in \(0, 1\]"):
        t("0")


@pytest.mark.parametrize("text", ["-1", "4294967296", "1.5", "1e3", "", "0x10"])
def test_seed_refuses(text, capsys):
    err = _fails(_parser(type=options.SEED), [f"--x={text}"], capsys)
    assert err.startswith("octofuzz: error: --x: ")


@pytest.mark.parametrize("text", ["0", "-1", "65", "two"])
def test_jobs_refuses(text, capsys):
    _fails(_parser(type=options.JOBS), [f"--x={text}"], capsys)


def test_seed_and_jobs_accept():
    assert options.SEED("0") == 0 and options.SEED("4294967295") == 2**32 - 1
    assert options.JOBS("1") == 1


def test_size_refused_before_allocating_with_the_memory_it_needs(monkeypatch):
    monkeypatch.setattr(memory, "available_bytes", lambda: 8 << 30)
    t = options.size_wxh(lo=16, hi=200_000, bytes_per_pixel=96)
    with pytest.raises(argparse.ArgumentTypeError, match=r"needs about 894\.1 GiB of memory"):
        t("100000x100000")
    assert t("640x360") == (640, 360)
    for bad in ("640", "640x", "ax3", "8x8", "640x360x3"):
        with pytest.raises(argparse.ArgumentTypeError):
            t(bad)


def test_output_dir(tmp_path):
    (tmp_path / "f").write_text("x")
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "dangling").symlink_to(tmp_path / "missing")
    (tmp_path / "dirlink").symlink_to(tmp_path, target_is_directory=True)
    assert options.output_dir(str(tmp_path / "new" / "deeper")) == tmp_path / "new" / "deeper"
    assert options.output_dir(str(tmp_path / "dirlink")) == tmp_path / "dirlink"
    for name, reason in (
        ("f", "regular file, not a folder"),
        ("fifo", "FIFO, not a folder"),
        ("dangling", "dangling symbolic link"),
        ("f/sub", "cannot create it"),
    ):
        with pytest.raises(argparse.ArgumentTypeError, match=reason):
            options.output_dir(str(tmp_path / name))


def test_output_file(tmp_path):
    (tmp_path / "f").write_text("x")
    os.mkfifo(tmp_path / "fifo")
    assert options.output_file(str(tmp_path / "f")) == tmp_path / "f"
    assert options.output_file(str(tmp_path / "fifo")) == tmp_path / "fifo"
    assert options.output_file("/dev/null") == options.Path("/dev/null")
    with pytest.raises(argparse.ArgumentTypeError, match="is a folder, not a file"):
        options.output_file(str(tmp_path))
    with pytest.raises(argparse.ArgumentTypeError, match="cannot create it"):
        options.output_file(str(tmp_path / "f" / "x.csv"))


def test_input_file_and_dir(tmp_path):
    (tmp_path / "f").write_text("x")
    assert options.input_file(str(tmp_path / "f")) == tmp_path / "f"
    assert options.input_dir(str(tmp_path)) == tmp_path
    with pytest.raises(argparse.ArgumentTypeError, match="no such file"):
        options.input_file(str(tmp_path / "missing"))
    with pytest.raises(argparse.ArgumentTypeError, match="folder, not a file"):
        options.input_file(str(tmp_path))
    with pytest.raises(argparse.ArgumentTypeError, match="regular file, not a folder"):
        options.input_dir(str(tmp_path / "f"))


@pytest.mark.parametrize(
    "message, line",
    [
        ("argument -s/--seed: invalid int value: 'x'", "--seed: invalid int value: 'x'"),
        (
            "the following arguments are required: --spec, --fixed",
            "--spec: required, not given (all: --spec, --fixed)",
        ),
        ("unrecognized arguments: --bogus 3", "--bogus: unrecognised argument (all: --bogus 3)"),
        ("one of the arguments --input --at is required", "--input/--at: give one of them"),
    ],
)
def test_one_line_error(message, line):
    assert options.one_line_error(message) == line
