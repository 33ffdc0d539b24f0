# SPDX-License-Identifier: MIT
"""The PS test program (vectors/ps/) compiles with gcc -Wall -Wextra -Werror and, run on the
host against the register shim, prints the right UART summary.

The shim answers from a table this test writes by calling the fixed-point model directly
(not from vectors.h); one test plants a wrong answer in that table and expects the program
to name the vector and the field.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.vectors import VectorParams, generate, write_vector_set
from octofuzz.hw.ps_binding import write_ps_headers

ROOT = Path(__file__).resolve().parents[1]
PS = ROOT / "vectors" / "ps"
CFLAGS = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-O1"]
COUNT = 48

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not installed")


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    root = tmp_path_factory.mktemp("ps")
    vec, gen = root / "vectors", root / "gen"
    write_vector_set(generate(VectorParams("fuzzy", "paper", "paper-q", "random", COUNT, 11)), vec)
    write_ps_headers(vec, gen)
    exe = root / "ps_host"
    includes = [f"-I{vec}", f"-I{gen}", f"-I{PS}"]
    proc = subprocess.run(
        [
            "gcc",
            *CFLAGS,
            *includes,
            str(PS / "octofuzz_ps_test.c"),
            str(PS / "shim" / "ofz_io_shim.c"),
            "-o",
            str(exe),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    return {"root": root, "vec": vec, "gen": gen, "exe": exe, "includes": includes}


def _golden_table(vec: Path) -> list[list[int]]:
    spec = load_spec("paper")
    model = FixedModel(build_constants(spec, load_fixed_config("paper-q", spec)))
    with np.load(vec / "vectors.npz") as f:
        x = f["inputs"]
    r = model.infer_raw(x)
    flags = np.concatenate([r.input_saturated, r.no_rule_fired[:, None]], axis=1).astype(int)
    return np.concatenate([x, r.outputs_raw, flags], axis=1).tolist()


def _run(build, rows, name: str):
    table = build["root"] / f"{name}.txt"
    table.write_text("# golden fixed model\n" + "".join(" ".join(map(str, r)) + "\n" for r in rows))
    proc = subprocess.run(
        [str(build["exe"])], capture_output=True, text=True, env={"OFZ_SHIM_TABLE": str(table)}
    )
    return proc.returncode, proc.stdout.splitlines()


def test_zynq_io_compiles_against_the_bsp_prototypes(build, tmp_path):
    proc = subprocess.run(
        [
            "gcc",
            *CFLAGS,
            *build["includes"],
            f"-I{PS / 'shim'}",
            "-c",
            str(PS / "ofz_io_zynq.c"),
            "-o",
            str(tmp_path / "zynq.o"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr


def test_host_run_against_golden_shim_passes(build):
    code, lines = _run(build, _golden_table(build["vec"]), "good")
    assert lines[0] == f"octofuzz PS test: core octofuzz_paper_q, set paper-q, {COUNT} vectors"
    assert lines[1].startswith("MAGIC 0x4F465A31 ok, ID 0x") and lines[1].endswith(" ok")
    assert lines[-2:] == [
        f"SUMMARY vectors={COUNT} passed={COUNT} failed=0 timeouts=0 first_fail=none",
        "RESULT PASS",
    ]
    assert code == 0


def test_host_run_reports_a_wrong_core_answer(build):
    rows = _golden_table(build["vec"])
    bad = 20
    assert sum(r[:2] == rows[bad][:2] for r in rows) == 1  # its inputs occur once
    want = rows[bad][2 + 3]  # dW2L (outputs start after the two inputs)
    rows[bad][2 + 3] = want + 1
    code, lines = _run(build, rows, "bad")
    assert f"FAIL vector {bad}: dW2L = {want + 1}, expected {want}" in lines
    assert lines[-2:] == [
        f"SUMMARY vectors={COUNT} passed={COUNT - 1} failed=1 timeouts=0 first_fail={bad}",
        "RESULT FAIL",
    ]
    assert code == 1


def test_host_run_reports_a_wrong_flag(build):
    rows = _golden_table(build["vec"])
    bad = 33
    rows[bad][-1] ^= 1  # no_rule_fired
    code, lines = _run(build, rows, "flag")
    assert any(line.startswith(f"FAIL vector {bad}: no_rule_fired = ") for line in lines)
    assert lines[-2].endswith(f"failed=1 timeouts=0 first_fail={bad}")
    assert code == 1
