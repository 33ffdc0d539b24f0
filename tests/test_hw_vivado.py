# SPDX-License-Identifier: MIT
"""octofuzz.hw.vivado: the Vivado scripts pass tclint, and a dry run in a real Tcl interpreter
(Python's tkinter.Tcl, every Vivado command a stub that records its call) shows that they name
every emitted file, the right tops, and the address map of the register maps."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
from board_fixtures import GROUP, board_build, dry_run

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group(GROUP)]
ROOT = Path(__file__).resolve().parents[1]
TCLINT = Path(sys.executable).with_name("tclint")

#: LED pins of the self-test, from the boards' master XDC files (Digilent, TUL, Avnet).
LED_PINS = {
    "pynq-z2": ("R14", "P14"),
    "zybo-z7-20": ("M14", "M15"),
    "zedboard": ("T22", "T21"),
}
PARTS = {
    "pynq-z2": "xc7z020clg400-1",
    "zybo-z7-20": "xc7z020clg400-1",
    "zedboard": "xc7z020clg484-1",
}


def _calls(calls, name):
    return [c for c in calls if c[0] == name]


def _modules(path: Path) -> list[str]:
    return re.findall(r"^\s*module\s+(\w+)", path.read_text(), re.M)


def test_tclint_passes():
    out, _build = board_build()
    vivado = out / "vivado"
    scripts = sorted(vivado.glob("*.tcl"))
    assert [p.name for p in scripts] == ["block_design.tcl", "ooc.tcl", "project.tcl"]
    proc = subprocess.run(
        [str(TCLINT), *map(str, scripts)], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    xdc = sorted(vivado.glob("*.xdc"))
    proc = subprocess.run(
        [str(TCLINT), "--extensions", "xdc", *map(str, xdc)], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_tclint_can_fail(tmp_path):
    bad = tmp_path / "bad.tcl"
    bad.write_text("if {1} {\n  puts x\n}\nset a [expr $b + 1]\n")  # unbraced expr
    proc = subprocess.run([str(TCLINT), str(bad)], capture_output=True, text=True)
    assert proc.returncode != 0


@pytest.mark.parametrize("board", sorted(LED_PINS))
def test_project_script(board, tmp_path):
    out, build = board_build()
    calls = dry_run(out / "vivado" / "project.tcl", [f"board={board}", f"out={tmp_path}"])
    create = _calls(calls, "create_project")[0]
    assert create[-1] == PARTS[board]
    # sources: each AXI4-Lite top and its bus module, as files that exist
    added = [Path(c[-1]) for c in _calls(calls, "add_files") if "-fileset" not in c]
    axil = [cb for cb in build.cores if cb.axil_top is not None]
    assert {p.resolve() for p in added[:-1]} == {
        p.resolve() for cb in axil for p in (cb.axil_top, cb.axil_regs)
    }
    assert all(p.is_file() for p in added[:-1])
    # one module-reference cell per top, named after the module its .v declares
    refs = [c[c.index("-reference") + 1] for c in _calls(calls, "create_bd_cell") if "module" in c]
    assert refs == [_modules(cb.axil_top)[0] for cb in axil]
    ips = {
        c[c.index("-vlnv") + 1].split(":")[2]
        for c in _calls(calls, "create_bd_cell")
        if "-vlnv" in c
    }
    assert ips == {"processing_system7", "proc_sys_reset", "axi_interconnect", "xlconcat"}
    assert ["connect_bd_net", "irq_concat/dout", "ps7/IRQ_F2P"] in calls
    for step in ("validate_bd_design", "save_bd_design", "make_wrapper", "wait_on_run"):
        assert _calls(calls, step), step
    assert ["set_property", "top", "octofuzz_wrapper", "current_fileset"] in calls
    assert _calls(calls, "launch_runs")[0][1:4] == ["impl_1", "-to_step", "write_bitstream"]
    assert _calls(calls, "write_hw_platform")[0][-1] == str(tmp_path / "octofuzz.xsa")


def _address_map(calls) -> dict[str, tuple[int, int]]:
    """{top: (base, range in bytes)} from the assign_bd_address calls."""
    units = {"K": 1024, "M": 1 << 20}
    amap = {}
    for c in _calls(calls, "assign_bd_address"):
        base = int(c[c.index("-offset") + 1], 0)
        text = c[c.index("-range") + 1]
        size = int(text[:-1]) * units[text[-1]] if text[-1] in units else int(text, 0)
        top = re.fullmatch(r"u_(\w+)/S_AXI/\*", c[-1]).group(1)
        amap[top] = (base, size)
    return amap


def test_address_map_equals_the_register_maps(tmp_path):
    out, build = board_build()
    calls = dry_run(out / "vivado" / "project.tcl", ["board=zedboard", f"out={tmp_path}"])
    amap = _address_map(calls)
    rdl = sorted(p.stem for p in out.glob("*.rdl"))
    assert sorted(t.removesuffix("_axil") for t in amap) == rdl
    first = re.search(
        r"#define OFZ_BASEADDR (0x[0-9A-Fa-f]+)u", (ROOT / "vectors/ps/ofz_io_zynq.c").read_text()
    )
    spans = sorted(amap.values())
    assert spans[0][0] == int(first.group(1), 16)  # what the PS program expects first
    for top, (base, size) in amap.items():
        # the window is the one the top declares (ADDR_WIDTH) and the register map fills
        width = int(re.search(r"ADDR_WIDTH (\d+)", (out / f"{top}.v").read_text()).group(1))
        assert size == 1 << width, top
        regs = re.findall(
            r"@ 0x([0-9A-F]+);", (out / f"{top.removesuffix('_axil')}.rdl").read_text()
        )
        assert max(int(r, 16) for r in regs) < size, top
        assert base % size == 0, top
    for (b0, s0), (b1, _s1) in zip(spans, spans[1:], strict=False):
        assert b0 + s0 <= b1  # no overlap


def test_selftest_variant_constrains_the_leds(tmp_path):
    out, build = board_build()
    top = tmp_path / "octofuzz_selftest_x.v"
    calls = dry_run(
        out / "vivado" / "project.tcl",
        ["board=pynq-z2", "cores=octofuzz_tiny_wavg_axil", f"selftest={top}", f"out={tmp_path}"],
    )
    constrs = [c for c in _calls(calls, "add_files") if "constrs_1" in c]
    xdc = Path(constrs[0][-1])
    assert xdc.name == "selftest_pynq-z2.xdc" and xdc.is_file()
    refs = [c[c.index("-reference") + 1] for c in _calls(calls, "create_bd_cell") if "module" in c]
    assert refs == ["octofuzz_tiny_wavg_axil", "octofuzz_selftest_x"]
    assert ["create_bd_port", "-dir", "O", "led_pass"] in calls
    amap = _address_map(calls)
    assert amap["octofuzz_selftest_x"][0] > amap["octofuzz_tiny_wavg_axil"][0]


@pytest.mark.parametrize("board", sorted(LED_PINS))
def test_selftest_xdc_pins(board):
    out, _build = board_build()
    text = (out / "vivado" / f"selftest_{board}.xdc").read_text()
    pins = dict(re.findall(r"PACKAGE_PIN (\w+) IOSTANDARD LVCMOS33\} \[get_ports (\w+)\]", text))
    assert pins == dict(zip(LED_PINS[board], ("led_pass", "led_done"), strict=True))


def test_ooc_script_for_every_emitted_module(tmp_path):
    out, build = board_build()
    hdl = sorted(p for p in out.iterdir() if p.suffix in (".v", ".sv"))
    modules = {m: p for p in hdl for m in _modules(p)}
    script = out / "vivado" / "ooc.tcl"
    text = script.read_text()
    for p in hdl:  # every emitted HDL file is named
        assert re.search(rf"^\s+{re.escape(p.name)}$", text, re.M), p.name
    for top in modules:
        work = tmp_path / top
        calls = dry_run(script, [f"top={top}", "mhz=250", f"out={work}"])
        reads = [Path(c[-1]) for c in _calls(calls, "read_verilog")]
        assert all(p.is_file() for p in reads), top
        declared = {m for p in reads for m in _modules(p)}
        assert top in declared, top
        synth = _calls(calls, "synth_design")[0]
        assert synth[synth.index("-top") + 1] == top
        assert synth[-2:] == ["-mode", "out_of_context"]
        clock = (work / "clock.xdc").read_text()
        port = re.search(r"get_ports (\w+)", clock).group(1)
        assert re.search(rf"^\s*input\s+(?:wire\s+)?{port}\b", modules[top].read_text(), re.M)
        assert "-period 4.000" in clock
        assert [c[0] for c in calls if c[0].startswith("report_")] == [
            "report_utilization",
            "report_timing_summary",
        ]
