# SPDX-License-Identifier: MIT
"""Mamdani OR / NOT / rule weights and the new MATLAB shapes against an independent oracle:
scikit-fuzzy's membership functions (MATLAB's documented formulas where scikit-fuzzy has
none), firing strengths written out with numpy (``1 - mu`` for NOT, max / ``a + b - ab``
for OR, times the weight), aggregation with fmin/fmax and ``skfuzzy.defuzz``.
Random specs from ``tests/test_reference_oracle.py`` with their rules and some sets changed;
both evaluation paths; within 1e-4 of each output's range (that file's tolerance).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import skfuzzy as fuzz
from test_reference_oracle import METHODS, oracle_mf, oracle_output_mf, random_inputs, random_spec

from octofuzz.golden.reference import fast_path_applies, infer
from octofuzz.golden.spec import FuzzySet
from octofuzz.golden.spec_loader import validate_spec

TOL = 1e-4


def oracle(spec, x):
    lo = np.array([v.lo for v in spec.inputs])
    hi = np.array([v.hi for v in spec.inputs])
    xc = np.clip(x, lo, hi)
    n = x.shape[0]
    strengths = np.zeros((n, len(spec.rules)))
    for r, rule in enumerate(spec.rules):
        acc = None
        for i, (s, neg) in enumerate(zip(rule.antecedents, rule.negated, strict=True)):
            if s is None:
                continue
            mu = oracle_mf(spec.inputs[i].sets[s], xc[:, i])
            mu = 1.0 - mu if neg else mu
            if acc is None:
                acc = mu
            elif rule.connective == "and":
                acc = np.fmin(acc, mu) if spec.and_method == "min" else acc * mu
            else:
                acc = np.fmax(acc, mu) if spec.or_method == "max" else acc + mu - acc * mu
        strengths[:, r] = acc * rule.weight
    expected = np.full((n, len(spec.outputs)), np.nan)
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
            if agg.sum() == 0 or spec.defuzz == "bisector":  # skfuzzy's bisector: see oracle
                continue
            expected[row, j] = fuzz.defuzz(grid, agg, spec.defuzz)
    return expected


def _new_shape(rng, fs: FuzzySet, lo: float, hi: float) -> FuzzySet:
    w = hi - lo
    kind = rng.choice(["sigmoid", "psigmoid", "s", "z", "pi", "lins"])
    c = np.sort(rng.uniform(lo, hi, 4))
    if kind == "sigmoid":
        p = (float(rng.choice([-1, 1]) * rng.uniform(2, 20) / w), float(c[0]))
    elif kind == "psigmoid":
        a = float(rng.uniform(2, 20) / w)
        p = (a, float(c[0]), -a, float(c[3]))
    elif kind == "pi":
        p = tuple(float(v) for v in c)
        if p[0] == p[1] or p[2] == p[3]:
            return fs
    else:
        p = (float(c[0]), float(c[2]))
    return FuzzySet(fs.name, str(kind), p)


def extended_spec(seed: int, methods):
    rng = np.random.default_rng(seed)
    spec = random_spec(seed, methods)
    inputs = []
    for var in spec.inputs:
        sets = tuple(
            _new_shape(rng, fs, var.lo, var.hi) if rng.random() < 0.4 else fs for fs in var.sets
        )
        inputs.append(dataclasses.replace(var, sets=sets))
    outputs = []
    for var in spec.outputs:
        sets = tuple(
            _new_shape(rng, fs, var.lo, var.hi)
            if fs.shape != "singleton" and rng.random() < 0.3
            else fs
            for fs in var.sets
        )
        outputs.append(dataclasses.replace(var, sets=sets))
    rules = []
    for rule in spec.rules:
        negated = tuple(a is not None and rng.random() < 0.25 for a in rule.antecedents)
        weight = 1.0 if rng.random() < 0.5 else float(np.round(rng.uniform(0.05, 1.0), 3))
        connective = "or" if rng.random() < 0.4 else "and"
        rules.append(
            dataclasses.replace(rule, negated=negated, weight=weight, connective=connective)
        )
    or_method = str(rng.choice(["max", "probor"]))
    return validate_spec(
        dataclasses.replace(
            spec,
            inputs=tuple(inputs),
            outputs=tuple(outputs),
            rules=tuple(rules),
            or_method=or_method,
        ),
        label=spec.name,
    )


@pytest.mark.parametrize("case", range(len(METHODS)), ids=["-".join(m) for m in METHODS])
def test_or_not_weights_new_shapes_match_oracle(case):
    spec = extended_spec(2000 + case, METHODS[case])
    assert not spec.plain_rules
    x = random_inputs(spec, np.random.default_rng(case), 16)
    expected = oracle(spec, x)
    span = np.array([v.hi - v.lo for v in spec.outputs])
    paths = ["dense"] + (["fast"] if fast_path_applies(spec) else [])
    for method in paths:
        got = infer(spec, x, method=method).outputs
        checked = ~np.isnan(expected)
        err = np.abs(got - expected) / span
        assert float(np.max(err[checked], initial=0.0)) <= TOL, (method, spec.name)
