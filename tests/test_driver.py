# SPDX-License-Identifier: MIT
"""octofuzz.driver without a simulator: a fake register block answering from golden/
(the RTL itself is driven in tests/test_driver_cosim.py): identity check, real-unit
conversion, flags, batch mode, timeouts and bad inputs."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.driver import (
    DriverError,
    DriverTimeout,
    FuzzyDriver,
    IdentityError,
    register_map_for,
)
from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config, quantize_inputs
from octofuzz.golden.spec_loader import load_spec

CONFIG = "paper-q8-wavg"


class FakeCore:
    """The fuzzy AXI4-Lite top's register behaviour (docs/hardware.md) over golden/:
    IN_* hold words, START computes the golden result and sets DONE after ``delay`` polls."""

    def __init__(self, regmap, model, *, delay=2, done=True):
        self.words = {r.offset: r.value for r in regmap.registers if r.value is not None}
        self.off = {r.name: r.offset for r in regmap.registers}
        self.inputs = [r for r in regmap.registers if r.name.startswith("IN_")]
        self.outputs = [r for r in regmap.registers if r.name.startswith("OUT_")]
        self.model, self.delay, self.done = model, delay, done
        self.pending = None
        self.log = []

    def read(self, offset):
        self.log.append(("r", offset))
        if offset == self.off["STATUS"] and self.pending is not None:
            self.pending -= 1
            if self.pending <= 0 and self.done:
                self.pending = None
                self.words[offset] = 0b10
            else:
                return 0b01  # BUSY
        return self.words.get(offset, 0)

    def write(self, offset, value):
        self.log.append(("w", offset, value))
        if offset == self.off["CTRL"] and value & 1:
            raw = []
            for r in self.inputs:
                f = r.fields[0].fmt
                w = self.words.get(r.offset, 0) & ((1 << f.width) - 1)
                raw.append(w - (1 << f.width) if f.signed and w >> (f.width - 1) else w)
            res = self.model.infer_raw(np.array([raw]))
            for o, r in enumerate(self.outputs):
                self.words[r.offset] = int(res.outputs_raw[0, o]) & 0xFFFF_FFFF
            flags = sum(int(s) << i for i, s in enumerate(res.input_saturated[0]))
            flags |= int(res.no_rule_fired[0]) << len(raw)
            self.words[self.off["FLAGS"]] = flags
            self.words[self.off["STATUS"]] = 0
            self.pending = self.delay
        elif offset == self.off["STATUS"]:
            self.words[offset] = self.words.get(offset, 0) & ~value
        elif any(offset == r.offset for r in self.inputs):
            self.words[offset] = value


@pytest.fixture(scope="module")
def setup():
    spec = load_spec("paper")
    c = build_constants(spec, load_fixed_config(CONFIG, spec))
    return spec, FixedModel(c), register_map_for("paper", CONFIG)


def test_infer_in_real_units_equals_golden(setup):
    spec, model, regmap = setup
    core = FakeCore(regmap, model)
    driver = FuzzyDriver(core, regmap)
    assert driver.input_names == ["dtheta", "dphi"]
    driver.check_identity()
    x = np.array([[1.0, 0.5], [-2.25, 3.0], [40.0, -40.0]])
    raw, _ = quantize_inputs(spec, model, x)
    res = model.infer_raw(raw)
    got = driver.infer_batch(x.tolist())
    got[0] = driver.infer(dtheta=1.0, dphi=0.5)
    for k, r in enumerate(got):
        assert list(r.inputs_raw.values()) == raw[k].tolist()
        assert list(r.raw.values()) == res.outputs_raw[k].tolist()
        frac = [f.frac_bits for f in model.constants.output_formats]
        assert list(r.outputs.values()) == [
            v / 2**b for v, b in zip(res.outputs_raw[k], frac, strict=True)
        ]
        assert list(r.saturated.values()) == res.input_saturated[k].tolist()
        assert r.no_rule_fired == bool(res.no_rule_fired[k])
    assert got[2].saturated == {"dtheta": True, "dphi": True}
    # DONE acknowledged (w1c) after each result
    assert core.log[-1] == ("w", regmap.by_name("STATUS").offset, 0b10)


def test_identity_names_the_register_that_differs(setup):
    _spec, model, regmap = setup
    core = FakeCore(regmap, model)
    core.words[regmap.by_name("CONFIG_ID").offset] ^= 1
    with pytest.raises(IdentityError, match=r"CONFIG_ID \(offset 0x024\) reads"):
        FuzzyDriver(core, regmap).check_identity()
    core.words[regmap.by_name("MAGIC").offset] = 0
    with pytest.raises(IdentityError, match="MAGIC"):
        FuzzyDriver(core, regmap).check_identity()


def test_timeout_is_a_clear_error(setup):
    _spec, model, regmap = setup
    now = [0.0]

    def clock():
        now[0] += 0.1
        return now[0]

    driver = FuzzyDriver(FakeCore(regmap, model, done=False), regmap, timeout=1.0, clock=clock)
    with pytest.raises(DriverTimeout, match=r"STATUS.DONE not set 1 s after START \(1\d polls"):
        driver.infer(dtheta=0.0, dphi=0.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"dtheta": 0.0}, r"missing \['dphi'\]"),
        ({"dtheta": 0.0, "dphi": 0.0, "dpsi": 1.0}, r"unknown \['dpsi'\]"),
        ({"dtheta": float("nan"), "dphi": 0.0}, "dtheta is NaN"),
    ],
)
def test_bad_inputs_are_refused_before_any_write(setup, kwargs, match):
    _spec, model, regmap = setup
    core = FakeCore(regmap, model)
    with pytest.raises(DriverError, match=match):
        FuzzyDriver(core, regmap).infer(**kwargs)
    assert core.log == []
