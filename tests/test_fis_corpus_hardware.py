# SPDX-License-Identifier: MIT
"""The real ``.fis`` corpus (``tests/data/fis/``) through the hardware path: every file the
float reference loads gets a fixed-point model and a core (issue 17: ``octofuzz rtl``
refuses nothing the float reference accepts), and a few of them cosimulate bit-exact.

The config of each file is the one a user would start from: the narrowest words of at
least 8 (inputs) and 12 (outputs) bits that hold the variables' ranges (``octofuzz
explore``'s ``input.width`` / ``output.width``), uQ1.7 degrees, the centroid architecture
with 32 samples for Mamdani systems.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from amaranth.hdl import Fragment
from test_fis_corpus import DATA, FILES, REFUSED

from octofuzz.explore.sweep import make_config
from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed import FixedModel, build_constants
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.build import make_core

LOADABLE = [f for f in FILES if f not in REFUSED]

_BASE = {
    "fixed": {"name": "corpus", "architecture": "centroid"},
    "formats": {
        "input": "sQ3.4",
        "output": "sQ7.4",
        "membership": "uQ1.7",
        "strength": "uQ1.7",
    },
    "rounding": {
        "constants": "half-even",
        "and_prod": "half-up",
        "strength": "half-up",
        "implication": "half-even",
        "divide": "half-even",
    },
    "centroid": {"samples": 32, "lanes": 4},
}


def architecture_for(spec) -> str:
    """The architecture a user picks for ``spec``: Sugeno systems have their own core;
    Mamdani systems the centroid one (wavg needs every rule to name every output)."""
    return "sugeno" if spec.is_sugeno else "centroid"


def corpus_config(spec):
    base = {k: dict(v) for k, v in _BASE.items()}
    base["fixed"]["architecture"] = architecture_for(spec)
    if spec.is_sugeno:
        base.pop("centroid")
    widths = {"input.width": 8, "output.width": 12}  # widened until every range fits
    while True:
        try:
            config, _ = make_config(spec, base, widths, name=f"{spec.name}-q")
            return config
        except ConfigError as exc:
            what = str(exc).split("=", 1)[0]
            if "cannot hold the range" not in str(exc) or widths[what] >= 20:
                raise
            widths[what] += 1


@functools.cache  # _pick and the tests ask for the same files: build each model once
def _constants(name: str):
    spec = load_spec(str(DATA / name))
    return spec, build_constants(spec, corpus_config(spec))


def test_the_corpus_is_mostly_loadable():
    assert len(FILES) >= 30
    assert len(LOADABLE) >= 0.9 * len(FILES)


@pytest.mark.parametrize("name", LOADABLE)
def test_every_loadable_file_has_a_fixed_point_model(name):
    spec, c = _constants(name)
    n = 512
    rng = np.random.default_rng(3)
    x = np.stack([rng.integers(f.min_raw, f.max_raw + 1, size=n) for f in c.input_formats], axis=1)
    result = FixedModel(c).infer_raw(x)
    assert result.outputs_raw.shape == (n, len(spec.outputs))


@pytest.mark.slow
@pytest.mark.parametrize("name", LOADABLE)
def test_every_loadable_file_elaborates_to_a_core(name):
    _, c = _constants(name)
    core = make_core(c)
    Fragment.get(core, None)  # elaborates every submodule (no tool runs)
    assert core.latency > 0 and core.ii >= 1


def _pick(predicate) -> str:
    for name in LOADABLE:
        spec = load_spec(str(DATA / name))
        if (
            len(spec.inputs) == 2
            and predicate(spec)
            and _constants(name)[1].input_formats[0].width == 8
        ):
            return name
    raise AssertionError("no corpus file of that kind")


@pytest.mark.sim
@pytest.mark.parametrize(
    "kind",
    ["sugeno", "or-not-or-weights"],
)
def test_corpus_files_cosimulate_bit_exact(kind):
    from octofuzz.sim.fuzzy_cosim import harness_check, prepare_fuzzy_dut
    from octofuzz.sim.fuzzy_vectors import exhaustive_chunks

    if kind == "sugeno":
        name = _pick(lambda s: s.is_sugeno)
    else:
        name = _pick(lambda s: not s.is_sugeno and not all(r.is_plain for r in s.rules))
    _, c = _constants(name)
    report = harness_check(prepare_fuzzy_dut(c), exhaustive_chunks(c.input_formats))
    assert report.count == 65536
    assert report.mismatches == 0, "\n".join(m.describe() for m in report.first)
