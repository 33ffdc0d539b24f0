# SPDX-License-Identifier: MIT
"""Cosimulation of the AXI4-Stream top of a fuzzy core (cocotbext-axi source and sink).

:func:`run_axis_cosim` emits the RTL exactly as ``octofuzz rtl`` does
(:func:`octofuzz.hw.build.build_rtl`: the thin top ``<core>_axis.sv`` and the Amaranth stream block
``<core>_axis_core.sv``), writes the bench configuration (the tdata packing from the build's
manifest, expected outputs and flags from golden/) and runs every test of
:mod:`octofuzz.sim.tb_axis_fuzzy` in ONE simulator build.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.runner import CocotbResults, run_cocotb

__all__ = ["golden_vectors", "run_axis_cosim"]


def golden_vectors(constants, x_raw: np.ndarray) -> list[dict]:
    """Per input row: ``in`` (raw words), golden ``out`` (raw words) and ``flags``
    (bit i = input i saturated, bit n_inputs = no rule fired)."""
    c = constants
    x_raw = np.asarray(x_raw, dtype=np.int64)
    res = FixedModel(c).infer_raw(x_raw)
    vectors = []
    for k in range(len(x_raw)):
        flags = sum(int(res.input_saturated[k, i]) << i for i in range(len(c.input_names)))
        flags |= int(res.no_rule_fired[k]) << len(c.input_names)
        vectors.append(
            {
                "in": [int(v) for v in x_raw[k]],
                "out": [int(v) for v in res.outputs_raw[k]],
                "flags": flags,
            }
        )
    return vectors


def run_axis_cosim(
    spec_arg,
    config_path,
    x_raw: np.ndarray,
    *,
    work_dir: Path,
    frames=(1, 4, 7, 2),
    pause=(0.3, 0.4),
    seed: int = 1,
    check: bool = True,
) -> tuple[CocotbResults, dict]:
    """Emit the stream top for ``config_path`` into ``work_dir`` and run its benches.

    Returns the cocotb results and the full-rate trace (``n``, clocks, gaps, mismatches).
    """
    from octofuzz.hw.build import build_rtl

    work_dir = Path(work_dir)
    spec = load_spec(spec_arg)
    constants = build_constants(spec, load_fixed_config(config_path, spec))
    rtl = build_rtl(spec_arg, [str(config_path)], [], work_dir / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "fuzzy")
    manifest = json.loads((rtl.out_dir / "manifest.json").read_text())
    entry = next(c for c in manifest["cores"] if c["module"] == built.name)
    trace_path = (work_dir / "axis-trace.json").resolve()
    cfg = {
        "packing": entry["axis_packing"],
        "latency": entry["axis_latency"],
        "ii": entry["ii"],
        "vectors": golden_vectors(constants, x_raw),
        "frames": list(frames),
        "pause": {"source": pause[0], "sink": pause[1]},
        "seed": seed,
        "trace_out": str(trace_path),
    }
    cfg_path = (work_dir / "axis.json").resolve()
    cfg_path.write_text(json.dumps(cfg, indent=1) + "\n")
    results = run_cocotb(
        name=f"{built.name}-axis",
        sources=[built.axis_core, built.axis_top],
        toplevel=f"{built.name}_axis",
        test_module="octofuzz.sim.tb_axis_fuzzy",
        extra_env={"OCTOFUZZ_TB_CONFIG": str(cfg_path)},
        check=check,
    )
    trace = json.loads(trace_path.read_text()) if trace_path.is_file() else {}
    return results, trace
