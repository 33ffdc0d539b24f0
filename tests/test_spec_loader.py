# SPDX-License-Identifier: MIT
"""Spec TOML loading: the built-in paper spec and one-line errors naming file, field, reason."""

from __future__ import annotations

import textwrap

import pytest

from octofuzz.golden.errors import SpecError
from octofuzz.golden.spec_loader import load_spec, spec_from_mapping
from octofuzz.golden.spec_toml import dumps_spec

# Table 2 of the paper, copied verbatim from shared/paper.md (the expectation of the transcription).
TABLE_2 = """
| Δ Theta | Δ Phi | Δ W1R | Δ W1L | Δ W2R | Δ W2L | Δ W3R | Δ W3L | Δ W4R | Δ W4L |
|---|---|---|---|---|---|---|---|---|---|
| NL | NL | PL | Z | Z | NL | NL | Z | Z | PL |
|    | NM | PL | Z | Z | NM | NL | Z | Z | PM |
|    | NS | PL | Z | Z | NS | NL | Z | Z | PS |
|    | Z  | PL | PL | Z | Z | NL | Z | Z | Z |
|    | PS | Z | PL | PS | Z | Z | NL | NS | Z |
|    | PM | Z | PL | PM | Z | Z | NL | NM | Z |
|    | PL | Z | PL | PL | Z | Z | NL | NL | Z |
| NM | NL | PM | Z | Z | NL | NM | Z | Z | PL |
|    | NM | PM | Z | Z | NM | NM | Z | Z | PM |
|    | NS | PM | Z | Z | NS | NM | Z | Z | PS |
|    | Z  | PM | PM | Z | Z | NM | NM | Z | Z |
|    | PS | Z | PM | PS | Z | Z | NM | NS | Z |
|    | PM | Z | PM | PM | Z | Z | NM | NM | Z |
|    | PL | Z | PM | PL | Z | Z | NM | NL | Z |
| NS | NL | PS | Z | Z | NL | NS | Z | Z | PL |
|    | NM | PS | Z | Z | NM | NS | Z | Z | PM |
|    | NS | PS | Z | Z | NS | NS | Z | Z | PS |
|    | Z  | PS | PS | Z | Z | NS | NS | Z | Z |
|    | PS | Z | PS | PS | Z | Z | NS | NS | Z |
|    | PM | Z | PS | PM | Z | Z | NS | NM | Z |
|    | PL | Z | PS | PL | Z | Z | NS | NL | Z |
| Z | NL | Z | Z | NL | NL | Z | Z | PL | PL |
|   | NM | Z | Z | NM | NM | Z | Z | PM | PM |
|   | NS | Z | Z | NS | NS | Z | Z | PS | PS |
|   | Z  | Z | Z | Z | Z | Z | Z | Z | Z |
|   | PS | Z | Z | PS | PS | Z | Z | NS | NS |
|   | PM | Z | Z | PM | PM | Z | Z | NM | NM |
|   | PL | Z | Z | PL | PL | Z | Z | NL | NL |
| PS | NL | NS | Z | Z | NL | PS | Z | Z | PL |
|    | NM | NS | Z | Z | NM | PS | Z | Z | PM |
|    | NS | NS | Z | Z | NS | PS | Z | Z | PS |
|    | Z  | NS | NS | Z | Z | PS | PS | Z | Z |
|    | PS | Z | NS | PS | Z | Z | PS | NS | Z |
|    | PM | Z | NS | PM | Z | Z | PS | NM | Z |
|    | PL | Z | NS | PL | Z | Z | PS | NL | Z |
| PM | NL | NM | Z | Z | NL | PM | Z | Z | PL |
|    | NM | NM | Z | Z | NM | PM | Z | Z | PM |
|    | NS | NM | Z | Z | NS | PM | Z | Z | PS |
|    | Z  | NM | NM | Z | Z | PM | PM | Z | Z |
|    | PS | Z | NM | PS | Z | Z | PM | NS | Z |
|    | PM | Z | NM | PM | Z | Z | PM | NM | Z |
|    | PL | Z | NM | PL | Z | Z | PM | NL | Z |
| PL | NL | NL | Z | Z | NL | PL | Z | Z | PL |
|    | NM | NL | Z | Z | NM | PL | Z | Z | PM |
|    | NS | NL | Z | Z | NS | PL | Z | Z | PS |
|    | Z  | NL | NL | Z | Z | PL | PL | Z | Z |
|    | PS | Z | NL | PS | Z | Z | PL | NS | Z |
|    | PM | Z | NL | PM | Z | Z | PL | NM | Z |
|    | PL | Z | NL | PL | Z | Z | PL | NL | Z |
"""

OUTPUTS = ["dW1R", "dW1L", "dW2R", "dW2L", "dW3R", "dW3L", "dW4R", "dW4L"]


def _table2_rows():
    rows, current = [], None
    for line in TABLE_2.strip().splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        current = cells[0] or current
        rows.append([current, *cells[1:]])
    return rows


def test_paper_spec_transcribes_table_2_exactly():
    spec = load_spec("paper")
    assert spec.input_names == ("dtheta", "dphi")
    assert spec.output_names == tuple(OUTPUTS)
    assert (spec.and_method, spec.implication, spec.aggregation, spec.defuzz) == (
        "min",
        "min",
        "max",
        "centroid",
    )
    assert spec.resolution == 2101
    got = [
        [
            v.sets[i].name
            for v, i in zip(
                (*spec.inputs, *spec.outputs), (*r.antecedents, *r.consequents), strict=True
            )
        ]
        for r in spec.rules
    ]
    assert got == _table2_rows()
    assert len(got) == 49


def test_paper_spec_ranges_and_set_names():
    spec = load_spec("paper")
    names = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
    for var in spec.inputs:
        assert (var.lo, var.hi, var.unit, var.set_names) == (-30, 30, "deg", names)
    for var in spec.outputs:
        assert (var.lo, var.hi, var.unit, var.set_names) == (-1050, 1050, "rpm", names)
    # Table 3 supports: the interval where each input set is > 0.
    supports = {
        "NL": (-30, -20),
        "NM": (-25, -5),
        "NS": (-10, 0),
        "PS": (0, 10),
        "PM": (5, 25),
        "PL": (20, 30),
    }
    for s in spec.inputs[0].sets:
        if s.name in supports:
            assert (s.params[0], s.params[-1]) == supports[s.name]
    assert spec.source == "builtin:paper" and len(spec.source_sha256) == 64


MINIMAL = """
[fis]
name = "t"

[[inputs]]
name = "x"
unit = "deg"
range = [-1, 1]
[inputs.sets]
N = ["triangle", -1, -1, 0]
P = ["triangle", 0, 1, 1]

[[outputs]]
name = "y"
range = [-1, 1]
[outputs.sets]
N = ["trapezoid", -1, -1, -0.5, 0]
P = ["gaussian", 0.5, 0.2]

[rules]
columns = ["x", "y"]
rows = [["N", "N"], ["P", "P"]]
"""


def _write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_minimal_defaults(tmp_path):
    spec = load_spec(_write(tmp_path, MINIMAL))
    assert (spec.and_method, spec.implication, spec.aggregation, spec.defuzz, spec.resolution) == (
        "min",
        "min",
        "max",
        "centroid",
        2101,
    )
    assert spec.outputs[0].unit == ""
    assert spec.rules[1].antecedents == (1,) and spec.rules[1].consequents == (1,)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            'name = "t"',
            'name = "t"\nand = "max"',
            "fis.and: unknown method 'max' (allowed: min, prod)",
        ),
        ('name = "t"', 'name = "t"\ndefuzz = "wtaver"', "fis.defuzz: unknown method 'wtaver'"),
        (
            'name = "t"',
            'name = "t"\nresolution = 1',
            "fis.resolution: must be in [2, 1000000], got 1",
        ),
        ('name = "t"', 'name = "t"\nresolutoin = 11', "fis.resolutoin: unknown key"),
        (
            "range = [-1, 1]\n[inputs",
            "range = [1, -1]\n[inputs",
            "inputs[0].range: reversed range [1, -1] (need lo < hi)",
        ),
        (
            "range = [-1, 1]\n[inputs",
            "range = [1, 1]\n[inputs",
            "inputs[0].range: empty range [1, 1] (need lo < hi)",
        ),
        (
            'P = ["triangle", 0, 1, 1]',
            'P = ["triangle", 0.5, 0, 1]',
            "inputs[0].sets.P: triangle needs a <= b <= c, got [0.5, 0.0, 1.0]",
        ),
        (
            'P = ["triangle", 0, 1, 1]',
            'P = ["triangle", 0, 1]',
            "inputs[0].sets.P: triangle takes 3 parameters, got 2",
        ),
        (
            'P = ["triangle", 0, 1, 1]',
            'P = ["blob", 0, 1]',
            "inputs[0].sets.P[0]: unknown shape 'blob'",
        ),
        (
            'P = ["triangle", 0, 1, 1]',
            'P = ["triangle", 0, "1", 1]',
            "inputs[0].sets.P[2]: expected a number, got string '1'",
        ),
        (
            'N = ["trapezoid", -1, -1, -0.5, 0]',
            'N = ["trapezoid", -1, -0.5, -1, 0]',
            "outputs[0].sets.N: trapezoid needs a <= b <= c <= d",
        ),
        (
            'P = ["gaussian", 0.5, 0.2]',
            'P = ["gaussian", 0.5, 0]',
            "outputs[0].sets.P: gaussian sigma must be > 0, got 0",
        ),
        (
            'P = ["gaussian", 0.5, 0.2]',
            'P = ["singleton", 2]',
            "outputs[0].sets.P: singleton 2 lies outside range [-1, 1]",
        ),
        (
            'rows = [["N", "N"], ["P", "P"]]',
            'rows = [["N", "N"], ["P", "Q"]]',
            "rules.rows[1][1]: unknown set 'Q' for y (sets: N, P)",
        ),
        (
            'rows = [["N", "N"], ["P", "P"]]',
            'rows = [["N", "N"], ["P"]]',
            "rules.rows[1]: has 1 cells, expected 2 (x, y)",
        ),
        (
            'rows = [["N", "N"], ["P", "P"]]',
            'rows = [["N", "N"], ["N", "P"]]',
            "rules.rows[1]: duplicate rule: same antecedents as rules.rows[0]",
        ),
        (
            'rows = [["N", "N"], ["P", "P"]]',
            'rows = [["N", "N"], ["P", "-"]]',
            "rules.rows[1]: rule has no consequent",
        ),
        ('columns = ["x", "y"]', 'columns = ["x", "z"]', "rules.columns[1]: unknown variable 'z'"),
        (
            'columns = ["x", "y"]',
            'columns = ["y", "x"]',
            "rules.columns: input columns must come before output columns",
        ),
        (
            'name = "y"',
            'name = "x"',
            "outputs[0].name: duplicate variable name 'x' (also inputs[0])",
        ),
        ('name = "y"', 'name = "1y"', "outputs[0].name: '1y' is not a valid name"),
        ("[rules]", "[rulez]", "rulez: unknown key"),
        ("[rules]", "[rules", "toml: "),
    ],
)
def test_errors_name_file_field_and_reason(tmp_path, old, new, message):
    assert old in MINIMAL
    path = _write(tmp_path, MINIMAL.replace(old, new, 1))
    with pytest.raises(SpecError) as info:
        load_spec(path)
    text = str(info.value)
    assert "\n" not in text
    assert text.startswith(f"{path}: {message}"), text


def test_missing_file_and_unknown_builtin(tmp_path):
    with pytest.raises(
        SpecError,
        match=r"^nosuchspec: spec: no such file and no built-in spec "
        r"of that name \(built-ins: .*paper",
    ):
        load_spec("nosuchspec")
    with pytest.raises(SpecError, match="not a regular file"):
        load_spec(tmp_path)


def test_dump_round_trips_the_paper_spec(tmp_path):
    spec = load_spec("paper")
    path = _write(tmp_path, dumps_spec(spec, comment="round trip"), "rt.toml")
    again = load_spec(path)
    assert again.inputs == spec.inputs and again.outputs == spec.outputs
    assert again.rules == spec.rules and again.name == spec.name


def test_spec_from_mapping_rejects_missing_sections():
    with pytest.raises(SpecError, match=r"^m: fis: missing$"):
        spec_from_mapping({"inputs": [], "outputs": [], "rules": {}}, label="m")


def test_the_example_in_docs_loads(tmp_path):
    from pathlib import Path

    doc = (Path(__file__).resolve().parent.parent / "docs" / "spec-format.md").read_text()
    example = doc.split("```toml\n", 1)[1].split("```", 1)[0]
    spec = load_spec(_write(tmp_path, example))
    assert spec.name == "tiny" and len(spec.rules) == 3
    assert spec.outputs[0].sets[2].shape == "singleton"


def test_builtin_names_are_the_fuzzy_specs_only():
    from octofuzz.golden.spec_source import builtin_names

    names = builtin_names("fuzzy")
    assert {"paper", "paper-rate"} <= set(names)
    assert not any(n.startswith(("hopfield", "harvester")) for n in names)
    for name in names:
        load_spec(name)  # every listed name loads as a fuzzy spec
