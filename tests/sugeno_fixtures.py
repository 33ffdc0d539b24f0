# SPDX-License-Identifier: MIT
"""Small Sugeno specs and configs (2 inputs x 3 sets, 8-bit inputs) shared by
tests/test_fixed_sugeno.py and tests/test_cosim_sugeno.py: zero order wtaver, first order
wtaver (linear and constant sets mixed) and first order wtsum (gaussian inputs, so that the
strength sum exceeds 1 and the output saturates to its format at some inputs)."""

from __future__ import annotations

from pathlib import Path

_HEAD = """\
[fis]
name = "{name}"
type = "sugeno"
and = "min"
defuzz = "{defuzz}"

[[inputs]]
name = "a"
range = [-4, 4]
[inputs.sets]
{sets}

[[inputs]]
name = "b"
range = [-4, 4]
[inputs.sets]
{sets}

[[outputs]]
name = "y"
range = [{lo}, {hi}]
[outputs.sets]
{outs}

[rules]
columns = ["a", "b", "y"]
rows = [
  ["N", "N", "{r0}"], ["N", "Z", "{r1}"], ["N", "P", "{r2}"],
  ["Z", "N", "{r3}"], ["Z", "Z", "{r4}"], ["Z", "P", "{r5}"],
  ["P", "N", "{r6}"], ["P", "Z", "{r7}"], ["P", "P", "{r8}"],
]
"""

_LINEAR_SETS = """\
N = ["trapezoid", -4, -4, -2, 0]
Z = ["triangle", -2, 0, 2]
P = ["trapezoid", 0, 2, 4, 4]"""

_GAUSS_SETS = """\
N = ["gaussian", -3, 1.6]
Z = ["gaussian", 0, 1.6]
P = ["gaussian", 3, 1.6]"""

_ZERO_OUTS = """\
NB = ["constant", -6]
NS = ["constant", -1.5]
Z = ["constant", 0]
PS = ["constant", 2.25]
PB = ["constant", 7]"""

_FIRST_OUTS = """\
L1 = ["linear", 1.5, -0.75, 1]
L2 = ["linear", -0.5, 2, 0.3]
L3 = ["linear", 0.25, 0.125, -2.2]
C = ["constant", 3.1]"""

ZERO_RULES = ("NB", "NS", "Z", "NS", "Z", "PS", "Z", "PS", "PB")
FIRST_RULES = ("L1", "L2", "C", "L3", "C", "L1", "L2", "L3", "L1")

SPECS = {
    "sug0": dict(defuzz="wtaver", sets=_LINEAR_SETS, outs=_ZERO_OUTS, rules=ZERO_RULES),
    "sug1": dict(defuzz="wtaver", sets=_LINEAR_SETS, outs=_FIRST_OUTS, rules=FIRST_RULES),
    # output range [-4, 4] in sQ3.4: levels up to 10 and sums up to ~14 saturate at 7.9375
    "sug1sum": dict(
        defuzz="wtsum", sets=_GAUSS_SETS, outs=_FIRST_OUTS, rules=FIRST_RULES, lo=-4, hi=4
    ),
}

CONFIG = """\
[fixed]
name = "{name}-q8"
architecture = "sugeno"

[formats]
input = "sQ3.4"
membership = "uQ1.6"
strength = "uQ1.6"
output = "{output}"

[rounding]
divide = "half-even"
linear = "half-up"

[accumulators]
numerator_bits = 22
denominator_bits = 11
"""


#: First order with an input that has no sets (MATLAB allows it in a Sugeno system): ``b``
#: enters the linear levels only, every rule has ``-`` for it.
LINEAR_ONLY_INPUT = """\
[fis]
name = "sug1b"
type = "sugeno"
defuzz = "wtaver"

[[inputs]]
name = "a"
range = [-4, 4]
[inputs.sets]
N = ["trapezoid", -4, -4, -2, 0]
Z = ["triangle", -2, 0, 2]
P = ["trapezoid", 0, 2, 4, 4]

[[inputs]]
name = "b"
range = [-2, 2]
sets = {}

[[outputs]]
name = "y"
range = [-8, 8]
[outputs.sets]
L1 = ["linear", 1.5, -0.75, 1]
C = ["constant", 2]
L2 = ["linear", -0.5, 2, 0.3]

[rules]
columns = ["a", "b", "y"]
rows = [["N", "-", "L1"], ["Z", "-", "C"], ["P", "-", "L2"]]
"""


def spec_text(name: str) -> str:
    if name == "sug1b":
        return LINEAR_ONLY_INPUT
    d = SPECS[name]
    rules = {f"r{k}": v for k, v in enumerate(d["rules"])}
    return _HEAD.format(
        name=name,
        defuzz=d["defuzz"],
        sets=d["sets"],
        outs=d["outs"],
        lo=d.get("lo", -8),
        hi=d.get("hi", 8),
        **rules,
    )


def write_sugeno(folder: Path, name: str, extra_config: str = "") -> tuple[Path, Path]:
    """Write ``<name>.toml`` and ``<name>-q8.toml`` into ``folder``; return both paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    spec = folder / f"{name}.toml"
    spec.write_text(spec_text(name))
    config = folder / f"{name}-q8.toml"
    output = "sQ3.4" if SPECS.get(name, {}).get("hi", 8) == 4 else "sQ4.3"
    config.write_text(CONFIG.format(name=name, output=output) + extra_config)
    return spec, config
