# SPDX-License-Identifier: MIT
"""Vivado batch scripts and board constraints for the cores of one ``octofuzz rtl`` build.

Written into ``<out>/vivado/`` (no Vivado here: ``tests/test_hw_vivado.py`` lints them with
tclint and parses what they name; a user with Vivado runs them as they are):

- ``project.tcl``: ``vivado -mode batch -source vivado/project.tcl -tclargs board=pynq-z2``
  creates the project for the board's part (:data:`BOARDS`; the board file is applied when
  Vivado has it), adds the AXI4-Lite tops and their bus modules, builds the block design
  (``processing_system7`` with M_AXI_GP0, FCLK_CLK0 and IRQ_F2P, its block automation, one
  ``axi_interconnect`` with a master port per core, ``proc_sys_reset``, each core's ``irq``
  through an ``xlconcat`` into IRQ_F2P, the addresses of :data:`BASE_ADDRESS` on), validates
  it, makes the HDL wrapper, runs synthesis and implementation to the bitstream and exports
  the ``.xsa``. ``selftest=DIR/octofuzz_selftest_<set>.v`` adds the self-test top of
  ``octofuzz vectors selftest`` with its LEDs on the board's pins (``selftest_<board>.xdc``);
  ``cores=a,b`` keeps a subset of the cores, ``jobs=N`` the parallel runs.
- ``ooc.tcl``: ``vivado -mode batch -source vivado/ooc.tcl -tclargs top=<module> mhz=200``:
  out-of-context synthesis and implementation of one emitted module with ``create_clock`` at
  the given frequency; writes ``report_utilization`` and ``report_timing_summary`` under
  ``vivado/ooc/<module>/``.
- ``selftest_<board>.xdc``: LED pins of the self-test (``led_pass``, ``led_done``) per board.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "BASE_ADDRESS",
    "BOARDS",
    "Board",
    "address_map",
    "clock_port",
    "render_block_design_tcl",
    "render_ooc_tcl",
    "render_project_tcl",
    "render_selftest_xdc",
    "write_vivado_files",
]

#: First M_AXI_GP0 address a core gets (what Vivado's address editor gives the first slave,
#: and ``OFZ_BASEADDR``'s default in vectors/ps/ofz_io_zynq.c); the next cores follow
#: :data:`ADDRESS_STRIDE` apart.
BASE_ADDRESS = 0x43C0_0000
ADDRESS_STRIDE = 0x1_0000


@dataclass(frozen=True)
class Board:
    """A Zynq-7000 board: part, board-file pattern, LED pins (LVCMOS33) for the self-test."""

    name: str
    part: str
    board_glob: str
    led_pass: str
    led_done: str
    leds: str  # what the pins are called on the board


BOARDS = (
    Board("pynq-z2", "xc7z020clg400-1", "*pynq-z2*", "R14", "P14", "LD0 / LD1"),
    Board("zybo-z7-20", "xc7z020clg400-1", "*zybo-z7-20*", "M14", "M15", "LD0 / LD1"),
    Board("zedboard", "xc7z020clg484-1", "*zedboard*", "T22", "T21", "LD0 / LD1"),
)


def address_map(rmaps) -> list[tuple[str, int, int]]:
    """(AXI4-Lite top module, base address, range in bytes) per register map, in order."""
    return [
        (f"{rmap.core}_axil", BASE_ADDRESS + k * ADDRESS_STRIDE, 1 << rmap.addr_bits)
        for k, rmap in enumerate(rmaps)
    ]


def clock_port(hdl_text: str) -> str:
    """The clock input of an emitted module: ``aclk`` (bus tops) or ``clk`` (Amaranth cores)."""
    for name in ("aclk", "clk"):
        pattern = rf"^\s*input\s+(?:wire\s+)?{name}\s*[,;]?\s*$"
        if re.search(pattern, hdl_text, re.M):
            return name
    raise ValueError("no aclk or clk input")


def _range_text(size: int) -> str:
    return f"{size // 1024}K" if size % 1024 == 0 else str(size)


def _dict_entry(var: str, key: str, head: str, files: list[str]) -> str:
    """``dict set var key {head {file ...}}`` over several lines (Tcl braces span lines)."""
    body = "\n".join(f"        {f}" for f in files)
    return f"dict set {var} {key} {{\n    {head} {{\n{body}\n    }}\n}}"


_ARGS = """\
# key=value arguments after -tclargs
proc ofz_args {defaults} {
    set args $defaults
    foreach item $::argv {
        set kv [split $item =]
        if {[llength $kv] != 2 || ![dict exists $defaults [lindex $kv 0]]} {
            error "octofuzz: $item: expected one of [dict keys $defaults] as key=value"
        }
        dict set args [lindex $kv 0] [lindex $kv 1]
    }
    return $args
}
"""


def render_block_design_tcl(cores: list[tuple[str, list[str], int, int]]) -> str:
    """``block_design.tcl`` for ``cores``: (AXI4-Lite top module, its source files relative
    to the build folder, base address, range in bytes) per core. Sourced by ``project.tcl``,
    or by FuseSoC's ``synth`` target as a ``tclSource`` hook (then it builds the design with
    every core, in the project FuseSoC made)."""
    core_lines = "\n".join(
        _dict_entry("ofz_cores", top, f"0x{base:08X} {_range_text(size)}", files)
        for top, files, base, size in cores
    )
    return f"""\
# SPDX-License-Identifier: MIT
# Block design of the octofuzz cores of this build: processing_system7 (M_AXI_GP0,
# FCLK_CLK0, IRQ_F2P), axi_interconnect, proc_sys_reset, the cores, their interrupts, their
# addresses; validated, with its HDL wrapper octofuzz_wrapper added to the project.
# Generated by octofuzz hw.vivado; do not edit. Sourced by project.tcl, or by FuseSoC's
# synth target (octofuzz.core), which gets every core.

# AXI4-Lite top -> {{base address, range, sources relative to the build folder}}
set ofz_cores [dict create]
{core_lines}

# tops: AXI4-Lite tops (keys of ofz_cores); selftest: the self-test top module or ""
proc ofz_block_design {{tops selftest}} {{
    global ofz_cores
    create_bd_design octofuzz
    set ps [create_bd_cell -type ip -vlnv xilinx.com:ip:processing_system7:5.5 ps7]
    apply_bd_automation -rule xilinx.com:bd_rule:processing_system7 \\
        -config {{make_external "FIXED_IO, DDR" apply_board_preset "1"}} $ps
    set_property -dict [list CONFIG.PCW_USE_M_AXI_GP0 1 CONFIG.PCW_EN_CLK0_PORT 1 \\
        CONFIG.PCW_FPGA0_PERIPHERAL_FREQMHZ 100 CONFIG.PCW_USE_FABRIC_INTERRUPT 1 \\
        CONFIG.PCW_IRQ_F2P_INTR 1] $ps
    set clk [get_bd_pins ps7/FCLK_CLK0]
    connect_bd_net $clk [get_bd_pins ps7/M_AXI_GP0_ACLK]

    create_bd_cell -type ip -vlnv xilinx.com:ip:proc_sys_reset:5.0 rst_ps7
    connect_bd_net $clk [get_bd_pins rst_ps7/slowest_sync_clk]
    connect_bd_net [get_bd_pins ps7/FCLK_RESET0_N] [get_bd_pins rst_ps7/ext_reset_in]
    set periph_rst [get_bd_pins rst_ps7/peripheral_aresetn]

    set slaves $tops
    if {{$selftest ne ""}} {{
        lappend slaves $selftest
    }}
    set n [llength $slaves]
    set ic [create_bd_cell -type ip -vlnv xilinx.com:ip:axi_interconnect:2.1 axi_ic]
    set_property CONFIG.NUM_MI $n $ic
    connect_bd_intf_net [get_bd_intf_pins ps7/M_AXI_GP0] [get_bd_intf_pins axi_ic/S00_AXI]
    connect_bd_net $clk [get_bd_pins axi_ic/ACLK] [get_bd_pins axi_ic/S00_ACLK]
    connect_bd_net [get_bd_pins rst_ps7/interconnect_aresetn] [get_bd_pins axi_ic/ARESETN]
    connect_bd_net $periph_rst [get_bd_pins axi_ic/S00_ARESETN]

    set irqs [create_bd_cell -type ip -vlnv xilinx.com:ip:xlconcat:2.1 irq_concat]
    set_property CONFIG.NUM_PORTS $n $irqs
    connect_bd_net [get_bd_pins irq_concat/dout] [get_bd_pins ps7/IRQ_F2P]

    set k 0
    foreach top $slaves {{
        set cell u_$top
        create_bd_cell -type module -reference $top $cell
        set mi [format M%02d $k]
        connect_bd_intf_net [get_bd_intf_pins axi_ic/${{mi}}_AXI] [get_bd_intf_pins $cell/S_AXI]
        connect_bd_net $clk [get_bd_pins axi_ic/${{mi}}_ACLK] [get_bd_pins $cell/aclk]
        connect_bd_net $periph_rst [get_bd_pins axi_ic/${{mi}}_ARESETN] \\
            [get_bd_pins $cell/aresetn]
        connect_bd_net [get_bd_pins $cell/irq] [get_bd_pins irq_concat/In$k]
        incr k
    }}

    # addresses: each register map's window (regmap.md), the self-test after the cores
    foreach top $tops {{
        lassign [dict get $ofz_cores $top] base range
        assign_bd_address -offset $base -range $range [get_bd_addr_segs u_$top/S_AXI/*]
    }}
    if {{$selftest ne ""}} {{
        set base [expr {{0x{BASE_ADDRESS:08X} + [llength $tops] * 0x{ADDRESS_STRIDE:X}}}]
        assign_bd_address -offset $base -range 4K [get_bd_addr_segs u_$selftest/S_AXI/*]
        foreach led {{led_pass led_done}} {{
            create_bd_port -dir O $led
            connect_bd_net [get_bd_pins u_$selftest/$led] [get_bd_ports $led]
        }}
    }}
    validate_bd_design
    save_bd_design
    add_files -norecurse [make_wrapper -files [get_files octofuzz.bd] -top]
    set_property top octofuzz_wrapper [current_fileset]
    update_compile_order -fileset sources_1
}}

# sourced by FuseSoC: every core whose top is in the project
if {{![info exists ofz_from_project]}} {{
    set tops {{}}
    foreach top [dict keys $ofz_cores] {{
        if {{[llength [get_files -quiet $top.v]]}} {{
            lappend tops $top
        }}
    }}
    ofz_block_design $tops ""
}}
"""


def render_project_tcl() -> str:
    """``project.tcl``: project for a board, sources, :func:`render_block_design_tcl`'s block
    design, bitstream and ``.xsa``."""
    boards = "\n".join(f"    {b.name} {{{b.part} {b.board_glob}}}" for b in BOARDS)
    return f"""\
# SPDX-License-Identifier: MIT
# Vivado project, block design and bitstream for the octofuzz cores of this build.
# Generated by octofuzz hw.vivado; do not edit. From the build folder's parent:
#   vivado -mode batch -source rtl/vivado/project.tcl -tclargs board=pynq-z2
# Arguments: board=({"|".join(b.name for b in BOARDS)}) cores=a,b (default all)
# selftest=FILE.v jobs=N out=DIR (default: vivado/<board> beside this script).

{_ARGS}
# board -> {{part board-file pattern}}
set ofz_boards [dict create \\
{boards.replace(chr(10), " " + chr(92) + chr(10))} \\
]

set here [file dirname [file normalize [info script]]]
set rtl [file dirname $here]
set ofz_from_project 1
source [file join $here block_design.tcl]
set opts [ofz_args [dict create board pynq-z2 cores all selftest "" jobs 2 out ""]]
set board [dict get $opts board]
if {{![dict exists $ofz_boards $board]}} {{
    error "octofuzz: board=$board: expected one of [dict keys $ofz_boards]"
}}
lassign [dict get $ofz_boards $board] part board_glob
set out [dict get $opts out]
if {{$out eq ""}} {{
    set out [file join $here $board]
}}

create_project -force octofuzz $out -part $part
set board_part [lindex [get_board_parts -quiet -latest_file_version $board_glob] 0]
if {{$board_part ne ""}} {{
    set_property board_part $board_part [current_project]
}}

# ---- sources
set tops [split [dict get $opts cores] ,]
if {{$tops eq "all"}} {{
    set tops [dict keys $ofz_cores]
}}
foreach top $tops {{
    if {{![dict exists $ofz_cores $top]}} {{
        error "octofuzz: cores: $top: expected some of [dict keys $ofz_cores]"
    }}
    foreach f [lindex [dict get $ofz_cores $top] 2] {{
        add_files -norecurse [file join $rtl $f]
    }}
}}
set selftest [dict get $opts selftest]
set st_top ""
if {{$selftest ne ""}} {{
    set selftest [file normalize $selftest]
    set st_top [file rootname [file tail $selftest]]
    add_files -norecurse [list $selftest [file rootname $selftest]_regs.sv]
    add_files -fileset constrs_1 -norecurse [file join $here selftest_$board.xdc]
}}
update_compile_order -fileset sources_1

# ---- block design, wrapper, bitstream, hardware platform
ofz_block_design $tops $st_top
launch_runs impl_1 -to_step write_bitstream -jobs [dict get $opts jobs]
wait_on_run impl_1
if {{[get_property PROGRESS [get_runs impl_1]] ne "100%"}} {{
    error "octofuzz: implementation failed: see [get_property DIRECTORY [get_runs impl_1]]"
}}
write_hw_platform -fixed -include_bit -force [file join $out octofuzz.xsa]
puts "octofuzz: [file join $out octofuzz.xsa]"
"""


def render_ooc_tcl(modules: list[tuple[str, str, list[str]]]) -> str:
    """``ooc.tcl`` for ``modules``: (module, clock port, source files relative to the build
    folder) per emitted module."""
    lines = "\n".join(_dict_entry("ofz_modules", top, clk, files) for top, clk, files in modules)
    first = modules[0][0]
    return f"""\
# SPDX-License-Identifier: MIT
# Out-of-context synthesis and implementation of one octofuzz module with a clock
# constraint; writes report_utilization and report_timing_summary.
# Generated by octofuzz hw.vivado; do not edit. From the build folder's parent:
#   vivado -mode batch -source rtl/vivado/ooc.tcl -tclargs top={first} mhz=200
# Arguments: top=MODULE mhz=MHZ part=PART out=DIR (default: vivado/ooc/<top>).

{_ARGS}
# module -> {{clock port, sources relative to the build folder}}
set ofz_modules [dict create]
{lines}

set here [file dirname [file normalize [info script]]]
set rtl [file dirname $here]
set opts [ofz_args [dict create top {first} mhz 200 part xc7z020clg400-1 out ""]]
set top [dict get $opts top]
if {{![dict exists $ofz_modules $top]}} {{
    error "octofuzz: top=$top: expected one of [dict keys $ofz_modules]"
}}
lassign [dict get $ofz_modules $top] clk files
set out [dict get $opts out]
if {{$out eq ""}} {{
    set out [file join $here ooc $top]
}}
file mkdir $out
set period [format %.3f [expr {{1000.0 / [dict get $opts mhz]}}]]

set xdc [file join $out clock.xdc]
set fh [open $xdc w]
puts $fh "create_clock -name $clk -period $period \\[get_ports $clk\\]"
close $fh

create_project -in_memory -part [dict get $opts part]
foreach f $files {{
    if {{[file extension $f] eq ".sv"}} {{
        read_verilog -sv [file join $rtl $f]
    }} else {{
        read_verilog [file join $rtl $f]
    }}
}}
read_xdc -mode out_of_context $xdc
synth_design -top $top -part [dict get $opts part] -mode out_of_context
opt_design
place_design
route_design
report_utilization -file [file join $out utilization.rpt]
report_timing_summary -file [file join $out timing_summary.rpt]
set wns [get_property SLACK [get_timing_paths -max_paths 1 -nworst 1 -setup]]
puts "octofuzz: $top at [dict get $opts mhz] MHz: WNS $wns ns; reports in $out"
"""


def render_selftest_xdc(board: Board) -> str:
    """The self-test's LED pins on ``board`` (LVCMOS33)."""
    return (
        "# SPDX-License-Identifier: MIT\n"
        f"# octofuzz self-test LEDs on {board.name} ({board.part}): {board.leds}.\n"
        "# Generated by octofuzz hw.vivado; do not edit.\n"
        f"set_property -dict {{PACKAGE_PIN {board.led_pass} IOSTANDARD LVCMOS33}} "
        "[get_ports led_pass]\n"
        f"set_property -dict {{PACKAGE_PIN {board.led_done} IOSTANDARD LVCMOS33}} "
        "[get_ports led_done]\n"
    )


def write_vivado_files(out_dir, cores, rmaps, write) -> list[Path]:
    """Write ``out_dir/vivado/*`` for ``cores`` (:class:`octofuzz.hw.build.CoreBuild`) whose
    AXI4-Lite register maps are ``rmaps`` (same order as their AXI4-Lite tops); ``write(path,
    text)`` writes one file and returns its path."""
    out_dir = Path(out_dir)
    vivado = out_dir / "vivado"
    vivado.mkdir(parents=True, exist_ok=True)
    axil = [cb for cb in cores if cb.axil_top is not None]
    by_top = {top: (base, size) for top, base, size in address_map(rmaps)}
    project = []
    for cb in axil:
        top = cb.axil_top.stem
        base, size = by_top[top]
        project.append((top, [cb.axil_top.name, cb.axil_regs.name], base, size))
    modules = []
    for cb in cores:
        modules.append((cb.sv.stem, clock_port(cb.sv.read_text()), [cb.sv.name]))
        for wrapper, inner in ((cb.axil_top, cb.axil_regs), (cb.axis_top, cb.axis_core)):
            if wrapper is None:
                continue
            files = [wrapper.name] + ([inner.name] if inner is not None else [cb.sv.name])
            modules.append((wrapper.stem, clock_port(wrapper.read_text()), files))
            if inner is not None:  # the Amaranth bus module on its own
                modules.append((inner.stem, clock_port(inner.read_text()), [inner.name]))
    files = [
        write(vivado / "block_design.tcl", render_block_design_tcl(project)),
        write(vivado / "project.tcl", render_project_tcl()),
    ]
    files.append(write(vivado / "ooc.tcl", render_ooc_tcl(modules)))
    for board in BOARDS:
        files.append(write(vivado / f"selftest_{board.name}.xdc", render_selftest_xdc(board)))
    return files
