# SPDX-License-Identifier: MIT
"""The Sugeno core's plan and netlist without a simulator: latency derived by hand from the
stage rules of hw/plans.py, the core elaborates to the plan's last stage (it checks that
itself), the register map's INFO.ARCH, and what the core refuses."""

from __future__ import annotations

import dataclasses

import pytest
from amaranth.hdl import Fragment
from sugeno_fixtures import write_sugeno

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.build import make_core
from octofuzz.hw.plans import SugenoPlan, plan_for
from octofuzz.hw.regmap import fuzzy_register_map


def _constants(tmp_path, name):
    spec_path, cfg_path = write_sugeno(tmp_path, name)
    spec = load_spec(str(spec_path))
    return build_constants(spec, load_fixed_config(str(cfg_path), spec))


def test_zero_order_latency_by_hand(tmp_path):
    """sug0: strengths in stage 3; den = 9-term tree (2 levels per register) -> 5; set groups
    NB, PB (1 rule) stay at 3, NS, PS (2 rules) -> 4, Z has level 0 (no multiplier);
    products + 2 -> 5, 6, 6, 5; numerator tree of 4 (1 level per register) -> 8; |num| -> 9;
    divider q_bits = 6 (|z| <= 56 raw) + 3 -> 18; output register 19; skid buffer 20."""
    c = _constants(tmp_path, "sug0")
    plan = plan_for(c)
    assert isinstance(plan, SugenoPlan)
    assert (plan.latency, plan.ii, plan.q_bits) == (20, 1, [6])
    assert plan.summary() == {"groups": 3, "level_units": 0, "multipliers": 4, "dividers": 1}
    core = make_core(c)
    Fragment.get(core, None)  # elaborates; raises if the netlist's last stage is not the plan's
    assert core.latency == 20


@pytest.mark.parametrize("name", ["sug1", "sug1sum"])
def test_first_order_elaborates_to_its_plan(tmp_path, name):
    c = _constants(tmp_path, name)
    plan = plan_for(c)
    # 3 linear sets x 2 nonzero coefficients; one group x level multiply per used set (4)
    assert plan.summary()["multipliers"] == 3 * 2 + 4
    assert plan.summary()["dividers"] == (1 if name == "sug1" else 0)
    Fragment.get(make_core(c), None)


def test_register_map_says_sugeno(tmp_path):
    c = _constants(tmp_path, "sug1")
    regs = fuzzy_register_map(
        c, core="x", spec_sha256="0" * 64, config_sha256="0" * 64, latency=23, ii=1
    )
    info = regs.by_name("INFO")
    assert (info.value >> 16) & 3 == 2
    assert "2 = sugeno" in " ".join(f.description for f in info.fields)


def test_the_core_refuses_what_the_rtl_lacks(tmp_path):
    c = _constants(tmp_path, "sug1")
    with pytest.raises(ConfigError, match="no and = 'einstein'"):
        make_core(dataclasses.replace(c, and_method="einstein"))
    with pytest.raises(ValueError, match="architecture 'sugeno'"):
        from octofuzz.hw.fuzzy_sugeno import FuzzySugenoCore

        FuzzySugenoCore(constants=dataclasses.replace(c, architecture="wavg"))


def test_explore_builds_sugeno_variants(tmp_path):
    """octofuzz explore on a Sugeno spec: the variant keeps architecture 'sugeno' (no
    [centroid] table), its [sugeno] table and the exact accumulator widths (the 8-bit
    config of cart2.fis was sized by hand from the refusals: 16 and 9 bits)."""
    import tomllib
    from pathlib import Path

    from octofuzz.explore import sweep as ex

    data = Path(__file__).resolve().parent / "data" / "sugeno"
    spec = load_spec(data / "cart2.fis")
    base = tomllib.loads((data / "cart2-q8.toml").read_text())
    base["sugeno"] = {"coefficient": "sQ3.14"}
    doc = ex.variant_doc(base, spec, {"strength.frac": 7})
    assert doc["fixed"]["architecture"] == "sugeno" and "centroid" not in doc
    assert doc["accumulators"] == {"numerator_bits": 16, "denominator_bits": 9}
    assert 'coefficient = "sQ3.14"' in ex.config_toml(doc)
    assert ex.variant_doc(base, spec, {"rounding": "truncate"})["rounding"]["linear"] == "truncate"
