# SPDX-License-Identifier: MIT
"""Shared check for the bad-input tables (``tests/test_bad_input_*.py``).

A case is a CLI argument list that must be refused the way the README promises: exit status
2, exactly one line on stderr of the form ``octofuzz: error: <file or field>: <reason>`` that
names ``field``, no traceback, and every file under ``keep`` byte-identical afterwards.

The CLI runs in-process (``octofuzz.cli.main``) so that a table of hundreds of cases stays
cheap; an exception that escapes ``main`` fails the case with its traceback, as it should.
Case ids start with the subcommand (``"eval-..."``) so that ``pytest --collect-only -q``
counts cases per subcommand.
"""

from __future__ import annotations

import os
from pathlib import Path

from octofuzz import cli

__all__ = ["snapshot", "run_cli", "assert_refused"]


def snapshot(*roots: os.PathLike | str) -> dict[str, bytes | str]:
    """Every regular file under ``roots`` (files or folders) with its bytes; links by target."""
    seen: dict[str, bytes | str] = {}
    for root in map(Path, roots):
        paths = [root] if not root.is_dir() or root.is_symlink() else sorted(root.rglob("*"))
        for path in paths:
            if path.is_symlink():
                seen[str(path)] = "link:" + os.readlink(path)
            elif path.is_file():
                seen[str(path)] = path.read_bytes()
            elif path.exists() and not path.is_dir():
                seen[str(path)] = "special"
    return seen


def run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    """``octofuzz ARGV`` in-process: (exit status, stdout, stderr)."""
    capsys.readouterr()
    try:
        code = cli.main([str(a) for a in argv])
    except SystemExit as exc:  # argparse exits on its own errors
        code = exc.code if isinstance(exc.code, int) else 2
    out, err = capsys.readouterr()
    return int(code or 0), out, err


def assert_refused(argv: list, *, field: str, capsys, keep=()) -> str:
    """Run ``argv``; assert exit 2, one ``octofuzz: error:`` line naming ``field``, ``keep``
    unchanged. Returns the error line."""
    before = snapshot(*keep)
    code, _out, err = run_cli(argv, capsys)
    lines = err.strip().splitlines()
    assert code == 2, f"exit {code}, stderr:\n{err}"
    assert "Traceback" not in err, err
    assert len(lines) == 1, f"expected one line, got {len(lines)}:\n{err}"
    assert lines[0].startswith("octofuzz: error: "), lines[0]
    assert field in lines[0], f"{field!r} not named in: {lines[0]}"
    after = snapshot(*keep)
    assert after == before, f"files changed: {sorted(set(before) ^ set(after)) or 'contents'}"
    return lines[0]
