# SPDX-License-Identifier: MIT
"""octofuzz.explore.budget: which swept row the budget search chooses, and why."""

import pytest

from octofuzz.explore import sweep as ex
from octofuzz.explore.budget import NoConfigMeetsBudget, budget_slug, choose_within_budget
from octofuzz.golden.spec_loader import load_spec

SPEC = load_spec("paper")
BASE, _ = ex.load_base_doc("paper-q")
BUDGET = ex.parse_budget("1%", SPEC)
FITS = {"lut": 1000, "ff": 1000, "dsp48e1": 1, "ramb18": 0, "ramb36": 0, "carry4": 10}


def _row(width, ok, pct):
    return ex.SweepRow(
        params={"input.width": width},
        config=f"w{width}",
        max_pct={"dw1": pct},
        max_abs={"dw1": pct},
        budget_ok="yes" if ok else "no",
    )


def _estimator(table):
    """Resources by input width (a stand-in for yosys: the choice, not the estimate, is tested)."""
    calls = []

    def estimate(config):
        width = config.input_formats[0].width
        calls.append(width)
        return {**FITS, "fmax_mhz_est": 100.0, "latency": 1, "ii": 1, **table[width]}

    estimate.calls = calls
    return estimate


def test_only_the_minimal_passing_rows_are_estimated_and_the_cheapest_wins():
    rows = [_row(12, False, 2.0), _row(14, True, 0.9), _row(16, True, 0.5)]
    estimate = _estimator({14: {"lut": 3000}, 16: {"lut": 2000}})
    choice = choose_within_budget(rows, BUDGET, spec=SPEC, base=BASE, estimate=estimate)
    # width 16 is at least as wide as 14 in every width: not a candidate, never estimated
    assert estimate.calls == [14]
    assert choice.best.config == "w14" and choice.passing == 2 and choice.overflow == []


def test_a_candidate_that_overflows_the_device_loses_to_one_that_fits():
    rows = [_row(14, True, 0.9), _row(14, True, 0.8)]
    rows[1].params = {"input.width": 14, "lanes": 2}
    rows[1].config = "w14x2"
    table = {14: {}}
    estimate = _estimator(table)
    # the first is cheaper by summed device fraction (221/220 DSP = 1.005 against
    # 50,000/53,200 LUT + 100,000/106,400 FF = 1.88) but the xc7z020 has only 220 DSP48E1
    results = iter([{"dsp48e1": 221, "lut": 0, "ff": 0}, {"lut": 50_000, "ff": 100_000}])

    def estimate_two(config):
        return {**estimate(config), **next(results)}

    choice = choose_within_budget(rows, BUDGET, spec=SPEC, base=BASE, estimate=estimate_two)
    assert choice.best.config == "w14x2" and choice.overflow == []
    assert ex.device_cost(choice.candidates[0].resources) < ex.device_cost(choice.best.resources)


def test_no_passing_row_names_the_closest_one():
    rows = [_row(10, False, 3.0), _row(12, False, 1.5)]
    with pytest.raises(NoConfigMeetsBudget, match=r"1\.5 % of range\) for w12; widen"):
        choose_within_budget(rows, BUDGET, spec=SPEC, base=BASE, estimate=_estimator({}))


def test_budget_slug_is_a_config_name():
    assert budget_slug("0.5%") == "0_5pct"
