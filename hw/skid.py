# SPDX-License-Identifier: MIT
"""Skid buffer (AXI-Stream register slice): every output of the component is a register.

:class:`SkidBuffer` sits between a valid/ready producer (``i``) and consumer (``o``) and cuts
every combinational path between them: ``i.ready``, ``o.valid`` and ``o.payload`` are
flip-flop outputs, ``o.ready`` reaches only flip-flop inputs. It still moves one payload
per clock while ``o.ready`` stays high (latency 1 clock), and loses or repeats nothing under
any pattern of ``i.valid`` / ``o.ready``.

Two payload registers: the output register ``o.payload`` and the skid register. When the
output is stalled (``o.valid & ~o.ready``) in the clock that accepts a payload, that payload
goes to the skid register and ``i.ready`` falls on the next edge; when the output drains, the
skid register moves to the output and ``i.ready`` rises again. ``i.ready`` is low during
reset and in the first clock after it (its register's reset value is 0); ``o.valid`` is low
during reset. The payload registers are not reset (no reset network on the datapath).

Cost: ``2 * width`` flip-flops, one 2:1 mux per payload bit, two control flip-flops.
"""

from __future__ import annotations

from amaranth.hdl import Module, Mux, Shape, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

__all__ = ["SkidBuffer"]


class SkidBuffer(wiring.Component):
    """Fully registered skid buffer for payloads of shape ``shape`` (a shape or a layout).

    Ports: ``i`` (``In(stream.Signature(shape))``), ``o`` (``Out(stream.Signature(shape))``);
    clocked in ``sync``. See the module docstring for the timing. :attr:`skid_valid` and
    :attr:`skid_payload` (the skid register) are for formal harnesses.
    """

    def __init__(self, *, shape):
        Shape.cast(shape)  # refuses what is not a shape; a layout stays one (payload is a View)
        self.shape = shape
        super().__init__(
            {
                "i": In(stream.Signature(self.shape)),
                "o": Out(stream.Signature(self.shape)),
            }
        )
        self.skid_payload = Signal(self.shape, name="skid_payload", reset_less=True)
        self.skid_valid = Signal(name="skid_valid")

    def elaborate(self, platform):
        m = Module()
        out = Signal(self.shape, name="out_payload", reset_less=True)
        skid, skid_valid = self.skid_payload, self.skid_valid
        accept = Signal()
        out_free = Signal()  # the output register may load this clock
        m.d.comb += [
            accept.eq(self.i.valid & self.i.ready),
            out_free.eq(~self.o.valid | self.o.ready),
            self.o.payload.eq(out),
        ]
        # i.ready is the register itself (no inverter in front of the producer's enables):
        # high next clock unless the skid register holds a payload then. While it is high the
        # skid register is empty, so it may load i.payload unconditionally (no mux).
        m.d.sync += self.i.ready.eq(out_free | ~(skid_valid | accept))
        with m.If(self.i.ready):
            m.d.sync += skid.eq(self.i.payload)
        with m.If(out_free):
            m.d.sync += [
                out.eq(Mux(skid_valid, skid, self.i.payload)),
                self.o.valid.eq(skid_valid | accept),
                skid_valid.eq(0),
            ]
        with m.Elif(accept):
            m.d.sync += skid_valid.eq(1)
        return m
