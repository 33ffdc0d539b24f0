# SPDX-License-Identifier: MIT
"""The RTL rule front end beyond plain min-AND (hw/rule_ops.py, hw/plans.py): stage counts
by hand, the cores build (their netlists' last stage checked against the plan while
elaborating) and are no longer refused."""

from __future__ import annotations

import pytest
from amaranth.back import rtlil

from octofuzz.hw.build import make_core
from octofuzz.hw.plans import ROM_STAGE, CentroidPlan, WavgPlan, combine_stages, rule_stages
from tests.rule_ops_fixtures import PROD_SPEC, ops_constants, ops_spec


def test_combine_stages_by_hand():
    c = ops_constants(ops_spec("prod", "max"), "wavg")
    # 2 per product of two degrees (MREG + PREG); min / max none
    assert combine_stages(c, 2, uses_and=True, uses_or=False, weighted=False) == 2
    assert combine_stages(c, 3, uses_and=True, uses_or=False, weighted=True) == 6
    assert combine_stages(c, 3, uses_and=False, uses_or=True, weighted=False) == 0  # OR max
    assert combine_stages(c, 1, uses_and=True, uses_or=False, weighted=True) == 2


def test_rule_stages_of_the_ops_spec_by_hand():
    """prod AND / probor OR: rules (N,N) 2 | (N,!P) w 2+2 | (Z or Z) 2 | (!Z or P) w 2+2 |
    (P,-) w 0+2 | (P or N) 2 | (-, !N) w 0+2, each after the ROM stage, + the strength
    register."""
    c = ops_constants(ops_spec("prod", "probor"), "wavg")
    extra = [2, 4, 2, 4, 2, 2, 2]
    assert rule_stages(c) == [ROM_STAGE + e + 1 for e in extra]
    m = ops_constants(ops_spec("min", "max"), "wavg")  # only the weights take stages
    assert rule_stages(m) == [ROM_STAGE + e + 1 for e in (0, 2, 0, 2, 2, 0, 2)]


def test_centroid_plan_makes_room_for_the_combination():
    c = ops_constants(ops_spec("prod", "probor"), "centroid")
    plan = CentroidPlan(c)
    # both connectives and a weight: 2 inputs -> one product, then the weight: 4 stages
    assert plan.combine == {"uses_and": True, "uses_or": True, "weighted": True, "stages": 4}
    assert plan.front_end.mode == "dense"
    steps = plan.front_end.steps
    assert 2 + steps + 1 + 4 <= plan.engine_ii  # FE_LEAD + steps + 1 + stages


@pytest.mark.parametrize("arch", ["wavg", "centroid"])
@pytest.mark.parametrize(
    ("and_method", "or_method", "prod_only"),
    [("prod", "probor", False), ("min", "max", False), ("prod", "max", True)],
)
def test_cores_build_with_the_planned_schedule(arch, and_method, or_method, prod_only):
    spec = ops_spec(and_method, text=PROD_SPEC) if prod_only else ops_spec(and_method, or_method)
    c = ops_constants(spec, arch)
    core = make_core(c)  # prod AND used to be refused here
    text = rtlil.convert(core, name="t")  # elaborating checks the stages against the plan
    plan = WavgPlan(c) if arch == "wavg" else CentroidPlan(c)
    assert (core.latency, core.ii) == (plan.latency, plan.ii)
    assert "module \\t" in text
    assert "$mul" in text  # the products are there


def test_saturation_flag_leaves_out_impossible_comparisons():
    """uQ4.4 input with range [0, 10]: ``x < 0`` cannot be true (Verilator -Wall refuses the
    constant comparison, seen on MATLAB's tipper.fis); the flag is still ``x > 160``."""
    from amaranth.hdl import Module, Signal
    from amaranth.sim import Simulator

    from octofuzz.golden.qformat import QFormat
    from octofuzz.hw.fuzzy_common import out_of_range

    fmt = QFormat.parse("uQ4.4")
    x = Signal(8)
    flag = Signal()
    m = Module()
    m.d.comb += flag.eq(out_of_range(x, fmt, 0, 160))
    assert "<" not in repr(out_of_range(x, fmt, 0, 160))  # only "x > 160" is built
    seen = []

    async def bench(ctx):
        for v in range(256):
            ctx.set(x, v)
            seen.append(ctx.get(flag))

    sim = Simulator(m)
    sim.add_testbench(bench)
    sim.run()
    assert seen == [int(v > 160) for v in range(256)]
    signed = QFormat.parse("sQ3.4")  # both ends inside the format: both comparisons
    assert "<" in repr(out_of_range(Signal(8), signed, -64, 64))
