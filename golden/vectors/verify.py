# SPDX-License-Identifier: MIT
"""Re-check an exported vector set: hashes, identity, and golden/ recomputation.

:func:`verify_vector_set` returns a :class:`VerifyReport` with at most one problem line
per file (``PATH:LINE: reason``): a missing or unlisted file, a manifest from another spec
or config, a file that differs from what golden/ computes now (with the line, and for
``.mem`` / ``.coe`` words the vector, field and bit), a truncated file, and an expected
word that disagrees with golden/ recomputed from the file's own input words.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from octofuzz.golden.errors import InputDataError, UserError
from octofuzz.golden.vectors.layout import WordLayout, fuzzy_layouts, hopfield_layouts
from octofuzz.golden.vectors.manifest import GENERATOR, MANIFEST, params_of
from octofuzz.golden.vectors.schema import validate_manifest
from octofuzz.golden.vectors.sets import expected_raw_for, generate
from octofuzz.golden.vectors.writers import FILE_NAMES, FORMAT_VERSION, render_all

__all__ = [
    "VerifyReport",
    "check_recorded_hashes",
    "load_manifest",
    "load_sources",
    "read_mem",
    "verify_vector_set",
]

_IDENTITY = re.compile(
    r"spec (?P<spec>\S+) sha256 (?P<spec_sha>[0-9a-f]{64}) \| "
    r"config (?P<config>\S+)(?: sha256 (?P<config_sha>[0-9a-f]{64}))?"
)
#: Line (1-based) of vector 0 in each word file.
_FIRST_WORD_LINE = {"inputs.mem": 2, "expected.mem": 2, "inputs.coe": 4, "expected.coe": 4}


@dataclass
class VerifyReport:
    """Outcome of :func:`verify_vector_set`; ``problems`` empty means the set is good."""

    directory: Path
    problems: list[str] = field(default_factory=list)
    set_name: str = ""
    kind: str = ""
    count: int = 0
    files_checked: int = 0
    recomputed: int = 0

    @property
    def ok(self) -> bool:
        return not self.problems

    def summary(self) -> str:
        if not self.ok:
            return f"{self.directory}: {len(self.problems)} problem(s)"
        return (
            f"{self.directory}: OK: set {self.set_name} ({self.kind}), {self.count} vectors, "
            f"{self.files_checked} files match manifest.json and golden/, "
            f"{self.recomputed} expected words recomputed from the input words: 0 mismatches"
        )


def _short(sha: str) -> str:
    return f"{sha[:12]}..."


def load_manifest(path: Path) -> dict:
    """Parse and check ``manifest.json``; :class:`InputDataError` names the file and field."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputDataError(f"{path}: missing (not a vector set folder?)") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputDataError(f"{path}: cannot read: {exc}") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputDataError(f"{path}:{exc.lineno}: not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise InputDataError(f"{path}: not valid JSON: nested too deeply") from None
    return validate_manifest(doc, path, generator=GENERATOR, format_version=FORMAT_VERSION)


def check_recorded_hashes(directory, manifest: dict, names=None) -> None:
    """Every file the manifest lists (or those of ``names``) has the recorded SHA-256 and
    size; :class:`InputDataError` names the first file that does not."""
    d = Path(directory)
    for entry in manifest["files"]:
        if names is not None and entry["file"] not in names:
            continue
        path = d / entry["file"]
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise InputDataError(f"{path}: missing (listed in {d / MANIFEST})") from None
        except OSError as exc:
            raise InputDataError(f"{path}: cannot read: {exc.strerror or exc}") from None
        sha = hashlib.sha256(data).hexdigest()
        if sha != entry["sha256"] or len(data) != entry["bytes"]:
            raise InputDataError(
                f"{path}: sha256 {_short(sha)} ({len(data)} bytes) is not the "
                f"{_short(entry['sha256'])} ({entry['bytes']} bytes) {d / MANIFEST} records "
                f"(run octofuzz vectors verify {d})"
            )


def read_mem(path, layout: WordLayout, *, count: int | None = None) -> list[int]:
    """Words of a ``$readmemh`` file written by octofuzz (``//`` comments and blank lines
    skipped); :class:`InputDataError` ``PATH:LINE: reason`` for a bad word or count."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="ascii").split("\n")
    except FileNotFoundError:
        raise InputDataError(f"{path}: missing") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputDataError(f"{path}: cannot read as ASCII text: {exc}") from None
    words = []
    for number, line in enumerate(lines, start=1):
        text = line.strip()
        if not text or text.startswith("//"):
            continue
        try:
            word = int(text, 16)
        except ValueError:
            raise InputDataError(f"{path}:{number}: {text[:40]!r} is not a hex word") from None
        if word >> layout.width:
            raise InputDataError(f"{path}:{number}: word {text} is wider than {layout.width} bits")
        words.append(word)
    if count is not None and len(words) != count:
        raise InputDataError(f"{path}: {len(words)} words, expected {count}")
    return words


def _bit_note(layout: WordLayout, a: int, b: int) -> str:
    diff = a ^ b
    if not diff:
        return ""
    bits = [i for i in range(diff.bit_length()) if diff >> i & 1]
    notes = []
    for f, off in zip(layout.fields, layout.offsets(), strict=True):
        mine = [i - off for i in bits if off <= i < off + f.width]
        if mine:
            notes.append(f"{f.name} bit{'s' if len(mine) > 1 else ''} {','.join(map(str, mine))}")
    flipped = "one flipped bit: " if len(bits) == 1 else f"{len(bits)} bits differ: "
    return f" ({flipped}{'; '.join(notes)})"


def _text_difference(name: str, path: Path, mine: bytes, gold: bytes, layouts) -> str:
    """First difference of a text file against golden/'s bytes, as ``PATH:LINE: reason``."""
    a_lines = mine.split(b"\n")
    b_lines = gold.split(b"\n")
    if gold.startswith(mine):
        complete, total = mine.count(b"\n"), gold.count(b"\n")
        return (
            f"{path}:{complete + 1}: truncated: the file ends after {len(mine)} of "
            f"{len(gold)} bytes ({complete} of {total} complete lines)"
        )
    for k, (a, b) in enumerate(zip(a_lines, b_lines, strict=False)):
        if a == b:
            continue
        line = k + 1
        a_txt = a.decode("utf-8", "replace")
        b_txt = b.decode("utf-8", "replace")
        first = _FIRST_WORD_LINE.get(name)
        if first is not None and line >= first:
            layout = layouts["inputs" if name.startswith("inputs") else "expected"]
            vector = line - first
            try:
                note = _bit_note(layout, int(a_txt.strip(",;"), 16), int(b_txt.strip(",;"), 16))
            except ValueError:
                note = ""
            return f"{path}:{line}: vector {vector}: word {a_txt!r} != golden/ {b_txt!r}{note}"
        if name == "vectors.csv" and line >= 2:
            header = b_lines[0].decode().split(",")
            cells_a, cells_b = a_txt.split(","), b_txt.split(",")
            for col, (x, y) in enumerate(zip(cells_a, cells_b, strict=False)):
                if x != y:
                    return (
                        f"{path}:{line}: vector {line - 2}, column {header[col]}: "
                        f"{x!r} != golden/ {y!r}"
                    )
            return f"{path}:{line}: {len(cells_a)} cells, golden/ has {len(cells_b)}"
        if name == "vectors.h":
            where = _c_array_cell(b_lines, k, a_txt, b_txt, layouts)
            if where:
                return f"{path}:{line}: {where}"
        return f"{path}:{line}: {a_txt[:60]!r} != golden/ {b_txt[:60]!r}"
    return f"{path}:{len(b_lines) + 1}: extra data after the last line golden/ writes"


def _c_array_cell(gold_lines, k, a_txt, b_txt, layouts) -> str:
    """For a row of ``octofuzz_vec_input`` / ``octofuzz_vec_expected``: vector and field."""
    for start in range(k - 1, -1, -1):
        head = gold_lines[start].decode("utf-8", "replace")
        for array, stream in (
            ("octofuzz_vec_input[", "inputs"),
            ("octofuzz_vec_expected[", "expected"),
        ):
            if array in head:
                names = layouts[stream].names
                cells_a = a_txt.strip().strip("{},").split(",")
                cells_b = b_txt.strip().strip("{},").split(",")
                for col, (x, y) in enumerate(zip(cells_a, cells_b, strict=False)):
                    if x.strip() != y.strip() and col < len(names):
                        return (
                            f"{array[:-1]}[{k - start - 1}], field {names[col]}: "
                            f"{x.strip()!r} != golden/ {y.strip()!r}"
                        )
                return f"{array[:-1]}[{k - start - 1}]: {a_txt.strip()[:60]!r} != golden/"
        if head.startswith("};"):
            return ""
    return ""


def _npz_difference(path: Path, mine: bytes, gold: bytes, layouts) -> str:
    if gold.startswith(mine):
        return f"{path}: truncated: {len(mine)} of {len(gold)} bytes"
    try:
        with np.load(io.BytesIO(mine), allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        return f"{path}: not a readable .npz (corrupt): {exc}"
    with np.load(io.BytesIO(gold), allow_pickle=False) as g:
        for key in g.files:
            if key not in arrays:
                return f"{path}: array {key} missing"
            want, have = g[key], arrays[key]
            if want.shape != have.shape:
                return f"{path}: array {key}: shape {have.shape} != golden/ {want.shape}"
            if not np.array_equal(want, have):
                r, *c = map(int, np.argwhere(want != have)[0])
                where = f"row {r}" + (
                    f", field {layouts[key].names[c[0]]}" if c and key in layouts else ""
                )
                return f"{path}: array {key}, {where}: {have[(r, *c)]} != golden/ {want[(r, *c)]}"
    return f"{path}: bytes differ from golden/'s (same arrays: zip metadata changed)"


def _identity(data: bytes) -> dict | None:
    first = data.split(b"\n", 1)[0].decode("utf-8", "replace")
    m = _IDENTITY.search(first)
    return m.groupdict() if m else None


def _check_identity(report, mpath, manifest, data, explained) -> None:
    """A manifest from another spec/config: the files' header lines name a different one."""
    want_spec = manifest["spec"]["sha256"]
    want_cfg = (manifest["config"] or {}).get("sha256")
    for name in FILE_NAMES:
        if name not in data or name.endswith(".npz"):
            continue
        ident = _identity(data[name])
        if ident is None:
            continue
        if ident["spec_sha"] != want_spec or ident["config_sha"] != want_cfg:
            explained.update(n for n in data if n != name)
            explained.add(name)
            what = "config" if ident["spec_sha"] == want_spec else "spec"
            m_name = manifest[what]["name"] if manifest.get(what) else "none"
            m_sha = manifest[what]["sha256"] if manifest.get(what) else ""
            f_sha = ident[f"{what}_sha"] or ""
            report.problems.append(
                f"{mpath}: {what}: manifest from another {what}: it names {m_name} (sha256 "
                f"{_short(m_sha)}) but {report.directory / name}:1 was made from {ident[what]} "
                f"(sha256 {_short(f_sha)})"
            )
            return


def _check_sources(report, mpath, manifest, params) -> bool:
    """The spec/config files the manifest names still hash to what it records."""
    from octofuzz.golden.spec_loader import load_spec

    try:
        if params.kind == "fuzzy":
            from octofuzz.golden.fixed import load_fixed_config

            spec = load_spec(params.spec)
            loaded = {"spec": spec, "config": load_fixed_config(params.config, spec)}
        else:
            from octofuzz.golden.hopfield_spec import load_hopfield_spec

            loaded = {"spec": load_hopfield_spec(params.spec)}
    except UserError as exc:
        report.problems.append(
            f"{mpath}: cannot load what the manifest names: {exc} "
            "(give --spec / --fixed to load it from elsewhere)"
        )
        return False
    for what, obj in loaded.items():
        recorded = manifest[what]["sha256"]
        if obj.source_sha256 != recorded:
            report.problems.append(
                f"{mpath}: {what}: {obj.source} has sha256 {_short(obj.source_sha256)}, the "
                f"manifest records {_short(recorded)}: the vectors come from another {what}"
            )
            return False
    return True


def verify_vector_set(
    directory, *, spec: str | None = None, config: str | None = None
) -> VerifyReport:
    """Check the set in ``directory``; ``spec`` / ``config`` override the manifest's sources."""
    d = Path(directory)
    report = VerifyReport(directory=d)
    if not d.is_dir():
        report.problems.append(f"{d}: no such directory")
        return report
    mpath = d / MANIFEST
    try:
        manifest = load_manifest(mpath)
    except InputDataError as exc:
        report.problems.append(str(exc))
        return report
    report.set_name, report.kind, report.count = (
        manifest["set"],
        manifest["kind"],
        manifest["count"],
    )
    entries = {e["file"]: e for e in manifest["files"]}
    for name in FILE_NAMES:
        if name not in entries:
            report.problems.append(f"{mpath}: files: {name} is not listed")
    data: dict[str, bytes] = {}
    hash_ok: dict[str, bool] = {}
    for name, entry in entries.items():
        if name not in FILE_NAMES:
            report.problems.append(f"{mpath}: files: {name!r} is not a file of a vector set")
            continue
        path = d / name
        if not path.is_file():
            report.problems.append(f"{path}: missing (listed in {MANIFEST})")
            continue
        try:
            data[name] = path.read_bytes()
        except OSError as exc:
            report.problems.append(f"{path}: cannot read: {exc.strerror or exc}")
            continue
        hash_ok[name] = hashlib.sha256(data[name]).hexdigest() == entry["sha256"]
    explained: set[str] = set()
    _check_identity(report, mpath, manifest, data, explained)
    if explained:
        return report
    try:
        params = params_of(manifest, spec=spec, config=config)
        layouts = {
            "inputs": WordLayout.from_list(manifest["layout"]["inputs"]),
            "expected": WordLayout.from_list(manifest["layout"]["expected"]),
        }
    except (KeyError, TypeError, ValueError) as exc:
        report.problems.append(f"{mpath}: layout: malformed: {exc}")
        return report
    if not _check_sources(report, mpath, manifest, params):
        return report
    try:
        vs = generate(params)
    except UserError as exc:
        report.problems.append(f"{mpath}: cannot regenerate the set: {exc}")
        return report
    gold_layouts = {"inputs": vs.input_layout, "expected": vs.expected_layout}
    if layouts != gold_layouts or vs.count != manifest["count"]:
        report.problems.append(
            f"{mpath}: layout/count: the manifest's word layout or count ({manifest['count']}) "
            f"is not what golden/ gives ({vs.count} vectors) for this spec and config"
        )
        return report
    # The reference every file is compared with: the input words of inputs.mem when that
    # file is intact (else the ones the seed gives), and the expected words golden/
    # computes for them now.
    reference = vs
    if hash_ok.get("inputs.mem"):
        try:
            words = read_mem(d / "inputs.mem", layouts["inputs"], count=manifest["count"])
        except InputDataError as exc:
            report.problems.append(str(exc))
            return report
        x = layouts["inputs"].unpack(words)
        if not np.array_equal(x, vs.inputs_raw):
            reference = dataclasses.replace(
                vs, inputs_raw=x, expected_raw=expected_raw_for(params, x)
            )
    report.recomputed = reference.count
    gold = render_all(reference)
    npz_layouts = {"inputs": layouts["inputs"], "expected": layouts["expected"]}
    done: set[str] = set()
    for name, mine in data.items():
        path = d / name
        note = "" if hash_ok[name] else " [sha256 differs from manifest.json]"
        if mine != gold[name]:
            if name.endswith(".npz"):
                problem = _npz_difference(path, mine, gold[name], npz_layouts)
            else:
                problem = _text_difference(name, path, mine, gold[name], layouts)
            report.problems.append(problem + note)
            done.add(name)
        elif not hash_ok[name]:
            report.problems.append(
                f"{mpath}: files: {name}: the recorded sha256 {_short(entries[name]['sha256'])} "
                "does not match the file, which equals what golden/ computes (manifest edited?)"
            )
            done.add(name)
        report.files_checked += name not in done
    return report


def load_sources(
    directory, *, spec: str | None = None, config: str | None = None, check_hashes: bool = True
):
    """(manifest, spec, config or None) of the set in ``directory``, the spec/config loaded
    from the manifest's sources (or the overrides) and checked against its SHA-256, every
    listed file checked against its recorded SHA-256; :class:`InputDataError` names the
    file that is wrong and the reason."""
    d = Path(directory)
    mpath = d / MANIFEST
    manifest = load_manifest(mpath)
    if check_hashes:
        check_recorded_hashes(d, manifest)
    params = params_of(manifest, spec=spec, config=config)
    report = VerifyReport(directory=d)
    if not _check_sources(report, mpath, manifest, params):
        raise InputDataError(report.problems[0])
    if params.kind == "fuzzy":
        from octofuzz.golden.fixed import build_constants, load_fixed_config
        from octofuzz.golden.spec_loader import load_spec

        fis = load_spec(params.spec)
        loaded = (manifest, fis, load_fixed_config(params.config, fis))
        want = fuzzy_layouts(build_constants(fis, loaded[2]))
    else:
        from octofuzz.golden.hopfield_spec import load_hopfield_spec

        loaded = (manifest, load_hopfield_spec(params.spec), None)
        want = hopfield_layouts(loaded[1])
    for stream, layout in zip(("inputs", "expected"), want, strict=True):
        if WordLayout.from_list(manifest["layout"][stream]) != layout:
            raise InputDataError(
                f"{mpath}: layout.{stream}: not the word layout golden/ gives for this spec "
                f"and config ({layout.describe()[:80]})"
            )
    return loaded
