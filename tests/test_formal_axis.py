# SPDX-License-Identifier: MIT
"""AXI4-Stream handshake properties (octofuzz.sim.formal_axis): the skid buffer and the AXI4-Stream
top of a wavg core (core cut away) keep the handshake rules and lose, repeat or
reorder nothing (the top by k-induction); a buffer that drops a beat fails, and so does a
tlast FIFO that loses an entry; no combinational path from the consumer's
ready to the producer's ready, in the shipped tops with their real cores."""

from __future__ import annotations

import dataclasses

import pytest
from amaranth.hdl import Module, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from octofuzz.hw.sideband_fifo import SidebandFIFO
from octofuzz.sim.formal import run_task
from octofuzz.sim.formal_axil import flat_ports, formal_task
from octofuzz.sim.formal_axis import comb_paths, skid_tasks, stream_checks, stream_top_tasks

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("formal")]


class DroppingSlice(wiring.Component):
    """A one-register slice that is always ready and overwrites a stalled beat (the bug a
    skid buffer exists to avoid)."""

    def __init__(self):
        super().__init__({"i": In(stream.Signature(8)), "o": Out(stream.Signature(8))})

    def elaborate(self, platform):
        m = Module()
        m.d.comb += self.i.ready.eq(1)
        with m.If(self.i.valid):
            m.d.sync += [self.o.valid.eq(1), self.o.payload.eq(self.i.payload)]
        with m.Elif(self.o.ready):
            m.d.sync += self.o.valid.eq(0)
        return m


class PassThrough(wiring.Component):
    """Wires only: ready goes straight back (a combinational path)."""

    def __init__(self):
        super().__init__({"i": In(stream.Signature(8)), "o": Out(stream.Signature(8))})

    def elaborate(self, platform):
        m = Module()
        m.d.comb += [
            self.o.valid.eq(self.i.valid),
            self.o.payload.eq(self.i.payload),
            self.i.ready.eq(self.o.ready),
        ]
        # a register so that the module has a sync domain like the real ones
        seen = Signal()
        m.d.sync += seen.eq(self.i.valid)
        return m


def _run(task, tmp_path):
    result = run_task(task, workdir=tmp_path)
    print(result.summary())
    return result


def test_skid_buffer_keeps_the_stream_rules_and_every_beat(tmp_path):
    result = _run(skid_tasks()["stream"], tmp_path)
    assert (result.mode, result.status) == ("bmc", "PASS"), result.summary()


def test_skid_buffer_fills_and_drains(tmp_path):
    result = _run(skid_tasks()["cover"], tmp_path)
    assert result.status == "PASS", result.summary()
    assert {h.name.rsplit(".", 1)[-1] for h in result.reached} == {"c_full", "c_through"}


def test_a_slice_that_overwrites_a_stalled_beat_fails(tmp_path):
    dut = DroppingSlice()

    def attach(m, p):
        stream_checks(m, p, i="i", o="o", width=8, max_fill=2)

    task = formal_task("dropping", "bmc", 10, dut, attach, ports=flat_ports(dut, sync=True))
    result = _run(task, tmp_path)
    assert result.status == "FAIL"
    assert result.failed_names() & {
        "a_output_in_order_unchanged",
        "a_payload_stable_while_stalled",
        "a_fill_bounded",
    }, result.summary()


@pytest.fixture(scope="module")
def tiny_wavg_constants(tmp_path_factory):
    """The tiny wavg config (2 x 6-bit inputs, 8-bit output): the stream top's control logic
    does not depend on the widths, and BMC of the paper's 131-bit results is slow."""
    from hw_fixtures import constants_for, write_tiny

    return constants_for(*write_tiny(tmp_path_factory.mktemp("tiny"), arch="wavg"))


@pytest.mark.parametrize("kind", ["stream_in", "stream_out", "stream_tlast"])
def test_stream_top_keeps_the_rules_and_every_beat(tiny_wavg_constants, kind, tmp_path):
    result = _run(stream_top_tasks(tiny_wavg_constants)[kind], tmp_path)
    assert (result.mode, result.status) == ("prove", "PASS"), result.summary()


class LandsTooHigh(SidebandFIFO):
    """A side-band FIFO whose write lands at ``level`` even in a clock that also reads (one
    slot above the entry that the read shifts down): the tlast of one beat is lost."""

    def _landing(self, read):
        return self.level


def test_a_tlast_fifo_that_loses_an_entry_fails(tiny_wavg_constants, tmp_path, monkeypatch):
    import octofuzz.hw.axis

    monkeypatch.setattr(octofuzz.hw.axis, "SidebandFIFO", LandsTooHigh)
    task = stream_top_tasks(tiny_wavg_constants)["stream_tlast"]
    # BMC: the base case of the proof (4 clocks) is too short to reach the defect
    result = _run(dataclasses.replace(task, mode="bmc", depth=10), tmp_path)
    assert result.status == "FAIL", result.summary()
    assert result.failed_names() & {
        "a_output_in_order_unchanged",
        "a_chain_holds_tracked_beat",
        "a_chain_holds_fill",
    }, result.summary()


def test_stream_top_covers(tiny_wavg_constants, tmp_path):
    result = _run(stream_top_tasks(tiny_wavg_constants)["cover"], tmp_path)
    assert result.status == "PASS", result.summary()
    names = {h.name.split("formal_top.", 1)[-1] for h in result.reached}
    assert {"order_tlast.c_through", "order_out.c_full", "order_in.c_full"} <= names


def test_comb_path_check_sees_a_path_and_none_in_the_skid_buffer():
    from octofuzz.hw.skid import SkidBuffer

    assert comb_paths(PassThrough(), source="o__ready", sink="i__ready") != []
    assert comb_paths(SkidBuffer(shape=8), source="o__ready", sink="i__ready") == []


@pytest.mark.parametrize("config", ["paper-q-wavg", "paper-q"])
def test_stream_top_ready_is_registered_with_the_real_core(config):
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.hw.axis import AxiStreamFuzzy
    from octofuzz.hw.build import make_core

    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(f"golden/configs/{config}.toml", spec))
    top = AxiStreamFuzzy(core=make_core(c))
    assert comb_paths(top, source="m_axis_tready", sink="s_axis_tready") == []
