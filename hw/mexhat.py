# SPDX-License-Identifier: MIT
"""Mexican-hat video filter core: u8 pixels in, integer magnitude out, one pixel per clock.

Implements exactly :func:`octofuzz.golden.mexhat_fixed.mexhat_fixed_raw` (docs/vision.md,
"Integer Mexican hat"): per scale the scale-normalised LoG as a sum of two separable
products, ``b(x) a(y) + a(x) b(y)`` (``a`` Gaussian, ``b = -sigma^2 g2``), the sum of the
squared responses and its integer square root. Every constant comes from
:class:`~octofuzz.golden.mexhat_fixed.MexhatConstants`.

Structure (``half`` = largest kernel half-width, 24 for sigma 6):

- line buffer: one block RAM of ``width`` words x ``2 half`` pixels (the previous ``2 half``
  rows of each column), read, registered and written back shifted by one row two clocks
  later (the next read of that column is ``width + half`` slots later); the first row
  of a frame is written into every slot and, after the last row, the last row is repeated
  (``half`` flush rows): replicated borders at no extra cost;
- vertical pass: symmetric pre-add, constant products, a pipelined adder tree per scale and
  kernel (``a``, ``b``), round-half-up shift;
- horizontal pass: per scale two shift registers of vertical results (left border
  replicated by loading the first column into every tap, right border by ``half`` flush
  columns repeating the last one), pre-add, products, one tree for ``b*va + a*vb``, shift;
- squares, their sum, a digit-by-digit square root (one stage per result bit).

Flow control: the pipeline never stalls (no clock enable to fan out). Each slot takes a
credit when issued; there are as many credits as entries of the output FIFO
(``fifo_depth``, more than the latency), and a credit comes back when the slot's pixel
leaves the FIFO (or when a slot that emits nothing leaves the pipeline). Output
backpressure thus fills the FIFO and then holds ``i.ready`` low; it never drops a pixel.

Streams (valid/ready, AXI4-Stream semantics; ``o.valid`` is the FIFO's registered output,
``i.ready`` = a credit is left and the slot takes a pixel, both from registers only):
``i.payload`` = ``pixel`` (u8), ``sof`` (AXI4-Stream video ``tuser``: first pixel of a
frame), ``eol`` (``tlast``: last pixel of a line); ``o.payload`` = ``magnitude``
(unsigned, ``magnitude_bits``), ``sof``, ``eol``. The core counts pixels (``width`` x
``height`` are build parameters) and raises the
sticky ``sync_error`` when an input ``sof``/``eol`` disagrees with its count.

Timing: a frame takes ``(width + half) * (height + half)`` slots, one per clock while both
streams flow (the ``half`` flush columns and rows take no input); the output pixel of input
(y, x) is written into the output FIFO ``latency`` clocks after input (y + half, x + half)
is accepted (the FIFO, ``SyncFIFOBuffered``, adds its own clocks before ``o.valid``).
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Signal, signed, unsigned
from amaranth.lib import data, fifo, memory, stream, wiring
from amaranth.lib.wiring import In, Out

from octofuzz.golden.mexhat_fixed import MexhatConstants

__all__ = ["MexhatCore", "core_layouts", "render_axis_video_top", "MAX_WIDTH", "MAX_HEIGHT"]

MAX_WIDTH = 3840
MAX_HEIGHT = 4096


def core_layouts(constants: MexhatConstants) -> tuple[data.StructLayout, data.StructLayout]:
    """(input, output) payload layouts (fields LSB first)."""
    inputs = data.StructLayout({"pixel": unsigned(8), "sof": unsigned(1), "eol": unsigned(1)})
    outputs = data.StructLayout(
        {"magnitude": unsigned(constants.magnitude_bits), "sof": unsigned(1), "eol": unsigned(1)}
    )
    return inputs, outputs


def _levels(count: int) -> int:
    """Levels of a binary adder tree over ``count`` leaves."""
    return max(0, (count - 1).bit_length())


class MexhatCore(wiring.Component):
    """Mexican-hat filter core (see the module docstring for ports and timing).

    Parameters
    ----------
    constants : MexhatConstants
        Kernels, shifts and widths (:func:`octofuzz.golden.mexhat_fixed.mexhat_constants`).
    width, height : int
        Frame size in pixels (2..3840 columns, 1..4096 rows).
    """

    def __init__(self, *, constants: MexhatConstants, width: int, height: int):
        if not (2 <= width <= MAX_WIDTH):
            raise ValueError(f"width {width}: must lie in [2, {MAX_WIDTH}]")
        if not (1 <= height <= MAX_HEIGHT):
            raise ValueError(f"height {height}: must lie in [1, {MAX_HEIGHT}]")
        self.constants = constants
        self.width = width
        self.height = height
        self.half = constants.half
        c = constants
        taps = [len(a) // 2 + 1 for a in c.a_raw]
        self.vertical_levels = _levels(max(taps) + 1)  # + 1: the rounding constant
        self.horizontal_levels = _levels(2 * max(taps) + 1)
        self.energy_levels = _levels(len(c.a_raw))
        self.sqrt_stages = (c.energy_bits + 1) // 2
        # S0 (slot + line buffer read), S1 (word), window, pairs, products (2), tree, shift
        # register, pairs, products (2), tree, squares (2), energy tree, square roots, output
        self.latency = (
            6 + self.vertical_levels + 4 + self.horizontal_levels
            + 2 + self.energy_levels + self.sqrt_stages + 1
        )  # fmt: skip
        self.slots_per_frame = (width + self.half) * (height + self.half)
        #: output FIFO entries = credits: more than the latency, so the pipeline is never
        #: starved of credits while the output flows
        self.fifo_depth = 1 << (self.latency + 4).bit_length()
        self.input_layout, self.output_layout = core_layouts(c)
        super().__init__(
            {
                "i": In(stream.Signature(self.input_layout)),
                "o": Out(stream.Signature(self.output_layout)),
                "sync_error": Out(1),
            }
        )

    def elaborate(self, platform):
        m = Module()
        c = self.constants
        w, h, half = self.width, self.height, self.half

        def stage(value, name, shape=None):
            """A pipeline register of ``value`` (the pipeline never stalls: no enable)."""
            reg = Signal(shape if shape is not None else value.shape(), name=name)
            m.d.sync += reg.eq(value)
            return reg

        def product(value, name, shape):
            """A product registered twice (the DSP48E1's MREG and PREG: no multiplier or
            post-adder delay on a fabric path)."""
            return stage(stage(value, f"{name}_m", shape), name, shape)

        def delay(value, n, name):
            for k in range(n):
                value = stage(value, f"{name}_d{k}")
            return value

        def tree(leaves, levels, shape, name):
            """Pipelined sum of ``leaves`` (values or ints) over exactly ``levels`` stages."""
            values = list(leaves)
            for level in range(levels):
                nxt = []
                for k in range(0, len(values) - 1, 2):
                    nxt.append(stage(values[k] + values[k + 1], f"{name}_l{level}_{k}", shape))
                if len(values) % 2:
                    last = values[-1]
                    nxt.append(stage(last if not isinstance(last, int) else Const(last, shape),
                                     f"{name}_l{level}_{len(values) - 1}", shape))  # fmt: skip
                values = nxt
            assert len(values) == 1, "tree too shallow"
            return values[0]

        # ---- slot sequencer: (row, col) over (height + half) x (width + half)
        # A slot is issued only with a credit: one per entry of the output FIFO, taken at
        # issue, given back when the slot's pixel leaves the FIFO (or, for a slot that
        # emits nothing, when it leaves the pipeline). So the FIFO never overflows, the
        # pipeline needs no stall and i.ready comes from registers only.
        row = Signal(range(h + half))
        col = Signal(range(w + half))
        takes_pixel = Signal()
        fire = Signal()
        credits = Signal(range(self.fifo_depth + 1), init=self.fifo_depth)
        has_credit = Signal()
        m.d.comb += [
            takes_pixel.eq((row < h) & (col < w)),
            has_credit.eq(credits != 0),
            fire.eq(has_credit & (~takes_pixel | self.i.valid)),
            self.i.ready.eq(has_credit & takes_pixel),
        ]
        with m.If(fire):
            with m.If(col == w + half - 1):
                m.d.sync += col.eq(0)
                m.d.sync += row.eq(Mux(row == h + half - 1, 0, row + 1))
            with m.Else():
                m.d.sync += col.eq(col + 1)
        with m.If(fire & takes_pixel):
            want_sof = (row == 0) & (col == 0)
            want_eol = col == w - 1
            with m.If((self.i.payload.sof != want_sof) | (self.i.payload.eol != want_eol)):
                m.d.sync += self.sync_error.eq(1)

        # ---- S0: the slot, its pixel and its flags; the line buffer word arrives with it
        flags = data.StructLayout(
            {
                "valid": 1,
                "row0": 1,  # first row: fill every line slot with this pixel
                "vflush": 1,  # a flush row after the last one: repeat the last row
                "hflush": 1,  # a flush column after the last one: repeat the last column
                "col0": 1,  # first column: fill every horizontal tap
                "emit": 1,  # the window centre is a pixel of the frame
                "sof": 1,
                "eol": 1,
            }
        )
        slot = Signal(flags)
        m.d.comb += [
            slot.valid.eq(fire),
            slot.row0.eq(row == 0),
            slot.vflush.eq(row >= h),
            slot.hflush.eq(col >= w),
            slot.col0.eq(col == 0),
            slot.emit.eq((row >= half) & (col >= half)),
            slot.sof.eq((row == half) & (col == half)),
            slot.eol.eq(col == w + half - 1),
        ]
        s0 = stage(slot, "s0_flags")
        s0_pixel = stage(self.i.payload.pixel, "s0_pixel")
        s0_col = stage(col[: (w - 1).bit_length()], "s0_col")

        lines = 2 * half
        m.submodules.line_buffer = buf = memory.Memory(shape=unsigned(8 * lines), depth=w, init=[])
        rd = buf.read_port()
        wr = buf.write_port()
        m.d.comb += rd.addr.eq(col[: len(rd.addr)])

        # S1: the line buffer word registered (keeps the block RAM's clock-to-out off the
        # next path); the window is formed and written back from here
        s1 = stage(s0, "s1_flags")
        s1_pixel = stage(s0_pixel, "s1_pixel")
        s1_col = stage(s0_col, "s1_col")
        s1_word = stage(rd.data, "s1_word")
        # window: k = 0 newest row (this slot's), k = 1 .. 2 half older rows
        window = [Signal(8, name=f"win{k}") for k in range(lines + 1)]
        word = [s1_word[8 * j : 8 * j + 8] for j in range(lines)]  # rows k = 1 .. 2 half
        with m.If(s1.row0):
            m.d.comb += [wk.eq(s1_pixel) for wk in window]
        with m.Else():
            m.d.comb += window[0].eq(Mux(s1.vflush, word[0], s1_pixel))
            m.d.comb += [window[k].eq(word[k - 1]) for k in range(1, lines + 1)]
        m.d.comb += [
            wr.addr.eq(s1_col),
            wr.data.eq(Cat(*window[:lines])),
            wr.en.eq(s1.valid & ~s1.hflush),
        ]

        # ---- vertical pass: row (centre + d) is window[half - d]; the window is
        # registered first so that the pre-adders (in the DSP48E1s) start from flip-flops
        taps_v = [stage(wk, f"win{k}_r") for k, wk in enumerate(window)]
        pairs_v = [stage(taps_v[half], "pv0", unsigned(8))]
        pairs_v += [
            stage(taps_v[half - d] + taps_v[half + d], f"pv{d}", unsigned(9))
            for d in range(1, half + 1)
        ]
        prod_shape = signed(c.vertical_bits)
        bias_v = 1 << (c.vertical_shift - 1)
        vout_shape = signed(c.vertical_out_bits)
        vertical = []  # per scale (va', vb')
        for s, (ka, kb) in enumerate(zip(c.a_raw, c.b_raw, strict=True)):
            hs = len(ka) // 2
            outs = []
            for tag, kern in (("a", ka), ("b", kb)):
                leaves = [
                    product(pairs_v[d] * kern[hs + d], f"v{tag}{s}_p{d}", prod_shape)
                    for d in range(hs + 1)
                    if kern[hs + d]
                ]
                total = tree([*leaves, bias_v], self.vertical_levels, prod_shape, f"v{tag}{s}")
                shifted = Signal(vout_shape, name=f"v{tag}{s}_out")
                m.d.comb += shifted.eq(total[c.vertical_shift :])
                outs.append(shifted)
            vertical.append(outs)
        v_flags = delay(s1, 4 + self.vertical_levels, "vflags")

        # ---- horizontal pass: shift registers of vertical results, newest at tap 0
        hreg_flags = stage(v_flags, "hflags")
        bias_h = 1 << (c.horizontal_shift - 1)
        h_shape = signed(c.horizontal_bits)
        r_shape = signed(c.response_bits)
        responses = []
        for s, (ka, kb) in enumerate(zip(c.a_raw, c.b_raw, strict=True)):
            hs = len(ka) // 2
            leaves = []
            for tag, value, kern in (("a", vertical[s][0], kb), ("b", vertical[s][1], ka)):
                taps = [Signal(vout_shape, name=f"h{tag}{s}_t{k}") for k in range(half + hs + 1)]
                with m.If(v_flags.valid):
                    with m.If(v_flags.col0):
                        m.d.sync += [t.eq(value) for t in taps]
                    with m.Else():
                        m.d.sync += taps[0].eq(Mux(v_flags.hflush, taps[0], value))
                        m.d.sync += [taps[k].eq(taps[k - 1]) for k in range(1, len(taps))]
                # column (centre + d) is tap half - d
                pair = [stage(taps[half], f"ph{tag}{s}_0", signed(c.vertical_out_bits + 1))]
                pair += [
                    stage(
                        taps[half - d] + taps[half + d],
                        f"ph{tag}{s}_{d}",
                        signed(c.vertical_out_bits + 1),
                    )  # fmt: skip
                    for d in range(1, hs + 1)
                ]
                leaves += [
                    product(pair[d] * kern[hs + d], f"h{tag}{s}_p{d}", h_shape)
                    for d in range(hs + 1)
                    if kern[hs + d]
                ]
            total = tree([*leaves, bias_h], self.horizontal_levels, h_shape, f"h{s}")
            r = Signal(r_shape, name=f"r{s}")
            m.d.comb += r.eq(total[c.horizontal_shift :])
            responses.append(r)
        r_flags = delay(hreg_flags, 3 + self.horizontal_levels, "rflags")

        # ---- energy E = sum r^2 and M = floor(sqrt(E))
        e_shape = unsigned(c.energy_bits)
        squares = [product(r * r, f"sq{s}", e_shape) for s, r in enumerate(responses)]
        energy = tree(squares, self.energy_levels, e_shape, "energy")
        e_flags = delay(r_flags, 2 + self.energy_levels, "eflags")

        n = self.sqrt_stages
        rem_shape = unsigned(n + 2)
        padded = Signal(2 * n, name="energy_padded")
        m.d.comb += padded.eq(energy)
        radicand, rem, root, sflags = padded, Const(0, rem_shape), Const(0, n), e_flags
        for i in reversed(range(n)):
            cur = Signal(rem_shape, name=f"sqrt{i}_cur")
            trial = Signal(rem_shape, name=f"sqrt{i}_trial")
            diff = Signal(signed(n + 3), name=f"sqrt{i}_diff")
            take = Signal(name=f"sqrt{i}_take")
            # one subtraction; its sign is the comparison (one carry chain, then the mux)
            m.d.comb += [
                cur.eq(Cat(radicand[2 * i : 2 * i + 2], rem)),
                trial.eq(Cat(Const(1, 2), root)),
                diff.eq(cur - trial),
                take.eq(~diff[-1]),
            ]
            rem = stage(Mux(take, diff[: n + 2], cur), f"sqrt{i}_rem", rem_shape)
            root = stage(Cat(take, root), f"sqrt{i}_root", unsigned(n))
            radicand = stage(radicand, f"sqrt{i}_e") if i else radicand
            sflags = stage(sflags, f"sqrt{i}_flags")

        # ---- output register, output FIFO, credits
        out_flags = stage(sflags, "out_flags")
        out_mag = stage(root, "out_mag", unsigned(c.magnitude_bits))
        m.submodules.out_fifo = out_fifo = fifo.SyncFIFOBuffered(
            width=self.output_layout.size, depth=self.fifo_depth
        )
        m.d.comb += [
            out_fifo.w_stream.valid.eq(out_flags.valid & out_flags.emit),
            out_fifo.w_stream.payload.eq(Cat(out_mag, out_flags.sof, out_flags.eol)),
            self.o.valid.eq(out_fifo.r_stream.valid),
            self.o.payload.eq(out_fifo.r_stream.payload),
            out_fifo.r_stream.ready.eq(self.o.ready),
        ]
        given = (out_fifo.r_stream.valid & self.o.ready) + (out_flags.valid & ~out_flags.emit)
        m.d.sync += credits.eq(credits - fire + given)
        return m


def render_axis_video_top(core: MexhatCore, *, top: str, inner: str) -> str:
    """The thin SystemVerilog top ``top``: AXI4-Stream video names around ``inner``.

    ``s_axis_video``: 8-bit ``tdata`` (grey pixel), ``tuser`` = start of frame, ``tlast`` =
    end of line; ``m_axis_video``: the magnitude zero-extended to whole bytes, same
    sideband. ``aresetn`` is active low, synchronous, registered once.
    """
    mb = core.constants.magnitude_bits
    ob = 8 * ((mb + 7) // 8)
    pad = f"{ob - mb}'d0, " if ob > mb else ""
    lines = [
        "// SPDX-License-Identifier: MIT",
        f"// {top}: AXI4-Stream video top of the Mexican-hat filter ({core.width}x{core.height},",
        f"// sigmas {', '.join(f'{s:g}' for s in core.constants.sigmas_px)} px). Generated by "
        "octofuzz hw.mexhat; do not edit.",
        f"// Instantiates {inner} (emitted from Amaranth). aresetn: active low, synchronous.",
        "`default_nettype none",
        f"module {top} (",
        '  (* X_INTERFACE_INFO = "xilinx.com:signal:clock:1.0 aclk CLK" *)',
        '  (* X_INTERFACE_PARAMETER = "ASSOCIATED_BUSIF s_axis_video:m_axis_video, '
        'ASSOCIATED_RESET aresetn" *)',
        "  input  wire        aclk,",
        '  (* X_INTERFACE_INFO = "xilinx.com:signal:reset:1.0 aresetn RST" *)',
        '  (* X_INTERFACE_PARAMETER = "POLARITY ACTIVE_LOW" *)',
        "  input  wire        aresetn,",
        "  input  wire [7:0]  s_axis_video_tdata,",
        "  input  wire        s_axis_video_tvalid,",
        "  output wire        s_axis_video_tready,",
        "  input  wire        s_axis_video_tuser,",
        "  input  wire        s_axis_video_tlast,",
        f"  output wire [{ob - 1}:0] m_axis_video_tdata,",
        "  output wire        m_axis_video_tvalid,",
        "  input  wire        m_axis_video_tready,",
        "  output wire        m_axis_video_tuser,",
        "  output wire        m_axis_video_tlast,",
        "  output wire        sync_error",
        ");",
        "  logic rst_q;",
        "  always_ff @(posedge aclk) rst_q <= ~aresetn;",
        f"  wire [{mb + 1}:0] o_payload;",
        f"  {inner} u_core (",
        "    .clk(aclk),",
        "    .rst(rst_q),",
        "    .i__payload({s_axis_video_tlast, s_axis_video_tuser, s_axis_video_tdata}),",
        "    .i__valid(s_axis_video_tvalid),",
        "    .i__ready(s_axis_video_tready),",
        "    .o__payload(o_payload),",
        "    .o__valid(m_axis_video_tvalid),",
        "    .o__ready(m_axis_video_tready),",
        "    .sync_error(sync_error)",
        "  );",
        f"  assign m_axis_video_tdata = {{{pad}o_payload[{mb - 1}:0]}};",
        f"  assign m_axis_video_tuser = o_payload[{mb}];",
        f"  assign m_axis_video_tlast = o_payload[{mb + 1}];",
        "endmodule",
        "`default_nettype wire",
        "",
    ]
    return "\n".join(lines)
