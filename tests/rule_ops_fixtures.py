# SPDX-License-Identifier: MIT
"""A small spec with OR rules, NOT and rule weights (issue 17), and 8-bit configs for both
architectures: shared by the golden tests and the cosimulations."""

from __future__ import annotations

import tomllib

OPS_SPEC = """\
[fis]
name = "ops"
and = "{and_method}"
or = "{or_method}"
implication = "min"
aggregation = "max"
defuzz = "centroid"
resolution = 401

[[inputs]]
name = "a"
unit = "deg"
range = [-4, 4]
[inputs.sets]
N = ["trapezoid", -4, -4, -2, 0]
Z = ["triangle", -2.5, 0, 2]
P = ["gaussian", 3, 1.1]

[[inputs]]
name = "b"
unit = "deg"
range = [-4, 4]
[inputs.sets]
N = ["trapezoid", -4, -4, -1.5, 0.5]
Z = ["triangle", -2, 0, 2.5]
P = ["trapezoid", 0, 2, 4, 4]

[[outputs]]
name = "y"
unit = "rpm"
range = [-8, 8]
[outputs.sets]
N = ["triangle", -8, -4, 0]
Z = ["triangle", -4, 0, 4]
P = ["triangle", 0, 4, 8]

[rules]
columns = ["a", "b", "y", "weight", "connective"]
rows = [
  ["N", "N", "N", 1, "and"],
  ["N", "!P", "N", 0.6, "and"],
  ["Z", "Z", "Z", 1, "or"],
  ["!Z", "P", "P", 0.3, "or"],
  ["P", "-", "P", 0.9, "and"],
  ["P", "N", "Z", 1, "or"],
  ["-", "!N", "Z", 0.45, "or"],
]
"""

#: prod AND only (no OR, NOT or weights): the DSP path of the RTL front end
PROD_SPEC = (
    OPS_SPEC.split("[rules]")[0].replace('or = "{or_method}"\n', "")
    + """\
[rules]
columns = ["a", "b", "y"]
rows = [
  ["N", "N", "N"], ["N", "Z", "N"], ["N", "P", "Z"],
  ["Z", "N", "N"], ["Z", "Z", "Z"], ["Z", "P", "P"],
  ["P", "N", "Z"], ["P", "Z", "P"], ["P", "P", "P"], ["-", "Z", "Z"],
]
"""
)

OPS_CONFIG = """\
[fixed]
name = "ops-{arch}"
architecture = "{arch}"

[formats]
input = "sQ3.4"
membership = "uQ1.8"
strength = "uQ1.{g}"
output = "sQ4.3"

[rounding]
constants = "{constants}"
and_prod = "{and_prod}"
strength = "{strength}"
implication = "half-up"
divide = "half-up"
weight = "{weight}"

[accumulators]
numerator_bits = 24
denominator_bits = 14
"""


def ops_spec(and_method: str = "prod", or_method: str = "probor", *, text: str = OPS_SPEC):
    from octofuzz.golden.spec_loader import spec_from_mapping

    doc = tomllib.loads(text.format(and_method=and_method, or_method=or_method))
    return spec_from_mapping(doc, label="ops.toml")


def ops_config_text(arch: str, *, g: int = 6, rounding: str = "half-up", **modes) -> str:
    keys = {k: modes.get(k, rounding) for k in ("constants", "and_prod", "strength", "weight")}
    text = OPS_CONFIG.format(arch=arch, g=g, **keys)
    if arch == "centroid":
        text += "\n[centroid]\nsamples = 16\nlanes = 2\n"
    return text


def ops_constants(spec, arch: str, **kw):
    from octofuzz.golden.fixed import build_constants
    from octofuzz.golden.fixed.config import parse_fixed_config

    config = parse_fixed_config(tomllib.loads(ops_config_text(arch, **kw)), spec, label="ops-q8")
    return build_constants(spec, config)
