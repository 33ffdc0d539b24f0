# SPDX-License-Identifier: MIT
"""The float engine against an independent oracle: scikit-fuzzy membership functions,
aggregation written out with numpy's fmin/fmax, and ``skfuzzy.defuzz``, row by row.

Covers the paper spec and 40 random specs (every and/implication/aggregation/defuzz
combination, 1-3 inputs, 1-4 outputs, 3-9 sets of random shapes). Agreement: within
1e-4 of each output's range where a rule fires; where none fires, flag + midpoint.
A deliberately wrong engine (max instead of min) must fail the same check.
"""

from __future__ import annotations

import itertools
import types

import numpy as np
import pytest
import skfuzzy as fuzz

import octofuzz.golden.reference as reference
from octofuzz.golden.reference import infer
from octofuzz.golden.spec import FisSpec, FuzzySet, Rule, Variable
from octofuzz.golden.spec_loader import load_spec

TOL = 1e-4  # of each output's range


def oracle_mf(fs: FuzzySet, x: np.ndarray) -> np.ndarray:
    """Membership of ``fs`` at ``x`` by scikit-fuzzy (MATLAB's formula for lins, and the
    singleton by definition); also the rules oracle's (tests/test_reference_oracle_rules.py)."""
    p = fs.params
    if fs.shape == "triangle":
        return fuzz.trimf(x, list(p))
    if fs.shape == "trapezoid":
        return fuzz.trapmf(x, list(p))
    if fs.shape == "gaussian":
        return fuzz.gaussmf(x, *p)
    if fs.shape == "gbell":
        return fuzz.gbellmf(x, *p)
    if fs.shape == "sigmoid":
        return fuzz.sigmf(x, p[1], p[0])
    if fs.shape == "psigmoid":
        return fuzz.psigmf(x, p[1], p[0], p[3], p[2])
    if fs.shape == "s":
        return fuzz.smf(x, *p)
    if fs.shape == "z":
        return fuzz.zmf(x, *p)
    if fs.shape == "pi":
        return fuzz.pimf(x, *p)
    if fs.shape == "lins":  # MATLAB linsmf (a < b here)
        return np.clip((x - p[0]) / (p[1] - p[0]), 0, 1)
    if fs.shape == "singleton":
        return (x == p[0]).astype(float)
    raise AssertionError(fs.shape)


def oracle_output_mf(fs: FuzzySet, grid: np.ndarray) -> np.ndarray:
    if fs.shape != "singleton":
        return oracle_mf(fs, grid)
    y = np.zeros(grid.size)  # convention: on the nearest sample, lower one on a tie
    d = np.abs(grid - fs.params[0])
    y[np.flatnonzero(d == d.min())[0]] = 1.0
    return y


def _skfuzzy_bisector_bug(grid, mfx) -> bool:
    """skfuzzy 0.5's bisector forgets the area before an all-zero segment (accum_area = 0)."""
    seg = 0.5 * np.diff(grid) * (mfx[:-1] + mfx[1:])
    cum = np.cumsum(seg)
    index = np.flatnonzero(cum >= cum[-1] / 2)[0]
    return index > 0 and seg[index - 1] == 0 and cum[index - 1] > 0


def oracle(spec: FisSpec, x: np.ndarray):
    """Expected outputs (n, n_out) and empty mask (n, n_out); NaN where the oracle abstains."""
    lo = np.array([v.lo for v in spec.inputs])
    hi = np.array([v.hi for v in spec.inputs])
    xc = np.clip(x, lo, hi)
    n = x.shape[0]
    strengths = np.ones((n, len(spec.rules)))
    for r, rule in enumerate(spec.rules):
        for i, s in enumerate(rule.antecedents):
            if s is None:
                continue
            mu = oracle_mf(spec.inputs[i].sets[s], xc[:, i])
            if spec.and_method == "min":
                strengths[:, r] = np.fmin(strengths[:, r], mu)
            else:
                strengths[:, r] = strengths[:, r] * mu
    expected = np.full((n, len(spec.outputs)), np.nan)
    empty = np.zeros((n, len(spec.outputs)), dtype=bool)
    for j, var in enumerate(spec.outputs):
        grid = np.linspace(var.lo, var.hi, spec.resolution)
        mfs = [oracle_output_mf(fs, grid) for fs in var.sets]
        for row in range(n):
            agg = np.zeros(grid.size)
            for r, rule in enumerate(spec.rules):
                s = rule.consequents[j]
                if s is None:
                    continue
                w = strengths[row, r]
                implied = np.fmin(w, mfs[s]) if spec.implication == "min" else w * mfs[s]
                agg = np.fmax(agg, implied) if spec.aggregation == "max" else agg + implied
            if agg.sum() == 0:
                empty[row, j] = True
                continue
            if spec.defuzz == "bisector" and _skfuzzy_bisector_bug(grid, agg):
                continue
            expected[row, j] = fuzz.defuzz(grid, agg, spec.defuzz)
    return expected, empty


def check_against_oracle(spec: FisSpec, x: np.ndarray, result) -> float:
    """Largest error in units of each output's range; raises if a flag disagrees."""
    expected, empty = oracle(spec, x)
    np.testing.assert_array_equal(result.no_rule_fired, empty.any(axis=1))
    lo = np.array([v.lo for v in spec.inputs])
    hi = np.array([v.hi for v in spec.inputs])
    np.testing.assert_array_equal(result.input_saturated, (x < lo) | (x > hi))
    span = np.array([v.hi - v.lo for v in spec.outputs])
    mid = np.array([(v.hi + v.lo) / 2 for v in spec.outputs])
    np.testing.assert_array_equal(result.outputs[empty], np.broadcast_to(mid, empty.shape)[empty])
    checked = ~np.isnan(expected)
    assert checked.sum() >= 0.9 * (~empty).sum()  # the oracle abstains only rarely
    err = np.abs(result.outputs - expected) / span
    return float(np.max(err[checked], initial=0.0))


# --------------------------------------------------------------------------- random specs

SHAPE_NAMES = ("triangle", "trapezoid", "gaussian", "gbell", "singleton")


def _random_set(rng, name, lo, hi, shape, allow_singleton):
    w = hi - lo
    if shape == "singleton" and not allow_singleton:
        shape = "triangle"
    if shape == "triangle":
        p = np.sort(rng.uniform(lo - 0.1 * w, hi + 0.1 * w, 3))
        if rng.random() < 0.2:
            p[1] = p[0]  # left shoulder
    elif shape == "trapezoid":
        p = np.sort(rng.uniform(lo - 0.1 * w, hi + 0.1 * w, 4))
    elif shape == "gaussian":
        p = np.array([rng.uniform(lo, hi), rng.uniform(0.03, 0.3) * w])
    elif shape == "gbell":
        p = np.array([rng.uniform(0.05, 0.3) * w, rng.uniform(0.5, 4), rng.uniform(lo, hi)])
    else:
        p = np.array([round(rng.uniform(lo, hi), 1)])
    return FuzzySet(name, shape, tuple(float(v) for v in p))


def _random_variable(rng, name, is_output):
    lo = float(rng.uniform(-100, 50))
    hi = lo + float(rng.uniform(1, 200))
    count = int(rng.integers(3, 10))
    shapes = rng.choice(SHAPE_NAMES, size=count)
    sets = tuple(
        _random_set(rng, f"S{k}", lo, hi, str(sh), allow_singleton=is_output or k == 0)
        for k, sh in enumerate(shapes)
    )
    return Variable(name, "u", lo, hi, sets)


def random_spec(seed: int, methods) -> FisSpec:
    rng = np.random.default_rng(seed)
    and_method, implication, aggregation, defuzz = methods
    inputs = tuple(_random_variable(rng, f"x{i}", False) for i in range(rng.integers(1, 4)))
    outputs = tuple(_random_variable(rng, f"y{j}", True) for j in range(rng.integers(1, 5)))
    combos = list(itertools.product(*[range(len(v.sets)) for v in inputs]))
    rng.shuffle(combos)
    rules, seen = [], set()
    for combo in combos[: int(rng.integers(4, 30))]:
        ante = tuple(None if (len(inputs) > 1 and rng.random() < 0.2) else int(c) for c in combo)
        if all(a is None for a in ante) or ante in seen:
            continue
        seen.add(ante)
        cons = [None if rng.random() < 0.15 else int(rng.integers(len(v.sets))) for v in outputs]
        if all(c is None for c in cons):
            cons[0] = 0
        rules.append(Rule(ante, tuple(cons)))
    return FisSpec(
        name=f"random{seed}",
        and_method=and_method,
        implication=implication,
        aggregation=aggregation,
        defuzz=defuzz,
        resolution=int(rng.integers(101, 402)),
        inputs=inputs,
        outputs=outputs,
        rules=tuple(rules),
        source=f"random:{seed}",
    )


def random_inputs(spec: FisSpec, rng, n: int) -> np.ndarray:
    cols = []
    for var in spec.inputs:
        w = var.hi - var.lo
        col = rng.uniform(var.lo - 0.15 * w, var.hi + 0.15 * w, n)
        points = [fs.params[0] for fs in var.sets if fs.shape == "singleton"] + [var.lo, var.hi]
        col[: len(points)] = points  # hit singletons and range ends exactly
        cols.append(col)
    return np.stack(cols, axis=1)


METHODS = list(
    itertools.product(
        ("min", "prod"),
        ("min", "prod"),
        ("max", "sum"),
        ("centroid", "bisector", "mom", "som", "lom"),
    )
)
assert len(METHODS) == 40


@pytest.mark.parametrize("case", range(len(METHODS)), ids=["-".join(m) for m in METHODS])
def test_random_spec_matches_oracle(case):
    spec = random_spec(1000 + case, METHODS[case])
    x = random_inputs(spec, np.random.default_rng(case), 24)
    assert check_against_oracle(spec, x, infer(spec, x)) <= TOL
    if spec.defuzz == "centroid":  # both paths, where the fast one applies
        assert check_against_oracle(spec, x, infer(spec, x, method="dense")) <= TOL


def _paper_inputs():
    rng = np.random.default_rng(7)
    grid = np.array([-30, -25, -20, -15, -10, -5, 0, 5, 10, 15, 20, 25, 30], float)
    table4 = [[-3.2, 1.7]]
    return np.concatenate(
        [table4, rng.uniform(-33, 33, (12, 2)), np.stack([grid, grid[::-1]], axis=1)]
    )


@pytest.mark.parametrize("method", ["fast", "dense"])
def test_paper_spec_matches_oracle(method):
    spec = load_spec("paper")
    x = _paper_inputs()
    assert check_against_oracle(spec, x, infer(spec, x, method=method)) <= TOL


class _MaxForMin(types.SimpleNamespace):
    """numpy with ``minimum`` swapped for ``maximum``: a deliberately wrong `and`/`min`."""

    def __getattr__(self, name):
        return getattr(np, name)


@pytest.mark.parametrize("method", ["fast", "dense"])
def test_wrong_engine_fails_the_oracle(monkeypatch, method):
    monkeypatch.setattr(reference, "np", _MaxForMin(minimum=np.maximum))
    spec = load_spec("paper")
    x = _paper_inputs()
    assert check_against_oracle(spec, x, infer(spec, x, method=method)) > 100 * TOL
