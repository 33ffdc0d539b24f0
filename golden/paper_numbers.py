# SPDX-License-Identifier: MIT
"""The paper's published numbers (Table 4) and the Figure-5 interpretations tried against them.

Table 4 gives the eight rotor-speed changes at ``dtheta = -3.2 deg, dphi = 1.7 deg``.
Figure 5 (the membership functions) carries no numbers, so the built-in spec
``paper`` is one interpretation of Table 3; :data:`FIGURE5_VARIANTS` lists the
others tried, each as input sets + output sets (same names NL..PL, same rules),
and :func:`variant_spec` builds the corresponding spec. ``octofuzz paper
--variants`` prints them all; ``docs/paper.md`` records the result.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from octofuzz.golden.spec import FisSpec, FuzzySet

__all__ = [
    "TABLE4_INPUT",
    "TABLE4_RPM",
    "TABLE4_RAD_S",
    "RPM_TO_RAD_S",
    "FIGURE5_VARIANTS",
    "variant_spec",
    "spec_with_sets",
    "table4_rows",
    "rms_to_table4",
    "TABLE3_RANGES",
    "VARIANT_A_SETS",
    "scaled_sets",
]

#: Table 4's input (degrees), in the spec's input order (dtheta, dphi).
TABLE4_INPUT = (-3.2, 1.7)
#: Table 4, rpm column, in the order of the spec's outputs.
TABLE4_RPM = {
    "dW1R": 2.62,
    "dW1L": 120.0,
    "dW2R": 116.0,
    "dW2L": -5.05,
    "dW3R": -2.62,
    "dW3L": -120.0,
    "dW4R": -116.0,
    "dW4L": 5.05,
}
#: Table 4, rad/s column as printed (note 120 rpm is 12.566 rad/s, not 12.552).
TABLE4_RAD_S = {
    "dW1R": 0.274,
    "dW1L": 12.552,
    "dW2R": 12.1336,
    "dW2L": -0.528,
    "dW3R": -0.274,
    "dW3L": -12.552,
    "dW4R": -12.1336,
    "dW4L": 0.528,
}
RPM_TO_RAD_S = 2 * math.pi / 60

_NAMES = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
_OUT_SCALE = 1050 / 30  # rpm per degree: output sets = input sets scaled to +-1050
#: Table 3: each set's crisp range, degrees (Z is given as the single value 0).
TABLE3_RANGES = {
    "NL": (-30.0, -20.0),
    "NM": (-25.0, -5.0),
    "NS": (-10.0, 0.0),
    "Z": (0.0, 0.0),
    "PS": (0.0, 10.0),
    "PM": (5.0, 25.0),
    "PL": (20.0, 30.0),
}

_A = (
    ("trapezoid", -30, -30, -25, -20),
    ("triangle", -25, -15, -5),
    ("triangle", -10, -5, 0),
    ("triangle", -5, 0, 5),
    ("triangle", 0, 5, 10),
    ("triangle", 5, 15, 25),
    ("trapezoid", 20, 25, 30, 30),
)


#: Variant A (the built-in spec's input sets), NL..PL as (shape, params...).
VARIANT_A_SETS = _A


def scaled_sets(defs, k=_OUT_SCALE):
    """Input sets (degrees) scaled to output sets (rpm): Figure 5 serves both phases."""
    return tuple((d[0], *(v * k for v in d[1:])) for d in defs)


def _with(defs, index, new):
    out = list(defs)
    out[index] = new
    return tuple(out)


_scaled = scaled_sets


_NO_SHOULDERS = _with(_with(_A, 0, ("triangle", -30, -25, -20)), 6, ("triangle", 20, 25, 30))
_CORES = (
    ("trapezoid", -35, -30, -20, -15),
    ("trapezoid", -30, -25, -5, 0),
    ("trapezoid", -15, -10, 0, 5),
    ("triangle", -5, 0, 5),
    ("trapezoid", -5, 0, 10, 15),
    ("trapezoid", 0, 5, 25, 30),
    ("trapezoid", 15, 20, 30, 35),
)
_EVEN_IN = (
    ("trapezoid", -30, -30, -30, -20),
    *(("triangle", c - 10, c, c + 10) for c in (-20, -10, 0, 10, 20)),
    ("trapezoid", 20, 30, 30, 30),
)
_SIGMA = 10 / (2 * math.sqrt(2 * math.log(2)))  # full width at half maximum = 10 deg
_GAUSS = tuple(("gaussian", c, _SIGMA) for c in (-30, -20, -10, 0, 10, 20, 30))

#: name -> (what it assumes, input sets, output sets); sets as (shape, params...) NL..PL.
FIGURE5_VARIANTS: dict[str, tuple[str, tuple, tuple]] = {
    "A": (
        "built-in `paper`: Table 3 ranges are supports, triangles peaking mid-range, NL/PL "
        "shoulders to +-30, Z = triangle(-5, 0, 5); outputs = inputs x 35",
        _A,
        _scaled(_A),
    ),
    "B": (
        "A with Z a singleton at 0 (inputs and outputs), as Table 3 literally says",
        _with(_A, 3, ("singleton", 0)),
        _with(_scaled(_A), 3, ("singleton", 0)),
    ),
    "C": (
        "A without shoulders: NL = triangle(-30, -25, -20), PL mirrored (+-30 fires nothing)",
        _NO_SHOULDERS,
        _scaled(_NO_SHOULDERS),
    ),
    "D": ("Table 3 ranges are CORES (membership 1), 5-deg feet", _CORES, _scaled(_CORES)),
    "E": (
        "A with a wide Z = triangle(-10, 0, 10)",
        _with(_A, 3, ("triangle", -10, 0, 10)),
        _scaled(_with(_A, 3, ("triangle", -10, 0, 10))),
    ),
    "F": ("A inputs; outputs with Z a singleton at 0", _A, _with(_scaled(_A), 3, ("singleton", 0))),
    "G": (
        "A inputs; outputs = seven evenly spaced triangles over +-1050 (MATLAB default)",
        _A,
        _scaled(_EVEN_IN),
    ),
    "H": (
        "inputs and outputs = seven evenly spaced triangles (MATLAB default)",
        _EVEN_IN,
        _scaled(_EVEN_IN),
    ),
    "I": (
        "seven gaussians, centres -30..30 step 10, FWHM 10 deg; outputs x 35",
        _GAUSS,
        _scaled(_GAUSS),
    ),
    "K": (
        "A with a narrow Z = triangle(-2, 0, 2) on the inputs only",
        _with(_A, 3, ("triangle", -2, 0, 2)),
        _scaled(_A),
    ),
}


def _sets(defs) -> tuple[FuzzySet, ...]:
    return tuple(
        FuzzySet(n, d[0], tuple(float(v) for v in d[1:])) for n, d in zip(_NAMES, defs, strict=True)
    )


def spec_with_sets(base: FisSpec, name: str, ins, outs) -> FisSpec:
    """``base`` (the paper spec) with input sets ``ins`` and output sets ``outs`` (NL..PL)."""
    return dataclasses.replace(
        base,
        name=f"{base.name}-figure5-{name}",
        inputs=tuple(dataclasses.replace(v, sets=_sets(ins)) for v in base.inputs),
        outputs=tuple(dataclasses.replace(v, sets=_sets(outs)) for v in base.outputs),
        source=f"{base.source}#figure5-{name}",
    )


def variant_spec(base: FisSpec, name: str) -> FisSpec:
    """``base`` (the paper spec) with the sets of Figure-5 variant ``name``."""
    _, ins, outs = FIGURE5_VARIANTS[name]
    return spec_with_sets(base, name, ins, outs)


def rms_to_table4(spec: FisSpec) -> float:
    """Root-mean-square difference (rpm) from Table 4 over the eight outputs."""
    got = table4_rows(spec)
    return math.sqrt(sum((e - p) ** 2 for _, p, e in got) / len(got))


def table4_rows(spec: FisSpec) -> list[tuple[str, float, float]]:
    """``(output, paper rpm, engine rpm)`` at Table 4's input, in the spec's output order."""
    from octofuzz.golden.reference import infer

    result = infer(spec, np.array([TABLE4_INPUT]))
    return [
        (name, TABLE4_RPM[name], float(result.outputs[0, j]))
        for j, name in enumerate(spec.output_names)
    ]
