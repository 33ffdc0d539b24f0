# SPDX-License-Identifier: MIT
"""The float reference's fast path equal to the dense one on the whole matrix (issue 17 item 7):
every and x implication x aggregation x defuzzifier, both modes (exact, MATLAB), every
membership shape, NOT / OR / weights, and Sugeno of both orders and both defuzzifiers.

Bound: ``max |fast - dense| <= 1e-9`` of each output's range. Measured (this file's specs,
``-s`` prints it): 0 for som / lom and for bisector with max aggregation (the same samples,
bit for bit); ~1e-14 for centroid (prefix sums) and mom (the mean of the same maximisers
summed in another order); up to ~5e-11 for the bisector with sum aggregation and prod
implication (the aggregate as a matrix product over the sets instead of rule by rule).
A fast path whose block bounds leave out the maximum (``SLACK`` made negative) fails it.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from test_reference_oracle import random_inputs, random_spec
from test_sugeno_fuzzylite import _random_spec as random_sugeno_mapping

import octofuzz.golden.fast_defuzz as fast_defuzz
from octofuzz.golden.reference import MODES, infer
from octofuzz.golden.spec import SHAPES, FuzzySet, Rule
from octofuzz.golden.spec_loader import spec_from_mapping, validate_spec

BOUND = 1e-9
METHODS = list(
    itertools.product(
        ("min", "prod"),
        ("min", "prod"),
        ("max", "sum"),
        ("centroid", "bisector", "mom", "som", "lom"),
    )
)


def _random_params(rng, shape: str, lo: float, hi: float) -> tuple[float, ...]:
    w = hi - lo

    def pick(k):
        return np.sort(rng.uniform(lo - 0.1 * w, hi + 0.1 * w, k))

    slope = float(rng.uniform(2, 20) / w)
    if shape == "triangle":
        p = pick(3)
    elif shape in ("trapezoid", "pi"):
        p = pick(4)
    elif shape == "gaussian":
        p = [rng.uniform(lo, hi), rng.uniform(0.03, 0.3) * w]
    elif shape == "gbell":
        p = [rng.uniform(0.05, 0.3) * w, rng.uniform(0.5, 4), rng.uniform(lo, hi)]
    elif shape == "singleton":
        p = [round(float(rng.uniform(lo, hi)), 1)]
    elif shape == "gauss2":
        m = pick(2)
        p = [m[0], rng.uniform(0.03, 0.2) * w, m[1], rng.uniform(0.03, 0.2) * w]
    elif shape == "sigmoid":
        p = [slope * rng.choice([-1, 1]), rng.uniform(lo, hi)]
    elif shape in ("dsigmoid", "psigmoid"):
        c = pick(2)
        p = [slope, c[0], slope if shape == "dsigmoid" else -slope, c[1]]
    else:  # s, z, lins, linz
        p = pick(2)
    return tuple(float(v) for v in p)


def all_shapes_spec(seed: int, methods, *, general_rules: bool) -> object:
    """:func:`random_spec` with every set's shape drawn from all of :data:`SHAPES` (input
    singletons excepted) and, if ``general_rules``, NOT / OR / weights in the rules."""
    spec = random_spec(seed, methods)
    rng = np.random.default_rng(seed + 99)
    shapes = sorted(SHAPES)

    def redraw(var, is_output):
        sets = []
        for fs in var.sets:
            shape = str(rng.choice(shapes))
            if shape == "singleton" and not is_output:
                shape = "gaussian"
            sets.append(FuzzySet(fs.name, shape, _random_params(rng, shape, var.lo, var.hi)))
        return dataclasses.replace(var, sets=tuple(sets))

    rules = spec.rules
    if general_rules:
        rules = tuple(
            Rule(
                r.antecedents,
                r.consequents,
                negated=tuple(bool(rng.random() < 0.25) for _ in r.antecedents),
                weight=float(np.round(rng.uniform(0.1, 1.0), 3)) if rng.random() < 0.5 else 1.0,
                connective=str(rng.choice(["and", "or"])),
            )
            for r in rules
        )
    spec = dataclasses.replace(
        spec,
        inputs=tuple(redraw(v, False) for v in spec.inputs),
        outputs=tuple(redraw(v, True) for v in spec.outputs),
        rules=rules,
        or_method=str(rng.choice(["max", "probor"])),
    )
    return validate_spec(spec, label=f"fast{seed}")


def _worst(spec, x, mode) -> float:
    dense = infer(spec, x, method="dense", mode=mode)
    fast = infer(spec, x, method="fast", mode=mode)
    auto = infer(spec, x, mode=mode)
    np.testing.assert_array_equal(auto.outputs, fast.outputs)
    np.testing.assert_array_equal(fast.no_rule_fired, dense.no_rule_fired)
    np.testing.assert_array_equal(fast.input_saturated, dense.input_saturated)
    span = np.array([v.hi - v.lo for v in spec.outputs])
    return float(np.max(np.abs(fast.outputs - dense.outputs) / span, initial=0.0))


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("case", range(len(METHODS)), ids=["-".join(m) for m in METHODS])
def test_fast_equals_dense_every_combination(case, mode):
    worst = 0.0
    for rep, general in ((0, False), (1, True)):
        spec = all_shapes_spec(9000 + 100 * rep + case, METHODS[case], general_rules=general)
        x = random_inputs(spec, np.random.default_rng(case + rep), 150)
        worst = max(worst, _worst(spec, x, mode))
    print(f"{'-'.join(METHODS[case])} {mode}: worst {worst:.3g} of range")
    assert worst <= BOUND


@pytest.mark.parametrize("defuzz", ["centroid", "bisector", "mom", "som", "lom"])
def test_fast_equals_dense_on_paper(defuzz):
    from octofuzz.golden.spec_loader import load_spec

    spec = dataclasses.replace(load_spec("paper"), defuzz=defuzz)
    x = np.random.default_rng(3).uniform(-32, 32, (100, 2))
    x[:13, 0] = np.arange(-30, 31, 5)  # the sets' corners: plateaus and ties
    x[:13, 1] = 0.0
    for mode in MODES:
        assert _worst(spec, x, mode) <= BOUND


def test_fast_equals_dense_sugeno():
    rng = np.random.default_rng(23)
    worst = 0.0
    for k in range(20):
        spec = spec_from_mapping(random_sugeno_mapping(rng, k), label=f"tsk{k}")
        x = rng.uniform(-6, 6, (300, len(spec.inputs)))
        worst = max(worst, _worst(spec, x, "exact"))
    print(f"sugeno: worst {worst:.3g} of range")
    assert worst <= 1e-12


@pytest.mark.parametrize("defuzz", ["mom", "som", "lom"])
def test_bounds_that_miss_the_maximum_are_caught(monkeypatch, defuzz):
    """The check can fail: candidates cut at 1.5x the lower bound leave out the true maximum."""
    spec = all_shapes_spec(9100, ("prod", "prod", "sum", defuzz), general_rules=False)
    x = random_inputs(spec, np.random.default_rng(1), 150)
    monkeypatch.setattr(fast_defuzz, "SLACK", -0.5)
    with np.errstate(invalid="ignore"):
        worst = _worst(spec, x, "exact")
    assert not worst <= 1e-3
