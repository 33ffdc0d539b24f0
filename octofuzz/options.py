# SPDX-License-Identifier: MIT
"""Command-line value types, checked at the edge before any work starts.

Every type here is a callable for ``argparse``'s ``type=``: it returns the parsed value or
raises :class:`argparse.ArgumentTypeError` with a reason, which :class:`Parser` prints as the
one line ``octofuzz: error: <option>: <reason>`` (exit 2, no usage block).

Paths: an output *folder* may be missing (it is created) or an existing folder (a symlink to
one is followed: the link stays, the folder it names is written); an output *file* may be a
regular file (replaced atomically), a FIFO or a character device such as ``/dev/null``
(streamed to, never replaced: see :mod:`octofuzz.golden.atomic_write`); anything else is refused.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import stat
import sys
from pathlib import Path

from octofuzz.golden.errors import UserError
from octofuzz.golden.memory import require_memory

__all__ = [
    "Parser",
    "describe_kind",
    "finite_float",
    "integer",
    "SEED",
    "JOBS",
    "duration",
    "size_wxh",
    "output_dir",
    "output_file",
    "input_file",
    "input_dir",
    "one_line_error",
    "assignment",
]

#: Largest seed: every random source in the project (numpy, random, the C++ harness) takes
#: an unsigned 32-bit seed.
SEED_MAX = 2**32 - 1
#: Most parallel workers one command starts (the machine has 2 cores; 64 is generous).
JOBS_MAX = 64


class _Fail(argparse.ArgumentTypeError):
    pass


def _named(fn, name: str):
    fn.__name__ = name  # argparse names the type in "invalid <name> value" messages
    return fn


# -- numbers ---------------------------------------------------------------------------------


def _num(v) -> str:
    return str(v) if isinstance(v, int) else f"{v:g}"


def _range_text(lo, hi, lo_open=False, hi_open=False) -> str:
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{_num(lo)}, {_num(hi)}{')' if hi_open else ']'}"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {_num(lo)}"
    return f"{'<' if hi_open else '<='} {_num(hi)}"


def finite_float(lo=None, hi=None, *, lo_open=False, hi_open=False, unit: str = ""):
    """A finite float within ``[lo, hi]`` (open ends with ``lo_open``/``hi_open``)."""
    suffix = f" {unit}" if unit else ""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise _Fail(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise _Fail(f"{text!r}: must be a finite number")
        bad_lo = lo is not None and (value <= lo if lo_open else value < lo)
        bad_hi = hi is not None and (value >= hi if hi_open else value > hi)
        if bad_lo or bad_hi:
            raise _Fail(f"{text}: must be {_range_text(lo, hi, lo_open, hi_open)}{suffix}")
        return value

    return _named(parse, "number")


_INT = re.compile(r"^[+-]?\d+$")


def integer(lo=None, hi=None, *, what: str = "integer"):
    """A whole number (decimal digits; no ``1e3``, no ``2.0``) within ``[lo, hi]``."""

    def parse(text: str) -> int:
        body = text.strip().replace("_", "")
        if not _INT.match(body) or len(body) > 40:
            raise _Fail(f"{text!r} is not a whole number")
        value = int(body)
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise _Fail(f"{text}: {what} must be {_range_text(lo, hi)}")
        return value

    return _named(parse, what)


SEED = integer(0, SEED_MAX, what="seed")
JOBS = integer(1, JOBS_MAX, what="worker count")


def duration(lo: float = 0.0, hi: float = 3600.0):
    """A run length in seconds: finite, ``> lo`` and ``<= hi``."""
    return finite_float(lo, hi, lo_open=True, unit="s")


def size_wxh(*, lo: int = 16, hi: int = 16384, bytes_per_pixel: float, what: str = "image"):
    """``WIDTHxHEIGHT`` in pixels, each side in ``[lo, hi]``, and the memory of one image
    (``bytes_per_pixel`` per pixel, every buffer the command holds at once) available."""

    def parse(text: str) -> tuple[int, int]:
        parts = text.lower().split("x")
        if len(parts) != 2 or not all(_INT.match(p.strip()) for p in parts):
            raise _Fail(f"{text!r}: expected WIDTHxHEIGHT, e.g. 640x360")
        w, h = (int(p) for p in parts)
        try:  # the memory first: it is the reason a user can act on for a huge size
            require_memory(text, w * h * bytes_per_pixel, f"{w * h:,} pixels per {what}")
        except UserError as exc:  # the type reports it as its reason
            raise _Fail(str(exc)) from None
        if not (lo <= w <= hi and lo <= h <= hi):
            raise _Fail(f"{text}: width and height must be in [{lo}, {hi}] pixels")
        return w, h

    return _named(parse, "size")


# -- paths -----------------------------------------------------------------------------------


def describe_kind(mode: int) -> str:
    """``regular file``, ``folder``, ``FIFO``, ``character device``, ... for ``st_mode``."""
    for test, name in (
        (stat.S_ISREG, "regular file"),
        (stat.S_ISDIR, "folder"),
        (stat.S_ISFIFO, "FIFO"),
        (stat.S_ISCHR, "character device"),
        (stat.S_ISBLK, "block device"),
        (stat.S_ISSOCK, "socket"),
        (stat.S_ISLNK, "symbolic link"),
    ):
        if test(mode):
            return name
    return "special file"


def _stat(path: Path):
    try:
        return path.stat()
    except (FileNotFoundError, NotADirectoryError):  # missing, or under a file
        return None
    except OSError as exc:
        raise _Fail(f"{path}: cannot inspect: {exc.strerror or exc}") from None


def _nearest_existing(path: Path) -> Path:
    path = Path(os.path.abspath(path))
    while not os.path.lexists(path) and path != path.parent:
        path = path.parent
    return path


def _creatable(path: Path) -> None:
    """The nearest existing ancestor of ``path`` is a writable folder."""
    anc = _nearest_existing(path.parent if str(path.parent) else Path("."))
    st = _stat(anc)
    if st is None:
        raise _Fail(f"{anc}: is a dangling symbolic link")
    if not stat.S_ISDIR(st.st_mode):
        raise _Fail(f"{path}: cannot create it: {anc} is a {describe_kind(st.st_mode)}")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise _Fail(f"{path}: cannot create it: folder {anc} is not writable")


def _lookup(text: str, *, must_exist: str = "") -> tuple[Path, os.stat_result | None]:
    """``(path, its stat)``; a missing path is ``None`` (refused if ``must_exist`` names what
    was expected), a dangling symlink is refused, a new path must be creatable."""
    if not text:
        raise _Fail("empty path")
    path = Path(text)
    st = _stat(path)
    if st is None:
        if must_exist:
            raise _Fail(f"{text}: no such {must_exist}")
        if path.is_symlink():
            raise _Fail(f"{text}: is a dangling symbolic link")
        _creatable(path)
    return path, st


def _readable_file(text: str, st, *, streams: str) -> None:
    mode = st.st_mode
    if stat.S_ISDIR(mode):
        raise _Fail(f"{text}: is a folder, not a file")
    if not (stat.S_ISREG(mode) or stat.S_ISFIFO(mode) or stat.S_ISCHR(mode)):
        raise _Fail(f"{text}: is a {describe_kind(mode)}; {streams}")


def _folder(text: str, st, access: int, what: str) -> None:
    if not stat.S_ISDIR(st.st_mode):
        raise _Fail(f"{text}: is a {describe_kind(st.st_mode)}, not a folder")
    if not os.access(text, access):
        raise _Fail(f"{text}: folder is not {what}")


def output_dir(text: str) -> Path:
    """An output folder: missing (created) or an existing writable folder."""
    path, st = _lookup(text)
    if st is not None:
        _folder(text, st, os.W_OK | os.X_OK, "writable")
    return path


def output_file(text: str) -> Path:
    """An output file: missing, a writable regular file, a FIFO or a character device."""
    path, st = _lookup(text)
    if st is None:
        return path
    _readable_file(text, st, streams="give a file, a FIFO or /dev/stdout")
    if not os.access(path, os.W_OK):
        raise _Fail(f"{text}: is not writable")
    if stat.S_ISREG(st.st_mode):
        _creatable(Path(os.path.realpath(path)))  # the atomic replace writes beside it
    return path


def input_file(text: str) -> Path:
    """An input file: exists, readable, a regular file, FIFO or character device."""
    path, st = _lookup(text, must_exist="file")
    _readable_file(text, st, streams="not a file")
    if not os.access(path, os.R_OK):
        raise _Fail(f"{text}: is not readable")
    return path


def input_dir(text: str) -> Path:
    """An input folder: exists, a folder, readable."""
    path, st = _lookup(text, must_exist="folder")
    _folder(text, st, os.R_OK | os.X_OK, "readable")
    return path


for _fn, _kind in ((output_dir, "folder"), (output_file, "file"), (input_file, "file")):
    _named(_fn, _kind)
_named(input_dir, "folder")


# -- the parser ------------------------------------------------------------------------------

_ARGUMENT = re.compile(r"^argument (?P<name>[^:]+): (?P<reason>.*)$", re.S)


def one_line_error(message: str) -> str:
    """argparse's message as ``<option>: <reason>`` on one line."""
    message = " ".join(message.split())
    m = _ARGUMENT.match(message)
    if m:
        name = m["name"].split("/")[-1]  # "-s/--seed" -> "--seed"
        if not name.startswith("-") and not m["reason"].startswith(("invalid", "expected")):
            return m["reason"]  # a positional path: its reason starts with the path itself
        return f"{name}: {m['reason']}"
    for head, reason in (
        ("the following arguments are required: ", "required, not given"),
        ("unrecognized arguments: ", "unrecognised argument"),
    ):
        if message.startswith(head):
            names = message[len(head) :]
            first = names.split(", ")[0].split(" ")[0]
            return f"{first}: {reason}" + (f" (all: {names})" if names != first else "")
    m = re.match(r"^one of the arguments (.*) is required$", message)
    if m:
        return f"{m[1].replace(' ', '/')}: give one of them"
    return message


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose own errors are one line ``octofuzz: error: <option>: <reason>``
    and exit status 2 (no usage block: ``--help`` shows it)."""

    def error(self, message: str):
        sys.stderr.write(f"octofuzz: error: {one_line_error(message)}\n")
        sys.exit(2)


def assignment(value_type=None):
    """``NAME=VALUE`` (e.g. a repeatable ``--at``): ``(name, value)``, the value parsed by
    ``value_type`` (default :func:`finite_float`)."""
    value_type = value_type or finite_float()

    def parse(text: str) -> tuple[str, object]:
        name, sep, rest = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise _Fail(f"{text!r}: expected NAME=VALUE")
        try:
            return name, value_type(rest.strip())
        except argparse.ArgumentTypeError as exc:
            raise _Fail(f"{name}: {exc}") from None

    return _named(parse, "NAME=VALUE")
