# SPDX-License-Identifier: MIT
"""MATLAB .fis reading/writing: the toolbox's tipper example, refusals naming the line."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from octofuzz.cli import main
from octofuzz.golden.errors import SpecError
from octofuzz.golden.fis_matlab import dumps_fis
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

# MATLAB's tipper.fis with its two OR rules (1 1 -> 1, 3 2 -> 3) split into one rule per
# antecedent: with max aggregation, OR(a, b) -> C equals the pair a -> C, b -> C.
TIPPER = """\
[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=5
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 0, 1 (1) : 2
0 1, 1 (1) : 2
2 0, 2 (1) : 1
3 0, 3 (1) : 2
0 2, 3 (1) : 2
"""


def _write(tmp_path, text, name="t.fis"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_tipper_matches_matlab_documentation(tmp_path):
    spec = load_spec(_write(tmp_path, TIPPER))
    assert spec.input_names == ("service", "food") and spec.output_names == ("tip",)
    assert spec.inputs[0].sets[1].params == (5.0, 1.5)  # gaussmf [sigma mean] -> (mean, sigma)
    # MATLAB documentation: evalfis(readfis('tipper'), [1 2]) = 5.5586 (101 output samples);
    # (5, 5) is symmetric around 'average' = trimf [10 15 20]: 15.
    at_101 = dataclasses.replace(spec, resolution=101)
    got = infer(at_101, np.array([[1.0, 2.0], [5.0, 5.0]])).outputs[:, 0]
    np.testing.assert_allclose(got, [5.5586, 15.0], atol=5e-5)


def test_paper_round_trips_through_fis(tmp_path):
    spec = load_spec("paper")
    again = load_spec(_write(tmp_path, dumps_fis(spec)))
    assert again.rules == spec.rules
    assert [v.sets for v in again.inputs + again.outputs] == [
        v.sets for v in spec.inputs + spec.outputs
    ]


ORIGINAL_RULE = "1 0, 1 (1) : 2"


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (ORIGINAL_RULE, "1 0, 1 (1.5) : 1", "line 38: rule weight 1.5 is outside [0, 1]"),
        (ORIGINAL_RULE, "1 0, -1 (1) : 1", "line 38: rule uses NOT on a consequent"),
        (ORIGINAL_RULE, "1 0, 1 (1) : 3", "line 38: rule connective 3 (expected 1 = AND or 2"),
        (ORIGINAL_RULE, "0 0, 1 (1) : 1", "line 38: rule has no antecedent"),
        (ORIGINAL_RULE, "4 0, 1 (1) : 1", "line 38: rule: input 1 has no set 4 (it has 3)"),
        (ORIGINAL_RULE, "-4 0, 1 (1) : 1", "line 38: rule: input 1 has no set 4 (it has 3)"),
        (
            ORIGINAL_RULE,
            "1 0 1, 1 (1) : 1",
            "line 38: rule has 3 antecedents and 1 consequents, expected 2 and 1",
        ),
        ("Type='mamdani'", "Type='type2'", "line 3: Type='type2': only Mamdani and Sugeno"),
        (
            "Type='mamdani'",
            "Type='sugeno'",
            "line 12: DefuzzMethod='centroid' is not supported (supported: wtaver, wtsum)",
        ),
        ("AggMethod='max'", "AggMethod='probor'", "line 11: AggMethod='probor' is not supported"),
        (
            "DefuzzMethod='centroid'",
            "DefuzzMethod='mydefuzz'",
            "line 12: DefuzzMethod='mydefuzz' is not supported (a user-defined function?)",
        ),
        (
            "MF2='good':'gaussmf',[1.5 5]",
            "MF2='good':'mymf',[1.5 5]",
            "line 19: MF2: membership type 'mymf' is not a MATLAB built-in (a user-defined",
        ),
        (
            "MF2='good':'gaussmf',[1.5 5]",
            "MF2='good':'gaussmf',[1.5 5 7]",
            "line 19: MF2: gaussmf takes 2 parameters, got 3",
        ),
        (
            "MF1='cheap':'trimf',[0 5 10]",
            "MF1='cheap':'trimf',[5 0 10]",
            "line 33: triangle needs a <= b <= c, got [5.0, 0.0, 10.0]",
        ),
        ("NumMFs=2", "NumMFs=3", "line 25: NumMFs=3 but 2 MF lines follow"),
        ("Range=[0 30]", "Range=[30 0]", "line 31: empty or reversed Range [30 0]"),
    ],
)
def test_refusals_name_the_line(tmp_path, old, new, message):
    assert old in TIPPER
    path = _write(tmp_path, TIPPER.replace(old, new, 1))
    with pytest.raises(SpecError) as info:
        load_spec(path)
    assert str(info.value).startswith(f"{path}: {message}"), str(info.value)


def test_cli_convert_and_eval(tmp_path, capsys):
    src = _write(tmp_path, TIPPER)
    out = tmp_path / "tipper.toml"
    assert main(["spec", "convert", str(src), "--out", str(out)]) == 0
    converted = load_spec(out)
    assert converted.rules == load_spec(src).rules
    assert main(["eval", "--spec", str(src), "--at", "service=5", "--at", "food=5"]) == 0
    tip = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("tip"))
    assert float(tip.split()[1]) == pytest.approx(15.0)
    assert main(["spec", "convert", "paper", "--out", str(tmp_path / "x.json")]) == 2
    assert "unknown suffix '.json'" in capsys.readouterr().err
