# SPDX-License-Identifier: MIT
"""The Verilator optimiser bug behind ``sim/fuzzy_cosim.harness_workaround_flags``'s -O0
(tests/data/verilator_bug/README.md): ``|{4'h8 >> s, 5'h13 >> s}`` on 1-bit wires is wrong
for s = 4 at -O3, right at -O0. The -O3 case is a strict xfail: once a Verilator update
fixes the bug it fails, the cue to re-measure the workaround (docs/cosim.md)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from octofuzz.sim.runner import build_verilated

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("verilator-bug")]

DATA = Path(__file__).parent / "data" / "verilator_bug"


def _run(flags: tuple[str, ...]) -> subprocess.CompletedProcess:
    exe = build_verilated(
        name="verilator-bug",
        sources=[DATA / "t.sv"],
        toplevel="t",
        harness_cpp=DATA / "tb.cpp",
        flags=flags,
    )
    return subprocess.run([str(exe)], capture_output=True, text=True, check=False)


def test_reproducer_right_at_O0():
    proc = _run(("-O0",))
    assert proc.returncode == 0, proc.stdout
    assert proc.stdout.count("expected") == 8 and "WRONG" not in proc.stdout


@pytest.mark.xfail(
    strict=True, raises=AssertionError, reason="Verilator 5.048 -O3: y wrong for s = 4 (README.md)"
)
def test_reproducer_right_at_O3():
    proc = _run(())
    assert proc.returncode == 0, proc.stdout
