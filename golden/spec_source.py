# SPDX-License-Identifier: MIT
"""Where a spec or config comes from: a file path, or a built-in name.

Built-ins ship in golden/, one folder per kind (:data:`KIND_DIRS`), so the folder tells the
kind and nothing is parsed to find it: ``paper`` is ``golden/specs/fuzzy/paper.toml``,
``hopfield-paper`` is ``golden/specs/hopfield/hopfield-paper.toml``, ``harvester-paper``
is ``golden/specs/harvester/harvester-paper.toml``, ``paper-q`` is
``golden/configs/paper-q.toml``. :func:`load_source` resolves an argument and reads it;
each kind's parser (:mod:`octofuzz.golden.spec_loader`, :mod:`octofuzz.golden.hopfield_spec`,
:mod:`octofuzz.harvester.model`, :mod:`octofuzz.golden.fixed.config`) then validates the content.
Every problem is one line ``ARGUMENT: FIELD: reason`` (FIELD ``spec`` or ``config``, ``file``,
``toml``).
"""

from __future__ import annotations

import hashlib
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

from octofuzz.golden.errors import ConfigError, SpecError

__all__ = [
    "KIND_DIRS",
    "KIND_LABELS",
    "Source",
    "builtin_names",
    "builtin_kind",
    "resolve_source",
    "load_source",
]

_GOLDEN = Path(__file__).resolve().parent

#: The folder of each kind's built-ins: ``NAME`` of kind K is ``KIND_DIRS[K] / "NAME.toml"``.
KIND_DIRS: dict[str, Path] = {
    "fuzzy": _GOLDEN / "specs" / "fuzzy",
    "hopfield": _GOLDEN / "specs" / "hopfield",
    "harvester": _GOLDEN / "specs" / "harvester",
    "config": _GOLDEN / "configs",
}
#: How messages name a kind.
KIND_LABELS = {
    "fuzzy": "spec",
    "hopfield": "Hopfield spec",
    "harvester": "harvester spec",
    "config": "config",
}
_NAME_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_-]*$")


def _error(kind: str, message: str) -> Exception:
    return ConfigError(message) if kind == "config" else SpecError(message)


def _field(kind: str) -> str:
    return "config" if kind == "config" else "spec"


@dataclass(frozen=True)
class Source:
    """A resolved argument: ``path`` to read, ``source`` as recorded in outputs (the path
    as given, or ``builtin:NAME``), ``label`` as named in messages (the argument)."""

    kind: str
    path: Path
    source: str
    label: str
    data: bytes = b""

    @property
    def builtin(self) -> bool:
        return self.source.startswith("builtin:")

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.data).hexdigest()

    def text(self) -> str:
        """The content as UTF-8 text."""
        try:
            return self.data.decode("utf-8")
        except UnicodeDecodeError as exc:
            reason = f"not UTF-8 text (byte {exc.start})"
            raise _error(self.kind, f"{self.label}: file: {reason}") from None

    def toml(self) -> dict:
        """The content as a TOML document."""
        try:
            return tomllib.loads(self.text())
        except tomllib.TOMLDecodeError as exc:
            raise _error(self.kind, f"{self.label}: toml: {str(exc).splitlines()[0]}") from None


def builtin_names(kind: str) -> list[str]:
    """Names of the built-ins of ``kind`` (file stems in its folder)."""
    return sorted(p.stem for p in KIND_DIRS[kind].glob("*.toml"))


def builtin_kind(name: str) -> str | None:
    """The kind whose folder holds a built-in called ``name`` (None: no built-in)."""
    if not _NAME_RE.match(name):
        return None
    return next((k for k, d in KIND_DIRS.items() if (d / f"{name}.toml").is_file()), None)


def resolve_source(path_or_name: str | Path, kind: str) -> Source:
    """The file behind ``path_or_name``: an existing file, else the built-in of ``kind``."""
    text = str(path_or_name)
    path = Path(text)
    if path.is_file():
        return Source(kind, path, text, text)
    if _NAME_RE.match(text) and (KIND_DIRS[kind] / f"{text}.toml").is_file():
        return Source(kind, KIND_DIRS[kind] / f"{text}.toml", f"builtin:{text}", text)
    field = _field(kind)
    if path.exists():
        raise _error(kind, f"{text}: {field}: not a regular file")
    other = builtin_kind(text)
    if other is not None:
        raise _error(
            kind, f"{text}: {field}: is a built-in {KIND_LABELS[other]}, not a {KIND_LABELS[kind]}"
        )
    names = ", ".join(builtin_names(kind)) or "none"
    raise _error(
        kind,
        f"{text}: {field}: no such file and no built-in {KIND_LABELS[kind]} of that name "
        f"(built-ins: {names})",
    )


def load_source(path_or_name: str | Path, kind: str) -> Source:
    """:func:`resolve_source` and read the file's bytes."""
    src = resolve_source(path_or_name, kind)
    try:
        data = src.path.read_bytes()
    except OSError as exc:
        raise _error(kind, f"{src.label}: file: cannot read: {exc.strerror or exc}") from None
    return Source(src.kind, src.path, src.source, src.label, data)
