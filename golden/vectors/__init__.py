# SPDX-License-Identifier: MIT
"""Test vectors for board bring-up: inputs, golden expected outputs and flags, in files.

``generate(VectorParams(...)) -> VectorSet`` picks the inputs and computes the expected
words with golden/ (:mod:`octofuzz.golden.fixed` for the fuzzy controller,
:mod:`octofuzz.golden.hopfield` for the decision network); ``write_vector_set(vs, out_dir)`` writes
``inputs.mem`` / ``expected.mem`` (``$readmemh``), ``.coe`` (Vivado Block Memory Generator),
``vectors.h``, ``vectors.csv``, ``vectors.npz`` and ``manifest.json`` (spec/config SHA-256, counts,
seed, tool versions, SHA-256 of every file). ``verify_vector_set(dir)`` re-checks a folder and
returns one problem line per bad file (file, line, reason); ``read_mem(path, layout)``
parses a ``.mem`` file (the self-test wrapper initialises its block RAM from it).

Word layouts (which field sits at which bits) are in :mod:`octofuzz.golden.vectors.layout`.
"""

from octofuzz.golden.vectors.layout import Field, WordLayout, fuzzy_layouts, hopfield_layouts
from octofuzz.golden.vectors.manifest import MANIFEST, params_of, write_vector_set
from octofuzz.golden.vectors.sets import (
    MAX_VECTORS,
    VectorParams,
    VectorSet,
    expected_raw_for,
    generate,
)
from octofuzz.golden.vectors.verify import (
    VerifyReport,
    check_recorded_hashes,
    load_manifest,
    load_sources,
    read_mem,
    verify_vector_set,
)

__all__ = [
    "MAX_VECTORS",
    "MANIFEST",
    "Field",
    "WordLayout",
    "VectorParams",
    "VectorSet",
    "VerifyReport",
    "check_recorded_hashes",
    "expected_raw_for",
    "fuzzy_layouts",
    "generate",
    "hopfield_layouts",
    "load_manifest",
    "load_sources",
    "params_of",
    "read_mem",
    "verify_vector_set",
    "write_vector_set",
]
