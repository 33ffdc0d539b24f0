# SPDX-License-Identifier: MIT
"""Issue 17 (spec side): OR / NOT / weights, every MATLAB MF, Sugeno systems, MATLAB mode,
the forgiving .fis reader, and the fixed path refusing what it does not build."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
import skfuzzy as fuzz

from octofuzz.cli import main
from octofuzz.golden.defuzz import MATLAB_DEFUZZERS
from octofuzz.golden.errors import ConfigError, SpecError
from octofuzz.golden.fis_matlab import dumps_fis
from octofuzz.golden.fixed.config import load_fixed_config
from octofuzz.golden.membership import membership
from octofuzz.golden.reference import infer
from octofuzz.golden.spec import FuzzySet
from octofuzz.golden.spec_loader import load_spec, spec_from_mapping
from octofuzz.golden.spec_toml import dumps_spec, spec_to_mapping

X = np.concatenate([np.linspace(-12, 12, 4801), [-10, -5, -2, 0, 3, 7, 10]])


# ------------------------------------------------------------------ membership functions

SKFUZZY = [
    # spec shape, spec params (MATLAB's order except gauss2: mean first), scikit-fuzzy oracle
    ("sigmoid", (1.5, 2.0), lambda x: fuzz.sigmf(x, 2.0, 1.5)),
    ("sigmoid", (-0.7, -3.0), lambda x: fuzz.sigmf(x, -3.0, -0.7)),
    ("dsigmoid", (2.0, -4.0, 2.0, 5.0), lambda x: fuzz.dsigmf(x, -4.0, 2.0, 5.0, 2.0)),
    ("psigmoid", (2.0, -4.0, -1.5, 5.0), lambda x: fuzz.psigmf(x, -4.0, 2.0, 5.0, -1.5)),
    ("gauss2", (-2.0, 1.0, 3.0, 2.5), lambda x: fuzz.gauss2mf(x, -2.0, 1.0, 3.0, 2.5)),
    ("s", (-3.0, 4.0), lambda x: fuzz.smf(x, -3.0, 4.0)),
    ("z", (-3.0, 4.0), lambda x: fuzz.zmf(x, -3.0, 4.0)),
    ("pi", (-8.0, -2.0, 1.0, 9.0), lambda x: fuzz.pimf(x, -8.0, -2.0, 1.0, 9.0)),
]


@pytest.mark.parametrize(("shape", "params", "oracle"), SKFUZZY, ids=[c[0] for c in SKFUZZY])
def test_new_shapes_equal_scikit_fuzzy(shape, params, oracle):
    got = membership(FuzzySet("a", shape, params), X)
    np.testing.assert_allclose(got, oracle(X), rtol=0, atol=1e-15)


def test_lins_linz_and_gauss2_from_matlab_docs():
    # linsmf / linzmf [4 6] (MATLAB doc example) and the a == b step; gauss2mf c1 > c2
    x = np.array([3.0, 4.0, 5.0, 6.0, 7.0])
    lins = membership(FuzzySet("a", "lins", (4.0, 6.0)), x)
    linz = membership(FuzzySet("a", "linz", (4.0, 6.0)), x)
    np.testing.assert_array_equal(lins, [0, 0, 0.5, 1, 1])
    np.testing.assert_array_equal(linz, [1, 1, 0.5, 0, 0])
    np.testing.assert_array_equal(membership(FuzzySet("a", "lins", (5.0, 5.0)), x), [0, 0, 1, 1, 1])
    np.testing.assert_array_equal(membership(FuzzySet("a", "linz", (5.0, 5.0)), x), [1, 1, 0, 0, 0])
    # c1 = 2 > c2 = 0: between them both gaussians apply, the top is below 1
    g = membership(FuzzySet("a", "gauss2", (2.0, 1.0, 0.0, 1.0)), np.array([1.0]))
    assert g[0] == pytest.approx(math.exp(-0.5) ** 2)


# --------------------------------------------------------------------- OR / NOT / weights

SPEC = """
[fis]
name = "t"
and = "prod"
or = "probor"
resolution = 1001

[[inputs]]
name = "a"
range = [0, 1]
[inputs.sets]
lo = ["lins", 0, 1]
hi = ["linz", 0, 1]

[[inputs]]
name = "b"
range = [0, 1]
[inputs.sets]
lo = ["lins", 0, 1]

[[outputs]]
name = "y"
range = [0, 10]
[outputs.sets]
L = ["triangle", 0, 0, 5]
H = ["triangle", 5, 10, 10]

[rules]
columns = ["a", "b", "y", "weight", "connective"]
rows = [
  ["lo", "lo", "H", 0.5, "or"],
  ["!hi", "!lo", "L", 1, "and"],
]
"""


def _spec(text=SPEC):
    return spec_from_mapping(tomllib.loads(text), label="s.toml")


def test_or_not_weight_strengths_by_hand():
    from octofuzz.golden.reference import fuzzify, rule_strengths

    spec = _spec()
    a, b = 0.3, 0.6
    w = rule_strengths(spec, fuzzify(spec, np.array([[a, b]])))[0]
    # rule 1: probor(a, b) * 0.5; rule 2: (1 - (1 - a)) * (1 - b)
    assert w[0] == pytest.approx((a + b - a * b) * 0.5)
    assert w[1] == pytest.approx(a * (1 - b))


def test_round_trips_toml_and_fis(tmp_path):
    spec = _spec()
    again = _spec(dumps_spec(spec))
    assert again.rules == spec.rules and again.or_method == "probor"
    path = tmp_path / "t.fis"
    path.write_text(dumps_fis(spec))
    text = path.read_text()
    assert "1 1, 2 (0.5) : 2" in text and "-2 -1, 1 (1) : 1" in text
    back = load_spec(path)
    assert back.rules == spec.rules and back.or_method == "probor"
    x = np.random.default_rng(1).random((50, 2))
    import dataclasses

    back = dataclasses.replace(back, resolution=spec.resolution)  # not part of a .fis
    np.testing.assert_allclose(infer(back, x).outputs, infer(spec, x).outputs, atol=1e-12)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('0.5, "or"]', '1.5, "or"]', "rules.rows[0][3]: rule weight must be in [0, 1], got 1.5"),
        ('0.5, "or"]', '0.5, "xor"]', "rules.rows[0][4]: unknown connective 'xor'"),
        ('"!lo", "L"', '"!lo", "!L"', "rules.rows[1][2]: NOT ('!L') on a consequent"),
        ('["!hi", "!lo"', '["!hi", "!-"', "rules.rows[1][1]: NOT of '-'"),
        ('or = "probor"', 'or = "min"', "fis.or: unknown method 'min' (allowed: max, probor)"),
        (
            '"y", "weight", "connective"]',
            '"weight", "y", "connective"]',
            "rules.columns: the weight / connective columns come after the output columns",
        ),
        ('["lins", 0, 1]\nhi', '["lins", 1, 0]\nhi', "inputs[0].sets.lo: lins needs a <= b"),
        ('["triangle", 0, 0, 5]', '["constant", 3]', "(constant and linear are Sugeno outputs"),
    ],
)
def test_spec_refusals(old, new, message):
    assert old in SPEC
    with pytest.raises(SpecError) as info:
        _spec(SPEC.replace(old, new, 1))
    assert message in str(info.value)


def test_variable_named_weight_is_still_a_variable():
    text = SPEC.replace('name = "b"', 'name = "weight"').replace(
        '"a", "b", "y", "weight"', '"a", "weight", "y"'
    )
    text = text.replace(', "connective"]', "]").replace('0.5, "or"]', "]").replace('1, "and"]', "]")
    text = text.replace('"lo", "H", ]', '"lo", "H"]').replace('"!lo", "L", ]', '"!lo", "L"]')
    spec = _spec(text)
    assert spec.input_names == ("a", "weight") and all(r.weight == 1 for r in spec.rules)


# --------------------------------------------------------------------------------- Sugeno

SUGENO = """
[fis]
name = "s"
type = "sugeno"
and = "min"
defuzz = "wtaver"

[[inputs]]
name = "x"
range = [0, 10]
[inputs.sets]
lo = ["gaussian", 0, 3]
hi = ["gaussian", 10, 3]

[[outputs]]
name = "y"
range = [-50, 50]
[outputs.sets]
c = ["constant", 4]
l = ["linear", 2, -1]

[rules]
columns = ["x", "y"]
rows = [["lo", "c"], ["hi", "l"]]
"""


def test_sugeno_by_hand_and_round_trip(tmp_path):
    spec = _spec(SUGENO)
    x = np.array([[2.0], [7.5]])
    lo = np.exp(-(x[:, 0] ** 2) / 18)
    hi = np.exp(-((x[:, 0] - 10) ** 2) / 18)
    want = (lo * 4 + hi * (2 * x[:, 0] - 1)) / (lo + hi)
    np.testing.assert_allclose(infer(spec, x).outputs[:, 0], want, rtol=1e-14)
    wtsum = _spec(SUGENO.replace('"wtaver"', '"wtsum"'))
    np.testing.assert_allclose(infer(wtsum, x).outputs[:, 0], lo * 4 + hi * (2 * x[:, 0] - 1))
    path = tmp_path / "s.fis"
    path.write_text(dumps_fis(spec))
    assert "Type='sugeno'" in path.read_text() and "'linear',[2 -1]" in path.read_text()
    assert load_spec(path) == dataclasses_replace_source(spec, load_spec(path))
    assert _spec(dumps_spec(spec)) == spec


def dataclasses_replace_source(spec, other):
    import dataclasses

    return dataclasses.replace(spec, source=other.source)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('defuzz = "wtaver"', 'defuzz = "centroid"', "fis.defuzz: unknown method 'centroid'"),
        ('defuzz = "wtaver"', "resolution = 101", "fis.resolution: not used by a Sugeno system"),
        ('["linear", 2, -1]', '["linear", 2]', "linear takes 2 parameters (one coefficient"),
        ('["constant", 4]', '["triangle", 0, 1, 2]', "a Sugeno output takes 'constant' or"),
    ],
)
def test_sugeno_refusals(old, new, message):
    with pytest.raises(SpecError) as info:
        _spec(SUGENO.replace(old, new, 1))
    assert message in str(info.value)


# ---------------------------------------------------------------------------- MATLAB mode


def test_matlab_som_lom_by_absolute_value():
    grid = np.linspace(-1, 1, 11)
    mu = np.full((1, 11), 0.2)
    mu[0, 1:5] = 1.0  # the maximum on [-0.8, -0.2]
    assert MATLAB_DEFUZZERS["som"](grid, mu)[0] == pytest.approx(-0.2)
    assert MATLAB_DEFUZZERS["lom"](grid, mu)[0] == pytest.approx(-0.8)
    from octofuzz.golden.defuzz import DEFUZZERS  # by value: the other way round

    assert DEFUZZERS["som"](grid, mu)[0] == pytest.approx(-0.8)
    assert DEFUZZERS["lom"](grid, mu)[0] == pytest.approx(-0.2)
    mu2 = np.arange(11.0)[None, :]  # running sum reaches half (27.5) at index 7 (sum 28)
    assert MATLAB_DEFUZZERS["bisector"](grid, mu2)[0] == pytest.approx(grid[7])
    assert MATLAB_DEFUZZERS["centroid"](grid, mu2)[0] == pytest.approx((grid * mu2).sum() / 55)


def test_cli_eval_matlab_reproduces_evalfis(capsys):
    # MATLAB documentation: evalfis(readfis('tipper'), [1 2]) = 5.5586
    spec = str(Path(__file__).resolve().parent / "data" / "fis" / "tipper.fis")
    assert main(["eval", "--spec", spec, "--at", "service=1", "--at", "food=2", "--matlab"]) == 0
    tip = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("tip"))
    assert float(tip.split()[1]) == pytest.approx(5.5586, abs=5e-5)
    argv = ["eval", "--spec", "paper", "--fixed", "paper-q", "--at", "dtheta=0", "--at"]
    assert main([*argv, "dphi=0", "--matlab"]) == 2
    assert "--matlab: evaluates the float reference" in capsys.readouterr().err


# ------------------------------------------------------------------ the forgiving reader


FORGIVING = """\
## Octave-style header
% MATLAB comment
[System]
Name = 'f'   % trailing comment
Type = 'mamdani'
NumInputs = 2
NumOutputs = 1
NumRules = 2
DefuzzMethod = 'centroid'

[Input1]
Name = 'Température'
Range = [-pi pi]
NumMFs = 2
MF2 = 'très chaud':'trimf',[0 3 6 0]
MF1 = 'froid':'trimf',[-6 -3 0 0]

[Input2]
Name = 'sw'
Range = [0 1]
NumMFs = 2
MF1 = 'off':'trimf',[0 0 0]
MF2 = 'on':'trimf',[1 1 1]

[Output1]
Name = 'ΔΕ'
Range = [0 1]
NumMFs = 2
MF1 = 'x':'trimf',[0 0 1]
MF2 = 'x':'trimf',[0 1 1]

[Rules]
1 1, 1 (1) : 1
2 -1, 2 (0.25) : 2
"""


def test_forgiving_reader(tmp_path):
    path = tmp_path / "f.fis"
    path.write_text(FORGIVING, encoding="utf-8")
    spec = load_spec(path)
    t, sw = spec.inputs
    assert (t.name, t.label, t.lo) == ("Temperature", "Température", -math.pi)
    assert [s.name for s in t.sets] == ["froid", "tres_chaud"]  # MF1 first, padding dropped
    assert t.sets[1].label == "très chaud" and t.sets[1].params == (0.0, 3.0, 6.0)
    assert [s.shape for s in sw.sets] == ["singleton", "singleton"]
    y = spec.outputs[0]
    assert (y.name, y.label) == ("DeltaEpsilon", "ΔΕ")
    assert [s.name for s in y.sets] == ["x", "x_2"] and y.sets[1].label == "x"
    assert spec.rules[1].negated == (False, True) and spec.rules[1].weight == 0.25
    assert spec.rules[1].connective == "or"
    again = tmp_path / "again.fis"
    again.write_text(dumps_fis(spec), encoding="utf-8")
    assert load_spec(again).rules == spec.rules
    assert "Name='Température'" in again.read_text(encoding="utf-8")
    text = dumps_spec(spec)
    assert 'label = "Température"' in text and _spec(text).inputs[0].label == "Température"
    assert spec_to_mapping(_spec(text)) == spec_to_mapping(spec)


# ------------------------------------------- the fixed path builds OR / NOT / weights


@pytest.mark.parametrize(
    "change",
    [{"negated": (True, False)}, {"weight": 0.5}, {"connective": "or"}],
)
def test_fixed_config_builds_or_not_and_weights(change):
    """Since issue 17 the fixed path builds them (docs/fixed-point.md steps 3c-3e): the
    changed rule 1 gives other strengths than the plain paper rule somewhere."""
    import dataclasses

    from octofuzz.golden.fixed import FixedModel, build_constants

    paper = load_spec("paper")
    rules = (dataclasses.replace(paper.rules[0], **change), *paper.rules[1:])
    changed = dataclasses.replace(paper, rules=rules)
    x = np.array([[a, b] for a in range(-1920, 1921, 64) for b in range(-1920, 1921, 64)])
    plain = FixedModel(build_constants(paper, load_fixed_config("paper-q", paper)))
    other = FixedModel(build_constants(changed, load_fixed_config("paper-q", changed)))
    w0, w1 = plain.strengths_raw(x), other.strengths_raw(x)
    assert (w0[:, 0] != w1[:, 0]).any()
    np.testing.assert_array_equal(w0[:, 1:], w1[:, 1:])


def test_fixed_config_refuses_sugeno():
    with pytest.raises(ConfigError) as info:
        load_fixed_config("paper-q", _spec(SUGENO))
    assert "is a Sugeno system (type = 'sugeno'" in str(info.value)


def test_fixed_model_takes_the_new_shapes():
    """The new MATLAB shapes go into the fixed path's membership ROMs and output tables as
    any other shape: the paper spec with z / pi / s inputs and a gauss2 output set stays
    within 0.5 % of each output's range of the float reference."""
    import dataclasses

    from octofuzz.golden.fixed import evaluate_fixed
    from octofuzz.golden.spec_loader import validate_spec

    paper = load_spec("paper")
    sets = list(paper.inputs[0].sets)
    sets[0] = FuzzySet("NL", "z", (-30.0, -10.0))
    sets[3] = FuzzySet("Z", "pi", (-10.0, -2.0, 2.0, 10.0))
    sets[-1] = FuzzySet("PL", "s", (10.0, 30.0))
    out = list(paper.outputs[0].sets)
    out[3] = FuzzySet(out[3].name, "gauss2", (-20.0, 60.0, 20.0, 60.0))
    spec = validate_spec(
        dataclasses.replace(
            paper,
            inputs=(dataclasses.replace(paper.inputs[0], sets=tuple(sets)), paper.inputs[1]),
            outputs=(dataclasses.replace(paper.outputs[0], sets=tuple(out)), *paper.outputs[1:]),
        )
    )
    x = np.random.default_rng(0).uniform(-30, 30, (5000, 2))
    fixed = evaluate_fixed(spec, "paper-q", x)
    ref = infer(spec, x).outputs
    for j, var in enumerate(spec.outputs):
        err = np.abs(fixed[var.name] - ref[:, j]).max() / (var.hi - var.lo)
        assert err <= 0.005, (var.name, err)


@pytest.mark.parametrize(
    ("text", "value"),
    [("-pi/4", -math.pi / 4), ("2*pi", 2 * math.pi), ("pi^2", math.pi**2), ("(1+2)/4", 0.75)],
)
def test_fis_numbers_may_be_constant_expressions(tmp_path, text, value):
    path = tmp_path / "e.fis"
    path.write_text(FORGIVING.replace("Range = [-pi pi]", f"Range = [-100 {text}]"), "utf-8")
    assert load_spec(path).inputs[0].hi == pytest.approx(value)


@pytest.mark.parametrize("text", ["1e5pi", "__import__('os')", "9^99", "1/0", "x", "((" * 30])
def test_fis_expressions_other_than_constants_are_refused_quietly(tmp_path, text):
    import warnings

    path = tmp_path / "e.fis"
    path.write_text(FORGIVING.replace("Range = [-pi pi]", f"Range = [-100 {text}]"), "utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a SyntaxWarning would reach the user's terminal
        with pytest.raises(SpecError) as info:
            load_spec(path)
    assert f"{path}: line 13: Range:" in str(info.value)


def test_a_config_object_does_not_drop_the_weight():
    """A FixedConfig validated for the plain paper spec, handed (as an object) with the same
    spec name but a weighted rule, must not be built as if the weight were 1."""
    import dataclasses

    from octofuzz.golden.fixed import evaluate_fixed
    from octofuzz.golden.fixed.constants import build_constants

    paper = load_spec("paper")
    config = load_fixed_config("paper-q", paper)
    weighted = dataclasses.replace(
        paper, rules=(dataclasses.replace(paper.rules[0], weight=0.5), *paper.rules[1:])
    )
    assert load_fixed_config(config, weighted) is config
    c = build_constants(weighted, config)
    assert c.weight_raw[0] == 128 and (c.weight_raw[1:] == 256).all()  # 0.5 * 2**8
    x = np.array([[-30.0, -30.0], [-25.0, -28.0]])  # rule 1 (NL, NL) fires alone here
    ones = evaluate_fixed(paper, config, x)["dW1R"]
    halves = evaluate_fixed(weighted, config, x)["dW1R"]
    assert (ones != halves).all()
