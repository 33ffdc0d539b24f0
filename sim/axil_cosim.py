# SPDX-License-Identifier: MIT
"""Cosimulation of the AXI4-Lite top of a fuzzy core (what the Zynq PS sees).

:func:`run_axil_cosim` emits the RTL exactly as ``octofuzz rtl`` does (:func:`hw.build.build_rtl`:
the SystemVerilog top ``<core>_axil.sv`` and the Amaranth register block it instantiates),
writes the bench configuration (register offsets from the generated register map, expected
outputs and flags from golden/, the expected MAGIC/ID/INFO words) and runs
:mod:`sim.tb_axil_fuzzy` with cocotbext-axi's ``AxiLiteMaster``.

The expected ID is recomputed here from its definition (the first 32 bits of
SHA-256(spec SHA-256 hex + config SHA-256 hex), ``docs/hardware.md``), with the config's
SHA-256 taken from the file bytes, not from hw/.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from golden.fixed import FixedModel, build_constants, load_fixed_config
from golden.names import clean_identifier
from golden.spec_loader import load_spec
from sim.runner import CocotbResults, run_cocotb

__all__ = ["expected_id", "write_axil_tb_config", "run_axil_cosim"]

MAGIC = 0x4F465A31  # ASCII "OFZ1"


def expected_id(spec_sha256: str, config_path: Path) -> int:
    config_sha = hashlib.sha256(Path(config_path).read_bytes()).hexdigest()
    return int(hashlib.sha256((spec_sha256 + config_sha).encode()).hexdigest()[:8], 16)


def _reg_name(text: str) -> str:
    return clean_identifier(text).upper()


def write_axil_tb_config(
    spec, config_path: Path, constants, core, regmap, x_raw: np.ndarray, path: Path
) -> Path:
    """Bench configuration for :mod:`sim.tb_axil_fuzzy`."""
    c = constants
    res = FixedModel(c).infer_raw(np.asarray(x_raw, dtype=np.int64))
    vectors = []
    for k in range(len(x_raw)):
        flags = 0
        for i in range(len(c.input_names)):
            flags |= int(res.input_saturated[k, i]) << i
        flags |= int(res.no_rule_fired[k]) << len(c.input_names)
        vectors.append(
            {
                "in": [int(v) for v in x_raw[k]],
                "out": [int(v) for v in res.outputs_raw[k]],
                "flags": flags,
            }
        )
    arch = 1 if c.architecture == "wavg" else 0
    info = len(c.input_names) | (len(c.output_names) << 8) | (arch << 16)
    info |= min(core.latency, 255) << 24
    cfg = {
        "regs": {r.name: r.offset for r in regmap.registers},
        "magic": MAGIC,
        "id": expected_id(spec.source_sha256, config_path),
        "info": info,
        "inputs": [
            [f"IN_{_reg_name(n)}", f.width]
            for n, f in zip(c.input_names, c.input_formats, strict=True)
        ],
        "outputs": [f"OUT_{_reg_name(n)}" for n in c.output_names],
        "vectors": vectors,
    }
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(cfg, indent=1) + "\n")
    return path


def run_axil_cosim(
    spec_arg, config_path, x_raw: np.ndarray, *, work_dir: Path, check: bool = True
) -> CocotbResults:
    """Emit the AXI4-Lite top for ``config_path`` into ``work_dir`` and run its benches."""
    from hw.build import build_rtl, make_fuzzy_core
    from hw.regmap import fuzzy_register_map

    work_dir = Path(work_dir)
    spec = load_spec(spec_arg)
    config = load_fixed_config(config_path, spec)
    constants = build_constants(spec, config)
    rtl = build_rtl(spec_arg, [str(config_path)], [], work_dir / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "fuzzy")
    core = make_fuzzy_core(constants)
    regmap = fuzzy_register_map(
        constants,
        core=built.name,
        spec_sha256=spec.source_sha256,
        config_sha256=config.source_sha256,
        latency=core.latency,
    )
    cfg = write_axil_tb_config(
        spec, Path(config_path), constants, core, regmap, x_raw, work_dir / "axil.json"
    )
    return run_cocotb(
        name=f"{built.name}-axil",
        sources=[built.axil_regs, built.axil_top],
        toplevel=f"{built.name}_axil",
        test_module="sim.tb_axil_fuzzy",
        extra_env={"OCTOFUZZ_TB_CONFIG": str(cfg)},
        check=check,
    )
