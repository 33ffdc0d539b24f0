# SPDX-License-Identifier: MIT
"""The operator matrix (octofuzz.sim.fuzzy_matrix): the short set covers what it claims,
every case's spec says what its name says, and each short case goes spec -> fixed -> RTL
-> cosim with 0 mismatches and a planted one-LSB constant caught."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_matrix import (
    AGGREGATIONS,
    ANDS,
    DEFUZZIFIERS,
    IMPLICATIONS,
    RULE_SETS,
    SUGENO_DEFUZZ,
    Case,
    full_matrix,
    main,
    run_case,
    short_matrix,
    write_case,
)


def test_names_are_unique_and_the_full_matrix_has_every_combination():
    full = full_matrix()
    assert len({c.name for c in full}) == len(full)
    centroid = {
        (c.and_method, c.implication, c.aggregation, c.defuzz)
        for c in full
        if c.architecture == "centroid" and c.rules == "plain" and c.width == 8
    }
    assert centroid == set(itertools.product(ANDS, IMPLICATIONS, AGGREGATIONS, DEFUZZIFIERS))
    sugeno = {(c.order, c.defuzz, c.and_method) for c in full if c.architecture == "sugeno"}
    assert sugeno == set(itertools.product((0, 1), SUGENO_DEFUZZ, ANDS))
    for arch in ("centroid", "wavg"):
        assert {c.rules for c in full if c.architecture == arch} == set(RULE_SETS)


def test_short_matrix_covers_what_its_docstring_says():
    cases = [c for c in short_matrix() if c.architecture == "centroid" and c.width == 8]
    assert {c.defuzz for c in cases} == set(DEFUZZIFIERS)
    factors = [
        [c.and_method for c in cases],
        [c.implication for c in cases],
        [c.aggregation for c in cases],
    ]
    values = [ANDS, IMPLICATIONS, AGGREGATIONS]
    for (fa, va), (fb, vb) in itertools.combinations(zip(factors, values, strict=True), 2):
        seen = set(zip(fa, fb, strict=True))
        assert seen == set(itertools.product(va, vb))
    assert {c.rules for c in cases} == set(RULE_SETS)
    short = short_matrix()
    assert {c.rules for c in short} == set(RULE_SETS)
    assert {(c.order, c.defuzz) for c in short if c.architecture == "sugeno"} == set(
        itertools.product((0, 1), SUGENO_DEFUZZ)
    )
    assert {c.width for c in short} == {8, 12}


@pytest.mark.parametrize("case", full_matrix(widths=(8,)), ids=lambda c: c.name)
def test_every_spec_loads_and_says_what_its_name_says(case, tmp_path):
    spec_path, _ = write_case(case, tmp_path)
    spec = load_spec(str(spec_path))
    assert spec.and_method == case.and_method
    assert spec.is_sugeno == (case.architecture == "sugeno")
    assert spec.defuzz == case.defuzz
    if not spec.is_sugeno:
        assert (spec.implication, spec.aggregation) == (case.implication, case.aggregation)
    ors = sum(r.connective == "or" for r in spec.rules)
    nots = sum(any(r.negated) for r in spec.rules)
    weighted = sum(r.weight != 1 for r in spec.rules)
    want = {
        "plain": (0, 0, 0),
        "or-max": (3, 0, 0),
        "or-probor": (3, 0, 0),
        "not": (0, 2, 0),
        "weights": (0, 0, 3),
        "mixed": (3, 2, 3),
    }[case.rules]
    assert (ors, nots, weighted) == want
    if case.rules in ("or-probor", "mixed"):
        assert spec.or_method == "probor"
    if case.architecture == "sugeno":
        kinds = {s.shape for s in spec.outputs[0].sets}
        assert kinds == {"constant" if case.order == 0 else "linear"}
    x = np.linspace([-4.5, -4.5], [4.5, 4.5], 37)
    y = infer(spec, x)
    assert np.isfinite(y.outputs).all()


def test_command_line_refuses_bad_arguments(tmp_path, capsys):
    assert main(["--jobs", "0"]) == 2
    afile = tmp_path / "f"
    afile.write_text("keep")
    assert main(["--out", str(afile), "--only", "no-such-case"]) == 2
    assert afile.read_text() == "keep"
    assert "not a folder" in capsys.readouterr().err


@pytest.mark.sim
@pytest.mark.parametrize("case", short_matrix(), ids=lambda c: c.name)
def test_short_matrix_case_cosimulates_bit_exact(case: Case, tmp_path):
    result = run_case(case, tmp_path)
    expected = 65536 if case.width == 8 else 20_000
    assert result.vectors == expected
    assert result.mismatches == 0, result.first_mismatch
    assert result.planted_mismatches == result.planted_expected > 0
