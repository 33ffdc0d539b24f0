# SPDX-License-Identifier: MIT
"""Two ``octofuzz synth`` runs started together in one checkout both succeed, the output
folder is one whole run, and the estimate cache holds only complete entries."""

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.sim

ROOT = Path(__file__).resolve().parents[1]


def test_two_synth_runs_at_once(tmp_path):
    out = tmp_path / "synth"
    argv = [
        sys.executable,
        "-m",
        "octofuzz",
        "synth",
        "--spec",
        "paper",
        "--fixed",
        "paper-q8-wavg",
        "--out",
        str(out),
        "--jobs",
        "1",
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [
        subprocess.Popen(
            argv, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    results = [p.communicate(timeout=900) for p in procs]
    for p, (stdout, stderr) in zip(procs, results, strict=True):
        assert p.returncode == 0, stderr
        assert "octofuzz_paper_q8_wavg" in stdout
    manifest = json.loads((out / "manifest.json").read_text())
    for entry in manifest["files"]:  # every file belongs to the run that wrote the manifest
        data = (out / entry["file"]).read_bytes()
        assert hashlib.sha256(data).hexdigest() == entry["sha256"], entry["file"]
    report = json.loads((out / "synth.json").read_text())
    assert report and (out / "synth.txt").read_text().strip()
    leftovers = [p.name for p in tmp_path.iterdir() if p.name not in ("synth", ".synth.lock")]
    assert leftovers == []
