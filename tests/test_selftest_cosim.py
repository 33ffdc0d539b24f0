# SPDX-License-Identifier: MIT
"""Self-test wrapper RTL (Verilator + cocotbext-axi, sim/tb_selftest.py): a good vector set
passes; with one bit of one expected word flipped the registers report exactly that index.

One Verilator build: the Vivado top around the paper's Hopfield network, its ROMs holding
the exhaustive set (27 ternary inputs x 2 modes = 54 vectors) generated here. The corrupted
word is planted in the expected-output block RAM of the running simulation (VPI), at the
index and bit chosen below; the path from a corrupted ``expected.mem`` file into the ROM is
covered in the Amaranth simulator (tests/test_selftest.py).
"""

from __future__ import annotations

import hashlib
import importlib.metadata

import pytest

from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.vectors import VectorParams, generate, write_vector_set
from octofuzz.hw.hopfield import build_hopfield_core
from octofuzz.hw.selftest import load_vectors, selftest_register_map, write_selftest_rtl
from octofuzz.sim import runner
from octofuzz.sim.axil_cosim import SELFTEST_MAGIC, bus_config, read_trace

pytestmark = pytest.mark.sim

CORRUPT_INDEX, CORRUPT_BIT = 37, 7


def _version_word() -> int:
    """X.Y.Z of the installed octofuzz as X << 16 | Y << 8 | Z (docs/hardware.md)."""
    major, minor, patch = (int(p) for p in importlib.metadata.version("octofuzz").split(".")[:3])
    return major << 16 | minor << 8 | patch  # bit 7 = iterations bit 1 (after the 6 state bits)


@pytest.mark.xdist_group("cosim-selftest")
def test_selftest_passes_and_reports_the_corrupted_index(tmp_path):
    vector_dir = tmp_path / "vectors"
    write_vector_set(
        generate(VectorParams("hopfield", "hopfield-paper", "", "exhaustive")), vector_dir
    )
    spec = load_hopfield_spec("hopfield-paper")
    name = "octofuzz_selftest_hp"
    paths = write_selftest_rtl(
        build_hopfield_core(spec), load_vectors(vector_dir), tmp_path / "rtl", name=name
    )
    expected_id = hashlib.sha256((vector_dir / "expected.mem").read_bytes()).hexdigest()[:8]
    regmap = selftest_register_map(load_vectors(vector_dir), core=name)
    offsets = {r.name: r.offset for r in regmap.registers}
    # the bus checks of every AXI4-Lite top; a "run" is one replay of the good set
    bus = bus_config(
        regmap,
        magic=SELFTEST_MAGIC,
        runs=[
            {
                "writes": [],
                "expect": [[offsets["MISMATCHES"], 0], [offsets["FIRST_FAIL"], 0xFFFF_FFFF]],
            }
        ],
        work_dir=tmp_path,
    )
    results = runner.run_cocotb(
        name=name,
        sources=[paths["inner"], paths["top"]],
        toplevel=name,
        test_module=["octofuzz.sim.tb_selftest", "octofuzz.sim.tb_axil_bus"],
        extra_env={
            "OCTOFUZZ_ST_COUNT": "54",
            "OCTOFUZZ_ST_VECTORS_ID": expected_id,
            "OCTOFUZZ_ST_MISMATCHES": "0",
            "OCTOFUZZ_ST_FIRST_FAIL": "none",
            "OCTOFUZZ_ST_CORRUPT": f"{CORRUPT_INDEX}:{CORRUPT_BIT}",
            "OCTOFUZZ_ST_VERSION": f"{_version_word():06x}",
            "OCTOFUZZ_BUS_CONFIG": str(bus),
        },
    )
    # the self-test has no IN_* words: the input-latch test of the shared bus bench skips itself
    assert [c.name for c in results.skipped] == [
        "inputs_written_while_busy_wait_for_the_next_start"
    ]
    assert {c.name for c in results.cases if c.passed} == {
        "autostart_after_reset_reports_result",
        "start_register_reruns_the_replay",
        "corrupted_rom_word_reports_its_index",
        "narrow_and_unaligned_reads",
        "byte_and_halfword_writes",
        "back_to_back_transactions",
        "reset_in_the_middle_of_transactions",
        "every_run_by_polling",
        "interrupt_masked_raised_and_cleared",
    }
    dut_cycles = read_trace(tmp_path)["start_to_done_clocks"]
    assert 54 <= dut_cycles <= 54 * 16, f"replay of 54 vectors took {dut_cycles} clocks"
