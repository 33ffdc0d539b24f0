# SPDX-License-Identifier: MIT
"""Formal proofs of the AXI4-Lite bus logic (octofuzz.sim.formal_axil) on the register map of the
paper's wavg core: the register file proven by k-induction, its covers reached, the fuzzy
bus top (core cut away) checked, and each of issue 14's three defects, planted back into the
register file, failing its task with the property that names it."""

from __future__ import annotations

import pytest

from octofuzz.hw.regmap import fuzzy_register_map
from octofuzz.sim.formal import run_task
from octofuzz.sim.formal_axil import regfile_tasks

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("formal")]


@pytest.fixture(scope="module")
def paper_wavg():
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config("golden/configs/paper-q-wavg.toml", spec))
    rmap = fuzzy_register_map(
        c,
        core="octofuzz_paper_q_wavg",
        spec_sha256="ab" * 32,
        config_sha256="cd" * 32,
        latency=5,
        ii=1,
    )
    return c, rmap


def _run(task, tmp_path):
    result = run_task(task, workdir=tmp_path)
    print(result.summary())
    return result


@pytest.mark.parametrize("kind", ["protocol", "regs"])
def test_register_file_is_proven(paper_wavg, kind, tmp_path):
    _c, rmap = paper_wavg
    result = _run(regfile_tasks(rmap)[kind], tmp_path)
    assert result.mode == "prove"
    assert result.status == "PASS", result.summary()


COVERS = {
    "c_write",
    "c_read",
    "c_back_to_back_writes",
    "c_back_to_back_reads",
    "c_aw_before_w",
    "c_w_before_aw",
    "c_read_during_write",
}


def test_register_file_covers_are_reached(paper_wavg, tmp_path):
    _c, rmap = paper_wavg
    result = _run(regfile_tasks(rmap)["cover"], tmp_path)
    assert result.status == "PASS", result.summary()
    assert {h.name.rsplit(".", 1)[-1] for h in result.reached} == COVERS
    assert all(h.step is not None and h.step <= 8 for h in result.reached)


# each planted defect and the properties that describe it; its task must fail on one of them
DECODE = {
    # a field model reads or writes its word through a byte address other than the offset
    "a_rw_port_holds_written_bytes",
    "a_rw_reads_written_bytes",
    "a_ro_constant",
    "a_ro_reads_hardware_value",
    "a_w1s_pulse_after_write",
    "a_event_w1c_clears",
    "a_event_reads_flag",
    "a_reserved_bits_read_zero",
}
PLANTED = [
    ("byte_address", "regs", DECODE),
    ("clear_wins", "regs", {"a_event_set_never_lost"}),
    ("late_reset", "protocol", {"a_no_bvalid_in_reset", "a_no_rvalid_in_reset"}),
]


@pytest.mark.parametrize(("plant", "kind", "names"), PLANTED, ids=[p[0] for p in PLANTED])
def test_each_planted_defect_fails_its_task(paper_wavg, plant, kind, names, tmp_path):
    _c, rmap = paper_wavg
    result = _run(regfile_tasks(rmap, plant=frozenset({plant}))[kind], tmp_path)
    assert result.status == "FAIL", result.summary()
    assert result.failed_names() and result.failed_names() <= names, result.summary()
    assert result.trace is not None and result.trace.is_file()


def _top_tasks(c, rmap, plant=frozenset(), **kw):
    from octofuzz.hw.axil import AxiLiteFuzzy
    from octofuzz.sim.formal_axil import top_tasks

    def make_bus(stub):
        return AxiLiteFuzzy(core=stub, regmap=rmap, plant=plant)

    return top_tasks(c, rmap, make_bus=make_bus, latency=5, **kw)


@pytest.mark.parametrize("kind", ["protocol", "regs", "latch"])
def test_fuzzy_bus_top_is_proven(paper_wavg, kind, tmp_path):
    """The slave and stream rules (protocol), the bus-level register model with DONE and irq
    end to end (regs) and the input latch (latch), by k-induction."""
    c, rmap = paper_wavg
    result = _run(_top_tasks(c, rmap)[kind], tmp_path)
    assert (result.mode, result.status) == ("prove", "PASS"), result.summary()


def test_fuzzy_bus_top_without_the_input_latch_fails(paper_wavg, tmp_path):
    """IN_* driving the core directly (before the latch): an IN_* write between START and the
    core taking the input changes what the core computes on (BMC finds it at step 4)."""
    c, rmap = paper_wavg
    plant = frozenset({"unlatched_inputs"})
    result = _run(_top_tasks(c, rmap, plant, mode="bmc", depth=20)["latch"], tmp_path)
    assert result.status == "FAIL", result.summary()
    assert result.failed_names() == {"a_core_input_latched_at_start"}, result.summary()


# the glue invariants a BUSY that drops while the core still holds the input breaks
TIMEOUT_BREAKS = {"a_busy_is_input_offered_or_in_core", "a_latch_running_is_busy_or_start"}


def test_a_busy_timeout_is_found_by_induction_only(paper_wavg, tmp_path, monkeypatch):
    """A watchdog that drops BUSY after 2^16 clocks without a result (and so accepts a START
    while the core still holds the old input): no trace shorter than 2^16 clocks shows it
    (BMC to depth 20 passes on it: docs/formal.md), but the induction step fails on the glue
    invariants; with the watchdog cut to 4 clocks, BMC from reset breaks the same invariants,
    so the state the induction names is a reachable one."""
    import octofuzz.hw.axil

    c, rmap = paper_wavg
    plant = frozenset({"busy_timeout"})
    proof = _run(_top_tasks(c, rmap, plant)["latch"], tmp_path / "prove")
    assert proof.status == "UNKNOWN", proof.summary()
    assert proof.failed_names() and proof.failed_names() <= TIMEOUT_BREAKS, proof.summary()
    monkeypatch.setattr(octofuzz.hw.axil, "BUSY_TIMEOUT", 4)
    short = _run(_top_tasks(c, rmap, plant, mode="bmc", depth=12)["latch"], tmp_path / "short")
    assert short.status == "FAIL", short.summary()
    assert short.failed_names() and short.failed_names() <= TIMEOUT_BREAKS, short.summary()
