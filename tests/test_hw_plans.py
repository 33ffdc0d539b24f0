# SPDX-License-Identifier: MIT
"""octofuzz.hw.plans: the cores' schedules from the constants alone, without Amaranth.

The expected latencies and initiation intervals are the measured figures of
docs/hardware.md (clocks counted in simulation); ``tests/test_hw_cores.py`` counts them
again on the built netlist, and every core checks its plan while it elaborates.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.plans import (
    CentroidPlan,
    HopfieldPlan,
    WavgPlan,
    plan_for,
    signed_tree_stage,
    tree_stage,
)

REPO = Path(__file__).resolve().parents[1]


def _constants(config: str, text_edit=None, tmp_path=None):
    spec = load_spec("paper")
    path = REPO / "golden" / "configs" / f"{config}.toml"
    if text_edit is not None:
        edited = tmp_path / path.name
        edited.write_text(text_edit(path.read_text()))
        path = edited
    return build_constants(spec, load_fixed_config(str(path), spec))


def test_plans_import_no_amaranth():
    """Pure Python: importing the plans (and computing one) loads no Amaranth module."""
    code = (
        "import sys\n"
        "from octofuzz.golden.fixed import build_constants, load_fixed_config\n"
        "from octofuzz.golden.spec_loader import load_spec\n"
        "from octofuzz.hw.plans import plan_for\n"
        "spec = load_spec('paper')\n"
        "c = build_constants(spec, load_fixed_config('golden/configs/paper-q.toml', spec))\n"
        "print(plan_for(c).latency)\n"
        "loaded = sorted(m for m in sys.modules if m.split('.')[0] == 'amaranth')\n"
        "assert not loaded, loaded\n"
    )
    run = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "99"


@pytest.mark.parametrize(
    ("config", "kind", "latency", "ii"),
    [
        ("paper-q-wavg", WavgPlan, 28, 1),
        ("paper-q8-wavg", WavgPlan, 26, 1),
        ("paper-q", CentroidPlan, 99, 64),
        ("paper-q8", CentroidPlan, 49, 16),
    ],
)
def test_documented_schedules(config, kind, latency, ii):
    """docs/hardware.md: paper-q-wavg 28 / 1 (LATENCY register), paper-q8-wavg 26 / 1,
    paper-q 99 / 64, paper-q8 49 / 16."""
    plan = plan_for(_constants(config))
    assert isinstance(plan, kind)
    assert (plan.latency, plan.ii) == (latency, ii)


def test_centroid_with_8_lanes(tmp_path):
    """paper-q with lanes = 8: latency 71, II 32 (docs/hardware.md, measured)."""
    c = _constants("paper-q", lambda t: t.replace("\nlanes = 4", "\nlanes = 8"), tmp_path)
    plan = plan_for(c)
    assert (plan.block, plan.latency, plan.ii) == (32, 71, 32)


def test_tree_stages_by_hand():
    # 4 operands in stage 3, a register every 2 levels: 4 -> 2 -> 1, no middle register
    assert tree_stage([3, 3, 3, 3]) == 4
    # 8 operands: 8 -> 4 -> 2 (register: stage 4) -> 1, result register
    assert tree_stage([3] * 8) == 5
    # the latest operand sets the start; one operand is just registered
    assert tree_stage([1, 5]) == 6
    assert tree_stage([2]) == 3
    # one level per stage: 4 -> 2 (register) -> 1, result register
    assert tree_stage([0] * 4, levels_per_stage=1) == 2
    assert signed_tree_stage([6] * 4) == 8
    assert signed_tree_stage([6] * 5) == 9  # 5 -> 3 -> 2 -> 1
    assert signed_tree_stage([]) == 0


def test_hopfield_plan():
    """docs/hopfield.md: o.valid I clocks (sync) or I*N clocks (async) after the accept;
    back to back a vector takes I + 2 (sync), I*N + 2 (async)."""
    plan = plan_for(load_hopfield_spec("hopfield-paper"))
    assert isinstance(plan, HopfieldPlan)
    assert [plan.latency(i) for i in (1, 2, 8)] == [1, 2, 8]
    assert [plan.latency(i, "async") for i in (1, 2)] == [3, 6]
    assert (plan.ii(2), plan.ii(2, "async")) == (4, 8)


def test_unknown_architecture_is_refused():
    class Odd:
        architecture = "fir"

    with pytest.raises(ValueError, match="fir"):
        plan_for(Odd())
