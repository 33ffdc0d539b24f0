# SPDX-License-Identifier: MIT
"""Bad-input table of the reading commands: spec check/convert, eval, quant, plot, vectors
(write, verify, ps, selftest). Every case must exit 2 with one line naming the field, and
leave every file already there byte-identical (tests/bad_input.py).

Files are written per case into ``tmp_path`` from tests/readers_fixtures.py: ``s.toml``
(spec), ``s.fis``, ``q.toml`` (config), ``in.csv``, ``old.csv`` (an earlier output), and for
the vectors cases a copy of a small fuzzy set in ``vs/`` (and of the committed Hopfield set
in ``hop/``). ``{d}`` in an argument is ``tmp_path``.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from bad_input import assert_refused
from readers_fixtures import CONFIG, CSV, FIS, SPEC, rename_input_b, rename_output_y

REPO = Path(__file__).resolve().parent.parent
UNREADABLE = "/proc/self/mem"  # a regular file whose read fails (EIO), even for root


def spec_edit(old: str, new: str) -> str:
    assert old in SPEC, old
    return SPEC.replace(old, new, 1)


def fis_edit(old: str, new: str) -> str:
    assert old in FIS, old
    return FIS.replace(old, new, 1)


def fis_line(text: str) -> str:
    """``line N`` of the first line of :data:`FIS` containing ``text``."""
    return f"line {next(n for n, line in enumerate(FIS.splitlines(), 1) if text in line)}"


def config_edit(old: str, new: str) -> str:
    assert old in CONFIG, old
    return CONFIG.replace(old, new, 1)


# (id, s.toml text, field the error must name)
BAD_SPECS = [
    (
        "gaussian-sigma-1e300",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", 0, 1e300]'),
        "inputs[1].sets.N[2]",
    ),
    (
        "gaussian-sigma-1e-300",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", 0, 1e-300]'),
        "inputs[1].sets.N",
    ),
    (
        "gaussian-sigma-0",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", 0, 0]'),
        "inputs[1].sets.N",
    ),
    (
        "gaussian-sigma-negative",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", 0, -1]'),
        "inputs[1].sets.N",
    ),
    (
        "gaussian-mean-nan",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", nan, 0.5]'),
        "inputs[1].sets.N[1]",
    ),
    (
        "gaussian-mean-inf",
        spec_edit('["gaussian", -1, 0.5]', '["gaussian", inf, 0.5]'),
        "inputs[1].sets.N[1]",
    ),
    (
        "gbell-slope-1e6",
        spec_edit('["gbell", 0.5, 2, 1]', '["gbell", 0.5, 1e6, 1]'),
        "inputs[1].sets.P",
    ),
    (
        "gbell-width-1e-20",
        spec_edit('["gbell", 0.5, 2, 1]', '["gbell", 1e-20, 2, 1]'),
        "inputs[1].sets.P",
    ),
    ("gbell-width-0", spec_edit('["gbell", 0.5, 2, 1]', '["gbell", 0, 2, 1]'), "inputs[1].sets.P"),
    (
        "param-integer-beyond-float",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", -1, -1, ' + "9" * 400 + "]"),
        "inputs[0].sets.N[3]",
    ),
    (
        "param-1e13",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", -1e13, -1, 0]'),
        "inputs[0].sets.N[1]",
    ),
    (
        "param-string",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", "-1", -1, 0]'),
        "inputs[0].sets.N[1]",
    ),
    (
        "param-boolean",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", true, -1, 0]'),
        "inputs[0].sets.N[1]",
    ),
    (
        "param-array",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", [-1], -1, 0]'),
        "inputs[0].sets.N[1]",
    ),
    (
        "triangle-unordered",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", 0, -1, -1]'),
        "inputs[0].sets.N",
    ),
    (
        "triangle-zero-width",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", 0, 0, 0]'),
        "inputs[0].sets.N",
    ),
    (
        "trapezoid-unordered",
        spec_edit('["trapezoid", -1, -1, -0.5, 0]', '["trapezoid", -1, 0, -0.5, 0]'),
        "outputs[0].sets.N",
    ),
    (
        "shape-unknown",
        spec_edit('["triangle", -1, -1, 0]', '["wobble", -1, -1, 0]'),
        "inputs[0].sets.N[0]",
    ),
    (
        "shape-param-count",
        spec_edit('["triangle", -1, -1, 0]', '["triangle", -1, 0]'),
        "inputs[0].sets.N",
    ),
    ("set-not-array", spec_edit('["triangle", -1, -1, 0]', "3"), "inputs[0].sets.N"),
    ("set-empty-array", spec_edit('["triangle", -1, -1, 0]', "[]"), "inputs[0].sets.N"),
    (
        "singleton-outside-range",
        spec_edit('P = ["triangle", 0, 1, 1]\n\n[rules]', 'P = ["singleton", 2]\n\n[rules]'),
        "outputs[0].sets.P",
    ),
    ("range-1e300", spec_edit("range = [-1, 1]", "range = [-1e300, 1e300]"), "inputs[0].range[0]"),
    ("range-nan", spec_edit("range = [-1, 1]", "range = [nan, 1]"), "inputs[0].range[0]"),
    ("range-inf", spec_edit("range = [-1, 1]", "range = [-1, inf]"), "inputs[0].range[1]"),
    ("range-reversed", spec_edit("range = [-1, 1]", "range = [1, -1]"), "inputs[0].range"),
    ("range-empty", spec_edit("range = [-1, 1]", "range = [1, 1]"), "inputs[0].range"),
    (
        "range-too-narrow",
        spec_edit("range = [-1, 1]", "range = [1e6, 1.0000000000001e6]"),
        "inputs[0].range",
    ),
    ("range-one-number", spec_edit("range = [-1, 1]", "range = [1]"), "inputs[0].range"),
    ("range-string", spec_edit("range = [-1, 1]", 'range = "-1..1"'), "inputs[0].range"),
    ("name-a-saturated", rename_input_b("a_saturated"), "inputs[1].name"),
    ("name-no-rule-fired", rename_input_b("no_rule_fired"), "inputs[1].name"),
    ("name-ready", rename_input_b("ready"), "inputs[1].name"),
    ("name-valid", rename_output_y("valid"), "outputs[0].name"),
    ("name-clk", rename_input_b("clk"), "inputs[1].name"),
    ("name-rst", rename_input_b("rst"), "inputs[1].name"),
    ("name-index", rename_input_b("index"), "inputs[1].name"),
    ("name-t-s", rename_output_y("t_s"), "outputs[0].name"),
    ("name-case-only", rename_input_b("A"), "inputs[1].name"),
    ("name-output-a-raw", rename_output_y("a_raw"), "outputs[0].name"),
    ("name-output-a-in-raw", rename_output_y("A_IN_RAW"), "outputs[0].name"),
    ("name-output-b-saturated", rename_output_y("b_saturated"), "outputs[0].name"),
    ("name-sv-module", rename_input_b("module"), "inputs[1].name"),
    ("name-sv-wire", rename_output_y("wire"), "outputs[0].name"),
    ("name-sv-logic", rename_input_b("logic"), "inputs[1].name"),
    ("name-c-static", rename_input_b("static"), "inputs[1].name"),
    ("name-c-double", rename_output_y("double"), "outputs[0].name"),
    ("name-python-lambda", rename_input_b("lambda"), "inputs[1].name"),
    ("name-python-None", rename_output_y("None"), "outputs[0].name"),
    ("name-duplicate", rename_output_y("a"), "outputs[0].name"),
    ("name-with-space", rename_input_b("b c"), "inputs[1].name"),
    ("name-digit-first", rename_input_b("1b"), "inputs[1].name"),
    ("name-non-ascii", rename_input_b("bé"), "inputs[1].name"),
    ("name-empty", rename_input_b(""), "inputs[1].name"),
    ("name-number", spec_edit('name = "a"', "name = 7"), "inputs[0].name"),
    ("unit-number", spec_edit('unit = "deg"', "unit = 3"), "inputs[0].unit"),
    ("unknown-top-key", SPEC + "\n[extra]\nx = 1\n", "extra"),
    ("unknown-fis-key", spec_edit("resolution = 101", 'resolution = 101\nxor = "max"'), "fis.xor"),
    ("fis-or-unknown", spec_edit("resolution = 101", 'resolution = 101\nor = "min"'), "fis.or"),
    ("unknown-input-key", spec_edit('unit = "deg"', 'unit = "deg"\nscale = 2'), "inputs[0].scale"),
    ("fis-name-missing", spec_edit('name = "small"\n', ""), "fis.name"),
    ("fis-and-unknown", spec_edit("resolution = 101", 'resolution = 101\nand = "max"'), "fis.and"),
    ("resolution-0", spec_edit("resolution = 101", "resolution = 0"), "fis.resolution"),
    ("resolution-huge", spec_edit("resolution = 101", "resolution = 10000000"), "fis.resolution"),
    ("resolution-float", spec_edit("resolution = 101", "resolution = 101.5"), "fis.resolution"),
    ("resolution-boolean", spec_edit("resolution = 101", "resolution = true"), "fis.resolution"),
    (
        "sets-not-table",
        spec_edit(
            '[inputs.sets]\nN = ["triangle", -1, -1, 0]\nP = ["triangle", 0, 1, 1]\n', "sets = 1\n"
        ),
        "inputs[0].sets",
    ),
    ("rules-missing", SPEC.split("[rules]")[0], "rules"),
    ("rules-unknown-set", spec_edit('["P", "-", "P"]', '["Q", "-", "P"]'), "rules.rows[2][0]"),
    ("rules-duplicate", spec_edit('["P", "-", "P"]', '["N", "N", "P"]'), "rules.rows[2]"),
    ("rules-no-antecedent", spec_edit('["P", "-", "P"]', '["-", "-", "P"]'), "rules.rows[2]"),
    ("rules-short-row", spec_edit('["P", "-", "P"]', '["P", "P"]'), "rules.rows[2]"),
    ("rules-cell-number", spec_edit('["P", "-", "P"]', '["P", 1, "P"]'), "rules.rows[2][1]"),
    (
        "rules-unknown-column",
        spec_edit('columns = ["a", "b", "y"]', 'columns = ["a", "c", "y"]'),
        "rules.columns[1]",
    ),
    ("toml-syntax", SPEC.replace("[rules]", "[rules"), "toml"),
    ("not-utf8", SPEC.encode().replace(b'"deg"', b'"\xff\xfe"'), "file"),
    ("empty-file", "", "fis"),
]


def _pick(rows, *names):
    """The rows of a table with these ids (the same bad file tried on another command)."""
    assert set(names) <= {r[0] for r in rows}, set(names) - {r[0] for r in rows}
    return [r for r in rows if r[0] in names]


def _case_table(rows, command):
    return [pytest.param(text, field, id=f"{command}-{name}") for name, text, field in rows]


# ----------------------------------------------------------------------------- spec check


@pytest.mark.parametrize(("text", "field"), _case_table(BAD_SPECS, "spec-check"))
def test_spec_check_refuses(tmp_path, capsys, text, field):
    spec = tmp_path / "s.toml"
    spec.write_bytes(text.encode() if isinstance(text, str) else text)
    assert_refused(["spec", "check", spec], field=field, capsys=capsys, keep=[tmp_path])


BAD_FIS = [
    ("numrules-disagrees", fis_edit("NumRules=3", "NumRules=4"), fis_line("NumRules=3")),
    (
        "rule-fractional-index",
        fis_edit("1 2, 2 (1) : 1", "1 1.5, 2 (1) : 1"),
        fis_line("1 2, 2 (1) : 1"),
    ),
    ("rule-unterminated-quote-name", fis_edit("Name='a'", "Name='a"), fis_line("Name='a'")),
    (
        "unterminated-quote-type",
        fis_edit("Type='mamdani'", "Type='mamdani"),
        fis_line("Type='mamdani'"),
    ),
    (
        "stray-quote-system-name",
        fis_edit("Name='small'", "Name='sm'all'"),
        fis_line("Name='small'"),
    ),
    (
        "nummfs-disagrees",
        fis_edit("NumMFs=2\nMF1='N':'trimf'", "NumMFs=3\nMF1='N':'trimf'"),
        fis_line("NumMFs=2"),
    ),
    ("numinputs-disagrees", fis_edit("NumInputs=2", "NumInputs=3"), fis_line("NumInputs=2")),
    ("range-nan", fis_edit("Range=[-1 1]", "Range=[nan 1]"), fis_line("Range=[-1 1]")),
    ("range-inf", fis_edit("Range=[-1 1]", "Range=[-1 inf]"), fis_line("Range=[-1 1]")),
    ("range-huge", fis_edit("Range=[-1 1]", "Range=[-1e300 1e300]"), fis_line("Range=[-1 1]")),
    (
        "range-narrow",
        fis_edit("Range=[-1 1]", "Range=[1e9 1.0000000000001e9]"),
        fis_line("Range=[-1 1]"),
    ),
    ("mf-param-huge", fis_edit("[-1 -1 0]", "[-1 -1 1e300]"), fis_line("[-1 -1 0]")),
    ("mf-gauss-sigma-tiny", fis_edit("[0.5 -1]", "[1e-300 -1]"), fis_line("[0.5 -1]")),
    (
        "mf-type-unknown",
        fis_edit("'trimf',[-1 -1 0]", "'mymf',[-1 -1 0]"),
        fis_line("'trimf',[-1 -1 0]"),
    ),
    ("mf-params-text", fis_edit("[-1 -1 0]", "[-1 x 0]"), fis_line("[-1 -1 0]")),
    ("rule-weight", fis_edit("1 1, 1 (1) : 1", "1 1, 1 (1.5) : 1"), fis_line("1 1, 1 (1) : 1")),
    ("rule-not-output", fis_edit("1 1, 1 (1) : 1", "1 1, -1 (1) : 1"), fis_line("1 1, 1 (1) : 1")),
    (
        "rule-connective-3",
        fis_edit("1 1, 1 (1) : 1", "1 1, 1 (1) : 3"),
        fis_line("1 1, 1 (1) : 1"),
    ),
    (
        "rule-index-out-of-range",
        fis_edit("1 1, 1 (1) : 1", "3 1, 1 (1) : 1"),
        fis_line("1 1, 1 (1) : 1"),
    ),
    (
        "rule-index-huge",
        fis_edit("1 1, 1 (1) : 1", "1" * 400 + " 1, 1 (1) : 1"),
        fis_line("1 1, 1 (1) : 1"),
    ),
    ("rule-garbage", fis_edit("1 1, 1 (1) : 1", "one one"), fis_line("1 1, 1 (1) : 1")),
    ("type-unknown", fis_edit("Type='mamdani'", "Type='type2'"), fis_line("Type='mamdani'")),
    ("and-unknown", fis_edit("AndMethod='min'", "AndMethod='max'"), fis_line("AndMethod='min'")),
    ("section-twice", FIS + "[Rules]\n", f"line {len(FIS.splitlines()) + 1}"),
    ("no-system", FIS.replace("[System]", "[Sys]"), "line 1"),
    ("output-name-ready", fis_edit("Name='y'", "Name='ready'"), fis_line("Name='y'")),
    ("input-names-case", fis_edit("Name='b'", "Name='A'"), fis_line("Name='b'")),
]


@pytest.mark.parametrize(("text", "field"), _case_table(BAD_FIS, "spec-check-fis"))
def test_spec_check_refuses_fis(tmp_path, capsys, text, field):
    spec = tmp_path / "s.fis"
    spec.write_text(text)
    assert_refused(["spec", "check", spec], field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(
    ("arg", "field"),
    [
        pytest.param("{d}/missing.toml", "missing.toml", id="spec-check-missing-file"),
        pytest.param("{d}", "spec", id="spec-check-a-directory"),
        pytest.param(UNREADABLE, UNREADABLE, id="spec-check-unreadable"),
        pytest.param("no-such-builtin", "no-such-builtin", id="spec-check-unknown-builtin"),
    ],
)
def test_spec_check_refuses_path(tmp_path, capsys, arg, field):
    assert_refused(["spec", "check", arg.format(d=tmp_path)], field=field, capsys=capsys)


# ---------------------------------------------------------------------------- spec convert

CONVERT_SPECS = _pick(
    BAD_SPECS,
    "gaussian-sigma-1e300",
    "range-nan",
    "name-a-saturated",
    "name-case-only",
    "name-sv-module",
    "unknown-top-key",
    "not-utf8",
    "toml-syntax",
)


@pytest.mark.parametrize(("text", "field"), _case_table(CONVERT_SPECS, "spec-convert"))
def test_spec_convert_refuses_spec(tmp_path, capsys, text, field):
    spec = tmp_path / "s.toml"
    spec.write_bytes(text.encode() if isinstance(text, str) else text)
    (tmp_path / "out.fis").write_text("earlier output\n")
    argv = ["spec", "convert", spec, "--out", tmp_path / "out.fis"]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(
    ("spec_text", "out", "field"),
    [
        pytest.param(SPEC, "{d}/out.txt", "--out", id="spec-convert-unknown-suffix"),
        pytest.param(SPEC, "{d}", "--out", id="spec-convert-out-is-a-directory"),
        pytest.param(SPEC, "{d}/s.toml/x.fis", "--out", id="spec-convert-out-under-a-file"),
        pytest.param(
            spec_edit('P = ["triangle", 0, 1, 1]\n\n[rules]', 'P = ["singleton", 1]\n\n[rules]'),
            "{d}/out.fis",
            "singleton",
            id="spec-convert-singleton-to-fis",
        ),
        pytest.param(
            FIS.replace("NumRules=3", "NumRules=2"),
            "{d}/out.toml",
            "line 7",
            id="spec-convert-bad-fis",
        ),
    ],
)
def test_spec_convert_refuses(tmp_path, capsys, spec_text, out, field):
    name = "s.fis" if spec_text.startswith("[System]") else "s.toml"
    (tmp_path / name).write_text(spec_text)
    (tmp_path / "out.fis").write_text("earlier output\n")
    argv = ["spec", "convert", tmp_path / name, "--out", out.format(d=tmp_path)]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


# ------------------------------------------------------------------------------------ eval

EVAL_SPECS = _pick(
    BAD_SPECS,
    "gaussian-sigma-1e300",
    "gaussian-sigma-1e-300",
    "gbell-slope-1e6",
    "range-1e300",
    "range-too-narrow",
    "name-a-saturated",
    "name-output-a-raw",
    "name-case-only",
    "name-ready",
    "name-sv-logic",
    "rules-duplicate",
)


def _write_inputs(d: Path, spec: str = SPEC, config: str = CONFIG, csv: str | bytes = CSV):
    (d / "s.toml").write_text(spec)
    (d / "q.toml").write_text(config)
    (d / "in.csv").write_bytes(csv.encode() if isinstance(csv, str) else csv)
    (d / "old.csv").write_text("y\n0.5\n")  # an earlier output, must survive


@pytest.mark.parametrize(("text", "field"), _case_table(EVAL_SPECS, "eval-spec"))
def test_eval_refuses_spec(tmp_path, capsys, text, field):
    _write_inputs(tmp_path, spec=text)
    argv = ["eval", "--spec", tmp_path / "s.toml", "--input", tmp_path / "in.csv"]
    assert_refused(
        [*argv, "--output", tmp_path / "old.csv"], field=field, capsys=capsys, keep=[tmp_path]
    )


BAD_CSV = [
    ("missing-column", "a,c\n0,0\n", "column b"),
    ("nan-cell", "a,b\n0,nan\n", "column b"),
    ("inf-cell", "a,b\n0,inf\n", "column b"),
    ("minus-inf-cell", "a,b\n-inf,0\n", "column a"),
    ("overflow-cell", "a,b\n0,1e999\n", "column b"),
    ("text-cell", "a,b\n0,zero\n", "column b"),
    ("empty-cell", "a,b\n0,\n", "column b"),
    ("ragged-row", "a,b\n0,1,2\n", "row 1"),
    ("short-row", "a,b\n0.5,0\n1\n", "row 2"),
    ("duplicate-header", "a,b,a\n0,0,0\n", "column a"),
    ("empty-header", "\n0,0\n", "line 1"),
    ("empty-file", "", "line 1"),
    ("cell-over-field-limit", "a,b\n0," + "1" * 200_000 + "\n", "line 2"),
    ("header-over-field-limit", "a,b" + "x" * 200_000 + "\n0,0\n", "line 1"),
    ("nul-byte", "a,b\n0,\x001\n", "line 2"),
    ("quoted-newline", 'a,b\n0,"1\n2"\n', "line 3"),
    ("not-utf8", b"a,b\n0,\xff\n", "in.csv"),
]


@pytest.mark.parametrize(("csv", "field"), _case_table(BAD_CSV, "eval-csv"))
def test_eval_refuses_csv(tmp_path, capsys, csv, field):
    _write_inputs(tmp_path, csv=csv)
    argv = ["eval", "--spec", tmp_path / "s.toml", "--input", tmp_path / "in.csv"]
    assert_refused(
        [*argv, "--output", tmp_path / "old.csv"], field=field, capsys=capsys, keep=[tmp_path]
    )


BAD_CONFIGS = [
    (
        "unknown-key",
        config_edit('architecture = "wavg"', 'architecture = "wavg"\nlanes = 2'),
        "fixed.lanes",
    ),
    ("architecture", config_edit('"wavg"', '"systolic"'), "fixed.architecture"),
    ("format-garbage", config_edit('input = "sQ1.6"', 'input = "Q1.6x"'), "formats.input"),
    ("format-number", config_edit('input = "sQ1.6"', "input = 7"), "formats.input"),
    ("format-too-narrow", config_edit('input = "sQ1.6"', 'input = "sQ0.6"'), "formats.input"),
    ("format-too-wide", config_edit('input = "sQ1.6"', 'input = "sQ40.40"'), "formats.input"),
    (
        "accumulator-huge",
        config_edit("numerator_bits = 32", "numerator_bits = 10000000000000000000000"),
        "accumulators.numerator_bits",
    ),
    (
        "accumulator-float",
        config_edit("numerator_bits = 32", "numerator_bits = 32.5"),
        "accumulators.numerator_bits",
    ),
    (
        "accumulator-nan",
        config_edit("numerator_bits = 32", "numerator_bits = nan"),
        "accumulators.numerator_bits",
    ),
    (
        "no-such-output",
        config_edit('output = "sQ1.8"', 'outputs = { z = "sQ1.8" }'),
        "formats.outputs.z",
    ),
    ("toml-syntax", CONFIG.replace("[formats]", "[formats"), "q.toml"),
    ("not-utf8", CONFIG.replace("small-q", "\udcff"), "q.toml"),
]


@pytest.mark.parametrize(("config", "field"), _case_table(BAD_CONFIGS, "eval-fixed"))
def test_eval_refuses_config(tmp_path, capsys, config, field):
    _write_inputs(tmp_path)
    (tmp_path / "q.toml").write_bytes(config.encode("utf-8", "surrogateescape"))
    argv = ["eval", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml"]
    argv += ["--input", tmp_path / "in.csv", "--output", tmp_path / "old.csv"]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(
    ("args", "field"),
    [
        pytest.param(
            ["--fixed", UNREADABLE, "--at", "a=0", "--at", "b=0"],
            UNREADABLE,
            id="eval-fixed-unreadable",
        ),
        pytest.param(
            ["--fixed", "{d}", "--at", "a=0", "--at", "b=0"],
            "not a regular file",
            id="eval-fixed-a-directory",
        ),
        pytest.param(
            ["--fixed", "{d}/none.toml", "--at", "a=0", "--at", "b=0"],
            "none.toml",
            id="eval-fixed-missing",
        ),
        pytest.param(
            ["--fixed", "paper-q.toml", "--at", "a=0", "--at", "b=0"],
            "paper-q.toml",
            id="eval-fixed-builtin-with-suffix",
        ),
        pytest.param(["--at", "a=nan", "--at", "b=0"], "--at", id="eval-at-nan"),
        pytest.param(["--at", "a=inf", "--at", "b=0"], "--at", id="eval-at-inf"),
        pytest.param(["--at", "a=-1e999", "--at", "b=0"], "--at", id="eval-at-overflow"),
        pytest.param(["--at", "a=x", "--at", "b=0"], "--at", id="eval-at-text"),
        pytest.param(["--at", "a", "--at", "b=0"], "--at", id="eval-at-no-equals"),
        pytest.param(["--at", "=1", "--at", "b=0"], "--at", id="eval-at-no-name"),
        pytest.param(["--at", "a=0"], "--at", id="eval-at-missing-input"),
        pytest.param(
            ["--at", "a=0", "--at", "b=0", "--at", "c=0"], "--at c", id="eval-at-unknown-input"
        ),
        pytest.param(["--at", "a=0", "--at", "a=1", "--at", "b=0"], "--at a", id="eval-at-twice"),
        pytest.param(["--input", "{d}/in.csv", "--at", "a=0"], "--at", id="eval-input-and-at"),
        pytest.param([], "--input", id="eval-no-input"),
        pytest.param(["--input", "{d}/none.csv"], "--input", id="eval-input-missing"),
        pytest.param(["--input", "{d}"], "--input", id="eval-input-a-directory"),
        pytest.param(["--input", UNREADABLE], UNREADABLE, id="eval-input-unreadable"),
        pytest.param(
            ["--input", "{d}/in.csv", "--output", "{d}"], "--output", id="eval-output-a-directory"
        ),
        pytest.param(
            ["--input", "{d}/in.csv", "--output", "{d}/in.csv/x.csv"],
            "--output",
            id="eval-output-under-a-file",
        ),
        pytest.param(
            ["--input", "{d}/in.csv", "--method", "quick"], "--method", id="eval-method-unknown"
        ),
        pytest.param(
            ["--fixed", "{d}/q.toml", "--input", "{d}/in.csv", "--method", "dense"],
            "--method",
            id="eval-method-with-fixed",
        ),
    ],
)
def test_eval_refuses_option(tmp_path, capsys, args, field):
    _write_inputs(tmp_path)
    argv = ["eval", "--spec", tmp_path / "s.toml", *[a.format(d=tmp_path) for a in args]]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


def test_eval_method_fast_covers_prod_implication(tmp_path, capsys):
    """The fast path covers every spec (issue 17): ``--method fast`` on prod implication with
    max aggregation, which it once refused, now evaluates, equal to ``--method dense``."""
    from octofuzz.cli import main
    from octofuzz.golden.csv_io import read_columns

    _write_inputs(
        tmp_path, spec=spec_edit("resolution = 101", 'resolution = 101\nimplication = "prod"')
    )
    outs = {}
    for method in ("fast", "dense"):
        out = tmp_path / f"{method}.csv"
        argv = ["eval", "--spec", str(tmp_path / "s.toml"), "--input", str(tmp_path / "in.csv")]
        assert main([*argv, "--method", method, "--output", str(out)]) == 0
        outs[method] = read_columns(out, ["y"])
    np.testing.assert_allclose(outs["fast"], outs["dense"], rtol=0, atol=1e-9)


# ----------------------------------------------------------------------------------- quant


@pytest.mark.parametrize(
    ("args", "field"),
    [
        pytest.param(["--bound", "nan"], "--bound", id="quant-bound-nan"),
        pytest.param(["--bound", "inf"], "--bound", id="quant-bound-inf"),
        pytest.param(["--bound", "-1"], "--bound", id="quant-bound-negative"),
        pytest.param(["--bound", "101"], "--bound", id="quant-bound-over-100"),
        pytest.param(["--bound", "x"], "--bound", id="quant-bound-text"),
        pytest.param(["--grid", "1"], "--grid", id="quant-grid-1"),
        pytest.param(["--grid", "-5"], "--grid", id="quant-grid-negative"),
        pytest.param(["--grid", "2.5"], "--grid", id="quant-grid-fraction"),
        pytest.param(["--grid", "100000"], "--grid", id="quant-grid-too-much-memory"),
        pytest.param(["--grid", "1e3"], "--grid", id="quant-grid-exponent"),
        pytest.param(["--at", "a=nan", "--at", "b=0"], "--at", id="quant-at-nan"),
        pytest.param(["--at", "a=inf", "--at", "b=0"], "--at", id="quant-at-inf"),
        pytest.param(["--at", "a=0"], "--at", id="quant-at-missing-input"),
        pytest.param(
            ["--at", "a=0", "--at", "b=0", "--at", "z=1"], "--at z", id="quant-at-unknown"
        ),
        pytest.param(["--at", "a=0", "--at", "a=0", "--at", "b=0"], "--at a", id="quant-at-twice"),
        pytest.param(["--at", "a:0"], "--at", id="quant-at-no-equals"),
    ],
)
def test_quant_refuses_option(tmp_path, capsys, args, field):
    _write_inputs(tmp_path)
    argv = ["quant", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml", *args]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


QUANT_SPECS = _pick(
    BAD_SPECS,
    "gaussian-sigma-1e300",
    "range-nan",
    "name-output-a-raw",
    "name-c-static",
    "rules-missing",
)


@pytest.mark.parametrize(("text", "field"), _case_table(QUANT_SPECS, "quant-spec"))
def test_quant_refuses_spec(tmp_path, capsys, text, field):
    _write_inputs(tmp_path, spec=text)
    argv = ["quant", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml"]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(("config", "field"), _case_table(BAD_CONFIGS[:6], "quant-fixed"))
def test_quant_refuses_config(tmp_path, capsys, config, field):
    _write_inputs(tmp_path, config=config)
    argv = ["quant", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml"]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


def test_quant_fixed_unreadable(tmp_path, capsys):
    _write_inputs(tmp_path)
    argv = ["quant", "--spec", tmp_path / "s.toml", "--fixed", UNREADABLE]
    assert_refused(argv, field=UNREADABLE, capsys=capsys, keep=[tmp_path])


# ------------------------------------------------------------------------------------ plot


@pytest.mark.parametrize(
    ("args", "field"),
    [
        pytest.param(["--output", "y", "--at", "a=inf"], "--at", id="plot-at-inf"),
        pytest.param(["--output", "y", "--at", "a=nan"], "--at", id="plot-at-nan"),
        pytest.param(["--output", "y", "--at", "z=0"], "--at z", id="plot-at-unknown"),
        pytest.param(["--output", "y", "--at", "a=0"], "--at a", id="plot-at-on-an-axis"),
        pytest.param(["--output", "y", "--points", "1"], "--points", id="plot-points-1"),
        pytest.param(["--output", "y", "--points", "5000"], "--points", id="plot-points-huge"),
        pytest.param(["--output", "y", "--points", "x"], "--points", id="plot-points-text"),
        pytest.param(["--output", "z"], "--output", id="plot-output-unknown"),
        pytest.param(["--output", "y", "--x", "c"], "--x", id="plot-x-unknown"),
        pytest.param(["--output", "y", "--x", "a", "--y", "a"], "--x", id="plot-x-equals-y"),
        pytest.param(["--output", "y", "--out-dir"], "--out-dir", id="plot-unknown-option"),
    ],
)
def test_plot_refuses_option(tmp_path, capsys, args, field):
    _write_inputs(tmp_path)
    (tmp_path / "old.png").write_bytes(b"an earlier plot")
    argv = ["plot", "surface", "--spec", tmp_path / "s.toml", "--out", tmp_path / "old.png", *args]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(
    ("out", "field"),
    [
        pytest.param("{d}", "--out", id="plot-out-a-directory"),
        pytest.param("{d}/s.toml/x.png", "--out", id="plot-out-under-a-file"),
    ],
)
def test_plot_refuses_out(tmp_path, capsys, out, field):
    _write_inputs(tmp_path)
    argv = ["plot", "surface", "--spec", tmp_path / "s.toml", "--output", "y", "--out"]
    assert_refused([*argv, out.format(d=tmp_path)], field=field, capsys=capsys, keep=[tmp_path])


PLOT_SPECS = _pick(BAD_SPECS, "gaussian-sigma-1e300", "name-case-only", "range-inf")


@pytest.mark.parametrize(("text", "field"), _case_table(PLOT_SPECS, "plot-spec"))
def test_plot_refuses_spec(tmp_path, capsys, text, field):
    _write_inputs(tmp_path, spec=text)
    argv = ["plot", "surface", "--spec", tmp_path / "s.toml", "--output", "y"]
    assert_refused(
        [*argv, "--out", tmp_path / "p.png"], field=field, capsys=capsys, keep=[tmp_path]
    )


# --------------------------------------------------------------------------- vectors (write)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        pytest.param(["--seed", "-1"], "--seed", id="vectors-seed-negative"),
        pytest.param(["--seed", str(2**32)], "--seed", id="vectors-seed-too-big"),
        pytest.param(["--seed", "1.5"], "--seed", id="vectors-seed-fraction"),
        pytest.param(["--count", "0"], "--count", id="vectors-count-0"),
        pytest.param(["--count", "-3"], "--count", id="vectors-count-negative"),
        pytest.param(["--count", str(2**21)], "--count", id="vectors-count-too-big"),
        pytest.param(["--count", "many"], "--count", id="vectors-count-text"),
        pytest.param(
            ["--count", "4", "--exhaustive"], "--exhaustive", id="vectors-count-and-exhaustive"
        ),
        pytest.param(
            ["--hopfield", "hopfield-paper"], "--hopfield", id="vectors-hopfield-and-spec"
        ),
        pytest.param(["--out", "{d}/s.toml"], "--out", id="vectors-out-a-file"),
        pytest.param(["--out", "{d}/s.toml/sub"], "--out", id="vectors-out-under-a-file"),
    ],
)
def test_vectors_refuses_option(tmp_path, capsys, args, field):
    _write_inputs(tmp_path)
    argv = ["vectors", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml"]
    if "--out" not in args:
        argv += ["--out", tmp_path / "vs"]
    argv += [a.format(d=tmp_path) for a in args]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])


VECTOR_SPECS = _pick(
    BAD_SPECS,
    "gaussian-sigma-1e300",
    "name-a-saturated",
    "name-case-only",
    "name-valid",
    "name-sv-module",
)


@pytest.mark.parametrize(("text", "field"), _case_table(VECTOR_SPECS, "vectors-spec"))
def test_vectors_refuses_spec(tmp_path, capsys, text, field):
    _write_inputs(tmp_path, spec=text)
    argv = ["vectors", "--spec", tmp_path / "s.toml", "--fixed", tmp_path / "q.toml"]
    assert_refused([*argv, "--out", tmp_path / "vs"], field=field, capsys=capsys, keep=[tmp_path])


def test_vectors_without_out_or_spec(tmp_path, capsys):
    assert_refused(
        ["vectors", "--spec", "paper", "--fixed", "paper-q"], field="--out", capsys=capsys
    )
    assert_refused(
        ["vectors", "--out", tmp_path / "v"], field="--spec", capsys=capsys, keep=[tmp_path]
    )


# ------------------------------------------------------------------- vectors verify/ps/selftest


@pytest.fixture(scope="module")
def fuzzy_set(tmp_path_factory):
    """A small fuzzy set of the built-in paper spec and config (their sources resolve from
    any folder), written once."""
    from octofuzz.golden.vectors import VectorParams, generate, write_vector_set

    out = tmp_path_factory.mktemp("set") / "vs"
    write_vector_set(generate(VectorParams("fuzzy", "paper", "paper-q", "random", 8, 3)), out)
    return out


def _entry(doc, name):
    return next(e for e in doc["files"] if e["file"] == name)


def _set_field(path, value):
    def edit(doc):
        *head, last = path
        target = doc
        for key in head:
            target = target[key]
        target[last] = value

    return edit


def _widen_first_input(doc):
    """One bit more for the first input field, its Q format and the word width: consistent
    in itself, but not what the spec and config give."""
    from octofuzz.golden.qformat import QFormat

    field = doc["layout"]["inputs"][0]
    q = QFormat.parse(field["q"])
    field.update(width=field["width"] + 1, q=str(QFormat(q.signed, q.int_bits + 1, q.frac_bits)))
    doc["layout"]["inputs_width"] += 1


# (id, edit of the manifest document, field the error must name)
MANIFEST_EDITS = [
    ("sha256-a-number", lambda d: _entry(d, "vectors.h").update(sha256=12345), "files[4].sha256"),
    ("sha256-short", lambda d: _entry(d, "inputs.mem").update(sha256="abc"), "files[0].sha256"),
    (
        "sha256-upper-case",
        lambda d: _entry(d, "inputs.mem").update(sha256=_entry(d, "inputs.mem")["sha256"].upper()),
        "files[0].sha256",
    ),
    ("bytes-boolean", lambda d: _entry(d, "inputs.mem").update(bytes=True), "files[0].bytes"),
    ("lines-negative", lambda d: _entry(d, "inputs.mem").update(lines=-1), "files[0].lines"),
    (
        "file-unknown",
        lambda d: _entry(d, "inputs.mem").update(file="../etc/passwd"),
        "files[0].file",
    ),
    ("file-listed-twice", lambda d: d["files"].append(dict(d["files"][0])), "files[7].file"),
    ("file-entry-key-missing", lambda d: _entry(d, "inputs.mem").pop("sha256"), "files[0].sha256"),
    ("file-entry-not-object", _set_field(["files", 0], "inputs.mem"), "files[0]"),
    ("files-not-array", _set_field(["files"], {}), "files"),
    ("layout-width-edited", lambda d: d["layout"]["inputs"][0].update(width=9), "layout.inputs[0]"),
    (
        "layout-width-zero",
        lambda d: d["layout"]["inputs"][0].update(width=0),
        "layout.inputs[0].width",
    ),
    (
        "layout-width-string",
        lambda d: d["layout"]["expected"][0].update(width="16"),
        "layout.expected[0].width",
    ),
    (
        "layout-total-width-edited",
        lambda d: d["layout"].update(inputs_width=99),
        "layout.inputs_width",
    ),
    ("layout-q-garbage", lambda d: d["layout"]["inputs"][0].update(q="Q9"), "layout.inputs[0].q"),
    ("layout-edited-consistently", _widen_first_input, "layout"),
    (
        "layout-signed-string",
        lambda d: d["layout"]["inputs"][0].update(signed="yes"),
        "layout.inputs[0].signed",
    ),
    (
        "layout-name-not-identifier",
        lambda d: d["layout"]["inputs"][0].update(name="d theta"),
        "layout.inputs[0].name",
    ),
    (
        "layout-name-twice",
        lambda d: d["layout"]["inputs"][1].update(name=d["layout"]["inputs"][0]["name"]),
        "layout.inputs[1].name",
    ),
    ("layout-fields-empty", lambda d: d["layout"].update(inputs=[]), "layout.inputs"),
    ("layout-unknown-key", lambda d: d["layout"].update(extra=1), "layout.extra"),
    ("count-string", _set_field(["count"], "8"), "count"),
    ("count-negative", _set_field(["count"], -1), "count"),
    ("count-too-big", _set_field(["count"], 2**40), "count"),
    ("seed-float", _set_field(["seed"], 1.5), "seed"),
    ("seed-negative", _set_field(["seed"], -2), "seed"),
    ("kind-unknown", _set_field(["kind"], "sugeno"), "kind"),
    ("selection-unknown", _set_field(["selection"], "some"), "selection"),
    ("config-null", _set_field(["config"], None), "config"),
    ("config-sha256-number", lambda d: d["config"].update(sha256=0), "config.sha256"),
    ("spec-missing-source", lambda d: d["spec"].pop("source"), "spec.source"),
    ("spec-not-object", _set_field(["spec"], "paper"), "spec"),
    ("tools-value-number", lambda d: d["tools"].update(numpy=2), "tools.numpy"),
    ("set-empty", _set_field(["set"], " "), "set"),
    ("unknown-top-key", lambda d: d.update(extra=True), "extra"),
    ("missing-top-key", lambda d: d.pop("layout"), "layout"),
    ("format-version", _set_field(["format_version"], 2), "format_version"),
    ("format-version-true", _set_field(["format_version"], True), "format_version"),
    ("generator", _set_field(["generator"], "someone else"), "generator"),
]


def _copy_set(fuzzy_set, tmp_path, edit=None) -> Path:
    d = tmp_path / "vs"
    shutil.copytree(fuzzy_set, d)
    if edit is not None:
        path = d / "manifest.json"
        doc = json.loads(path.read_text())
        edit(doc)
        path.write_text(json.dumps(doc, indent=2) + "\n")
    return d


def _manifest_cases(command, names=None):
    return [
        pytest.param(edit, field, id=f"{command}-manifest-{name}")
        for name, edit, field in MANIFEST_EDITS
        if names is None or name in names
    ]


@pytest.mark.parametrize(("edit", "field"), _manifest_cases("vectors-verify"))
def test_vectors_verify_refuses_manifest(fuzzy_set, tmp_path, capsys, edit, field):
    d = _copy_set(fuzzy_set, tmp_path, edit)
    line = assert_refused(["vectors", "verify", d], field=field, capsys=capsys, keep=[tmp_path])
    assert f"{d}/manifest.json" in line


def _flip_byte(path: Path, offset: int = -3) -> None:
    data = bytearray(path.read_bytes())
    data[offset] ^= 0x01
    path.write_bytes(bytes(data))


FILE_DAMAGE = [
    ("vectors-h-byte-flipped", lambda d: _flip_byte(d / "vectors.h"), "vectors.h"),
    ("expected-mem-byte-flipped", lambda d: _flip_byte(d / "expected.mem", -4), "expected.mem"),
    (
        "inputs-coe-truncated",
        lambda d: (d / "inputs.coe").write_bytes((d / "inputs.coe").read_bytes()[:40]),
        "inputs.coe",
    ),
    ("vectors-npz-emptied", lambda d: (d / "vectors.npz").write_bytes(b""), "vectors.npz"),
    ("vectors-csv-missing", lambda d: (d / "vectors.csv").unlink(), "vectors.csv"),
    ("manifest-missing", lambda d: (d / "manifest.json").unlink(), "manifest.json"),
    ("manifest-not-json", lambda d: (d / "manifest.json").write_text("{"), "manifest.json"),
    (
        "manifest-not-utf8",
        lambda d: (d / "manifest.json").write_bytes(b"\xff\xfe{}"),
        "manifest.json",
    ),
    (
        "manifest-nested-deeply",
        lambda d: (d / "manifest.json").write_text("[" * 100_000),
        "manifest.json",
    ),
    ("manifest-a-list", lambda d: (d / "manifest.json").write_text("[]"), "manifest.json"),
    (
        "manifest-a-directory",
        lambda d: ((d / "manifest.json").unlink(), (d / "manifest.json").mkdir()),
        "manifest.json",
    ),
]


def _damage_cases(command, names=None):
    return [
        pytest.param(damage, field, id=f"{command}-{name}")
        for name, damage, field in FILE_DAMAGE
        if names is None or name in names
    ]


@pytest.mark.parametrize(("damage", "field"), _damage_cases("vectors-verify"))
def test_vectors_verify_refuses_damaged_file(fuzzy_set, tmp_path, capsys, damage, field):
    d = _copy_set(fuzzy_set, tmp_path)
    damage(d)
    assert_refused(["vectors", "verify", d], field=field, capsys=capsys, keep=[tmp_path])


@pytest.mark.parametrize(
    ("arg", "field"),
    [
        pytest.param("{d}/none", "/none: no such folder", id="vectors-verify-dir-missing"),
        pytest.param("{d}/s.toml", "/s.toml: is a regular file", id="vectors-verify-dir-a-file"),
    ],
)
def test_vectors_verify_refuses_dir(tmp_path, capsys, arg, field):
    _write_inputs(tmp_path)
    assert_refused(
        ["vectors", "verify", arg.format(d=tmp_path)], field=field, capsys=capsys, keep=[tmp_path]
    )


SUBSET = {
    "sha256-a-number",
    "sha256-short",
    "layout-width-edited",
    "layout-total-width-edited",
    "layout-q-garbage",
    "layout-edited-consistently",
    "count-string",
    "seed-float",
    "kind-unknown",
    "config-null",
    "file-unknown",
    "unknown-top-key",
    "generator",
}
DAMAGE_SUBSET = {
    "vectors-h-byte-flipped",
    "expected-mem-byte-flipped",
    "inputs-coe-truncated",
    "vectors-csv-missing",
    "manifest-not-json",
    "manifest-nested-deeply",
}


@pytest.mark.parametrize(
    ("command", "edit", "field"),
    [
        pytest.param(command, *case.values, id=case.id)
        for command in ("ps", "selftest")
        for case in _manifest_cases(f"vectors-{command}", SUBSET)
    ],
)
def test_vectors_ps_and_selftest_refuse_manifest(fuzzy_set, tmp_path, capsys, command, edit, field):
    d = _copy_set(fuzzy_set, tmp_path, edit)
    argv = ["vectors", command, d, "--out", tmp_path / "out"]
    line = assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])
    assert f"{d}/manifest.json" in line


@pytest.mark.parametrize(
    ("command", "damage", "field"),
    [
        pytest.param(command, *case.values, id=case.id)
        for command in ("ps", "selftest")
        for case in _damage_cases(f"vectors-{command}", DAMAGE_SUBSET)
    ],
)
def test_vectors_ps_and_selftest_refuse_damaged_file(
    fuzzy_set, tmp_path, capsys, command, damage, field
):
    d = _copy_set(fuzzy_set, tmp_path)
    damage(d)
    argv = ["vectors", command, d, "--out", tmp_path / "out"]
    line = assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])
    for intact in {"vectors.h", "expected.mem", "inputs.coe", "vectors.csv"} - {field}:
        assert f"/{intact}" not in line  # names the file that is wrong, not the ones beside it


@pytest.mark.parametrize(
    "command", [pytest.param(c, id=f"vectors-{c}-out-a-file") for c in ("ps", "selftest")]
)
def test_vectors_ps_and_selftest_refuse_out(fuzzy_set, tmp_path, capsys, command):
    d = _copy_set(fuzzy_set, tmp_path)
    argv = ["vectors", command, d, "--out", d / "manifest.json"]
    assert_refused(argv, field="--out", capsys=capsys, keep=[tmp_path])


def test_vectors_ps_refuses_a_hopfield_set(tmp_path, capsys):
    d = tmp_path / "hop"
    shutil.copytree(REPO / "vectors" / "hopfield-paper", d)
    argv = ["vectors", "ps", d, "--out", tmp_path / "out"]
    assert_refused(argv, field="kind", capsys=capsys, keep=[tmp_path])
