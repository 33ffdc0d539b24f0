# SPDX-License-Identifier: MIT
"""Valid files for the reader tests (bad-input tables and fuzzing): a small spec as TOML and
as MATLAB ``.fis``, a fixed-point config for it, an input CSV. Each test mutates them."""

from __future__ import annotations

SPEC = """\
[fis]
name = "small"
resolution = 101

[[inputs]]
name = "a"
unit = "deg"
range = [-1, 1]
[inputs.sets]
N = ["triangle", -1, -1, 0]
P = ["triangle", 0, 1, 1]

[[inputs]]
name = "b"
range = [-1, 1]
[inputs.sets]
N = ["gaussian", -1, 0.5]
P = ["gbell", 0.5, 2, 1]

[[outputs]]
name = "y"
range = [-1, 1]
[outputs.sets]
N = ["trapezoid", -1, -1, -0.5, 0]
P = ["triangle", 0, 1, 1]

[rules]
columns = ["a", "b", "y"]
rows = [["N", "N", "N"], ["N", "P", "P"], ["P", "-", "P"]]
"""

FIS = """\
[System]
Name='small'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='a'
Range=[-1 1]
NumMFs=2
MF1='N':'trimf',[-1 -1 0]
MF2='P':'trimf',[0 1 1]

[Input2]
Name='b'
Range=[-1 1]
NumMFs=2
MF1='N':'gaussmf',[0.5 -1]
MF2='P':'gbellmf',[0.5 2 1]

[Output1]
Name='y'
Range=[-1 1]
NumMFs=2
MF1='N':'trapmf',[-1 -1 -0.5 0]
MF2='P':'trimf',[0 1 1]

[Rules]
1 1, 1 (1) : 1
1 2, 2 (1) : 1
2 0, 2 (1) : 1
"""

CONFIG = """\
[fixed]
name = "small-q"
architecture = "wavg"

[formats]
input = "sQ1.6"
output = "sQ1.8"
membership = "uQ1.8"
strength = "uQ1.8"

[accumulators]
numerator_bits = 32
denominator_bits = 16
"""

CSV = "a,b\n0.25,-0.5\n-1,1\n"


def rename_input_b(name: str) -> str:
    """:data:`SPEC` with input ``b`` called ``name`` (its rule column too)."""
    return SPEC.replace('name = "b"', f'name = "{name}"').replace(
        '"a", "b", "y"', f'"a", "{name}", "y"'
    )


def rename_output_y(name: str) -> str:
    """:data:`SPEC` with output ``y`` called ``name``."""
    return SPEC.replace('name = "y"', f'name = "{name}"').replace(
        '"a", "b", "y"', f'"a", "b", "{name}"'
    )
