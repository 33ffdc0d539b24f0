# SPDX-License-Identifier: MIT
"""Run INSIDE the pynq side venv (tests/test_driver_pynq.py): the pynq binding of
octofuzz.driver on a fake pynq device (capability REGISTER_RW) that models the fuzzy AXI4-Lite
top's registers and answers each START from a golden/ table computed by the caller.

``python tests/pynq_fake_device.py CASE.pkl OUT.json``; CASE holds the register map, the
golden table {raw inputs: (output words, FLAGS)} and the real input rows.
"""

from __future__ import annotations

import json
import pickle
import struct
import sys

import pynq

from octofuzz.driver.pynq_binding import bind, module_ref_vlnv

BASE = 0x43C0_0000


class FakeDevice:
    """pynq reaches the registers through read_registers / write_registers (bytes)."""

    capabilities = {"REGISTER_RW": True}

    def __init__(self, regmap, table):
        self.words = {r.offset: r.value for r in regmap.registers if r.value is not None}
        self.off = {r.name: r.offset for r in regmap.registers}
        self.inputs = [r for r in regmap.registers if r.name.startswith("IN_")]
        self.outputs = [r for r in regmap.registers if r.name.startswith("OUT_")]
        self.table = table
        self.busy_reads = 0

    def has_capability(self, cap):
        return self.capabilities.get(cap, False)

    def read_registers(self, address, length):
        offset = address - BASE
        if offset == self.off["STATUS"] and self.busy_reads:
            self.busy_reads -= 1
            word = 0b01 if self.busy_reads else 0b10
            self.words[offset] = word
        return struct.pack("<I", self.words.get(offset, 0))

    def write_registers(self, address, data):
        offset = address - BASE
        (value,) = struct.unpack("<I", data)
        if offset == self.off["CTRL"] and value & 1:
            key = tuple(self.words.get(r.offset, 0) for r in self.inputs)
            outs, flags = self.table[key]
            for r, w in zip(self.outputs, outs, strict=True):
                self.words[r.offset] = w
            self.words[self.off["FLAGS"]] = flags
            self.words[self.off["STATUS"]] = 0b01
            self.busy_reads = 3
        elif offset == self.off["STATUS"]:
            self.words[offset] &= ~value
        elif any(offset == r.offset for r in self.inputs):
            self.words[offset] = value


def main() -> int:
    with open(sys.argv[1], "rb") as f:
        case = pickle.load(f)
    regmap = case["regmap"]
    cls = bind(regmap)
    assert issubclass(cls, pynq.DefaultIP)
    device = FakeDevice(regmap, case["table"])
    ip = cls({"device": device, "phys_addr": BASE, "addr_range": 1 << regmap.addr_bits})
    results = ip.infer_batch(case["rows"])
    with open(sys.argv[2], "w") as f:
        json.dump(
            {
                "pynq": pynq.__version__,
                "bindto": cls.bindto,
                "vlnv": module_ref_vlnv(f"{regmap.core}_axil"),
                "identity": ip.identity,
                "results": [{"inputs_raw": r.inputs_raw, "raw": r.raw} for r in results],
                "flags": [r.flags for r in results],
            },
            f,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
