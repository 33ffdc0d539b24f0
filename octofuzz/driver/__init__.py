# SPDX-License-Identifier: MIT
"""Python driver of an octofuzz AXI4-Lite core over any two-method MMIO object.

The driver needs only ``mmio.read(offset) -> int`` and ``mmio.write(offset, value)`` (32-bit
words at byte offsets from the core's base address): a ``pynq`` ``DefaultIP``
(:mod:`octofuzz.driver.pynq_binding`), ``/dev/mem`` through ``mmap``, a cocotb bus master
behind a thread bridge (:mod:`octofuzz.sim.mmio_bridge`), or a fake in a test. Everything it knows
about the core comes from its :class:`octofuzz.hw.regmap.RegisterMap` (the description
``make rtl`` renders as RTL, ``octofuzz_regs.h`` and ``<core>.rdl``):

- :meth:`FuzzyDriver.check_identity`: every constant register (MAGIC, ID, INFO, VERSION,
  SPEC_ID, CONFIG_ID, LATENCY, II) read back and compared with the map, so a bitstream made
  from another spec, config or octofuzz version is refused with :class:`IdentityError`;
- :meth:`FuzzyDriver.infer` (``infer(dtheta=1.5, dphi=-0.25)``): real inputs converted with
  the input registers' Q formats (round half-up on the magnitude, saturated to the format:
  ``octofuzz.golden.qformat.QFormat.raw_from_fraction``, exact), START, STATUS polled until DONE (a
  :class:`DriverTimeout` after ``timeout`` seconds), OUT_* read back and converted to real
  values with the output Q formats, FLAGS decoded; :meth:`FuzzyDriver.infer_raw` takes raw
  words, :meth:`FuzzyDriver.infer_batch` a sequence of rows.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Protocol

from octofuzz.hw.regmap import Register, RegisterMap, c_name

__all__ = [
    "DriverError",
    "DriverTimeout",
    "FuzzyDriver",
    "IdentityError",
    "Inference",
    "Mmio",
    "register_map_for",
]


class Mmio(Protocol):
    """32-bit register access at byte offsets from the core's base address."""

    def read(self, offset: int) -> int: ...

    def write(self, offset: int, value: int) -> None: ...


class DriverError(RuntimeError):
    """A core that does not behave as its register map says."""


class IdentityError(DriverError):
    """A constant register reads another value than the map's (wrong bitstream or base)."""


class DriverTimeout(DriverError):
    """STATUS.DONE did not rise within the timeout after START."""


@dataclass(frozen=True)
class Inference:
    """One result: ``outputs`` in real units, ``raw`` words (sign-extended integers),
    ``inputs_raw`` as written, ``flags`` the FLAGS fields by name (e.g. ``NO_RULE_FIRED``)."""

    outputs: dict[str, float]
    raw: dict[str, int]
    inputs_raw: dict[str, int]
    flags: dict[str, bool]

    @property
    def saturated(self) -> dict[str, bool]:
        """Per input name: the word was outside the input range and was clamped."""
        return {
            name: self.flags.get(f"{c_name(name)}_SATURATED", False) for name in self.inputs_raw
        }

    @property
    def no_rule_fired(self) -> bool:
        return self.flags.get("NO_RULE_FIRED", False)


def _port_name(reg: Register, prefix: str) -> str:
    """The core's name for a data register: its port without ``s_``/``m_``/``i.``/``o.``."""
    if reg.signal:
        return re.sub(r"^(?:[sm]_|[io]\.)", "", reg.signal)
    return reg.name.removeprefix(prefix).lower()


def _field(reg: Register, name: str):
    for f in reg.fields:
        if f.name == name:
            return f
    raise KeyError(f"{reg.name}.{name}")


def _to_raw(word: int, width: int, signed: bool) -> int:
    raw = word & ((1 << width) - 1)
    if signed and raw >> (width - 1):
        raw -= 1 << width
    return raw


class FuzzyDriver:
    """Drives the AXI4-Lite top described by ``regmap`` through ``mmio``; ``timeout`` in
    seconds of wall time per inference (``clock`` returns seconds, for tests)."""

    def __init__(
        self,
        mmio: Mmio,
        regmap: RegisterMap,
        *,
        timeout: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.mmio, self.regmap, self.timeout, self._clock = mmio, regmap, timeout, clock
        regs = regmap.registers
        self._inputs = [r for r in regs if r.name.startswith("IN_")]
        self._outputs = [r for r in regs if r.name.startswith("OUT_")]
        self.input_names = [_port_name(r, "IN_") for r in self._inputs]
        self.output_names = [_port_name(r, "OUT_") for r in self._outputs]
        ctrl, status = regmap.by_name("CTRL"), regmap.by_name("STATUS")
        self._ctrl, self._start = ctrl.offset, _field(ctrl, "START").mask
        self._status = status.offset
        self._done, self._busy = _field(status, "DONE").mask, _field(status, "BUSY").mask
        try:
            self._flags = regmap.by_name("FLAGS")
        except KeyError:
            self._flags = None

    # -- identity ---------------------------------------------------------------
    def check_identity(self) -> dict[str, int]:
        """Read every constant register; raise :class:`IdentityError` naming the first that
        differs from the map, else return them by name."""
        seen = {}
        for reg in self.regmap.registers:
            if reg.value is None:
                continue
            word = self.mmio.read(reg.offset) & 0xFFFF_FFFF
            if word != reg.value:
                raise IdentityError(
                    f"{self.regmap.core}: {reg.name} (offset 0x{reg.offset:03X}) reads "
                    f"0x{word:08X}, the register map says 0x{reg.value:08X} "
                    f"({reg.description})"
                )
            seen[reg.name] = word
        return seen

    # -- conversions -----------------------------------------------------------
    def raw_inputs(self, values: Mapping[str, float]) -> dict[str, int]:
        """Real input values (by input name, all of them) -> raw words of their Q formats."""
        missing = [n for n in self.input_names if n not in values]
        extra = [n for n in values if n not in self.input_names]
        if missing or extra:
            raise DriverError(
                f"{self.regmap.core}: inputs are {self.input_names}; missing {missing}, "
                f"unknown {extra}"
            )
        out = {}
        for name, reg in zip(self.input_names, self._inputs, strict=True):
            fmt = reg.fields[0].fmt
            value = values[name]
            if fmt is None:
                out[name] = int(value)
            else:
                if value != value:  # NaN
                    raise DriverError(f"{self.regmap.core}: input {name} is NaN")
                out[name] = fmt.raw_from_fraction(Fraction(value), "half-up")
        return out

    # -- inference -------------------------------------------------------------
    def infer(self, **inputs: float) -> Inference:
        """One inference on real inputs given by name (``infer(dtheta=1.5, dphi=-0.25)``)."""
        return self.infer_raw(self.raw_inputs(inputs))

    def infer_raw(self, inputs_raw: Mapping[str, int] | Sequence[int]) -> Inference:
        """One inference on raw input words (by name, or in register order)."""
        if not isinstance(inputs_raw, Mapping):
            inputs_raw = dict(zip(self.input_names, inputs_raw, strict=True))
        for name, reg in zip(self.input_names, self._inputs, strict=True):
            mask = reg.fields[0].mask
            self.mmio.write(reg.offset, int(inputs_raw[name]) & mask)
        self.mmio.write(self._ctrl, self._start)
        self._wait_done()
        result = self._read_result(dict(inputs_raw))
        self.mmio.write(self._status, self._done)  # w1c: acknowledge
        return result

    def infer_batch(self, rows: Iterable[Mapping[str, float] | Sequence[float]]) -> list:
        """:meth:`infer` for each row (a mapping by input name, or values in input order)."""
        out = []
        for row in rows:
            if not isinstance(row, Mapping):
                row = dict(zip(self.input_names, row, strict=True))
            out.append(self.infer(**row))
        return out

    def _wait_done(self) -> None:
        deadline = self._clock() + self.timeout
        polls = 0
        while True:
            status = self.mmio.read(self._status)
            polls += 1
            if status & self._done and not status & self._busy:
                return
            if self._clock() > deadline:
                raise DriverTimeout(
                    f"{self.regmap.core}: STATUS.DONE not set {self.timeout:g} s after START "
                    f"({polls} polls, STATUS = 0x{status:08X}): check the clock, the reset "
                    "and the base address"
                )

    def _read_result(self, inputs_raw: dict[str, int]) -> Inference:
        outputs, raw = {}, {}
        for name, reg in zip(self.output_names, self._outputs, strict=True):
            word = self.mmio.read(reg.offset)
            fmt = reg.fields[0].fmt
            if fmt is None:
                raw[name] = word & reg.fields[0].mask
                outputs[name] = float(raw[name])
            else:
                raw[name] = _to_raw(word, fmt.width, fmt.signed)
                outputs[name] = raw[name] / (1 << fmt.frac_bits)
        flags = {}
        if self._flags is not None:
            word = self.mmio.read(self._flags.offset)
            flags = {f.name: bool(word & f.mask) for f in self._flags.fields}
        return Inference(outputs=outputs, raw=raw, inputs_raw=inputs_raw, flags=flags)


def register_map_for(spec, fixed) -> RegisterMap:
    """The register map ``octofuzz rtl --spec spec --fixed fixed`` builds (paths or built-in
    names), for a driver on a machine that has the spec and config but not the RTL."""
    from octofuzz.golden.fixed import load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.hw.ps_binding import fuzzy_core_register_map

    spec = load_spec(spec)
    return fuzzy_core_register_map(spec, load_fixed_config(fixed, spec))
