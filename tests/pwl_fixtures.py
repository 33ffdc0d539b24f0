# SPDX-License-Identifier: MIT
"""Fixtures of the pwl membership unit's tests: a small spec with every kind of set the
unit treats differently, its pwl configs, and a planted one-LSB error in a pwl table."""

from __future__ import annotations

import dataclasses

import numpy as np

MIXED_SPEC = """\
[fis]
name = "pwlmix"
and = "min"
implication = "min"
aggregation = "max"
defuzz = "centroid"
resolution = 101

[[inputs]]
name = "a"
unit = "deg"
range = [-4, 4]

[inputs.sets]
N = ["trapezoid", -4, -4, -2.3, 0.1]
Z = ["gaussian", 0.2, 1.1]
P = ["triangle", -0.3, 2.05, 4]

[[inputs]]
name = "b"
unit = "deg"
range = [-4, 4]

[inputs.sets]
N = ["triangle", -4, -3, 0.7]
Z = ["gbell", 1.3, 2.5, -0.1]
P = ["trapezoid", 0, 1.9, 3.1, 4]

[[outputs]]
name = "y"
unit = "rpm"
range = [-8, 8]

[outputs.sets]
N = ["triangle", -8, -4, 0]
Z = ["triangle", -4, 0, 4]
P = ["triangle", 0, 4, 8]

[rules]
columns = ["a", "b", "y"]
rows = [
  ["N", "N", "N"], ["N", "Z", "N"], ["N", "P", "Z"],
  ["Z", "N", "N"], ["Z", "Z", "Z"], ["Z", "P", "P"],
  ["P", "N", "Z"], ["P", "Z", "P"], ["P", "P", "P"],
]
"""

MIXED_CONFIG = """\
[fixed]
name = "pwlmix-{arch}"
architecture = "{arch}"
membership_unit = "pwl"

[formats]
input = "{input}"
membership = "uQ1.6"
strength = "uQ1.6"
output = "sQ4.3"

[rounding]
constants = "{constants}"
divide = "half-even"

[accumulators]
numerator_bits = 24
denominator_bits = 14
"""


def write_mixed(folder, *, arch="wavg", input_fmt="sQ3.4", constants="half-up"):
    """``pwlmix.toml`` (triangles, trapezoids, a gaussian, a gbell; 2 inputs x 3 sets) and
    its pwl config (8-bit inputs by default); returns both paths."""
    spec = folder / "pwlmix.toml"
    spec.write_text(MIXED_SPEC)
    text = MIXED_CONFIG.format(arch=arch, input=input_fmt, constants=constants)
    if arch == "centroid":
        text += "\n[centroid]\nsamples = 16\nlanes = 2\n"
    config = folder / f"pwlmix-{arch}.toml"
    config.write_text(text)
    return spec, config


def planted_pwl(c, input_index=0, set_index=1, word=-20):
    """``c`` with one pwl offset raised by one membership LSB (the segment holding ``word``;
    default: the gaussian of input a at -1.25, where 135 of the 65,536 8-bit pairs change)."""
    table = c.membership_pwl[input_index][set_index]
    j = int(np.searchsorted(table.starts, word, side="right")) - 1
    offsets = list(table.offsets)
    offsets[j] += 1 << table.shift
    bad = dataclasses.replace(table, offsets=tuple(offsets))
    tables = list(c.membership_pwl[input_index])
    tables[set_index] = bad
    pwl = list(c.membership_pwl)
    pwl[input_index] = tuple(tables)
    return dataclasses.replace(c, membership_pwl=tuple(pwl))
