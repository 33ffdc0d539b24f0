# SPDX-License-Identifier: MIT
"""golden/names.py: the identifier cleaner and the naming policy of generated artefacts."""

from __future__ import annotations

import subprocess
import textwrap
from types import SimpleNamespace

import pytest

from octofuzz.golden.errors import SpecError
from octofuzz.golden.names import (
    FIXED_NAMES,
    RESERVED_WORDS,
    SV_KEYWORDS,
    check_variable_names,
    clean_identifier,
    generated_names,
)
from octofuzz.golden.spec_loader import spec_from_mapping

# C11 6.4.1 keywords, transcribed from the standard (not from golden/names.py).
C11_KEYWORDS = """auto break case char const continue default do double else enum extern
float for goto if inline int long register restrict return short signed sizeof static struct
switch typedef union unsigned void volatile while _Alignas _Alignof _Atomic _Bool _Complex
_Generic _Imaginary _Noreturn _Static_assert _Thread_local""".split()


@pytest.mark.parametrize(
    ("text", "kwargs", "expected"),
    [
        ("paper-q", {}, "paper_q"),
        ("very good", {}, "very_good"),
        ("8bit", {}, "_8bit"),
        ("8bit", {"digit_first": True}, "8bit"),
        ("", {}, "_"),
        ("déjà vu", {}, "d_j__vu"),  # ASCII only: C and SV identifiers are ASCII
        ("x²", {}, "x_"),
        ("paper-q8.v2", {"keep": "-"}, "paper-q8_v2"),
    ],
)
def test_clean_identifier(text, kwargs, expected):
    assert clean_identifier(text, **kwargs) == expected


def test_every_listed_systemverilog_keyword_is_refused_by_pyslang_as_a_port_name():
    from pyslang import syntax

    def errors(name: str) -> int:
        tree = syntax.SyntaxTree.fromText(f"module m(input logic {name}); endmodule")
        return len(tree.diagnostics)

    assert errors("dtheta") == 0
    accepted = [kw for kw in sorted(SV_KEYWORDS) if errors(kw) == 0]
    assert accepted == []
    assert all(RESERVED_WORDS[kw].startswith("SystemVerilog") for kw in SV_KEYWORDS)


def test_c11_keywords_are_reserved_and_refused_by_the_c_compiler(tmp_path):
    assert [kw for kw in C11_KEYWORDS if "C" not in RESERVED_WORDS.get(kw, "")] == []
    source = tmp_path / "kw.c"
    source.write_text("".join(f"int {kw} = 0;\n" for kw in ["dtheta", *C11_KEYWORDS]))
    run = subprocess.run(
        ["cc", "-std=c11", "-fsyntax-only", str(source)], capture_output=True, text=True
    )
    bad_lines = {int(line.split(":")[1]) for line in run.stderr.splitlines() if ": error:" in line}
    assert 1 not in bad_lines  # the ordinary name compiles
    assert bad_lines >= set(range(2, len(C11_KEYWORDS) + 2))


def test_python_keywords_are_reserved():
    assert RESERVED_WORDS["lambda"] == "Python"
    assert RESERVED_WORDS["if"] == "SystemVerilog, C, Python"


def _names(*items):
    return [(f"{kind}s[{i}].name", name, kind) for i, (kind, name) in enumerate(items)]


@pytest.mark.parametrize(
    ("variables", "field", "both"),
    [
        ([("input", "a"), ("input", "a_saturated")], "inputs[1].name", ("a_saturated", "'a'")),
        ([("input", "a_saturated"), ("input", "a")], "inputs[1].name", ("'a'", "a_saturated")),
        ([("output", "y"), ("output", "y_raw")], "outputs[1].name", ("y_raw", "'y'")),
        ([("input", "x"), ("input", "X")], "inputs[1].name", ("'X'", "'x'")),
        ([("input", "x"), ("output", "X_RAW")], "outputs[1].name", ("X_RAW", "x_raw")),
        ([("input", "a"), ("output", "a_in_raw")], "outputs[1].name", ("a_in_raw", "'a'")),
        ([("input", "no_rule_fired")], "inputs[0].name", ("no_rule_fired",)),
        ([("output", "No_Rule_Fired")], "outputs[0].name", ("No_Rule_Fired", "no_rule_fired")),
        ([("input", "ready")], "inputs[0].name", ("ready", "s_ready")),
        ([("output", "valid")], "outputs[0].name", ("valid", "m_valid")),
        ([("input", "clk")], "inputs[0].name", ("clk",)),
        ([("input", "rst")], "inputs[0].name", ("rst",)),
        ([("input", "index")], "inputs[0].name", ("index", "vectors.csv")),
        ([("input", "t_s")], "inputs[0].name", ("t_s",)),
        ([("input", "module")], "inputs[0].name", ("module", "SystemVerilog")),
        ([("output", "static")], "outputs[0].name", ("static", "C")),
        ([("output", "lambda")], "outputs[0].name", ("lambda", "Python")),
        ([("input", "valid_saturated")], None, ()),  # generated from 'valid_saturated' only
    ],
)
def test_check_variable_names(variables, field, both):
    names = _names(*variables)
    if field is None:
        check_variable_names("s.toml", names)
        return
    with pytest.raises(SpecError) as err:
        check_variable_names("s.toml", names)
    message = str(err.value)
    assert message.startswith(f"s.toml: {field}: ")
    for part in both:
        assert part in message


def _spec_doc(in_names, out_names):
    sets = {"N": ["triangle", -1, -1, 0], "P": ["triangle", 0, 1, 1]}
    variables = lambda names: [{"name": n, "range": [-1, 1], "sets": sets} for n in names]  # noqa: E731
    return {
        "fis": {"name": "t"},
        "inputs": variables(in_names),
        "outputs": variables(out_names),
        "rules": {"columns": [*in_names, *out_names], "rows": [["N"] * len(in_names + out_names)]},
    }


def test_the_loader_enforces_the_policy():
    spec_from_mapping(_spec_doc(["a", "b"], ["y"]), label="ok.toml")
    with pytest.raises(SpecError, match=r"c\.toml: inputs\[1\]\.name: 'A' clashes with "):
        spec_from_mapping(_spec_doc(["a", "A"], ["y"]), label="c.toml")


def test_the_policy_covers_every_name_the_generators_make():
    """Every CSV column, payload field, SV port, register flag and log column generated for
    the paper spec is a variable's name or one the policy knows it generates."""
    import numpy as np

    from octofuzz.flight.controllers import FuzzyFixedController
    from octofuzz.golden.fixed import build_constants, evaluate_fixed, load_fixed_config
    from octofuzz.golden.reference import evaluate_reference
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.golden.vectors import VectorParams, generate
    from octofuzz.golden.vectors.writers import render_csv
    from octofuzz.hw.payload import fuzzy_payload_layouts
    from octofuzz.hw.regmap import fuzzy_register_map

    spec = load_spec("paper")
    config = load_fixed_config("paper-q", spec)
    constants = build_constants(spec, config)
    known = {n.lower() for n in FIXED_NAMES}
    for kind, names in (("input", spec.input_names), ("output", spec.output_names)):
        for name in names:
            known.add(name.lower())
            known |= {g.lower() for g in generated_names(name, kind)}
    x = np.zeros((1, 2))
    made = set(evaluate_reference(spec, x)) | set(evaluate_fixed(spec, config, x))
    vs = generate(VectorParams("fuzzy", "paper", "paper-q", "random", 4, 1))
    made |= set(render_csv(vs).decode().splitlines()[0].split(","))
    made |= {f.name for f in vs.input_layout.fields + vs.expected_layout.fields}
    made |= {name for layout in fuzzy_payload_layouts(constants) for name, _ in layout}
    rmap = fuzzy_register_map(
        constants, core="octofuzz_paper_q", spec_sha256="0", config_sha256="0", latency=1, ii=1
    )
    made |= {f.name for f in rmap.by_name("FLAGS").fields}
    made |= set(FuzzyFixedController.raw_columns(SimpleNamespace(spec=spec)))
    assert {m for m in made if m.lower() not in known} == set()
    assert len(made) >= 30  # the generators were really read (30 names for the paper spec)


def test_fis_names_are_cleaned_then_checked(tmp_path):
    from octofuzz.golden.spec_loader import load_spec

    fis = textwrap.dedent(
        """\
        [System]
        Name='t'
        NumInputs=1
        NumOutputs=1
        [Input1]
        Name='très bon'
        Range=[0 1]
        NumMFs=1
        MF1='lo':'trimf',[0 0 1]
        [Output1]
        Name='ready'
        Range=[0 1]
        NumMFs=1
        MF1='lo':'trimf',[0 0 1]
        [Rules]
        1, 1 (1) : 1
        """
    )
    path = tmp_path / "t.fis"
    path.write_text(fis)
    with pytest.raises(SpecError, match=r"t\.fis: line 11: 'ready' clashes"):
        load_spec(path)
    path.write_text(fis.replace("'ready'", "'speed'"))
    spec = load_spec(path)
    assert spec.input_names == ("tres_bon",) and spec.inputs[0].label == "très bon"
