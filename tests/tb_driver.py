# SPDX-License-Identifier: MIT
"""cocotb bench: :class:`octofuzz.driver.FuzzyDriver` on the AXI4-Lite top, through
cocotbext-axi and the thread bridge of :mod:`octofuzz.sim.mmio_bridge`.

Told through ``OCTOFUZZ_DRIVER_CONFIG`` (JSON): ``spec``, ``fixed`` (as for ``octofuzz rtl``),
``inputs`` (rows of real values in input order), ``out`` (the JSON file this bench writes:
what the driver returned, compared with golden/ by tests/test_driver_cosim.py).
"""

from __future__ import annotations

import json
import os

import cocotb
from cocotb.task import bridge

from octofuzz.driver import FuzzyDriver, register_map_for
from octofuzz.sim.mmio_bridge import CocotbMmio, start_axil_master

_CFG = json.loads(open(os.environ["OCTOFUZZ_DRIVER_CONFIG"]).read())


@cocotb.test()
async def driver_session(dut):
    axil = await start_axil_master(dut)
    regmap = register_map_for(_CFG["spec"], _CFG["fixed"])
    mmio = CocotbMmio(axil)

    @bridge
    def session():
        driver = FuzzyDriver(mmio, regmap, timeout=120.0)
        identity = driver.check_identity()
        first = driver.infer(**dict(zip(driver.input_names, _CFG["inputs"][0], strict=True)))
        batch = driver.infer_batch(_CFG["inputs"][1:])
        return driver, identity, [first, *batch]

    driver, identity, results = await session()
    with open(_CFG["out"], "w") as f:
        json.dump(
            {
                "input_names": driver.input_names,
                "output_names": driver.output_names,
                "identity": identity,
                "results": [
                    {
                        "inputs_raw": r.inputs_raw,
                        "raw": r.raw,
                        "outputs": r.outputs,
                        "flags": r.flags,
                    }
                    for r in results
                ],
                "reads": mmio.reads,
                "writes": mmio.writes,
            },
            f,
        )
