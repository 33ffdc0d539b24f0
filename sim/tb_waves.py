# SPDX-License-Identifier: MIT
"""cocotb bench for waveforms: a window of vectors through the stream ports of a fuzzy core
at full rate (no idle cycles, no backpressure), built with Verilator ``--trace`` so the run
leaves ``dump.vcd``; every output transfer is recorded with its simulation time, and nothing
is asserted here (:mod:`octofuzz.sim.waves` compares with golden/ and writes the CSV).

``OCTOFUZZ_WAVES_CONFIG`` (JSON): ``inputs`` (packed input payloads, hex strings), ``out``
(the JSON file written: ``{"beats": [[time_ns, payload hex], ...], "period_ns": 10}``),
``timeout_cycles``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import cocotb
from cocotb.triggers import RisingEdge
from cocotb.utils import get_sim_time

from octofuzz.sim.streams import StreamTB

_CFG = json.loads(Path(os.environ["OCTOFUZZ_WAVES_CONFIG"]).read_text())
PERIOD_NS = 10


@cocotb.test()
async def window(dut):
    tb = StreamTB(dut, period_ns=PERIOD_NS)
    beats = []
    tb.sink.on_receive.append(lambda word: beats.append([get_sim_time(unit="ns"), f"{word:x}"]))
    await tb.reset()
    for word in _CFG["inputs"]:
        tb.send(int(word, 16), None)
    for _ in range(int(_CFG["timeout_cycles"])):
        await RisingEdge(tb.clock)
        if tb.driver.idle and len(beats) >= len(_CFG["inputs"]):
            break
    with open(_CFG["out"], "w") as f:
        json.dump({"beats": beats, "period_ns": PERIOD_NS}, f)
