# SPDX-License-Identifier: MIT
"""Progress bars and run-time estimates for long commands, on stderr.

The bar is drawn only when stderr is a terminal (redrawn in place, erased when the run
stops), or on every step when ``OCTOFUZZ_PROGRESS=1``: a log or a pipe gets no bar, so
a refused or failed run still leaves exactly one ``octofuzz: error:`` line there.

:func:`announce` says how long a run will take before it starts when that is over
:data:`ANNOUNCE_S`, and refuses one over :data:`CONFIRM_S` unless ``--yes`` was given.
"""

from __future__ import annotations

import os
import sys
import time

from octofuzz.golden.errors import UserError

__all__ = ["Progress", "announce", "clock", "ANNOUNCE_S", "CONFIRM_S"]

#: Runs estimated longer than this (s) say so before they start.
ANNOUNCE_S = 180.0
#: Runs estimated longer than this (s) need ``--yes``.
CONFIRM_S = 4 * 3600.0


def clock(seconds: float) -> str:
    """``m:ss`` or ``h:mm:ss``; ``d`` days past 99 hours."""
    seconds = max(0.0, seconds)
    if seconds >= 99 * 3600:
        return f"{seconds / 86400:.0f} days"
    m, s = divmod(int(seconds), 60)
    return f"{m // 60}:{m % 60:02d}:{s:02d}" if m >= 60 else f"{m}:{s:02d}"


def _forced() -> bool:
    return os.environ.get("OCTOFUZZ_PROGRESS", "") not in ("", "0")


class Progress:
    """``label [#####-----] k/n  elapsed  eta  note`` on stderr; a context manager that
    erases the bar when the block ends (normally or not)."""

    def __init__(self, label: str, total: int, stream=None, width: int = 28):
        self.label, self.total, self.width = label, max(int(total), 1), width
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.enabled = self.tty or _forced()
        self.t0 = time.monotonic()
        self._drawn = False

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def line(self, k: int, note: str = "") -> str:
        elapsed = time.monotonic() - self.t0
        eta = elapsed / k * (self.total - k) if k else 0.0
        fill = int(self.width * min(k, self.total) / self.total)
        return (
            f"{self.label} [{'#' * fill}{'-' * (self.width - fill)}] {k}/{self.total} "
            f"{clock(elapsed)} eta {clock(eta)}" + (f"  {note}" if note else "")
        )

    def __call__(self, k: int, note: str = "") -> None:
        if not self.enabled:
            return
        text = self.line(k, note)
        if self.tty:
            self.stream.write("\r" + text[:150].ljust(150))
            self._drawn = True
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Erase the bar (a terminal keeps no half-drawn line before what follows)."""
        if self._drawn:
            self.stream.write("\r" + " " * 150 + "\r")
            self.stream.flush()
            self._drawn = False


def announce(what: str, seconds: float, *, yes: bool, field: str, stream=None) -> None:
    """Tell how long ``what`` will take when over :data:`ANNOUNCE_S`; refuse (UserError on
    ``field``) over :data:`CONFIRM_S` unless ``yes``."""
    if seconds > CONFIRM_S and not yes:
        raise UserError(
            f"{field}: {what} would take about {clock(seconds)}; narrow it, or add --yes to "
            "start it anyway"
        )
    if seconds > ANNOUNCE_S:
        print(f"octofuzz: {what}: about {clock(seconds)}", file=stream or sys.stderr, flush=True)
