# SPDX-License-Identifier: MIT
"""One small ``octofuzz rtl`` build shared by the board-file tests (tests/test_hw_vivado.py,
tests/test_hw_fusesoc.py; same xdist group, so one worker builds it once): the tiny spec's
wavg and centroid cores, the paper's Hopfield core and a 16x4 Mexican-hat core."""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import pytest
from hw_fixtures import write_tiny

GROUP = "board-files"


@functools.cache
def board_build():
    """(build folder, :class:`octofuzz.hw.build.RtlBuild`, register maps by core name)."""
    from octofuzz.hw.build import build_rtl

    base = Path(tempfile.mkdtemp(prefix="octofuzz-board-"))
    spec, wavg = write_tiny(base / "in", arch="wavg")
    _, centroid = write_tiny(base / "in", arch="centroid")
    out = base / "rtl"
    build = build_rtl(
        str(spec), [str(wavg), str(centroid)], ["hopfield-paper"], out, mexhat_args=["16x4"]
    )
    return out, build


# Every command a script calls that Tcl itself does not have is recorded with its words; a few
# return what the script needs to go on (as Vivado would). get_files finds what read_verilog or
# add_files took.
_STUBS = r"""
set ::calls {}
set ::files {}
proc unknown {args} {
    lappend ::calls $args
    switch -- [lindex $args 0] {
        get_property {
            if {[lindex $args 1] eq "PROGRESS"} { return 100% }
            return 0.1
        }
        get_board_parts { return "" }
        make_wrapper { return octofuzz_wrapper.v }
        read_verilog - add_files {
            foreach f [lindex $args end] { lappend ::files [file tail $f] }
            return ""
        }
        get_files {
            set name [lindex $args end]
            if {[string match *.bd $name]} { return $name }
            return [lsearch -all -inline $::files $name]
        }
        default { return [lindex $args end] }
    }
}
"""


def dry_run(script: Path, argv: list[str], *, cwd: Path | None = None) -> list[list[str]]:
    """Source ``script`` with ``argv`` in a Tcl interpreter (Python's tkinter.Tcl) whose
    unknown commands are recorded; return the recorded calls (each a list of words)."""
    tkinter = pytest.importorskip("tkinter", reason="Python has no tkinter (Tcl) here")
    tcl = tkinter.Tcl()
    tcl.eval(_STUBS)
    tcl.eval("set ::argv {" + " ".join(argv) + "}")
    if cwd is not None:
        tcl.eval(f"cd {{{cwd}}}")
    tcl.eval(f"source {{{script}}}")
    return [list(tcl.splitlist(c)) for c in tcl.splitlist(tcl.eval("set ::calls"))]
