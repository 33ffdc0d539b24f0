# SPDX-License-Identifier: MIT
"""Step 2 of docs/fixed-point.md, the membership unit of one input: the ROM or the pwl unit.

:func:`membership_read` is what the front ends call: it returns the read data of either

* ``membership_unit = "rom"``: an ``amaranth.lib.memory.Memory`` of ``2**W`` words with a
  non-transparent, enabled read port (a BRAM), or
* ``membership_unit = "pwl"``: a :class:`PwlMembershipUnit` — breakpoint comparators, a
  register, then one multiply-add per field (docs/fixed-point.md, "The pwl membership unit").

Both have the same contract (:data:`octofuzz.hw.plans.MEMBERSHIP_READ_LATENCY`): ``data`` is
the packed word of the address presented in the last clock ``en`` was high, one clock later,
held while ``en`` is low; so ``ROM_STAGE`` / ``FE_LEAD`` of the plans hold for both.

A front end packs its word as fields (dense: every set's membership; sparse: the first set
of the active window and the window's memberships). Each field is, as a function of the
input word, piecewise ``(d * K + H) >> shift`` (``d = x - min_raw``): the unit derives the
pieces from the golden pwl tables (``FixedConstants.membership_pwl``) and checks, word by
word, that they give the front end's packed word before it builds anything.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from amaranth.hdl import Module, Mux, Signal, signed, unsigned
from amaranth.lib import memory, wiring
from amaranth.lib.wiring import In, Out

from octofuzz.golden.fixed.pwl import evaluate_pwl
from octofuzz.hw.plans import MEMBERSHIP_READ_LATENCY

__all__ = [
    "Field",
    "FieldPieces",
    "field_pieces",
    "PwlMembershipUnit",
    "dense_fields",
    "sparse_fields",
    "membership_read",
]


@dataclass(frozen=True)
class Field:
    """Bits ``[offset, offset + width)`` of the packed word; ``source[a]`` = the set whose
    membership the field holds at address ``a`` (-1: a constant per word, e.g. a set index)."""

    offset: int
    width: int
    source: np.ndarray


@dataclass(frozen=True)
class FieldPieces:
    """``value(d) = (d * slopes[j] + offsets[j]) >> shift`` for ``starts[j] <= d``."""

    starts: tuple[int, ...]
    slopes: tuple[int, ...]
    offsets: tuple[int, ...]
    shift: int

    def evaluate(self, d: np.ndarray) -> np.ndarray:
        j = np.searchsorted(np.asarray(self.starts), d, side="right") - 1
        k = np.asarray(self.slopes, dtype=np.int64)[j]
        h = np.asarray(self.offsets, dtype=np.int64)[j]
        return (d * k + h) >> self.shift


def field_pieces(c, i: int, words: list[int], field: Field) -> FieldPieces:
    """The pieces of ``field`` of input ``i`` (checked against ``words`` at every address)."""
    fmt = c.input_formats[i]
    raw = fmt.from_address(np.arange(1 << fmt.width, dtype=np.int64))
    order = np.argsort(raw)
    d_all = raw[order] - fmt.min_raw  # 0 .. 2**W - 1
    mask = (1 << field.width) - 1
    value = np.array([(w >> field.offset) & mask for w in words], dtype=np.int64)[order]
    src = np.asarray(field.source, dtype=np.int64)[order]
    tables = c.membership_pwl[i]
    used = sorted({int(s) for s in src.tolist() if s >= 0})
    shift = max((tables[s].shift for s in used), default=0)
    cuts = {0, *(np.flatnonzero(np.diff(src)) + 1).tolist()}
    const = src < 0
    change = np.flatnonzero(np.diff(value) != 0) + 1
    cuts.update(int(k) for k in change if const[k] or const[k - 1])
    for s in used:
        cuts.update(t - fmt.min_raw for t in tables[s].starts)
    starts, slopes, offsets = [], [], []
    for u in sorted(cuts):
        s = int(src[u])
        if s < 0:
            k, h = 0, int(value[u]) << shift
        else:
            t = tables[s]
            j = int(np.searchsorted(np.asarray(t.starts), u + fmt.min_raw, side="right")) - 1
            e = shift - t.shift
            k, h = t.slopes[j] << e, t.offsets[j] << e
        if slopes and slopes[-1] == k and offsets[-1] == h:
            continue
        starts.append(int(u))
        slopes.append(int(k))
        offsets.append(int(h))
    pieces = FieldPieces(tuple(starts), tuple(slopes), tuple(offsets), shift)
    got = pieces.evaluate(d_all)
    if not np.array_equal(got, value):
        bad = int(np.flatnonzero(got != value)[0])
        raise AssertionError(
            f"pwl unit of input {c.input_names[i]!r}: field at bit {field.offset} gives "
            f"{int(got[bad])} for word {int(d_all[bad]) + fmt.min_raw}, "
            f"the packed word {int(value[bad])}"
        )
    for s in used:  # the golden tables themselves, at every word the field uses them
        sel = src == s
        golden = evaluate_pwl(tables[s], d_all[sel] + fmt.min_raw)
        if not np.array_equal(golden, value[sel]):  # pragma: no cover - build_constants checks
            raise AssertionError(f"pwl unit of input {c.input_names[i]!r}: set {s} differs")
    return pieces


class PwlMembershipUnit(wiring.Component):
    """The pwl unit of one input; ports as a ROM read port: ``addr`` (the raw input word's
    bit pattern), ``en``, ``data`` (the packed word, :data:`LATENCY` clock after ``en``).

    Clock 0: ``d = x - min_raw`` (the address with its sign bit flipped), per field the
    breakpoint comparators ``d >= start_j`` (shared between fields) and a balanced mux tree
    pick ``(K_j, H_j)``; ``d``, ``K``, ``H`` are registered (enabled by ``en``). After the
    register: ``(d * K + H) >> shift`` per field (one DSP48E1 multiply-add). A field whose
    pieces are all constant (``K = 0``, e.g. the sparse window's first set) is a comparator
    tree on the registered ``d`` instead.
    """

    LATENCY = 1

    def __init__(self, c, i: int, words: list[int], width: int, fields: list[Field]):
        if self.LATENCY != MEMBERSHIP_READ_LATENCY["pwl"]:
            raise AssertionError("pwl unit latency differs from the plan")
        self._fmt = c.input_formats[i]
        self._width = width
        self._fields = fields
        self._pieces = [field_pieces(c, i, words, f) for f in fields]
        super().__init__({"addr": In(self._fmt.width), "en": In(1), "data": Out(width)})

    @property
    def pieces(self) -> list[FieldPieces]:
        return list(self._pieces)

    def elaborate(self, platform):
        m = Module()
        w = self._fmt.width
        # d = x - min_raw: the address with its sign bit flipped (an expression, no named
        # wire: Yosys would alias its low bits to the port and leave the name unread)
        d = self.addr ^ (1 << (w - 1)) if self._fmt.signed else self.addr
        ge: dict[tuple[str, int], Signal] = {}

        def at_least(v, u: int) -> Signal:
            key = ("d_q" if v is d_q else "d", u)
            if key not in ge:
                sig = Signal(name=f"{key[0]}_ge_{u}")
                m.d.comb += sig.eq(v >= u)
                ge[key] = sig
            return ge[key]

        def tree(v, pieces: FieldPieces, values, lo: int, hi: int):
            if hi - lo == 1:
                return values[lo]
            mid = (lo + hi) // 2
            return Mux(
                at_least(v, pieces.starts[mid]),
                tree(v, pieces, values, mid, hi),
                tree(v, pieces, values, lo, mid),
            )

        d_q = Signal(w, name="d_q", reset_less=True)
        with m.If(self.en):
            m.d.sync += d_q.eq(d)
        for n, (field, pieces) in enumerate(zip(self._fields, self._pieces, strict=True)):
            top = field.offset + field.width
            if not any(pieces.slopes):  # constants: comparators on the registered d
                vals = [h >> pieces.shift for h in pieces.offsets]
                m.d.comb += self.data[field.offset : top].eq(tree(d_q, pieces, vals, 0, len(vals)))
                continue
            k_bits = max(abs(k).bit_length() for k in pieces.slopes) + 1
            h_bits = max(abs(h).bit_length() for h in pieces.offsets) + 1
            k_q = Signal(signed(k_bits), name=f"f{n}_k", reset_less=True)
            h_q = Signal(signed(h_bits), name=f"f{n}_h", reset_less=True)
            with m.If(self.en):
                m.d.sync += [
                    k_q.eq(tree(d, pieces, list(pieces.slopes), 0, len(pieces.slopes))),
                    h_q.eq(tree(d, pieces, list(pieces.offsets), 0, len(pieces.offsets))),
                ]
            # an expression, not a named wire: only the field's bits of the sum are read
            acc = d_q * k_q + h_q
            m.d.comb += self.data[field.offset : top].eq(
                acc[pieces.shift : pieces.shift + field.width]
            )
        return m


def dense_fields(rom, mu_width: int) -> list[Field]:
    """Every set's membership, set ``s`` at bits ``[s * mu_width, (s + 1) * mu_width)``."""
    n = rom.shape[0]
    return [Field(s * mu_width, mu_width, np.full(n, s)) for s in range(rom.shape[1])]


def sparse_fields(sw, i: int, mu_width: int) -> list[Field]:
    """The sparse window's packing (:class:`octofuzz.hw.plans.SparseWindows`): the first set
    in the low ``base_bits``, then the window's memberships."""
    firsts = np.asarray(sw.firsts[i], dtype=np.int64)
    bb = sw.base_bits[i]
    fields = [Field(0, bb, np.full(firsts.size, -1))] if bb else []
    for d in range(sw.widths[i]):
        fields.append(Field(bb + d * mu_width, mu_width, firsts + d))
    return fields


def membership_read(
    m: Module, name: str, c, i: int, words: list[int], width: int, fields, addr, en
):
    """Step 2 of input ``i``: the ROM (``words`` as its init) or the pwl unit (``fields``
    describe the packing of ``words``); returns the read data (valid one clock after ``en``)."""
    if c.membership_unit == "pwl":
        unit = PwlMembershipUnit(c, i, words, width, fields)
        m.submodules[f"mu_pwl_{name}"] = unit
        m.d.comb += [unit.addr.eq(addr), unit.en.eq(en)]
        return unit.data
    mem = memory.Memory(shape=unsigned(width), depth=len(words), init=words)
    m.submodules[f"mu_rom_{name}"] = mem
    port = mem.read_port(domain="sync", transparent_for=())
    m.d.comb += [port.addr.eq(addr), port.en.eq(en)]
    return port.data
