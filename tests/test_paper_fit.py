# SPDX-License-Identifier: MIT
"""The Table 3-consistent fit to Table 4: it beats every fixed variant, stays in Table 3."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.explore.paper_fit import fit_spec, fit_table4, plausibility, shapes_from
from octofuzz.golden.paper_numbers import (
    FIGURE5_VARIANTS,
    TABLE3_RANGES,
    TABLE4_RPM,
    rms_to_table4,
    table4_rows,
    variant_spec,
)
from octofuzz.golden.spec_loader import load_spec


@pytest.fixture(scope="module")
def base():
    return load_spec("paper")


@pytest.fixture(scope="module")
def small_fit(base):
    return fit_table4(base, budget=300, seed=0)


@pytest.mark.slow
def test_small_budget_beats_the_best_fixed_variant(base, small_fit):
    best_fixed = min(rms_to_table4(variant_spec(base, k)) for k in FIGURE5_VARIANTS)
    assert small_fit.evaluations <= 300
    assert small_fit.rms_rpm < best_fixed


def test_reported_rms_is_the_engines(small_fit):
    got = table4_rows(small_fit.spec)
    rms = np.sqrt(np.mean([(e - TABLE4_RPM[n]) ** 2 for n, _, e in got]))
    assert small_fit.rms_rpm == pytest.approx(rms, abs=1e-12)


def test_fit_shapes_stay_inside_table3(small_fit):
    var = small_fit.spec.inputs[0]
    for fs in var.sets:
        lo, hi = TABLE3_RANGES[fs.name]
        if fs.name == "Z":
            a, b, c = fs.params
            assert -10 <= a < b == 0.0 < c <= 10
        else:
            assert lo <= fs.params[0] and fs.params[-1] <= hi
            assert list(fs.params) == sorted(fs.params)
    outs = small_fit.spec.outputs[0].sets
    for fi, fo in zip(var.sets, outs, strict=True):  # Figure 5: outputs = inputs x 35
        assert fo.params == pytest.approx(tuple(35 * v for v in fi.params))


def test_parameter_corners_map_to_the_range_ends():
    names = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
    sets = dict(zip(names, shapes_from([0, 0, 1, 1, 1, 1, 0, 0, 1, 1]), strict=True))
    assert sets["NS"][1:] == (-10.0, -10.0, 0.0, 0.0)
    assert sets["Z"][1:] == (-10.0, 0.0, 10.0)
    assert sets["PS"][1:] == (0.0, 0.0, 10.0, 10.0)


def test_exact_family_keeps_the_feet_at_the_range_ends():
    sets = shapes_from(np.linspace(0.1, 0.9, 10), "exact")
    assert sets[2][1] == -10.0 and sets[2][4] == 0.0
    assert sets[4][1] == 0.0 and sets[4][4] == 10.0


def test_plausibility_accepts_a_and_flags_a_gap(base):
    ok, facts = plausibility(variant_spec(base, "A"))
    assert ok and facts[0] == "every input in [-30, 30] deg fires a rule"
    # PS squeezed to [0, 2], Z to [-5.0, 1.0]: inputs in (2, 5) are in no set (PM starts at 5)
    x = np.array([0.0, 0.5, 0.5, 1.0, 0.5, 0.1, 0.0, 0.1, 0.1, 0.2])
    squeezed = fit_spec(base, x)
    assert squeezed.inputs[0].sets[4].params[-1] == pytest.approx(2.0)
    ok, facts = plausibility(squeezed)
    assert not ok
    assert any("fire no rule" in f for f in facts)
