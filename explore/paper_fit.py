# SPDX-License-Identifier: MIT
"""The Table 3-consistent set shapes that come closest to Table 4, found by an optimiser.

Figure 5 draws one family of seven sets, used for both inputs and (scaled by 1050/30)
for every output: variant A's reading. Table 3 gives each set a crisp range. Two
families of shapes are searched:

* ``inside``: a set's support lies inside its Table 3 range: NS and PS any trapezoid
  (triangles included) inside [-10, 0] and [0, 10];
* ``exact``: Table 3's ranges *are* the supports (variant A's reading): NS and PS
  trapezoids with their feet at -10, 0 and 0, 10, the core anywhere between.

In both, Z ("0") is a triangle peaking at 0 with its feet inside [-10, 10], where its
neighbours end. At Table 4's input (-3.2°, 1.7°) only NS, Z and PS can be non-zero (NM
lies in [-25, -5], PM in [5, 25]) and only their output sets are concluded by the rules
that fire, so NL, NM, PM and PL stay as in variant A: they cannot change the fit.

The search is scipy's ``differential_evolution`` (seeded, a bounded number of
evaluations) over 10 shape parameters in [0, 1], minimising the rms difference from
Table 4 as the float engine (:func:`octofuzz.golden.reference.infer`) computes it.
:func:`plausibility` then checks the shapes found against what Table 3 and a
stabilizer need.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from octofuzz.golden.paper_numbers import (
    TABLE3_RANGES,
    TABLE4_INPUT,
    VARIANT_A_SETS,
    rms_to_table4,
    scaled_sets,
    spec_with_sets,
)
from octofuzz.golden.spec import FisSpec

__all__ = [
    "FAMILIES",
    "N_PARAMS",
    "FitResult",
    "shapes_from",
    "fit_spec",
    "fit_table4",
    "plausibility",
]

#: The two readings of Table 3 searched (see the module docstring).
FAMILIES = ("inside", "exact")
#: NS trapezoid (4), Z feet (2), PS trapezoid (4); ``exact`` ignores the NS/PS feet.
N_PARAMS = 10
_Z_MIN_FOOT_DEG = 0.05  # Z's feet stay this far from its peak (a triangle, not a spike)
#: A step larger than this between control-surface samples 0.01° apart is a jump, rpm
#: (1000 rpm/deg: half the output range within one degree).
JUMP_RPM = 10.0
#: Z narrower than this (support, degrees) is a near-singleton.
NARROW_DEG = 1.0
_GRID = np.round(np.linspace(-30.0, 30.0, 6001), 6)  # 0.01° samples of the input range


def _inside(unit: np.ndarray, lo: float, hi: float) -> tuple[float, ...]:
    return tuple(float(v) for v in lo + (hi - lo) * np.sort(unit))


def _trapezoid(unit: np.ndarray, name: str, family: str) -> tuple:
    lo, hi = TABLE3_RANGES[name]
    if family == "exact":
        return ("trapezoid", lo, *_inside(unit[1:3], lo, hi), hi)
    return ("trapezoid", *_inside(unit, lo, hi))


def shapes_from(x, family: str = "inside") -> tuple[tuple, ...]:
    """Parameters in [0, 1]^10 -> the seven input sets (NL..PL) of ``family``."""
    if family not in FAMILIES:
        raise ValueError(f"family {family!r}: expected one of {FAMILIES}")
    x = np.asarray(x, dtype=float)
    z_lo = -_Z_MIN_FOOT_DEG - (10.0 - _Z_MIN_FOOT_DEG) * float(x[4])
    z_hi = _Z_MIN_FOOT_DEG + (10.0 - _Z_MIN_FOOT_DEG) * float(x[5])
    a = VARIANT_A_SETS
    ns = _trapezoid(x[0:4], "NS", family)
    ps = _trapezoid(x[6:10], "PS", family)
    return (a[0], a[1], ns, ("triangle", z_lo, 0.0, z_hi), ps, a[5], a[6])


def fit_spec(base: FisSpec, x, family: str = "inside") -> FisSpec:
    """``base`` with the sets of parameters ``x`` (inputs, and outputs scaled by 35)."""
    ins = shapes_from(x, family)
    return spec_with_sets(base, f"fit-{family}", ins, scaled_sets(ins))


@dataclass(frozen=True)
class FitResult:
    """Best parameters found, their spec, rms difference (rpm) and evaluations spent."""

    family: str
    x: np.ndarray
    spec: FisSpec
    rms_rpm: float
    evaluations: int
    seed: int


def fit_table4(
    base: FisSpec, *, family: str = "inside", budget: int = 2000, seed: int = 0
) -> FitResult:
    """Differential evolution over ``family`` with at most ``budget`` engine evaluations."""
    from scipy.optimize import differential_evolution

    popsize = 10  # per parameter: 100 candidates per generation
    maxiter = max(0, budget // (popsize * N_PARAMS) - 1)
    res = differential_evolution(
        lambda x: rms_to_table4(fit_spec(base, x, family)),
        [(0.0, 1.0)] * N_PARAMS,
        popsize=popsize,
        maxiter=maxiter,
        seed=seed,
        polish=False,
        tol=0.0,
        init="latinhypercube",
    )
    spec = fit_spec(base, res.x, family)
    return FitResult(family, np.asarray(res.x), spec, rms_to_table4(spec), int(res.nfev), seed)


def plausibility(spec: FisSpec) -> tuple[bool, list[str]]:
    """Is ``spec``'s set family a plausible reading of Table 3? (verdict, one fact a line).

    Plausible when, on 0.01° grids: every input in [-30, 30] fires a rule; NS and PS
    are non-zero over their whole Table 3 range (what a "crisp range" says) and Z is at
    least :data:`NARROW_DEG` wide; the control surface along the two lines through
    Table 4's input never steps more than :data:`JUMP_RPM` between neighbouring samples.
    """
    from octofuzz.golden.membership import membership
    from octofuzz.golden.reference import infer

    var = spec.inputs[0]
    mu = np.stack([membership(fs, _GRID) for fs in var.sets])
    facts, ok = [], True
    uncovered = _GRID[mu.max(axis=0) <= 0.0]
    if uncovered.size:
        ok = False
        facts.append(
            f"{uncovered.size} of {_GRID.size} input samples (0.01 deg apart, between "
            f"{uncovered.min():+.2f} and {uncovered.max():+.2f} deg) fire no rule"
        )
    else:
        facts.append("every input in [-30, 30] deg fires a rule")
    for name in ("NS", "PS"):
        lo, hi = TABLE3_RANGES[name]
        inner = (_GRID > lo) & (_GRID < hi)
        share = float(np.mean(mu[var.set_index(name)][inner] > 0.0))
        if share < 1.0:
            ok = False
        facts.append(
            f"{name} is non-zero on {100 * share:.0f} % of its Table 3 range [{lo:g}, {hi:g}]"
        )
    z = var.sets[var.set_index("Z")]
    zmu = [float(membership(z, np.array([v]))[0]) for v in TABLE4_INPUT]
    width = z.params[2] - z.params[0]
    if width < NARROW_DEG:
        ok = False
    facts.append(
        f"Z = triangle({z.params[0]:.3f}, 0, {z.params[2]:.3f}), {width:.2f} deg wide: "
        f"Z(-3.2) = {zmu[0]:.3f}, Z(1.7) = {zmu[1]:.3f}"
    )
    line = np.round(np.linspace(-10.0, 10.0, 2001), 6)
    t0, p0 = TABLE4_INPUT
    rows = np.concatenate(
        [
            np.column_stack([np.full_like(line, t0), line]),
            np.column_stack([line, np.full_like(line, p0)]),
        ]
    )
    out = infer(spec, rows).outputs
    steps = np.abs(np.diff(out.reshape(2, line.size, -1), axis=1))
    worst = float(steps.max())
    where = np.unravel_index(int(steps.argmax()), steps.shape)
    axis = ("dphi", "dtheta")[where[0]]
    at = line[where[1]]
    kind = "a jump: a discontinuous stabilizer" if worst > JUMP_RPM else "no jump"
    if worst > JUMP_RPM:
        ok = False
    facts.append(
        f"largest control-surface step between samples 0.01 deg apart: {worst:.2f} rpm "
        f"({spec.output_names[where[2]]} at {axis} = {at:+.2f} deg; {kind})"
    )
    return ok, facts
