# SPDX-License-Identifier: MIT
"""The pynq binding of octofuzz.driver, run in the pynq side venv (``make pynq-venv``:
pynq 4.0 needs numpy < 2, so it cannot live in .venv) on a fake pynq device whose answers are
golden/'s; skipped, with the reason, when that venv is not there."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest

from octofuzz.driver import register_map_for
from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config, quantize_inputs
from octofuzz.golden.spec_loader import load_spec

ROOT = Path(__file__).resolve().parents[1]
PYNQ_PYTHON = ROOT / "build" / "pynq-venv" / "bin" / "python"
CONFIG = "paper-q8-wavg"


def _package_view(site: Path) -> Path:
    """``site/octofuzz`` laid out as ``pip install --no-deps .`` installs it (the rooms under
    the one namespace, as pyproject's package-dir maps them), made of symlinks into this
    checkout: what the board's Python sees after docs/bring-up.md step 3b, without
    installing into the shared side venv on every run."""
    package = site / "octofuzz"
    package.mkdir(parents=True)
    for entry in (ROOT / "octofuzz").iterdir():
        (package / entry.name).symlink_to(entry)
    for room in ("golden", "hw", "sim", "vision", "flight", "harvester", "explore"):
        (package / room).symlink_to(ROOT / room)
    return site


@pytest.mark.skipif(
    not PYNQ_PYTHON.exists(),
    reason="build/pynq-venv is missing: `make pynq-venv` makes it (pynq 4.0 needs numpy < 2, "
    "so it cannot be installed in .venv)",
)
def test_pynq_binding_on_a_fake_device(tmp_path):
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(CONFIG, spec))
    model = FixedModel(c)
    regmap = register_map_for("paper", CONFIG)
    rows = [[1.0, 0.5], [-2.0, 3.25], [50.0, -50.0]]
    raw, _ = quantize_inputs(spec, model, np.array(rows))
    res = model.infer_raw(raw)
    table = {}
    for k in range(len(rows)):
        key = tuple(
            int(v) & ((1 << f.width) - 1) for v, f in zip(raw[k], c.input_formats, strict=True)
        )
        flags = sum(int(s) << i for i, s in enumerate(res.input_saturated[k]))
        flags |= int(res.no_rule_fired[k]) << len(c.input_names)
        table[key] = ([int(v) & 0xFFFF_FFFF for v in res.outputs_raw[k]], flags)
    case = tmp_path / "case.pkl"
    case.write_bytes(pickle.dumps({"regmap": regmap, "table": table, "rows": rows}))
    out = tmp_path / "out.json"
    env = {**os.environ, "PYTHONPATH": str(_package_view(tmp_path / "site"))}
    proc = subprocess.run(
        [str(PYNQ_PYTHON), str(ROOT / "tests" / "pynq_fake_device.py"), str(case), str(out)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = json.loads(out.read_text())
    assert got["pynq"] == "4.0.0"
    assert got["bindto"] == [f"xilinx.com:module_ref:{regmap.core}_axil:1.0"]
    assert got["identity"]["MAGIC"] == int.from_bytes(b"OFZ1", "big")
    for k, r in enumerate(got["results"]):
        assert [r["inputs_raw"][n] for n in c.input_names] == raw[k].tolist()
        assert [r["raw"][n] for n in c.output_names] == res.outputs_raw[k].tolist()
        sat = [got["flags"][k][f"{n.upper()}_SATURATED"] for n in c.input_names]
        assert sat == res.input_saturated[k].tolist()
