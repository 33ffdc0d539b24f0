# SPDX-License-Identifier: MIT
"""The three checks of the emitted SystemVerilog (pyslang, verilator -Wall, synth_xilinx),
on the tiny configs of both architectures and their AXI4-Lite and AXI4-Stream tops, plus
proofs that each check can fail and a hand-computed timing estimate."""

import pytest
from hw_fixtures import write_tiny

from octofuzz.hw import checks
from octofuzz.hw.build import build_rtl

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def tiny_rtl(tmp_path_factory):
    base = tmp_path_factory.mktemp("tiny_rtl")
    spec, wavg = write_tiny(base / "in", arch="wavg")
    _, centroid = write_tiny(base / "in", arch="centroid")
    return build_rtl(str(spec), [str(wavg), str(centroid)], [], base / "out")


@pytest.mark.xdist_group("hw")
def test_pyslang_compiles_every_file(tiny_rtl):
    for cb in tiny_rtl.cores:
        checks.pyslang_compile([cb.sv])
        checks.pyslang_compile([cb.axil_top, cb.axil_regs])
        checks.pyslang_compile([cb.axis_top, cb.axis_core])


@pytest.mark.xdist_group("hw")
def test_verilator_lint_wall_is_clean(tiny_rtl):
    for cb in tiny_rtl.cores:
        vlt = cb.sv.with_suffix(".vlt").read_text()
        assert vlt.count("lint_off") == len(checks.VLT_WAIVERS)
        assert all(f"// {rule}: " in vlt for rule, _, _ in checks.VLT_WAIVERS)
        checks.verilator_lint(cb.sv)
        checks.verilator_lint(
            cb.axil_top,
            extra_files=[cb.axil_regs.with_suffix(".vlt"), cb.axil_regs],
            language="1364-2005",
        )
        checks.verilator_lint(
            cb.axis_top,
            extra_files=[cb.axis_core.with_suffix(".vlt"), cb.axis_core],
            language="1364-2005",
        )


@pytest.mark.xdist_group("hw")
def test_axil_top_is_plain_verilog_with_interface_parameters(tiny_rtl):
    for cb in tiny_rtl.cores:
        text = cb.axil_top.read_text()
        assert cb.axil_top.suffix == ".v"
        for word in ("logic", "always_ff", "always_comb", "always", "assign", "reg "):
            assert word not in text.split("module", 1)[1], f"{word} in the thin top"
        assert "PROTOCOL AXI4LITE, ADDR_WIDTH 12, DATA_WIDTH 32" in text
        assert '"ASSOCIATED_BUSIF S_AXI, ASSOCIATED_RESET aresetn"' in text
        assert '"POLARITY ACTIVE_LOW"' in text and '"SENSITIVITY LEVEL_HIGH"' in text


@pytest.mark.xdist_group("hw")
def test_synth_xilinx_maps_the_cores(tiny_rtl):
    for cb in tiny_rtl.cores:
        report = checks.synth_xilinx([cb.sv], top=cb.name)
        assert report.lut > 0 and report.ff > 0
        assert not [t for t in report.cells if t.startswith("$")], report.cells
        assert 0 < report.critical_ns < 20
        assert report.fmax_mhz_est == pytest.approx(1000 / report.critical_ns)


@pytest.mark.xdist_group("hw")
def test_synth_of_the_axil_top_counts_the_whole_top(tiny_rtl):
    cb = next(cb for cb in tiny_rtl.cores if cb.architecture == "wavg")
    core = checks.synth_xilinx([cb.sv], top=cb.name)
    top = checks.synth_xilinx([cb.axil_regs, cb.axil_top], top=f"{cb.name}_axil")
    # the core inside plus at least SCRATCH and RDATA (32 FF each) of the register file
    assert top.dsp48e1 == core.dsp48e1 and top.ramb18 == core.ramb18
    assert top.ff >= core.ff + 64, (top.ff, core.ff)
    assert top.lut > core.lut


def test_srl_counted_as_luts_and_fanout_reported(tmp_path):
    # a 16-deep shift register without reset maps to one SRL16E per bit; `en` loads the 8
    # SRLs and the 24 flip-flops of w (w's taps are all outputs: no SRL)
    v = tmp_path / "srl.v"
    v.write_text(
        "module srl(input wire clk, input wire en, input wire [7:0] d, output reg [7:0] q,\n"
        "           output reg [23:0] w);\n"
        "  reg [7:0] s [0:15];\n"
        "  integer i;\n"
        "  always @(posedge clk) if (en) begin\n"
        "    for (i = 15; i > 0; i = i - 1) s[i] <= s[i - 1];\n"
        "    s[0] <= d; q <= s[15]; w <= {w[15:0], d};\n"
        "  end\n"
        "endmodule\n"
    )
    report = checks.synth_xilinx([v], top="srl")
    assert report.srl >= 8, report.cells
    assert report.lut >= report.srl
    name, loads = report.top_fanout[0]
    assert name == "en" and loads >= 8 + 24, report.top_fanout  # q may fold into the SRLs


def test_pyslang_reports_errors(tmp_path):
    bad = tmp_path / "bad.sv"
    bad.write_text("module bad(input logic a, output logic b); assign b = a + x; endmodule\n")
    with pytest.raises(checks.CheckError, match="undeclared identifier 'x'"):
        checks.pyslang_compile([bad])


def test_verilator_lint_reports_warnings(tmp_path):
    sv = tmp_path / "unused.sv"
    sv.write_text(
        "module unused(input logic [3:0] a, output logic b);\n  assign b = a[0];\nendmodule\n"
    )
    with pytest.raises(checks.CheckError, match="UNUSEDSIGNAL"):
        checks.verilator_lint(sv)


def _cell(kind, inputs, outputs, params=None):
    dirs = {**{p: "input" for p in inputs}, **{p: "output" for p in outputs}}
    return {
        "type": kind,
        "parameters": params or {},
        "port_directions": dirs,
        "connections": {**inputs, **outputs},
    }


def test_timing_estimate_by_hand():
    m = checks.DELAY_MODEL_NS
    # FF(q=2) -> LUT -> LUT -> FF(d) ; and FF(q=10) -> CARRY4 -> CARRY4 -> FF
    module = {
        "ports": {},
        "cells": {
            "ff0": _cell("FDRE", {"C": [1], "D": [9], "CE": ["1"], "R": ["0"]}, {"Q": [2]}),
            "l1": _cell("LUT2", {"I0": [2], "I1": [2]}, {"O": [3]}),
            "l2": _cell("LUT3", {"I0": [3], "I1": [2], "I2": [3]}, {"O": [4]}),
            "ff1": _cell("FDRE", {"C": [1], "D": [4], "CE": ["1"], "R": ["0"]}, {"Q": [9]}),
        },
    }
    t = checks.estimate_timing(module)
    assert t["levels"] == 2
    expect = m["ff_clk_to_q"] + 2 * (m["net"] + m["lut"]) + m["net"] + m["ff_setup"]
    assert t["critical_ns"] == pytest.approx(expect, abs=1e-3)

    carry = {
        "ports": {},
        "cells": {
            "ff0": _cell("FDRE", {"C": [1], "D": [30], "CE": ["1"], "R": ["0"]}, {"Q": [10]}),
            "c0": _cell("CARRY4", {"CI": ["0"], "S": [10, 10, 10, 10]}, {"CO": [11, 12, 13, 14]}),
            "c1": _cell("CARRY4", {"CI": [14], "S": [10, 10, 10, 10]}, {"CO": [15, 16, 17, 18]}),
            "ff1": _cell("FDRE", {"C": [1], "D": [18], "CE": ["1"], "R": ["0"]}, {"Q": [30]}),
        },
    }
    t = checks.estimate_timing(carry)
    expect = (
        m["ff_clk_to_q"]
        + m["net"]
        + m["carry4_entry"]
        + m["carry4_chain"]
        + m["net"]
        + m["ff_setup"]
    )
    assert t["critical_ns"] == pytest.approx(expect, abs=1e-3)
    assert t["levels"] == 2


@pytest.mark.xdist_group("hw")
def test_default_configs_are_lint_clean(tmp_path):
    """`make rtl`'s cores (paper-q centroid, paper-q-wavg) with their AXI4-Lite tops:
    pyslang and verilator -Wall clean (build_rtl(check=True) raises otherwise)."""
    build = build_rtl(
        "paper",
        ["golden/configs/paper-q.toml", "golden/configs/paper-q-wavg.toml"],
        [],
        tmp_path,
        check=True,
    )
    assert [cb.architecture for cb in build.cores] == ["centroid", "wavg"]
