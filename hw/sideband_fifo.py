# SPDX-License-Identifier: MIT
"""Side-band FIFO: a few bits (a beat's ``tlast``) that wait beside a core while it computes.

:class:`SidebandFIFO` has the ports and the behaviour of :class:`amaranth.lib.fifo.SyncFIFO`
(first word fall-through, ``w_rdy = level != depth``, ``r_rdy = level != 0``, a write ignored
when not ``w_rdy``, a read when not ``r_rdy``, not writable when full even in a clock that
reads). Written here rather than taken from ``amaranth.lib.fifo`` because its storage must
be nameable: the k-induction proof of the AXI4-Stream top (``sim/formal_axis.py``) states
where each waiting beat is, and SyncFIFO keeps its memory and pointers private.

Storage is a shift register: :attr:`slots` ``[k]`` is the ``k``-th oldest entry (entry 0 is
``r_data``), valid for ``k < level``; a read shifts every entry down by one, a write lands at
``level`` (``level - 1`` in a clock that also reads). The slots are not reset (no reset
network on the data); ``level`` is. Cost: ``depth * width`` flip-flops, a 2:1 mux per bit
and a ``ceil(log2(depth + 1))``-bit counter; meant for small depths (here 3 to 10).
"""

from __future__ import annotations

from amaranth.hdl import Module, Signal
from amaranth.lib import data, wiring
from amaranth.lib.wiring import In, Out

__all__ = ["SidebandFIFO"]


class SidebandFIFO(wiring.Component):
    """``depth`` entries of ``width`` bits; ports as :class:`amaranth.lib.fifo.SyncFIFO`'s
    (``w_data``, ``w_en``, ``w_rdy``, ``r_data``, ``r_en``, ``r_rdy``, ``level``), clocked
    in ``sync``. :attr:`slots` (``depth`` x ``width`` bits, oldest first) is for formal
    harnesses."""

    def __init__(self, *, width: int, depth: int):
        if width < 1 or depth < 1:
            raise ValueError(f"SidebandFIFO needs width >= 1 and depth >= 1, not {width}, {depth}")
        self.width = width
        self.depth = depth
        super().__init__(
            {
                "w_data": In(width),
                "w_en": In(1),
                "w_rdy": Out(1),
                "r_data": Out(width),
                "r_en": In(1),
                "r_rdy": Out(1),
                "level": Out(range(depth + 1)),
            }
        )
        self.slots = Signal(data.ArrayLayout(width, depth), name="slots", reset_less=True)

    def elaborate(self, platform):
        m = Module()
        write, read = Signal(), Signal()
        m.d.comb += [
            self.w_rdy.eq(self.level != self.depth),
            self.r_rdy.eq(self.level != 0),
            write.eq(self.w_en & self.w_rdy),
            read.eq(self.r_en & self.r_rdy),
            self.r_data.eq(self.slots[0]),
        ]
        landing = Signal(range(self.depth + 1))  # where a write lands this clock
        m.d.comb += landing.eq(self._landing(read))
        for k in range(self.depth):
            with m.If(write & (landing == k)):
                m.d.sync += self.slots[k].eq(self.w_data)
            if k + 1 < self.depth:
                with m.Elif(read):
                    m.d.sync += self.slots[k].eq(self.slots[k + 1])
        m.d.sync += self.level.eq(self.level + write - read)
        return m

    def _landing(self, read):
        """The slot a write lands in: ``level``, one lower in a clock that also reads."""
        return self.level - read
