# SPDX-License-Identifier: MIT
"""Shared fixtures of the tests/test_hw_*.py files: a tiny spec + configs (fast to emit,
lint and synthesise) and helpers to load constants."""

from __future__ import annotations

from pathlib import Path

TINY_SPEC = """\
[fis]
name = "tiny"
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
N = ["trapezoid", -4, -4, -2, 0]
Z = ["triangle", -2, 0, 2]
P = ["trapezoid", 0, 2, 4, 4]

[[inputs]]
name = "b"
unit = "deg"
range = [-4, 4]

[inputs.sets]
N = ["trapezoid", -4, -4, -2, 0]
Z = ["triangle", -2, 0, 2]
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
columns = ["a", "b", "y"]
rows = [
  ["N", "N", "N"], ["N", "Z", "N"], ["N", "P", "Z"],
  ["Z", "N", "N"], ["Z", "Z", "Z"], ["Z", "P", "P"],
  ["P", "N", "Z"], ["P", "Z", "P"], ["P", "P", "P"],
]
"""

_CONFIG = """\
[fixed]
name = "tiny-{arch}"
architecture = "{arch}"

[formats]
input = "{input}"
membership = "uQ1.4"
strength = "uQ1.4"
output = "sQ4.3"

[rounding]
constants = "half-up"
and_prod = "half-up"
strength = "half-up"
implication = "half-up"
divide = "{divide}"

[saturation]
input = "clamp"
output = "clamp"

[accumulators]
numerator_bits = 20
denominator_bits = 12
"""


def write_tiny(
    folder: Path,
    *,
    arch: str,
    input_fmt: str = "sQ3.2",
    divide: str = "half-even",
    dont_care: bool = False,
) -> tuple[Path, Path]:
    """Write ``tiny.toml`` and ``tiny-<arch>.toml`` into ``folder``; return both paths.

    ``dont_care`` adds a rule with a don't-care antecedent (``Z, -``), which makes the wavg
    core use its dense front end (every rule evaluated) instead of the sparse window."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    spec = folder / "tiny.toml"
    text = TINY_SPEC
    if dont_care:
        text = text.replace('["P", "P", "P"],\n]', '["P", "P", "P"], ["Z", "-", "P"],\n]')
        assert '"-"' in text
    spec.write_text(text)
    text = _CONFIG.format(arch=arch, input=input_fmt, divide=divide)
    if arch == "centroid":
        text += "\n[centroid]\nsamples = 16\nlanes = 2\n"
    config = folder / f"tiny-{arch}.toml"
    config.write_text(text)
    return spec, config


def constants_for(spec_path, config_path):
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(str(spec_path))
    return build_constants(spec, load_fixed_config(str(config_path), spec))
