# SPDX-License-Identifier: MIT
"""golden/atomic_write.py: files and folders are replaced whole or not at all; special
targets are streamed to or refused, never replaced."""

import multiprocessing
import os
import threading

import pytest

from octofuzz.golden.atomic_write import (
    FOLDER_MARKER,
    atomic_folder,
    atomic_path,
    write_bytes_atomic,
    write_text_atomic,
)
from octofuzz.golden.errors import UserError


def test_file_replaced_whole_and_keeps_its_mode(tmp_path):
    f = tmp_path / "a.txt"
    f.write_text("old")
    f.chmod(0o640)
    assert write_text_atomic(f, "new\n") == f
    assert f.read_text() == "new\n" and (f.stat().st_mode & 0o777) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]  # no temporary left


def test_failed_writer_leaves_the_old_file(tmp_path):
    f = tmp_path / "fig.png"
    f.write_bytes(b"old")
    with pytest.raises(RuntimeError), atomic_path(f) as tmp:
        tmp.write_bytes(b"half")
        raise RuntimeError("writer crashed")
    assert f.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.png"]


def test_symlink_is_followed_not_replaced(tmp_path):
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    write_text_atomic(link, "new")
    assert link.is_symlink() and target.read_text() == "new"


def test_fifo_is_streamed_to(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    write_bytes_atomic(fifo, b"through the pipe")
    reader.join(10)
    assert got == [b"through the pipe"]
    assert fifo.exists() and not fifo.is_file()  # still a FIFO


def test_devnull_is_streamed_to():
    write_text_atomic("/dev/null", "discarded")
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


@pytest.mark.parametrize("make", ["dir", "dangling"])
def test_refused_targets(tmp_path, make):
    path = tmp_path / "x"
    if make == "dir":
        path.mkdir()
    else:
        path.symlink_to(tmp_path / "missing")
    with pytest.raises(UserError, match=str(path)):
        write_text_atomic(path, "x")


def test_folder_swapped_in_on_success(tmp_path):
    out = tmp_path / "rtl"
    with atomic_folder(out) as tmp:
        (tmp / "a.sv").write_text("one")
        (tmp / "old_only.sv").write_text("stale")
    with atomic_folder(out) as tmp:
        assert not out.samefile(tmp)
        (tmp / "a.sv").write_text("two")
    assert sorted(p.name for p in out.iterdir()) == [FOLDER_MARKER, "a.sv"]
    assert (out / "a.sv").read_text() == "two"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".rtl.lock", "rtl"]


def test_failed_run_leaves_the_earlier_folder(tmp_path):
    out = tmp_path / "rtl"
    with atomic_folder(out) as tmp:
        (tmp / "a.sv").write_text("good")
    with pytest.raises(KeyboardInterrupt), atomic_folder(out) as tmp:
        (tmp / "a.sv").write_text("half")
        raise KeyboardInterrupt
    assert (out / "a.sv").read_text() == "good"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".rtl.lock", "rtl"]


def test_foreign_folder_refused_untouched(tmp_path):
    home = tmp_path / "home"
    home.mkdir()
    (home / "thesis.tex").write_text("mine")
    with pytest.raises(UserError, match=r"--out: folder holds files octofuzz did not write"):
        with atomic_folder(home, field="--out") as tmp:
            (tmp / "x").write_text("x")
    assert [p.name for p in home.iterdir()] == ["thesis.tex"]


def test_owned_file_marks_an_earlier_run(tmp_path):
    out = tmp_path / "old-run"
    out.mkdir()
    (out / "manifest.json").write_text("{}")
    with atomic_folder(out, owned=("manifest.json",)) as tmp:
        (tmp / "manifest.json").write_text("{new}")
    assert (out / "manifest.json").read_text() == "{new}"


def test_symlinked_folder_keeps_the_link(tmp_path):
    real = tmp_path / "real"
    link = tmp_path / "link"
    with atomic_folder(real) as tmp:
        (tmp / "a").write_text("1")
    link.symlink_to(real, target_is_directory=True)
    with atomic_folder(link) as tmp:
        (tmp / "a").write_text("2")
    assert link.is_symlink() and (real / "a").read_text() == "2"


def _swap_many(out: str, token: str, n: int) -> None:
    for k in range(n):
        with atomic_folder(out) as tmp:
            for name in ("a", "b", "c"):
                (tmp / name).write_text(f"{token}-{k}")


def test_concurrent_writers_never_mix_folders(tmp_path):
    out = tmp_path / "shared"
    ctx = multiprocessing.get_context("fork")
    procs = [ctx.Process(target=_swap_many, args=(str(out), t, 15)) for t in "xyz"]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
        assert p.exitcode == 0
    texts = {(out / n).read_text() for n in ("a", "b", "c")}
    assert len(texts) == 1 and texts.pop().endswith("-14")
    leftovers = [p.name for p in tmp_path.iterdir() if p.name not in ("shared", ".shared.lock")]
    assert leftovers == []


def test_keep_existing_lets_the_first_folder_win(tmp_path):
    target = tmp_path / "cache"
    with atomic_folder(target, keep_existing=True) as tmp:
        (tmp / "a.o").write_text("first")
    with atomic_folder(target, keep_existing=True) as tmp:
        (tmp / "a.o").write_text("second")
        (tmp / "b.o").write_text("second")
    assert sorted(p.name for p in target.iterdir()) == [".octofuzz-output", "a.o"]
    assert (target / "a.o").read_text() == "first"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".cache.new-")] == []
