# SPDX-License-Identifier: MIT
"""The Table 3-consistent set shapes that come closest to Table 4, found by an optimiser.

Figure 5 draws one family of seven sets, used for both inputs and (scaled by 1050/30)
for every output: variant A's reading. Table 3 gives each set a crisp range; a shape is
*Table 3-consistent* here when its support lies inside that range: NS and PS any
trapezoid (triangles included) inside [-10, 0] and [0, 10]; Z ("0") a triangle peaking
at 0 with its feet inside [-10, 10], where its neighbours end. At Table 4's input
(-3.2°, 1.7°) only NS, Z and PS can be non-zero (NM lies in [-25, -5], PM in [5, 25]) and
only their output sets are concluded by the rules that fire, so NL, NM, PM and PL stay
as in variant A: they cannot change the fit.

The search is scipy's ``differential_evolution`` (seeded, bounded number of
evaluations) over the 10 shape parameters, minimising the rms difference from Table 4
as computed by the float engine (:func:`golden.reference.infer`), once over every
Table 3-consistent shape and once (``gap_free``) over those with which every input
fires a rule and no set is a near-singleton. :func:`plausibility` then checks the
shapes found against what a stabilizer needs (no input that fires no rule, a
continuous control surface, no near-singleton set).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from golden.paper_numbers import (
    TABLE3_RANGES,
    TABLE4_INPUT,
    VARIANT_A_SETS,
    rms_to_table4,
    scaled_sets,
    spec_with_sets,
)
from golden.spec import FisSpec, FuzzySet

__all__ = ["N_PARAMS", "FitResult", "shapes_from", "fit_spec", "fit_table4", "plausibility"]

#: NS trapezoid (4), Z feet (2), PS trapezoid (4).
N_PARAMS = 10
_Z_MIN_FOOT_DEG = 0.05  # Z's feet stay this far from its peak (a triangle, not a spike)
#: A step larger than this between control-surface samples 0.01° apart is a jump, rpm.
JUMP_RPM = 10.0
#: A set whose support is narrower than this is a near-singleton, degrees.
NARROW_DEG = 1.0
_NAMES = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
_COVER_GRID = np.round(np.linspace(-30.0, 30.0, 6001), 6)


def _inside(unit: np.ndarray, lo: float, hi: float) -> tuple[float, ...]:
    return tuple(float(v) for v in lo + (hi - lo) * np.sort(unit))


def shapes_from(x) -> tuple[tuple, ...]:
    """Parameters in [0, 1]^10 -> the seven input sets (NL..PL), Table 3-consistent."""
    x = np.asarray(x, dtype=float)
    ns = ("trapezoid", *_inside(x[0:4], *TABLE3_RANGES["NS"]))
    z_lo = -_Z_MIN_FOOT_DEG - (10.0 - _Z_MIN_FOOT_DEG) * float(x[4])
    z_hi = _Z_MIN_FOOT_DEG + (10.0 - _Z_MIN_FOOT_DEG) * float(x[5])
    z = ("triangle", z_lo, 0.0, z_hi)
    ps = ("trapezoid", *_inside(x[6:10], *TABLE3_RANGES["PS"]))
    a = VARIANT_A_SETS
    return (a[0], a[1], ns, z, ps, a[5], a[6])


def fit_spec(base: FisSpec, x) -> FisSpec:
    """``base`` with the sets of parameters ``x`` (inputs, and outputs scaled by 35)."""
    ins = shapes_from(x)
    return spec_with_sets(base, "fit", ins, scaled_sets(ins))


@dataclass(frozen=True)
class FitResult:
    """Best parameters found, their spec, rms difference (rpm) and evaluations spent."""

    x: np.ndarray
    spec: FisSpec
    rms_rpm: float
    evaluations: int
    seed: int
    gap_free: bool


def _defects(ins) -> float:
    """Fraction of [-30, 30] (0.01° samples) in no input set, plus one per narrow set."""
    from golden.membership import membership

    sets = [FuzzySet(n, d[0], tuple(d[1:])) for n, d in zip(_NAMES, ins, strict=True)]
    mu = np.stack([membership(fs, _COVER_GRID) for fs in sets])
    narrow = sum(d[-1] - d[1] < NARROW_DEG for d in ins)
    return float(np.mean(mu.max(axis=0) <= 0.0)) + narrow


def fit_table4(
    base: FisSpec, *, budget: int = 2000, seed: int = 0, gap_free: bool = False
) -> FitResult:
    """Differential evolution with at most ``budget`` engine evaluations.

    ``gap_free``: only shapes with which every input fires a rule and every set is at
    least :data:`NARROW_DEG` wide count (a penalty of 1000 rpm per defect otherwise).
    """
    from scipy.optimize import differential_evolution

    popsize = 10  # per parameter: 100 candidates per generation
    per_generation = popsize * N_PARAMS
    maxiter = max(0, budget // per_generation - 1)

    def cost(x):
        penalty = 1000.0 * _defects(shapes_from(x)) if gap_free else 0.0
        return rms_to_table4(fit_spec(base, x)) + penalty

    res = differential_evolution(
        cost,
        [(0.0, 1.0)] * N_PARAMS,
        popsize=popsize,
        maxiter=maxiter,
        seed=seed,
        polish=False,
        tol=0.0,
        init="latinhypercube",
    )
    spec = fit_spec(base, res.x)
    return FitResult(np.asarray(res.x), spec, rms_to_table4(spec), int(res.nfev), seed, gap_free)


def plausibility(spec: FisSpec) -> tuple[bool, list[str]]:
    """Is ``spec``'s input family a plausible stabilizer? (verdict, one fact per line).

    Checked on 0.01° grids: every input in [-30, 30] is in some set (else no rule fires);
    the control surface has no jump (> :data:`JUMP_RPM` between neighbouring samples)
    along the two lines through Table 4's input; no set narrower than :data:`NARROW_DEG`.
    """
    from golden.membership import membership
    from golden.reference import infer

    var = spec.inputs[0]
    grid = _COVER_GRID
    mu = np.stack([membership(fs, grid) for fs in var.sets])
    facts, ok = [], True
    uncovered = grid[mu.max(axis=0) <= 0.0]
    if uncovered.size:
        ok = False
        facts.append(
            f"{uncovered.size} of {grid.size} input samples fire no rule "
            f"(between {uncovered.min():+.2f} and {uncovered.max():+.2f} deg)"
        )
    else:
        facts.append("every input in [-30, 30] deg fires a rule")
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
    if worst > JUMP_RPM:
        ok = False
        facts.append(
            f"the control surface jumps {worst:.1f} rpm between {axis} = {at:+.2f} and "
            f"{at + 0.01:+.2f} deg ({spec.output_names[where[2]]}): a discontinuous stabilizer"
        )
    else:
        facts.append(
            f"largest control-surface step between samples 0.01 deg apart: {worst:.2f} rpm"
        )
    for fs in var.sets:
        width = fs.params[-1] - fs.params[0]
        if width < NARROW_DEG:
            ok = False
            facts.append(f"{fs.name} is {width:.3f} deg wide: a near-singleton")
    z = var.sets[var.set_index("Z")]
    zmu = [float(membership(z, np.array([v]))[0]) for v in TABLE4_INPUT]
    facts.append(
        f"Z = triangle({z.params[0]:.3f}, 0, {z.params[2]:.3f}): Z(-3.2) = {zmu[0]:.3f}, "
        f"Z(1.7) = {zmu[1]:.3f}"
    )
    return ok, facts
