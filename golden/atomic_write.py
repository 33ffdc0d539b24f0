# SPDX-License-Identifier: MIT
"""Outputs written whole or not at all: readers see the old content or the complete new one.

- :func:`write_text_atomic` / :func:`write_bytes_atomic`: one file, written to a temporary
  name beside it and renamed over it. :func:`atomic_path` does the same for writers that
  want a file name (matplotlib, OpenCV, numpy).
- :func:`atomic_folder`: a whole output folder, built in a temporary sibling and swapped in
  on success (an atomic exchange where the kernel has one), so a failed or interrupted run
  leaves the previous folder as it was.

Special targets are handled deliberately, never replaced: a symbolic link is followed (the
file or folder it names is replaced, the link stays); a FIFO or a character device
(``/dev/null``, ``/dev/stdout``) is streamed to; a folder where a file is expected, a block
device or a socket is refused with a :class:`~octofuzz.golden.errors.UserError`.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import fcntl
import os
import shutil
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path

from octofuzz.golden.errors import UserError

__all__ = [
    "write_text_atomic",
    "write_bytes_atomic",
    "atomic_path",
    "atomic_folder",
    "check_folder_replaceable",
    "FOLDER_MARKER",
]

#: Written into every folder made by :func:`atomic_folder`: such a folder may be replaced
#: by a later run (a folder holding other files is refused, never deleted).
FOLDER_MARKER = ".octofuzz-output"


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "folder"
    if stat.S_ISBLK(mode):
        return "block device"
    if stat.S_ISSOCK(mode):
        return "socket"
    return "special file"


def _resolve_target(path: Path) -> tuple[Path, bool]:
    """``(file to replace, stream_to_it)`` for an output file ``path``."""
    try:
        st = path.stat()
    except FileNotFoundError:
        if path.is_symlink():
            raise UserError(f"{path}: is a dangling symbolic link") from None
        return path, False
    except OSError as exc:
        raise UserError(f"{path}: cannot write: {exc.strerror or exc}") from None
    if stat.S_ISFIFO(st.st_mode) or stat.S_ISCHR(st.st_mode):
        return path, True
    if not stat.S_ISREG(st.st_mode):
        raise UserError(f"{path}: is a {_kind(st.st_mode)}, not a file")
    return Path(os.path.realpath(path)) if path.is_symlink() else path, False


def _mode_for(target: Path, new: int = 0o666) -> int:
    """Permission bits of ``target`` if it exists, else ``new`` less the umask."""
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return new & ~umask


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary file name beside ``path`` (same suffix); when the block ends
    without an exception it becomes ``path`` (or is streamed into a FIFO/device ``path``)."""
    path = Path(path)
    target, stream = _resolve_target(path)
    directory = Path(tempfile.gettempdir()) if stream else target.parent
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(
            prefix=f".{target.name}.", suffix=f".tmp{target.suffix}", dir=directory
        )
        os.close(fd)
    except OSError as exc:
        raise UserError(f"{path}: cannot write: {exc.strerror or exc}") from None
    tmp = Path(name)
    try:
        yield tmp
        if stream:
            with open(tmp, "rb") as src, open(target, "wb") as dst:
                shutil.copyfileobj(src, dst)
        else:
            os.chmod(tmp, _mode_for(target))
            os.replace(tmp, target)
    except OSError as exc:
        raise UserError(f"{path}: cannot write: {exc.strerror or exc}") from None
    finally:
        tmp.unlink(missing_ok=True)


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` whole (see the module docstring); returns ``path``."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` whole; returns ``path``."""
    return write_bytes_atomic(path, text.encode("utf-8"))


# -- folders ---------------------------------------------------------------------------------

_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths atomically (Linux ``renameat2(RENAME_EXCHANGE)``, called
    through ctypes: the standard library has no binding); False where unsupported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    rc = renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


@contextlib.contextmanager
def _locked(lock: Path) -> Iterator[None]:
    with open(lock, "a+b") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def check_folder_replaceable(path: str | Path, *, field: str, owned: tuple[str, ...] = ()) -> None:
    """Refuse now (before a long run) what :func:`atomic_folder` would refuse at its end."""
    given = Path(path)
    target = Path(os.path.realpath(given)) if given.is_symlink() else Path(os.path.abspath(given))
    _check_replaceable(target, field, owned)


def _check_replaceable(target: Path, field: str, owned: tuple[str, ...]) -> None:
    """An existing ``target`` must be a folder this project wrote (or empty)."""
    try:
        st = target.stat()
    except FileNotFoundError:
        return
    if not stat.S_ISDIR(st.st_mode):
        kind = "regular file" if stat.S_ISREG(st.st_mode) else _kind(st.st_mode)
        raise UserError(f"{field}: is a {kind}, not a folder")
    entries = sorted(p.name for p in target.iterdir())
    if not entries or FOLDER_MARKER in entries or any(o in entries for o in owned):
        return
    raise UserError(
        f"{field}: folder holds files octofuzz did not write (e.g. {entries[0]}); "
        "give a new or empty folder (it would be replaced whole)"
    )


@contextlib.contextmanager
def atomic_folder(
    path: str | Path,
    *,
    field: str | None = None,
    owned: tuple[str, ...] = (),
    keep_existing: bool = False,
) -> Iterator[Path]:
    """Yield an empty temporary sibling folder of ``path``; when the block ends without an
    exception it replaces ``path`` whole, else it is deleted and ``path`` is untouched.

    An existing ``path`` must be empty, carry :data:`FOLDER_MARKER`, or hold one of the
    ``owned`` file names (an earlier run's, e.g. ``manifest.json``); anything else is
    refused (``field``: the name in the message, default the path). A symlink to a folder
    is followed. Concurrent runs onto one ``path`` each swap in a whole folder (last wins).

    With ``keep_existing`` a ``path`` that exists when the block ends is kept and the new
    folder dropped (first wins): for caches that other processes may be reading.
    """
    given = Path(path)
    field = field or str(given)
    target = Path(os.path.realpath(given)) if given.is_symlink() else Path(os.path.abspath(given))
    _check_replaceable(target, field, owned)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.new-", dir=target.parent))
    except OSError as exc:
        raise UserError(f"{field}: cannot write: {exc.strerror or exc}") from None
    try:
        yield tmp
        (tmp / FOLDER_MARKER).write_bytes(b"")
        os.chmod(tmp, _mode_for(target, 0o777))
        with _locked(target.parent / f".{target.name}.lock"):
            if keep_existing and target.exists():
                shutil.rmtree(tmp, ignore_errors=True)
            elif target.exists() and _exchange(tmp, target):
                shutil.rmtree(tmp, ignore_errors=True)  # tmp now holds the old folder
            else:
                if target.exists():
                    old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
                    os.replace(target, old / "x")
                    shutil.rmtree(old, ignore_errors=True)
                os.rename(tmp, target)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise UserError(f"{field}: cannot write: {exc.strerror or exc}") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
