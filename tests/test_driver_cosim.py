# SPDX-License-Identifier: MIT
"""octofuzz.driver against the RTL: the driver drives the AXI4-Lite top (Verilator,
cocotbext-axi, a thread bridge from its blocking MMIO calls to the cocotb master) and every
input word, output word and flag equals golden/."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config, quantize_inputs
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim.axil_cosim import MAGIC, expected_id
from octofuzz.sim.runner import run_cocotb

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "golden" / "configs" / "paper-q8-wavg.toml"

pytestmark = pytest.mark.sim


@pytest.mark.xdist_group("cosim-axil-wavg")  # same RTL as test_cosim_axil: one Verilator build
def test_driver_on_the_axil_top_equals_golden(tmp_path):
    from octofuzz.hw.build import build_rtl

    spec = load_spec("paper")
    config = load_fixed_config(CONFIG, spec)
    c = build_constants(spec, config)
    lsb = [2.0**-f.frac_bits for f in c.input_formats]
    x = np.array(
        [
            [1.0, 0.5],  # Table 4's neighbourhood
            [0.0, 0.0],
            [-3.0, 2.0],
            [99.0, -99.0],  # far outside: saturated to the format, flags set
            [2.5 * lsb[0], -2.5 * lsb[1]],  # ties: half-up on the magnitude
            [-1.5 * lsb[0], 1.5 * lsb[1]],
            [0.3, -0.7],
            [float(spec.inputs[0].hi), float(spec.inputs[1].lo)],
        ]
    )
    rtl = build_rtl("paper", [str(CONFIG)], [], tmp_path / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "fuzzy")
    out = tmp_path / "driver.json"
    cfg = tmp_path / "driver-config.json"
    cfg.write_text(
        json.dumps({"spec": "paper", "fixed": str(CONFIG), "inputs": x.tolist(), "out": str(out)})
    )
    run_cocotb(
        name=f"{built.name}-axil",
        sources=[built.axil_regs, built.axil_top],
        toplevel=f"{built.name}_axil",
        test_module="tb_driver",
        extra_env={"OCTOFUZZ_DRIVER_CONFIG": str(cfg)},
    )
    got = json.loads(out.read_text())
    assert got["identity"]["MAGIC"] == MAGIC
    assert got["identity"]["ID"] == expected_id(spec.source_sha256, CONFIG)

    model = FixedModel(c)
    raw, _outside = quantize_inputs(spec, model, x)
    res = model.infer_raw(raw)
    assert got["input_names"] == list(c.input_names)
    assert got["output_names"] == list(c.output_names)
    assert len(got["results"]) == len(x)
    for k, r in enumerate(got["results"]):
        assert [r["inputs_raw"][n] for n in c.input_names] == raw[k].tolist(), k
        assert [r["raw"][n] for n in c.output_names] == res.outputs_raw[k].tolist(), k
        for o, n in enumerate(c.output_names):
            assert r["outputs"][n] == c.output_formats[o].to_real(res.outputs_raw[k, o]), (k, n)
        flags = [r["flags"][f"{n.upper()}_SATURATED"] for n in c.input_names]
        assert flags == res.input_saturated[k].tolist(), k
        assert r["flags"]["NO_RULE_FIRED"] == bool(res.no_rule_fired[k]), k
    assert res.input_saturated[3].all()  # the far-outside row did exercise the flags
