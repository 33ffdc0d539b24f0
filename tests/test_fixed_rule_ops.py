# SPDX-License-Identifier: MIT
"""Fixed-point rule front end beyond plain AND (docs/fixed-point.md steps 3c-3e): NOT, OR
(max / probor), rule weights. Fast path == literal path, bit for bit, on the whole 8-bit
input space; the strengths track the float reference within the documented bound; weight
1.0 keeps the plain path's bits."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.reference import fuzzify, rule_strengths
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.fuzzy_vectors import exhaustive_chunks
from tests.rule_ops_fixtures import PROD_SPEC, ops_constants, ops_spec

COMBOS = list(itertools.product(("min", "prod"), ("max", "probor")))


def _all_words(c) -> np.ndarray:
    return np.concatenate(list(exhaustive_chunks(c.input_formats)))


def test_constants_of_the_rule_front_end():
    spec = ops_spec("prod", "probor")
    c = ops_constants(spec, "wavg")
    # weights in uQ1.8 by hand: 0.6 * 256 = 153.6 -> 154, 0.3 -> 76.8 -> 77, 0.9 -> 230.4 ->
    # 230, 0.45 -> 115.2 -> 115 (half-up); weight 1 is 256 exactly
    assert c.weight_raw.tolist() == [256, 154, 256, 77, 230, 256, 115]
    assert c.negated.tolist() == [
        [False, False], [False, True], [False, False], [True, False],
        [False, False], [False, False], [False, True],
    ]  # fmt: skip
    # an OR over one antecedent (rule 7: "-", "!N") is that antecedent: not an OR
    assert c.rule_or.tolist() == [False, False, True, True, False, True, False]
    assert c.or_method == "probor" and not c.plain_rules
    assert build_constants(
        load_spec("paper"), load_fixed_config("paper-q", load_spec("paper"))
    ).plain_rules


@pytest.mark.slow
@pytest.mark.parametrize("arch", ["wavg", "centroid"])
@pytest.mark.parametrize(("and_method", "or_method"), COMBOS)
def test_fast_path_equals_literal_path_on_every_word(arch, and_method, or_method):
    spec = ops_spec(and_method, or_method)
    for rounding in ("half-up", "truncate", "half-even"):
        c = ops_constants(spec, arch, rounding=rounding)
        model = FixedModel(c)
        x = _all_words(c)
        assert len(x) == 65536
        fast, naive = model.infer_raw(x), model.infer_raw_naive(x)
        np.testing.assert_array_equal(fast.outputs_raw, naive.outputs_raw)
        np.testing.assert_array_equal(fast.no_rule_fired, naive.no_rule_fired)
        w_fast = model._strengths_t(x).T
        np.testing.assert_array_equal(w_fast, model.strengths_raw(x))
        assert (w_fast > 0).any() and (w_fast < c.one_strength).any()


def _e(mode: str) -> float:
    return 1.0 if mode == "truncate" else 0.5


@pytest.mark.parametrize(("and_method", "or_method"), COMBOS)
@pytest.mark.parametrize("rounding", ["half-up", "truncate"])
def test_strengths_track_the_float_reference_within_the_bound(and_method, or_method, rounding):
    spec = ops_spec(and_method, or_method)
    c = ops_constants(spec, "wavg", rounding=rounding)
    x = _all_words(c)
    fixed = FixedModel(c).strengths_raw(x) / c.one_strength
    x_real = np.column_stack(
        [
            np.clip(x[:, i], c.input_lo_raw[i], c.input_hi_raw[i]) * float(f.lsb)
            for i, f in enumerate(c.input_formats)
        ]
    )
    ref = rule_strengths(spec, fuzzify(spec, x_real))
    f_lsb = 2.0**-c.membership_format.frac_bits
    g_lsb = 2.0**-c.strength_format.frac_bits
    r = c.rounding
    worst = 0.0
    for k, rule in enumerate(spec.rules):
        n = sum(a is not None for a in rule.antecedents)
        product = (and_method == "prod") if not c.rule_or[k] else (or_method == "probor")
        terms, prods = (n, n - 1) if product else (1, 0)
        bound = _e(r.constants) * terms + _e(r.and_prod) * prods
        if rule.weight != 1.0:
            bound += _e(r.constants) + _e(r.weight)
        bound = bound * f_lsb + _e(r.strength) * g_lsb
        err = np.abs(fixed[:, k] - ref[:, k]).max()
        assert err <= bound, (k, err, bound)
        worst = max(worst, err)
    assert worst > 0  # the comparison sees the quantisation (not the same numbers twice)


def test_weight_one_is_the_plain_path_bit_for_bit():
    """The general front end (NOT / OR / weights) on a plain spec gives the plain path's
    strengths on every word of paper-q8 (both AND methods)."""
    paper = load_spec("paper")
    for and_method in ("min", "prod"):
        spec = dataclasses.replace(paper, and_method=and_method)
        c = build_constants(spec, load_fixed_config("paper-q8", spec))
        assert c.plain_rules
        model = FixedModel(c)
        x = _all_words(c)
        np.testing.assert_array_equal(model._general_strengths_t(x), model._strengths_t(x))


def test_weights_not_and_or_change_the_bits():
    """Each feature reaches the model: dropping it changes some strength."""
    spec = ops_spec("prod", "probor")
    c = ops_constants(spec, "wavg")
    x = _all_words(c)
    w = FixedModel(c).strengths_raw(x)
    one = c.one_membership
    for field, value in (
        ("weight_raw", np.full_like(c.weight_raw, one)),
        ("negated", np.zeros_like(c.negated)),
        ("rule_or", np.zeros_like(c.rule_or)),
    ):
        other = FixedModel(dataclasses.replace(c, **{field: value})).strengths_raw(x)
        assert (other != w).any(), field
    # one LSB on one weight moves that rule's strength somewhere and no other rule's
    bumped = c.weight_raw.copy()
    bumped[1] += 1
    other = FixedModel(dataclasses.replace(c, weight_raw=bumped)).strengths_raw(x)
    changed = np.flatnonzero((other != w).any(axis=0))
    assert changed.tolist() == [1]


def test_probor_by_hand():
    """Rule 3 (Z or Z, weight 1) at a = b = 0: both memberships are 1.0 (the peaks), so
    probor = 1 + 1 - 1 = 1.0; rule 4 (!Z or P, weight 0.3) there: NOT Z = 0 and
    P(b = 0) = 0 -> 0."""
    spec = ops_spec("prod", "probor")
    c = ops_constants(spec, "wavg")
    w = FixedModel(c).strengths_raw(np.array([[0, 0]]))[0]
    assert w[2] == c.one_strength and w[3] == 0


def test_prod_spec_loads():
    spec = ops_spec("prod", text=PROD_SPEC)
    c = ops_constants(spec, "centroid")
    assert c.plain_rules and c.and_method == "prod"
