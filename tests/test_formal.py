# SPDX-License-Identifier: MIT
"""The SymbiYosys runner (octofuzz.sim.formal) on designs small enough to know the answer by
hand."""

from __future__ import annotations

import pytest

from octofuzz.sim.formal import FormalTask, run_task

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("formal")]

# c counts the clocks with `a` high and saturates at 9 (so c < 10 always). Step 0 is a reset
# clock (c = 0 in step 1); c can count in steps 1..5, so "c < 5" fails first in step 6, and
# "c == 3" is first reached in step 4.
COUNTER = """\
module top(input wire clk, input wire rst, input wire a);
  reg [3:0] c;
  initial c = 0;
  initial assume(rst);
  always @(posedge clk) if (rst) c <= 0; else if (a && c < 9) c <= c + 1;
  always @(*) begin
    a_below_ten: assert(c < 10);
    if (BELOW_FIVE) a_below_five: assert(c < 5);
  end
  always @(*) begin
    c_three: cover(c == 3);
    if (ELEVEN) c_eleven: cover(c == 11);
  end
endmodule
"""


def _task(name, mode, *, below_five=False, eleven=False, depth=8):
    text = COUNTER.replace("BELOW_FIVE", str(int(below_five))).replace("ELEVEN", str(int(eleven)))
    return FormalTask(name=name, top="top", mode=mode, depth=depth, sources={"top.sv": text})


def test_a_true_property_is_proven_by_induction(tmp_path):
    result = run_task(_task("counter_prove", "prove"), workdir=tmp_path)
    assert result.status == "PASS" and result.passed
    assert result.failed == () and result.trace is None


def test_a_false_property_fails_named_at_its_step_with_a_trace(tmp_path):
    result = run_task(_task("counter_bmc", "bmc", below_five=True), workdir=tmp_path)
    assert result.status == "FAIL"
    assert [(h.name, h.step) for h in result.failed] == [("top.a_below_five", 6)]
    assert result.failed_names() == {"a_below_five"}
    assert result.trace is not None and result.trace.is_file()
    assert result.trace.suffix == ".vcd" and tmp_path in result.trace.parents


def test_covers_report_reached_and_unreached(tmp_path):
    result = run_task(_task("counter_cover", "cover", eleven=True), workdir=tmp_path)
    assert result.status == "FAIL"
    assert [(h.name, h.step) for h in result.reached] == [("top.c_three", 4)]
    assert result.unreached == ("top.c_eleven",)
    assert result.failed_names() == {"c_eleven"}


def test_a_task_is_checked_when_made():
    with pytest.raises(ValueError, match="mode 'sim'"):
        FormalTask(name="t", top="top", mode="sim", depth=1, sources={})
    with pytest.raises(ValueError, match="letters, digits"):
        FormalTask(name="a b", top="top", mode="bmc", depth=1, sources={})
    with pytest.raises(ValueError, match="not .il/.sv/.v"):
        FormalTask(name="t", top="top", mode="bmc", depth=1, sources={"x.vhd": ""})
