# SPDX-License-Identifier: MIT
"""Cosimulation of the AXI4-Lite top of a fuzzy core (what the Zynq PS sees).

:func:`run_axil_cosim` emits the RTL exactly as ``octofuzz rtl`` does
(:func:`octofuzz.hw.build.build_rtl`: the Verilog-2001 top ``<core>_axil.v`` and the Amaranth bus
module it instantiates), writes the bench configuration (register offsets from the generated
register map, expected outputs and flags from golden/, the expected MAGIC/ID/INFO words) and runs
:mod:`octofuzz.sim.tb_axil_fuzzy` with cocotbext-axi's ``AxiLiteMaster``.

The expected ID is recomputed here from its definition (the first 32 bits of
SHA-256(spec SHA-256 hex + config SHA-256 hex), ``docs/hardware.md``), with the config's
SHA-256 taken from the file bytes, not from hw/.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.regmap import ARCH_CODES, c_name
from octofuzz.sim.runner import CocotbResults, run_cocotb

__all__ = [
    "HOPFIELD_MAGIC",
    "MAGIC",
    "SELFTEST_MAGIC",
    "bus_config",
    "expected_id",
    "fuzzy_runs",
    "hopfield_runs",
    "read_trace",
    "run_axil_cosim",
    "run_hopfield_axil_cosim",
    "write_axil_tb_config",
]

# MAGIC words as docs/hardware.md defines them (ASCII), not read back from hw/
MAGIC = int.from_bytes(b"OFZ1", "big")
HOPFIELD_MAGIC = int.from_bytes(b"OFH1", "big")
SELFTEST_MAGIC = int.from_bytes(b"OFST", "big")
#: Bits of CTRL and STATUS in every octofuzz bus top (docs/hardware.md).
CTRL_START, CTRL_IRQ_EN, STATUS_BUSY, STATUS_DONE = 0x1, 0x2, 0x1, 0x2
TRACE = "axil-trace.json"


def expected_id(spec_sha256: str, config_path: Path) -> int:
    config_sha = hashlib.sha256(Path(config_path).read_bytes()).hexdigest()
    return int(hashlib.sha256((spec_sha256 + config_sha).encode()).hexdigest()[:8], 16)


def write_axil_tb_config(
    spec, config_path: Path, constants, regmap, x_raw: np.ndarray, path: Path
) -> Path:
    """Bench configuration for :mod:`octofuzz.sim.tb_axil_fuzzy`."""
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
    arch = ARCH_CODES[c.architecture]
    info = len(c.input_names) | (len(c.output_names) << 8) | (arch << 16)
    cfg = {
        "regs": {r.name: r.offset for r in regmap.registers},
        "magic": MAGIC,
        "id": expected_id(spec.source_sha256, config_path),
        "info": info,
        "inputs": [
            [f"IN_{c_name(n)}", f.width]
            for n, f in zip(c.input_names, c.input_formats, strict=True)
        ],
        "outputs": [f"OUT_{c_name(n)}" for n in c.output_names],
        "vectors": vectors,
    }
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(cfg, indent=1) + "\n")
    return path


def bus_config(regmap, *, magic: int, runs: list[dict], work_dir: Path) -> Path:
    """Write the :mod:`octofuzz.sim.tb_axil_bus` configuration (offsets from the register map, the
    expected words from the caller) and return its path; the trace goes beside it."""
    work_dir = Path(work_dir).resolve()
    offsets = {r.name: r.offset for r in regmap.registers}
    mapped = set(offsets.values())
    unmapped = max(o for o in range(0, 1 << regmap.addr_bits, 4) if o not in mapped)
    cfg = {
        "magic": [offsets["MAGIC"], magic],
        "scratch": offsets["SCRATCH"],
        "unmapped": unmapped,
        "ctrl": offsets["CTRL"],
        "status": offsets["STATUS"],
        "start": CTRL_START,
        "irq_en": CTRL_IRQ_EN,
        "busy": STATUS_BUSY,
        "done": STATUS_DONE,
        "runs": runs,
        "trace": str(work_dir / TRACE),
    }
    work_dir.mkdir(parents=True, exist_ok=True)
    path = work_dir / "axil-bus.json"
    path.write_text(json.dumps(cfg, indent=1) + "\n")
    return path


def read_trace(work_dir: Path) -> dict:
    """What :mod:`octofuzz.sim.tb_axil_bus` measured (``start_to_done_clocks``)."""
    return json.loads((Path(work_dir).resolve() / TRACE).read_text())


def fuzzy_runs(constants, regmap, x_raw: np.ndarray) -> list[dict]:
    """One bus run per input row: IN_* words, expected OUT_* words (sign-extended to 32
    bits) and FLAGS from golden/."""
    c = constants
    res = FixedModel(c).infer_raw(np.asarray(x_raw, dtype=np.int64))
    offsets = {r.name: r.offset for r in regmap.registers}
    runs = []
    for k in range(len(x_raw)):
        writes = [
            [offsets[f"IN_{c_name(n)}"], int(x_raw[k][i]) & ((1 << f.width) - 1)]
            for i, (n, f) in enumerate(zip(c.input_names, c.input_formats, strict=True))
        ]
        flags = sum(int(res.input_saturated[k, i]) << i for i in range(len(c.input_names)))
        flags |= int(res.no_rule_fired[k]) << len(c.input_names)
        expect = [
            [offsets[f"OUT_{c_name(n)}"], int(res.outputs_raw[k, o]) & 0xFFFF_FFFF]
            for o, n in enumerate(c.output_names)
        ]
        expect.append([offsets["FLAGS"], flags])
        runs.append({"writes": writes, "expect": expect})
    return runs


def hopfield_runs(spec, regmap, vectors_raw: np.ndarray, mode: str = "sync") -> list[dict]:
    """One bus run per ternary vector (values -1/0/1): IN_VECTOR/IN_MODE and the golden
    recall's OUT_* words (:func:`octofuzz.golden.hopfield.recall_batch_raw`)."""
    from octofuzz.golden.hopfield import encode_ternary, recall_batch_raw

    vectors_raw = np.asarray(vectors_raw, dtype=np.int64)
    batch = recall_batch_raw(spec, vectors_raw, mode=mode)
    packed_in = encode_ternary(vectors_raw)
    packed_state = encode_ternary(batch.state_raw)
    off = {r.name: r.offset for r in regmap.registers}

    def bits(row) -> int:
        return sum(int(b) << i for i, b in enumerate(row))

    runs = []
    for r in range(len(vectors_raw)):
        runs.append(
            {
                "writes": [
                    [off["IN_VECTOR"], int(packed_in[r])],
                    [off["IN_MODE"], int(mode == "async")],
                ],
                "expect": [
                    [off["OUT_STATE"], int(packed_state[r])],
                    [off["OUT_ITERATIONS"], int(batch.iterations[r])],
                    [off["OUT_CONVERGED"], int(batch.converged[r])],
                    [off["OUT_REPAINT"], bits(batch.repaint_mask[r])],
                    [off["OUT_WHITE"], bits(batch.white_mask[r])],
                    [off["OUT_INPUT_INVALID"], 0],
                ],
            }
        )
    return runs


def run_hopfield_axil_cosim(
    spec_arg: str, vectors_raw: np.ndarray, *, work_dir: Path, mode: str = "sync"
) -> CocotbResults:
    """Emit the Hopfield AXI4-Lite top (as ``octofuzz rtl``) and run :mod:`octofuzz.sim.tb_axil_bus`
    with one run per vector against golden/."""
    from octofuzz.golden.hopfield_spec import load_hopfield_spec
    from octofuzz.hw.build import build_rtl
    from octofuzz.hw.hopfield import core_layouts
    from octofuzz.hw.hopfield_axil import hopfield_register_map

    work_dir = Path(work_dir)
    spec = load_hopfield_spec(spec_arg)
    rtl = build_rtl("paper", [], [spec_arg], work_dir / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "hopfield")
    input_layout, output_layout = core_layouts(spec)
    regmap = hopfield_register_map(
        spec, core=built.name, input_layout=input_layout, output_layout=output_layout
    )
    cfg = bus_config(
        regmap,
        magic=HOPFIELD_MAGIC,
        runs=hopfield_runs(spec, regmap, vectors_raw, mode),
        work_dir=work_dir,
    )
    return run_cocotb(
        name=f"{built.name}-axil",
        sources=[built.axil_regs, built.axil_top],
        toplevel=f"{built.name}_axil",
        test_module="octofuzz.sim.tb_axil_bus",
        extra_env={"OCTOFUZZ_BUS_CONFIG": str(cfg)},
    )


def run_axil_cosim(
    spec_arg, config_path, x_raw: np.ndarray, *, work_dir: Path, check: bool = True
) -> CocotbResults:
    """Emit the AXI4-Lite top for ``config_path`` into ``work_dir`` and run its benches."""
    from octofuzz.hw.build import build_rtl
    from octofuzz.hw.plans import plan_for
    from octofuzz.hw.regmap import fuzzy_register_map

    work_dir = Path(work_dir)
    spec = load_spec(spec_arg)
    config = load_fixed_config(config_path, spec)
    constants = build_constants(spec, config)
    rtl = build_rtl(spec_arg, [str(config_path)], [], work_dir / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "fuzzy")
    plan = plan_for(constants)  # the schedule (LATENCY / II registers): no core is built
    regmap = fuzzy_register_map(
        constants,
        core=built.name,
        spec_sha256=spec.source_sha256,
        config_sha256=config.source_sha256,
        latency=plan.latency,
        ii=plan.ii,
    )
    cfg = write_axil_tb_config(
        spec, Path(config_path), constants, regmap, x_raw, work_dir / "axil.json"
    )
    bus = bus_config(
        regmap, magic=MAGIC, runs=fuzzy_runs(constants, regmap, x_raw[:4]), work_dir=work_dir
    )
    return run_cocotb(
        name=f"{built.name}-axil",
        sources=[built.axil_regs, built.axil_top],
        toplevel=f"{built.name}_axil",
        test_module=["octofuzz.sim.tb_axil_fuzzy", "octofuzz.sim.tb_axil_bus"],
        extra_env={"OCTOFUZZ_TB_CONFIG": str(cfg), "OCTOFUZZ_BUS_CONFIG": str(bus)},
        check=check,
    )
