# SPDX-License-Identifier: MIT
"""octofuzz.hw.fusesoc: the ``.core`` files of an ``octofuzz rtl`` build work with FuseSoC +
edalize: the ``lint`` target runs Verilator (and fails on a planted lint error), ``--setup`` of
``synth`` writes a Vivado project whose TCL hook builds the block design around this core,
``--setup`` of ``sim`` writes the Verilator build."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from board_fixtures import GROUP, board_build, dry_run

from octofuzz.hw.verilator_env import verilator_environ

pytestmark = [pytest.mark.sim, pytest.mark.xdist_group(GROUP)]
FUSESOC = Path(sys.executable).with_name("fusesoc")
CORE = "octofuzz_tiny_wavg"


def fusesoc(cores_root: Path, work: Path, *args: str) -> subprocess.CompletedProcess:
    env = verilator_environ()
    env = {**os.environ, **env, "PATH": f"{env['VERILATOR_ROOT']}/bin:{os.environ['PATH']}"}
    return subprocess.run(
        [str(FUSESOC), "--cores-root", str(cores_root), "run", "--build-root", str(work), *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=work.parent,
        timeout=300,
    )


def test_one_core_file_per_axil_core():
    out, build = board_build()
    assert sorted(p.stem for p in out.glob("*.core")) == sorted(
        cb.name for cb in build.cores if cb.axil_top is not None
    )
    text = (out / f"{CORE}.core").read_text()
    assert text.startswith("CAPI=2:\n")
    for name in (f"{CORE}_axil.v", f"{CORE}_axil_regs.sv", f"{CORE}_axil_regs.vlt"):
        assert f"- {name}:" in text and (out / name).is_file()


def test_lint_target_runs_verilator(tmp_path):
    out, _build = board_build()
    proc = fusesoc(out, tmp_path / "fs", "--target=lint", f"octofuzz:cores:{CORE}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (vc,) = (tmp_path / "fs").glob("*/lint-verilator/*.vc")
    text = vc.read_text()
    assert f"--top-module {CORE}_axil" in text
    for name in (f"{CORE}_axil.v", f"{CORE}_axil_regs.sv", f"{CORE}_axil_regs.vlt"):
        assert name in text


def test_lint_target_fails_on_a_lint_error(tmp_path):
    out, _build = board_build()
    copy = tmp_path / "rtl"
    copy.mkdir()
    for p in out.glob(f"{CORE}_axil*"):
        shutil.copy(p, copy / p.name)
    shutil.copy(out / f"{CORE}.core", copy)
    top = copy / f"{CORE}_axil.v"
    text = top.read_text()
    assert ");\n\n" in text
    # a wire read nowhere and driven nowhere (Verilator skips names matching *unused*)
    top.write_text(text.replace(");\n\n", ");\n  wire planted_dangling;\n\n", 1))
    proc = fusesoc(copy, tmp_path / "fs", "--target=lint", f"octofuzz:cores:{CORE}")
    assert proc.returncode != 0
    assert "planted_dangling" in proc.stdout + proc.stderr


def test_synth_setup_writes_a_vivado_project(tmp_path):
    out, _build = board_build()
    work = tmp_path / "fs"
    proc = fusesoc(out, work, "--setup", "--target=synth", f"octofuzz:cores:{CORE}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (project,) = work.glob("*/synth-vivado")
    name = f"octofuzz_cores_{CORE}_0.1.0"
    tcl = project / f"{name}.tcl"
    assert (project / "Makefile").is_file() and tcl.is_file()
    text = tcl.read_text()
    assert "set_property part xc7z020clg400-1" in text
    assert "set_property top octofuzz_wrapper" in text
    # the hook, run in that project (Vivado commands recorded): the block design holds
    # exactly this core, at the register map's base, and its wrapper becomes the top
    calls = dry_run(tcl, [], cwd=project)
    refs = [
        c[c.index("-reference") + 1]
        for c in calls
        if c[:3] == ["create_bd_cell", "-type", "module"]
    ]
    assert refs == [f"{CORE}_axil"]
    (assign,) = [c for c in calls if c[0] == "assign_bd_address"]
    assert assign[1:5] == ["-offset", "0x43C00000", "-range", "4K"]
    assert ["validate_bd_design"] in calls


def test_sim_setup_writes_the_verilator_build(tmp_path):
    out, _build = board_build()
    work = tmp_path / "fs"
    proc = fusesoc(out, work, "--setup", "--target=sim", f"octofuzz:cores:{CORE}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (vc,) = work.glob("*/sim-verilator/*.vc")
    text = vc.read_text()
    assert "--cc" in text and f"--top-module {CORE}_axil" in text
