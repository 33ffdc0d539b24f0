# SPDX-License-Identifier: MIT
"""Float engine: hand-worked values, flags, shapes, and the fast path equal to the dense one."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from test_reference_oracle import random_inputs, random_spec

from octofuzz.golden.reference import fast_path_applies, infer
from octofuzz.golden.spec import FisSpec, FuzzySet, Rule, Variable
from octofuzz.golden.spec_loader import load_spec, validate_spec


def test_paper_hand_worked_points():
    spec = load_spec("paper")
    x = np.array([[0.0, 0.0], [-5.0, 0.0], [-30.0, 30.0], [-40.0, 31.0]])
    r = infer(spec, x)
    # (0, 0): only rule (Z, Z) fires; every output is Z, centroid 0.
    np.testing.assert_allclose(r.outputs[0], 0.0, atol=1e-9)
    # (-5, 0): only (NS, Z) fires at 1: PS PS Z Z NS NS Z Z; full triangles, centroid +-175.
    np.testing.assert_allclose(r.outputs[1], [175, 175, 0, 0, -175, -175, 0, 0], atol=1e-9)
    # (-30, 30): only (NL, PL): Z PL PL Z Z NL NL Z. PL = trapezoid(700, 875, 1050, 1050):
    # ramp area 87.5 at 700 + 175*2/3, flat area 175 at 962.5.
    pl = (87.5 * (700 + 175 * 2 / 3) + 175 * 962.5) / 262.5
    np.testing.assert_allclose(r.outputs[2], [0, pl, pl, 0, 0, -pl, -pl, 0], atol=1e-9)
    # Out of range: clipped to (-30, 30), same outputs, flagged.
    np.testing.assert_allclose(r.outputs[3], r.outputs[2])
    np.testing.assert_array_equal(r.input_saturated, [[0, 0], [0, 0], [0, 0], [1, 1]])
    assert not r.no_rule_fired.any()
    assert r.outputs.dtype == np.float64 and r.outputs.shape == (4, 8)


def _toy(defuzz="centroid", aggregation="max", implication="min") -> FisSpec:
    """One input on [0, 10]; output on [0, 10] with singletons at 2 and 8 (11 samples)."""
    x = Variable(
        "x",
        "",
        0.0,
        10.0,
        (
            FuzzySet("lo", "triangle", (0.0, 0.0, 4.0)),
            FuzzySet("hi", "triangle", (4.0, 10.0, 10.0)),
        ),
    )
    y = Variable(
        "y", "", 0.0, 10.0, (FuzzySet("a", "singleton", (2.0,)), FuzzySet("b", "singleton", (8.0,)))
    )
    return FisSpec(
        "toy",
        "min",
        implication,
        aggregation,
        defuzz,
        11,
        (x,),
        (y,),
        (Rule((0,), (0,)), Rule((1,), (1,))),
    )


def test_centroid_by_hand_and_no_rule_fired():
    spec = _toy()
    # x = 1: lo = 0.75, hi = 0: only singleton a; x = 5.5: lo = 0, hi = 0.25: only b.
    # x = 4: nothing fires (both feet at 4): midpoint 5 and the flag.
    # Polyline around a sample k with height y: a triangle of area y centred on k.
    # x = 3: lo = 0.25 -> 2; x = 7: hi = 0.5 -> 8.
    r = infer(spec, np.array([[1.0], [5.5], [4.0], [3.0], [7.0]]))
    np.testing.assert_allclose(r.outputs[:, 0], [2, 8, 5, 2, 8])
    np.testing.assert_array_equal(r.no_rule_fired, [0, 0, 1, 0, 0])
    two = dataclasses.replace(spec, rules=(Rule((0,), (0,)), Rule((0,), (1,))))
    with pytest.raises(AssertionError):  # sanity: a duplicate antecedent changes the result
        np.testing.assert_allclose(infer(two, np.array([[1.0]])).outputs, 2)


def test_mixed_levels_by_hand():
    # Two rules on the same input set so both singletons fire: levels 0.25 (a) and 0.75 (b):
    # centroid (2 * 0.25 + 8 * 0.75) / (0.25 + 0.75) = 6.5.
    x = Variable(
        "x",
        "",
        0.0,
        1.0,
        (FuzzySet("q", "triangle", (0.0, 0.0, 1.0)), FuzzySet("p", "triangle", (0.0, 1.0, 1.0))),
    )
    spec = dataclasses.replace(_toy(), inputs=(x,), rules=(Rule((1,), (0,)), Rule((0,), (1,))))
    np.testing.assert_allclose(infer(spec, np.array([[0.25]])).outputs, [[6.5]])
    for defuzz, want in [("mom", 8.0), ("som", 8.0), ("lom", 8.0)]:
        got = infer(dataclasses.replace(spec, defuzz=defuzz), np.array([[0.25]])).outputs
        np.testing.assert_allclose(got, [[want]])


def test_empty_batch_and_bad_shapes():
    spec = load_spec("paper")
    r = infer(spec, np.zeros((0, 2)))
    assert r.outputs.shape == (0, 8) and r.no_rule_fired.shape == (0,)
    assert r.input_saturated.shape == (0, 2)
    with pytest.raises(ValueError, match=r"x must have shape \(n, 2\), got \(3,\)"):
        infer(spec, np.zeros(3))
    with pytest.raises(ValueError, match="NaN"):
        infer(spec, np.array([[0.0, np.nan]]))
    with pytest.raises(ValueError, match="unknown method"):
        infer(spec, np.zeros((1, 2)), method="quick")


FAST = [
    m
    for m in itertools.product(("min", "prod"), ("min", "prod"), ("max", "sum"))
    if not (m[1] == "prod" and m[2] == "max")
]


@pytest.mark.parametrize("seed", range(24))
def test_fast_path_equals_dense_path(seed):
    spec = random_spec(5000 + seed, (*FAST[seed % len(FAST)], "centroid"))
    x = random_inputs(spec, np.random.default_rng(seed), 200)
    dense = infer(spec, x, method="dense")
    if not fast_path_applies(spec):  # too many overlapping sets (seed 0): auto falls back
        assert spec.aggregation == "max"
        np.testing.assert_array_equal(infer(spec, x).outputs, dense.outputs)
        return
    fast = infer(spec, x, method="fast")
    span = np.array([v.hi - v.lo for v in spec.outputs])
    assert np.max(np.abs(fast.outputs - dense.outputs) / span) < 1e-9
    lo = np.array([v.lo for v in spec.outputs])
    hi = np.array([v.hi for v in spec.outputs])
    assert np.all((fast.outputs >= lo - 1e-9 * span) & (fast.outputs <= hi + 1e-9 * span))
    np.testing.assert_array_equal(fast.no_rule_fired, dense.no_rule_fired)
    np.testing.assert_array_equal(fast.input_saturated, dense.input_saturated)


def test_fast_path_equals_dense_path_on_paper():
    spec = load_spec("paper")
    x = np.random.default_rng(3).uniform(-32, 32, (120, 2))
    fast, dense = infer(spec, x, method="fast"), infer(spec, x, method="dense")
    np.testing.assert_allclose(fast.outputs, dense.outputs, rtol=0, atol=1e-9)


def test_random_specs_pass_validation():
    for seed in range(5):
        spec = random_spec(5000 + seed, ("min", "min", "max", "centroid"))
        assert validate_spec(spec, label="random") == spec
