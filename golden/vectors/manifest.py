# SPDX-License-Identifier: MIT
"""``manifest.json`` of a vector set, and writing a set to a folder (atomically per file).

The manifest records what determines the set (kind, spec, config with their SHA-256,
selection, count, seed), the word layouts, the tool versions and the SHA-256 and size of
every file. No time stamp and no absolute path: two runs give the same bytes.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from octofuzz.golden.atomic_write import write_bytes_atomic
from octofuzz.golden.errors import UserError
from octofuzz.golden.tool_versions import VECTOR_TOOLS, tool_versions
from octofuzz.golden.vectors.sets import VectorParams, VectorSet
from octofuzz.golden.vectors.writers import FILE_FORMATS, FORMAT_VERSION, render_all

__all__ = [
    "MANIFEST",
    "GENERATOR",
    "portable_source",
    "params_from_source",
    "build_manifest",
    "write_vector_set",
    "params_of",
]

MANIFEST = "manifest.json"
GENERATOR = "octofuzz vectors"


def portable_source(source: str) -> str:
    """A spec/config source as written to the manifest: ``builtin:NAME`` or a relative path
    as given; an absolute path becomes relative to the working directory when under it."""
    if source.startswith("builtin:") or not os.path.isabs(source):
        return source
    p = Path(source)
    try:
        return p.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return source


def params_from_source(source: str) -> str:
    """The argument that loads a recorded source again (``builtin:paper`` -> ``paper``)."""
    return source.removeprefix("builtin:")


def build_manifest(vs: VectorSet, files: dict[str, bytes]) -> dict:
    """The manifest document for ``vs`` whose rendered ``files`` are given."""
    identity = dict(vs.spec, source=portable_source(vs.spec["source"]))
    config = None
    if vs.config is not None:
        config = dict(vs.config, source=portable_source(vs.config["source"]))
    return {
        "generator": GENERATOR,
        "format_version": FORMAT_VERSION,
        "set": vs.name,
        "kind": vs.params.kind,
        "spec": identity,
        "config": config,
        "selection": vs.params.selection,
        "count": vs.count,
        "seed": vs.params.seed,
        "layout": {
            "inputs": vs.input_layout.to_list(),
            "expected": vs.expected_layout.to_list(),
            "inputs_width": vs.input_layout.width,
            "expected_width": vs.expected_layout.width,
        },
        "tools": tool_versions(VECTOR_TOOLS),
        "files": [
            {
                "file": name,
                "sha256": hashlib.sha256(data).hexdigest(),
                "bytes": len(data),
                "lines": data.count(b"\n") if not name.endswith(".npz") else None,
                "format": FILE_FORMATS[name],
            }
            for name, data in files.items()
        ],
    }


def _write_atomic(path: Path, data: bytes) -> None:
    write_bytes_atomic(path, data)


def write_vector_set(vs: VectorSet, out_dir) -> Path:
    """Render every format in memory, then write each file (temporary file + rename) and
    the manifest last; returns the manifest path."""
    files = render_all(vs)
    manifest = build_manifest(vs, files)
    out = Path(out_dir)
    path = out / MANIFEST
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            _write_atomic(out / name, data)
        _write_atomic(path, (json.dumps(manifest, indent=2) + "\n").encode())
    except OSError as exc:
        raise UserError(
            f"{out}: --out: cannot write the vector set: {exc.strerror or exc}"
        ) from None
    return path


def params_of(
    manifest: dict, *, spec: str | None = None, config: str | None = None
) -> VectorParams:
    """The :class:`VectorParams` a manifest records (``spec`` / ``config`` override the
    recorded sources, e.g. when the set was made from a file elsewhere)."""
    cfg = manifest.get("config") or {}
    return VectorParams(
        kind=manifest["kind"],
        spec=spec or params_from_source(manifest["spec"]["source"]),
        config=config or params_from_source(cfg.get("source", "")),
        selection=manifest["selection"],
        count=int(manifest["count"]),
        seed=int(manifest["seed"]),
    )
