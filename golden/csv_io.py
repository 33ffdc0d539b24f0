# SPDX-License-Identifier: MIT
"""CSV of named numeric columns: strict reading with row/column errors, atomic writing.

Reading refuses anything it cannot turn into a finite float with one line
``FILE: row R (line L), column C: reason`` (:class:`octofuzz.golden.errors.InputDataError`);
rows count data rows from 1, the header being line 1. Columns are found by
header name, so extra columns and any column order are fine. Writing goes to a
temporary file in the same directory and is renamed over the target only when
complete, so an existing file is never left half-written. Floats are written in
Python's shortest round-trip form (reading them back gives the same bits).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from octofuzz.golden.atomic_write import write_text_atomic
from octofuzz.golden.errors import InputDataError

__all__ = ["read_columns", "format_columns", "write_columns"]


def _cells(label: str, line_no: int, line: str) -> list[str]:
    """One CSV line split into cells; a csv module error (a cell over its field limit, a NUL
    byte) is an :class:`InputDataError` naming the line."""
    try:
        return next(csv.reader([line]), [])
    except csv.Error as exc:
        raise InputDataError(f"{label}: line {line_no}: not readable as CSV: {exc}") from None


def _locate_bad_cell(label: str, lines: list[str], header: list[str], wanted: Sequence[str]):
    """Slow scan that names the first bad row and column (used only after a fast parse fails)."""
    position = {name: k for k, name in enumerate(header)}
    index = {name: position[name] for name in wanted}
    row = 0
    for line_no, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        row += 1
        cells = _cells(label, line_no, line)
        if len(cells) != len(header):
            raise InputDataError(
                f"{label}: row {row} (line {line_no}): has {len(cells)} cells, "
                f"expected {len(header)} ({_listing(header)})"
            )
        for name in wanted:
            text = cells[index[name]].strip()
            try:
                value = float(text)
            except ValueError:
                raise InputDataError(
                    f"{label}: row {row} (line {line_no}), column {name}: {text[:40]!r} "
                    "is not a number"
                ) from None
            if math.isnan(value):
                raise InputDataError(f"{label}: row {row} (line {line_no}), column {name}: NaN")
            if math.isinf(value):
                raise InputDataError(
                    f"{label}: row {row} (line {line_no}), column {name}: infinite"
                )
    return None


def _listing(header: list[str], limit: int = 8) -> str:
    """The header's names for a message, cut after ``limit``."""
    shown = ", ".join(h[:40] for h in header[:limit])
    return shown + (f", ... ({len(header)} columns)" if len(header) > limit else "")


def read_columns(path: str | Path, names: Sequence[str]) -> np.ndarray:
    """The columns ``names`` of the CSV at ``path`` as float64 ``(n_rows, len(names))``."""
    label = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputDataError(f"{label}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputDataError(f"{label}: cannot read: {exc}") from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise InputDataError(f"{label}: line 1: empty header (expected {', '.join(names)})")
    header = [h.strip() for h in _cells(label, 1, lines[0])]
    position: dict[str, int] = {}
    for k, name in enumerate(header):
        if name in position:
            raise InputDataError(f"{label}: column {name[:40]}: appears twice in the header")
        position[name] = k
    for name in names:
        if name not in position:
            raise InputDataError(
                f"{label}: column {name}: missing from the header (header: {_listing(header)})"
            )
    body = [line for line in lines[1:] if line.strip()]
    if not body:
        return np.zeros((0, len(names)))
    cols = [position[name] for name in names]
    try:
        data = np.loadtxt(
            io.StringIO("\n".join(body)),
            delimiter=",",
            comments=None,
            usecols=cols,
            ndmin=2,
            dtype=np.float64,
        )
        ok = data.shape[0] == len(body) and all(line.count(",") == len(header) - 1 for line in body)
    except ValueError:
        ok = False
    if not ok or not np.isfinite(data).all():
        _locate_bad_cell(label, lines, header, names)
        raise InputDataError(f"{label}: not a valid CSV of numbers")  # pragma: no cover
    return data


def _column_text(values: np.ndarray) -> list[str]:
    values = np.asarray(values)
    if values.dtype == bool:
        return ["1" if v else "0" for v in values.tolist()]
    if np.issubdtype(values.dtype, np.integer):
        return list(map(str, values.tolist()))
    floats = values.astype(np.float64)
    if not np.isfinite(floats).all():  # a bug upstream: never write NaN / inf as data
        raise ValueError("refusing to write a non-finite value to CSV")
    return list(map(repr, floats.tolist()))


def format_columns(columns: Mapping[str, np.ndarray]) -> str:
    """CSV text: a header of the mapping's keys, then one row per element (same lengths);
    NaN or inf is never written (ValueError: an internal error, not data)."""
    names = list(columns)
    lengths = {len(np.asarray(v)) for v in columns.values()}
    if len(lengths) > 1:
        raise ValueError(f"columns have different lengths: {sorted(lengths)}")
    texts = [_column_text(columns[name]) for name in names]
    rows = map(",".join, zip(*texts, strict=True))
    return ",".join(names) + "\n" + "".join(row + "\n" for row in rows)


def write_columns(path: str | Path, columns: Mapping[str, np.ndarray]) -> None:
    """Write :func:`format_columns` to ``path`` atomically (temporary file + rename)."""
    write_text_atomic(path, format_columns(columns))
