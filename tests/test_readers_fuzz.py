# SPDX-License-Identifier: MIT
"""Property-based fuzzing of the readers: spec TOML, MATLAB ``.fis``, CSV, fixed-point config,
vector ``manifest.json``. Mutations of valid files (byte flips, truncation, insertions,
unicode, type changes, numeric extremes, missing and unknown keys) must give either the
project's :class:`UserError` with a one-line message naming the file, or a valid result
(a loaded spec evaluates to finite outputs). Any other exception fails.

Bounded for ``make test`` (derandomised, a fixed number of examples each); set
``OCTOFUZZ_FUZZ_EXAMPLES=N`` for a longer, random run.
"""

from __future__ import annotations

import copy
import json
import math
import os
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from readers_fixtures import CONFIG, CSV, FIS, SPEC

from octofuzz.golden.errors import UserError

pytestmark = pytest.mark.slow

_EXAMPLES = os.environ.get("OCTOFUZZ_FUZZ_EXAMPLES")


def fuzz_settings(examples: int):
    return settings(
        max_examples=int(_EXAMPLES) if _EXAMPLES else examples,
        derandomize=_EXAMPLES is None,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    )


# ----------------------------------------------------------------------------- mutations

EXTREME_NUMBERS = (
    st.sampled_from(
        [0, -0.0, 1e-320, 5e-324, 1e-300, 1e300, -1e300, 1e308, 2**63, -(2**63) - 1, 10**400]
    )
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.integers()
)
VALUES = st.recursive(
    st.booleans()
    | EXTREME_NUMBERS
    | st.text(max_size=20)
    | st.sampled_from(["", "-", "triangle", "gaussian", "sQ1.6", "uQ1.8", "min", "a", "ready"]),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=3)
    ),
    max_leaves=6,
)


@st.composite
def byte_mutations(draw, base: bytes) -> bytes:
    """1-3 edits of ``base``: a bit flip, a truncation, an insertion, a deletion, or a
    piece of unicode text written over it."""
    data = bytearray(base)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["flip", "truncate", "insert", "delete", "unicode"]))
        pos = draw(st.integers(0, max(0, len(data) - 1)))
        if op == "flip" and data:
            data[pos] ^= 1 << draw(st.integers(0, 7))
        elif op == "truncate":
            del data[pos:]
        elif op == "insert":
            data[pos:pos] = draw(st.binary(min_size=1, max_size=8))
        elif op == "delete":
            del data[pos : pos + draw(st.integers(1, 16))]
        else:
            text = draw(st.text(min_size=1, max_size=6)).encode("utf-8", "surrogatepass")
            data[pos : pos + len(text)] = text
    return bytes(data)


def _paths(doc, prefix=()):
    """Every path to a value in a nested dict/list document."""
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for key, value in doc.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(doc, list):
        for i, value in enumerate(doc):
            out += _paths(value, (*prefix, i))
    return out


@st.composite
def doc_mutations(draw, base, *, allow_none: bool):
    """``base`` with 1-3 values replaced (type changes, numeric extremes), removed, or an
    unknown key added."""
    doc = copy.deepcopy(base)
    values = VALUES | st.none() if allow_none else VALUES
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        op = draw(st.sampled_from(["replace", "replace", "number", "remove", "add"]))
        if op == "replace":
            parent[path[-1]] = draw(values)
        elif op == "number":
            parent[path[-1]] = draw(EXTREME_NUMBERS)
        elif op == "remove":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = draw(values)
        else:
            parent.append(draw(values))
    return doc


def refused_or_valid(call, label: str):
    """``call()``; a :class:`UserError` is fine when its message is one line naming
    ``label``. Returns the result, or None when refused."""
    try:
        return call()
    except UserError as exc:
        message = str(exc)
        assert "\n" not in message and "\r" not in message, message
        assert label in message, message
        return None


def _finite_outputs(spec) -> None:
    """A spec that loads evaluates to finite outputs at its range ends and middle."""
    from octofuzz.golden.reference import infer

    points = np.array(
        [
            [v.lo for v in spec.inputs],
            [v.hi for v in spec.inputs],
            [(v.lo + v.hi) / 2 for v in spec.inputs],
        ]
    )
    result = infer(spec, points, method="dense")
    assert np.isfinite(result.outputs).all(), result.outputs


# ------------------------------------------------------------------------------ spec TOML


def _load_spec_file(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` and load it as a spec: refused, or finite outputs."""
    from octofuzz.golden.spec_loader import load_spec

    path.write_bytes(data)
    spec = refused_or_valid(lambda: load_spec(path), str(path))
    if spec is not None:
        _finite_outputs(spec)


SPEC_DOC = tomllib.loads(SPEC)


@fuzz_settings(150)
@given(data=byte_mutations(SPEC.encode()))
def test_spec_toml_bytes(tmp_path, data):
    _load_spec_file(tmp_path / "s.toml", data)


@fuzz_settings(300)
@given(doc=doc_mutations(SPEC_DOC, allow_none=False))
def test_spec_toml_documents(doc):
    from octofuzz.golden.spec_loader import spec_from_mapping

    spec = refused_or_valid(lambda: spec_from_mapping(doc, label="m.toml"), "m.toml")
    if spec is not None:
        _finite_outputs(spec)


# ----------------------------------------------------------------------------- .fis


@st.composite
def fis_line_mutations(draw):
    """``FIS`` with lines dropped, doubled or given extreme numbers / stray quotes."""
    lines = FIS.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        k = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["drop", "double", "number", "quote", "text"]))
        if op == "drop":
            del lines[k]
        elif op == "double":
            lines.insert(k, lines[k])
        elif op == "number":
            number = draw(EXTREME_NUMBERS)
            words = lines[k].replace("[", "[ ").replace("]", " ]").split(" ")
            spots = [i for i, w in enumerate(words) if w.strip("-.,").replace(".", "").isdigit()]
            if spots:
                words[draw(st.sampled_from(spots))] = str(number)
                lines[k] = " ".join(words).replace("[ ", "[").replace(" ]", "]")
        elif op == "quote":
            lines[k] = lines[k].replace("'", "", 1)
        else:
            lines[k] = draw(st.text(max_size=30))
        if not lines:
            break
    return "\n".join(lines).encode("utf-8", "surrogatepass")


@fuzz_settings(150)
@given(data=byte_mutations(FIS.encode()) | fis_line_mutations())
def test_fis(tmp_path, data):
    _load_spec_file(tmp_path / "s.fis", data)


# ------------------------------------------------------------------------------------ CSV


@fuzz_settings(200)
@given(
    data=byte_mutations(CSV.encode())
    | st.lists(
        st.lists(st.text(max_size=6) | EXTREME_NUMBERS.map(str), max_size=4), max_size=4
    ).map(
        lambda rows: "\n".join(",".join(r) for r in [["a", "b"], *rows]).encode(
            "utf-8", "surrogatepass"
        )
    )
)
def test_csv(tmp_path, data):
    from octofuzz.golden.csv_io import read_columns

    path = tmp_path / "in.csv"
    path.write_bytes(data)
    x = refused_or_valid(lambda: read_columns(path, ["a", "b"]), str(path))
    if x is not None:
        assert x.ndim == 2 and x.shape[1] == 2 and np.isfinite(x).all()


# ---------------------------------------------------------------------------- fixed config

CONFIG_DOC = tomllib.loads(CONFIG)


@pytest.fixture(scope="module")
def small_spec(tmp_path_factory):
    from octofuzz.golden.spec_loader import load_spec

    path = tmp_path_factory.mktemp("spec") / "s.toml"
    path.write_text(SPEC)
    return load_spec(path)


@fuzz_settings(150)
@given(data=byte_mutations(CONFIG.encode()))
def test_fixed_config_bytes(tmp_path, small_spec, data):
    from octofuzz.golden.fixed import load_fixed_config

    path = tmp_path / "q.toml"
    path.write_bytes(data)
    refused_or_valid(lambda: load_fixed_config(path, small_spec), str(path))


@fuzz_settings(200)
@given(doc=doc_mutations(CONFIG_DOC, allow_none=False))
def test_fixed_config_documents(small_spec, doc):
    from octofuzz.golden.fixed.config import parse_fixed_config
    from octofuzz.golden.fixed.constants import build_constants

    def load():
        config = parse_fixed_config(doc, small_spec, label="q.toml")
        build_constants(small_spec, config)
        return config

    refused_or_valid(load, "q.toml")


# -------------------------------------------------------------------------------- manifest


@pytest.fixture(scope="module")
def vector_set(tmp_path_factory):
    from octofuzz.golden.vectors import VectorParams, generate, write_vector_set

    out = tmp_path_factory.mktemp("set") / "vs"
    write_vector_set(generate(VectorParams("fuzzy", "paper", "paper-q", "random", 4, 3)), out)
    return out


@fuzz_settings(80)
@given(data=st.data())
def test_manifest(tmp_path, vector_set, data):
    """Mutated manifests: load_manifest refuses or returns a document the schema allows, and
    the commands that read it back (ps / selftest hash checks) refuse in one line."""
    from octofuzz.golden.vectors import check_recorded_hashes, load_manifest

    base = json.loads((vector_set / "manifest.json").read_text())
    if data.draw(st.booleans()):
        text = json.dumps(data.draw(doc_mutations(base, allow_none=True)), indent=2)
        raw = text.encode("utf-8", "surrogatepass")
    else:
        raw = data.draw(byte_mutations((vector_set / "manifest.json").read_bytes()))
    d = tmp_path / "vs"
    d.mkdir(exist_ok=True)
    for f in vector_set.iterdir():
        (d / f.name).write_bytes(f.read_bytes())
    (d / "manifest.json").write_bytes(raw)
    manifest = refused_or_valid(lambda: load_manifest(d / "manifest.json"), str(d))
    if manifest is not None:
        refused_or_valid(lambda: check_recorded_hashes(d, manifest), str(d))
        assert all(isinstance(e["sha256"], str) for e in manifest["files"])
        assert math.isfinite(manifest["count"])


def test_the_committed_sets_pass_the_schema_and_their_hashes():
    """Sanity of the fuzzer's base: the committed sets load as they are."""
    from octofuzz.golden.vectors import check_recorded_hashes, load_manifest

    for name in ("paper-q", "hopfield-paper"):
        d = Path(__file__).resolve().parent.parent / "vectors" / name
        check_recorded_hashes(d, load_manifest(d / "manifest.json"))
