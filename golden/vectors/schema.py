# SPDX-License-Identifier: MIT
"""The schema of ``manifest.json``: every key, its type and range, and the cross-field rules.

:func:`validate_manifest` refuses a document that
:func:`octofuzz.golden.vectors.manifest.build_manifest` could not have written, with one line
``FILE: FIELD: reason`` (``files[2].sha256``, ``layout.inputs[0].width``). Written by hand rather
than with ``jsonschema``: golden/ stays stdlib + numpy (DESIGN.md), and the rules that catch an
edited manifest are cross-field (widths summing to ``inputs_width``, a Q format's width equal to its
field's, unique file names, a config exactly for fuzzy sets), which JSON Schema cannot say.
"""

from __future__ import annotations

import re
from typing import Any

from octofuzz.golden.errors import InputDataError, shown_key
from octofuzz.golden.qformat import QFormat

__all__ = ["MAX_FIELD_WIDTH", "MAX_SEED", "validate_manifest"]

#: Widest field of a vector word (a Hopfield state of 2 bits a neuron; fuzzy words <= 64).
MAX_FIELD_WIDTH = 4096
#: Seeds are unsigned 32-bit (``octofuzz vectors --seed``).
MAX_SEED = 2**32 - 1
_SHA256 = re.compile(r"^[0-9a-f]{64}$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class _Check:
    def __init__(self, path):
        self.path = path

    def fail(self, field: str, reason: str) -> InputDataError:
        return InputDataError(f"{self.path}: {field}: {reason}")

    def table(self, field: str, value: Any, keys: tuple[str, ...]) -> dict:
        if not isinstance(value, dict):
            raise self.fail(field, f"expected an object, got {_kind(value)}")
        for key in value:
            if key not in keys:
                where = f"{field}.{shown_key(key)}" if field else shown_key(key)
                raise self.fail(where, "unknown key")
        for key in keys:
            if key not in value:
                raise self.fail(f"{field}.{key}" if field else key, "missing")
        return value

    def integer(self, field: str, value: Any, lo: int, hi: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"expected an integer, got {_kind(value)}")
        if not lo <= value <= hi:
            raise self.fail(field, f"{value} is outside [{lo}, {hi}]")
        return value

    def string(self, field: str, value: Any, pattern: re.Pattern | None = None) -> str:
        if not isinstance(value, str):
            raise self.fail(field, f"expected a string, got {_kind(value)}")
        if pattern is not None and not pattern.match(value):
            raise self.fail(field, f"{value[:70]!r} is not of the form {pattern.pattern}")
        return value

    def choice(self, field: str, value: Any, allowed) -> Any:
        if value not in allowed or isinstance(value, bool):
            shown = ", ".join(map(repr, allowed))
            raise self.fail(field, f"{str(value)[:40]!r} is not one of {shown}")
        return value

    def array(self, field: str, value: Any, lo: int = 0) -> list:
        if not isinstance(value, list):
            raise self.fail(field, f"expected an array, got {_kind(value)}")
        if len(value) < lo:
            raise self.fail(field, f"needs at least {lo} entries")
        return value


def _kind(value: Any) -> str:
    name = {dict: "object", list: "array", str: "string", bool: "boolean", type(None): "null"}
    return f"{name.get(type(value), type(value).__name__)} {str(value)[:30]!r}"


def _source(ck: _Check, field: str, value: Any) -> None:
    ck.table(field, value, ("name", "source", "sha256"))
    ck.string(f"{field}.name", value["name"])
    ck.string(f"{field}.source", value["source"])
    ck.string(f"{field}.sha256", value["sha256"], _SHA256)


def _fields(ck: _Check, field: str, value: Any) -> int:
    """Check one word layout; returns its width."""
    names: set[str] = set()
    total = 0
    for k, item in enumerate(ck.array(field, value, lo=1)):
        where = f"{field}[{k}]"
        ck.table(where, item, ("name", "width", "signed", "q"))
        name = ck.string(f"{where}.name", item["name"], _NAME)
        if name in names:
            raise ck.fail(f"{where}.name", f"field {name!r} appears twice")
        names.add(name)
        width = ck.integer(f"{where}.width", item["width"], 1, MAX_FIELD_WIDTH)
        if not isinstance(item["signed"], bool):
            raise ck.fail(f"{where}.signed", f"expected true or false, got {_kind(item['signed'])}")
        q = ck.string(f"{where}.q", item["q"])
        if q:
            try:
                fmt = QFormat.parse(q)
            except ValueError as exc:
                raise ck.fail(f"{where}.q", str(exc)) from None
            if fmt.width != width or fmt.signed != item["signed"]:
                raise ck.fail(
                    where,
                    f"q {q} is a {fmt.width}-bit {'signed' if fmt.signed else 'unsigned'} "
                    f"word, the field says {width} bits, signed = {item['signed']}",
                )
        total += width
    return total


def validate_manifest(doc: Any, path, *, generator: str, format_version: int) -> dict:
    """``doc`` if it is a manifest this octofuzz writes; else :class:`InputDataError`."""
    from octofuzz.golden.vectors.sets import MAX_VECTORS
    from octofuzz.golden.vectors.writers import FILE_NAMES

    ck = _Check(path)
    if not isinstance(doc, dict) or doc.get("generator") != generator:
        raise ck.fail("generator", f"not a manifest written by {generator}")
    if doc.get("format_version") != format_version or isinstance(doc.get("format_version"), bool):
        raise ck.fail(
            "format_version",
            f"{str(doc.get('format_version'))[:20]!r}, this octofuzz reads {format_version}",
        )
    keys = (
        "generator",
        "format_version",
        "set",
        "kind",
        "spec",
        "config",
        "selection",
        "count",
        "seed",
        "layout",
        "tools",
        "files",
    )
    ck.table("", doc, keys)
    if not ck.string("set", doc["set"]).strip():
        raise ck.fail("set", "empty name")
    kind = ck.choice("kind", doc["kind"], ("fuzzy", "hopfield"))
    _source(ck, "spec", doc["spec"])
    if kind == "fuzzy":
        if doc["config"] is None:
            raise ck.fail("config", "a fuzzy set needs its fixed-point config")
        _source(ck, "config", doc["config"])
    elif doc["config"] is not None:
        raise ck.fail("config", "a Hopfield set has no fixed-point config (expected null)")
    ck.choice("selection", doc["selection"], ("random", "exhaustive"))
    ck.integer("count", doc["count"], 0, MAX_VECTORS)
    ck.integer("seed", doc["seed"], 0, MAX_SEED)
    layout = ck.table(
        "layout", doc["layout"], ("inputs", "expected", "inputs_width", "expected_width")
    )
    for stream in ("inputs", "expected"):
        width = _fields(ck, f"layout.{stream}", layout[stream])
        recorded = ck.integer(f"layout.{stream}_width", layout[f"{stream}_width"], 1, 1 << 20)
        if recorded != width:
            raise ck.fail(
                f"layout.{stream}_width",
                f"{recorded}, but the fields of layout.{stream} add up to {width} bits",
            )
    tools = doc["tools"]
    if not isinstance(tools, dict):
        raise ck.fail("tools", f"expected an object, got {_kind(tools)}")
    for key, value in tools.items():
        ck.string(f"tools.{key}", value)
    seen: set[str] = set()
    for k, entry in enumerate(ck.array("files", doc["files"])):
        where = f"files[{k}]"
        ck.table(where, entry, ("file", "sha256", "bytes", "lines", "format"))
        name = ck.choice(f"{where}.file", entry["file"], FILE_NAMES)
        if name in seen:
            raise ck.fail(f"{where}.file", f"{name} is listed twice")
        seen.add(name)
        ck.string(f"{where}.sha256", entry["sha256"], _SHA256)
        ck.integer(f"{where}.bytes", entry["bytes"], 0, 1 << 40)
        if entry["lines"] is not None:
            ck.integer(f"{where}.lines", entry["lines"], 0, 1 << 40)
        ck.string(f"{where}.format", entry["format"])
    return doc
