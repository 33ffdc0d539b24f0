# SPDX-License-Identifier: MIT
"""Hopfield decision core: ternary vector in, recalled state and repaint decision out.

Generated from a :class:`octofuzz.golden.hopfield_spec.HopfieldSpec`; the integer weights
come from :func:`octofuzz.golden.hopfield.hopfield_weights` (equation 6) and are folded into
the logic as constants (each product ``W_ij * s_j`` is a 3-way mux: ``+W_ij``, 0,
``-W_ij``, so no multiplier is inferred). The core implements exactly the integer
model :func:`octofuzz.golden.hopfield.recall_batch_raw`.

Streams (valid/ready, AXI-Stream semantics; ``o.valid`` and ``i.ready`` are decoded
from registers only, no combinational path from ``o.ready``):

- ``i.payload`` (:attr:`HopfieldCore.input_layout`): ``vector`` = 2 bits per neuron,
  neuron i at bits [2i+1:2i] (00 = 0 erased/grey, 01 = +1 white, 11 = -1 black,
  10 = invalid, read as 0 and flagged), ``mode`` = 0 synchronous, 1 asynchronous;
- ``o.payload`` (:attr:`HopfieldCore.output_layout`): ``state`` (same 2-bit code),
  ``iterations``, ``converged``, ``repaint`` (bit i = repaint block i), ``white``
  (bit i = paint block i white; 0 where ``repaint`` is 0), ``input_invalid``.

Schedule: one vector at a time. ``i.ready`` is high only while idle; the clock edge
that accepts a vector loads the state. Each following edge runs one synchronous
iteration (all neurons at once) or, in asynchronous mode, updates one neuron (0, 1,
..., N-1, so a sweep takes N clocks). ``o.valid`` rises I clocks (sync) or I*N clocks
(async) after the accepting edge, I = iterations run, and holds the payload until
``o.ready``; the next vector can be accepted on the edge after the output handshake.
Back to back with ``o.ready`` high, a vector takes I + 2 clocks (sync), I*N + 2 (async).
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Signal, signed
from amaranth.lib import data, wiring

from octofuzz.golden.hopfield import TERNARY_CODE, hopfield_weights
from octofuzz.golden.hopfield_spec import HopfieldSpec
from octofuzz.golden.names import clean_identifier
from octofuzz.hw.payload import hopfield_payload_layouts, stream_core_signature

__all__ = ["HopfieldCore", "build_hopfield_core", "core_layouts", "core_name"]

_POS = Const(TERNARY_CODE[1], 2)
_NEG = Const(TERNARY_CODE[-1], 2)
_ZERO = Const(TERNARY_CODE[0], 2)


def _is_const(value, const: int):
    """``value == const`` written so no constant is narrowed below ``value``'s width
    (Amaranth trims constants; Verilator -Wall then flags the width mismatch)."""
    return ~(value ^ Const(const, len(value))).any()


def _is_pos(c):
    """2-bit code 01 (+1)."""
    return c[0] & ~c[1]


def _is_neg(c):
    """2-bit code 11 (-1)."""
    return c[0] & c[1]


def core_layouts(spec: HopfieldSpec) -> tuple[data.StructLayout, data.StructLayout]:
    """(input, output) payload layouts of the core for ``spec`` (fields LSB first; defined
    once in :func:`octofuzz.golden.vectors.layout.hopfield_layouts`)."""
    return hopfield_payload_layouts(spec)


def core_name(spec: HopfieldSpec) -> str:
    """Default module name for a spec: ``hopfield_paper`` for ``hopfield-paper``."""
    base = clean_identifier(spec.name.lower()).strip("_") or "net"
    return base if base.startswith("hopfield") else f"hopfield_{base}"


class HopfieldCore(wiring.Component):
    """Hopfield recall core for ``spec`` (see the module docstring for ports and timing).

    Parameters
    ----------
    spec : HopfieldSpec
        Network: neurons, memories, ``max_iterations`` (sizes the iteration counter).
    """

    def __init__(self, *, spec: HopfieldSpec):
        n = spec.neurons
        self._spec = spec
        self.neurons = n
        self.weights = hopfield_weights(spec)
        self.default_name = core_name(spec)
        self.iterations_width = spec.max_iterations.bit_length()
        bound = int(abs(self.weights).sum(axis=1).max())  # largest |net input|
        self.net_shape = signed(max(bound, 1).bit_length() + 1)
        self.input_layout, self.output_layout = core_layouts(spec)
        super().__init__(stream_core_signature(self.input_layout, self.output_layout))

    @property
    def spec(self) -> HopfieldSpec:
        return self._spec

    def elaborate(self, platform):
        m = Module()
        n = self.neurons
        spec = self._spec

        state = Signal(2 * n)  # current neuron states, 2-bit codes
        start = Signal(2 * n)  # the decoded input vector (for the repaint decision)
        mode_async = Signal()
        iterations = Signal(self.iterations_width)
        neuron = Signal(range(n))  # async: the neuron updated this clock
        changed = Signal()  # async: some neuron changed earlier in this sweep
        converged = Signal()
        invalid = Signal()

        def code(vec, i):
            return vec[2 * i : 2 * i + 2]

        # Net input of every neuron from the current state (combinational): a balanced
        # tree of equal-width adds; every partial sum fits net_shape (|net| <= bound).
        def add_tree(values, prefix):
            level = 0
            while len(values) > 1:
                paired = []
                for k in range(0, len(values) - 1, 2):
                    total = Signal(self.net_shape, name=f"{prefix}_l{level}_{k // 2}")
                    m.d.comb += total.eq(values[k] + values[k + 1])
                    paired.append(total)
                if len(values) % 2:
                    paired.append(values[-1])
                values, level = paired, level + 1
            return values[0]

        new_codes = []
        for i in range(n):
            terms = []
            for j in range(n):
                w = int(self.weights[i, j])
                if j == i or w == 0:
                    continue
                s_j = code(state, j)
                term = Signal(self.net_shape, name=f"w{i}_{j}_term")
                m.d.comb += term.eq(
                    Mux(
                        _is_pos(s_j),
                        Const(w, self.net_shape),
                        Mux(_is_neg(s_j), Const(-w, self.net_shape), Const(0, self.net_shape)),
                    )
                )
                terms.append(term)
            net = Signal(self.net_shape, name=f"net{i}")
            m.d.comb += net.eq(add_tree(terms, f"net{i}") if terms else 0)
            negative = net[-1]
            positive = ~net[-1] & net.any()
            new_codes.append(Mux(positive, _POS, Mux(negative, _NEG, code(state, i))))
        sync_next = Signal(2 * n)
        m.d.comb += sync_next.eq(Cat(*new_codes))

        # Asynchronous step: only neuron `neuron` takes its new code.
        selected = [_is_const(neuron, i) for i in range(n)]
        async_next = Signal(2 * n)
        async_changed = Signal()  # the neuron updated this clock changes value
        m.d.comb += [
            async_next.eq(Cat(*[Mux(selected[i], new_codes[i], code(state, i)) for i in range(n)])),
            async_changed.eq(
                Cat(*[selected[i] & (new_codes[i] != code(state, i)) for i in range(n)]).any()
            ),
        ]

        # Input decode: code 10 is invalid, read as 0.
        in_vec = self.i.payload.vector
        bad = [code(in_vec, i)[1] & ~code(in_vec, i)[0] for i in range(n)]  # code 10
        decoded = Cat(*[Mux(bad[i], _ZERO, code(in_vec, i)) for i in range(n)])
        in_invalid = Cat(*bad).any()

        # Outputs are decoded from registers only.
        repaint = Cat(*[converged & (code(state, i) != code(start, i)) for i in range(n)])
        white = Cat(*[repaint[i] & _is_pos(code(state, i)) for i in range(n)])
        m.d.comb += [
            self.o.payload.state.eq(state),
            self.o.payload.iterations.eq(iterations),
            self.o.payload.converged.eq(converged),
            self.o.payload.repaint.eq(repaint),
            self.o.payload.white.eq(white),
            self.o.payload.input_invalid.eq(invalid),
        ]

        iterations_next = iterations + 1
        last_iteration = _is_const(iterations_next, spec.max_iterations)

        # Control: idle (i.ready) -> run (one iteration or one neuron a clock) -> done
        # (o.valid until o.ready). Two flag registers instead of m.FSM keep the emitted
        # Verilog free of Yosys case-compare temporaries.
        running = Signal()
        done = Signal()
        idle = ~running & ~done
        m.d.comb += [self.i.ready.eq(idle), self.o.valid.eq(done)]

        with m.If(idle & self.i.valid):
            m.d.sync += [
                state.eq(decoded),
                start.eq(decoded),
                mode_async.eq(self.i.payload.mode),
                iterations.eq(0),
                neuron.eq(0),
                changed.eq(0),
                converged.eq(0),
                invalid.eq(in_invalid),
                running.eq(1),
            ]
        finish = Signal()  # this clock ends the recall
        stable = Signal()  # ... because an iteration changed nothing
        with m.If(running):
            with m.If(~mode_async):
                m.d.sync += [state.eq(sync_next), iterations.eq(iterations_next)]
                m.d.comb += [
                    stable.eq(sync_next == state),
                    finish.eq(stable | last_iteration),
                ]
            with m.Else():
                m.d.sync += state.eq(async_next)
                sweep_changed = changed | async_changed
                with m.If(_is_const(neuron, n - 1)):
                    m.d.sync += [iterations.eq(iterations_next), neuron.eq(0), changed.eq(0)]
                    m.d.comb += [stable.eq(~sweep_changed), finish.eq(stable | last_iteration)]
                with m.Else():
                    m.d.sync += [neuron.eq(neuron + 1), changed.eq(sweep_changed)]
            with m.If(finish):
                m.d.sync += [converged.eq(stable), running.eq(0), done.eq(1)]
        with m.If(done & self.o.ready):
            m.d.sync += done.eq(0)
        return m


def build_hopfield_core(spec: HopfieldSpec) -> HopfieldCore:
    """The Hopfield core for ``spec``; its default module name is ``core.default_name``."""
    return HopfieldCore(spec=spec)
