# SPDX-License-Identifier: MIT
"""Plans of the centroid core's options (no tools): the bisector's two passes, engines shared
by mirrored outputs only where the defuzzifier is mirror-symmetric, widened group registers
for sum aggregation, and every Mamdani combination accepted by the RTL."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from test_fixed_sampled import COMBOS, tiny_variant  # noqa: E402

from octofuzz.golden.fixed import build_constants, load_fixed_config  # noqa: E402
from octofuzz.golden.spec_loader import load_spec  # noqa: E402
from octofuzz.hw.fuzzy_centroid import FuzzyCentroidCore  # noqa: E402
from octofuzz.hw.plans import CentroidPlan  # noqa: E402


@pytest.mark.parametrize(("imp", "agg", "dz"), COMBOS)
def test_every_combination_builds_a_plan_and_a_core(tmp_path, imp, agg, dz):
    _spec, c = tiny_variant(tmp_path, imp, agg, dz)
    core = FuzzyCentroidCore(constants=c)  # check_supported refuses nothing here
    plan = core.plan
    assert plan.issues == plan.block * (2 if dz == "bisector" else 1)
    assert core.ii >= plan.issues and core.latency > plan.issues + plan.acc_stage
    if agg == "sum" and imp == "prod":
        # W_g holds the sum of its rules' strengths: n_g * ONE
        assert plan.group_widths == [(len(r) * c.one_strength).bit_length() for r in plan.groups]
    if agg == "sum" and imp == "min":
        assert all(len(r) == 1 for r in plan.groups)  # one group per rule


def test_bisector_doubles_the_issues_and_the_latency_grows_by_them(tmp_path):
    _spec, cen = tiny_variant(tmp_path / "a", "min", "max", "centroid")
    _spec, bis = tiny_variant(tmp_path / "b", "min", "max", "bisector")
    p_cen, p_bis = CentroidPlan(cen), CentroidPlan(bis)
    assert p_bis.latency - p_cen.latency == p_cen.block + (
        p_bis.front_end.steps - p_cen.front_end.steps
    )
    assert p_bis.ii == max(2 * p_bis.block, p_bis.divider_cycles + 2)


def test_mirrored_outputs_share_an_engine_only_when_the_defuzzifier_mirrors():
    paper = load_spec("paper")
    shared = {}
    for dz in ("centroid", "mom", "som", "lom", "bisector"):
        spec = dataclasses.replace(paper, defuzz=dz)
        c = build_constants(spec, load_fixed_config("paper-q8", spec))
        signs = [sgn for _b, sgn in CentroidPlan(c).output_base]
        shared[dz] = -1 in signs
    assert shared == {"centroid": True, "mom": True, "som": False, "lom": False, "bisector": False}
