# SPDX-License-Identifier: MIT
"""AXI4-Lite bus top of the Hopfield core (:class:`octofuzz.hw.hopfield.HopfieldCore`).

:func:`hopfield_register_map` describes the registers (one ``IN_*`` per input payload field,
one ``OUT_*`` per output payload field, in the order of the core's layouts);
:class:`AxiLiteHopfield` is :class:`octofuzz.hw.axil.AxiLiteStreamTop` bound to the core's
``i``/``o`` streams: write ``IN_VECTOR`` (2 bits per neuron, :mod:`octofuzz.hw.hopfield`) and
``IN_MODE``, write CTRL.START, wait for STATUS.DONE (or ``irq`` with CTRL.IRQ_EN), read the
``OUT_*`` words. The recall takes I + 1 clocks (synchronous mode) or I * N + 1 (asynchronous), I =
iterations run (``OUT_ITERATIONS``), so there is no constant LATENCY register.
"""

from __future__ import annotations

from octofuzz.golden.hopfield_spec import HopfieldSpec
from octofuzz.hw.axil import AxiLiteStreamTop
from octofuzz.hw.regmap import (
    Field,
    Register,
    RegisterMap,
    c_name,
    handshake_registers,
    hash_word,
    identity_registers,
    scratch_register,
    version_word,
)

__all__ = ["HOPFIELD_MAGIC", "AxiLiteHopfield", "hopfield_register_map"]

#: MAGIC register of a Hopfield bus top: ASCII "OFH1".
HOPFIELD_MAGIC = 0x4F464831

_DESCRIPTIONS = {
    "vector": "input vector, 2 bits per neuron (00 = 0, 01 = +1, 11 = -1, 10 invalid)",
    "mode": "0 = synchronous update, 1 = asynchronous",
    "state": "recalled state, 2 bits per neuron",
    "iterations": "iterations run",
    "converged": "1: the last iteration changed nothing",
    "repaint": "bit i: repaint block i",
    "white": "bit i: paint block i white (0 where repaint is 0)",
    "input_invalid": "an input code was 10 (read as 0)",
}


def hopfield_register_map(
    spec: HopfieldSpec, *, core: str, input_layout, output_layout, version: int | None = None
) -> RegisterMap:
    """Register map of :class:`AxiLiteHopfield` for ``spec`` (``core`` = module name)."""
    info = spec.neurons | (spec.max_iterations << 8)
    regs = identity_registers(
        magic=HOPFIELD_MAGIC,
        what='"OFH1": an octofuzz Hopfield core is there',
        id_value=hash_word(spec.source_sha256) if spec.source_sha256 else 0,
        id_text="First 32 bits of the Hopfield spec's SHA-256.",
        version=version_word() if version is None else version,
    )
    regs[2:2] = [
        Register(
            "INFO",
            0x08,
            "Network shape: neurons, iteration cap.",
            (
                Field("NEURONS", 0, 8, "ro", "neurons"),
                Field("MAX_ITERATIONS", 8, 16, "ro", "iteration cap"),
            ),
            value=info,
        ),
        *handshake_registers(
            start="Write START=1 to recall the IN_* vector (ignored while BUSY); IRQ_EN "
            "enables the interrupt on DONE.",
            status="BUSY while recalling; DONE when OUT_* hold the result (write 1 to clear; "
            "an accepted START clears it too; a result in the same clock as a clear wins).",
            busy="recall running",
        ),
        scratch_register(),
    ]
    for k, (name, field) in enumerate(input_layout):
        width = field.shape.width
        regs.append(
            Register(
                f"IN_{c_name(name)}",
                0x40 + 4 * k,
                f"Input {name}: {_DESCRIPTIONS.get(name, name)}, bits [{width - 1}:0].",
                (Field("RAW", 0, width, "rw", f"{width}-bit word"),),
                signal=f"i.{name}",
            )
        )
    for k, (name, field) in enumerate(output_layout):
        width = field.shape.width
        regs.append(
            Register(
                f"OUT_{c_name(name)}",
                0x60 + 4 * k,
                f"Output {name}: {_DESCRIPTIONS.get(name, name)}, bits [{width - 1}:0].",
                (Field("RAW", 0, width, "ro", f"{width}-bit word"),),
                signal=f"o.{name}",
            )
        )
    return RegisterMap(core=core, prefix=f"OFZ_{c_name(core)}", registers=tuple(regs))


class AxiLiteHopfield(AxiLiteStreamTop):
    """:class:`octofuzz.hw.hopfield.HopfieldCore` behind the register file of
    :func:`hopfield_register_map` (``plant`` as the register file's)."""

    def __init__(self, *, core, regmap: RegisterMap, plant: frozenset[str] = frozenset()):
        by_signal = {r.signal: r.name for r in regmap.registers if r.signal}
        inputs = [
            (by_signal[f"i.{name}"], getattr(core.i.payload, name)) for name, _ in core.input_layout
        ]
        results = [
            (by_signal[f"o.{name}"], None, getattr(core.o.payload, name))
            for name, _ in core.output_layout
        ]
        super().__init__(
            core=core,
            regmap=regmap,
            handshake=(core.i.valid, core.i.ready, core.o.valid, core.o.ready),
            inputs=inputs,
            results=results,
            plant=plant,
        )
