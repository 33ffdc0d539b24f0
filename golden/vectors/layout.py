# SPDX-License-Identifier: MIT
"""Bit layout of one vector word: named fields packed LSB first.

This is the one definition of each core's payload layout: :mod:`octofuzz.hw.payload` turns it
into the Amaranth ``StructLayout`` of the core's stream ports, and the cosimulation
harnesses pack their byte records with :meth:`WordLayout.pack_records`.

A vector file holds two word streams per vector: the *input* word (what is sent to the
core) and the *expected* word (the core's output payload, flags included). Each is a
:class:`WordLayout`: fields in order, the first at bit 0. Signed fields are stored in
two's complement of their width. The field names are the core's port / payload names,
so :mod:`octofuzz.hw.selftest` can connect a memory word to a core field by field:

- fuzzy controller: input ``<input>`` (raw word in the input Q format);
  expected ``<output>`` (raw, output Q format), ``<input>_saturated``, ``no_rule_fired``;
- Hopfield network: input ``vector`` (2 bits a neuron, neuron i at bits [2i+1:2i]:
  00 = 0, 01 = +1, 11 = -1) and ``mode`` (0 sync, 1 async); expected ``state`` (same
  code), ``iterations``, ``converged``, ``repaint``, ``white``, ``input_invalid``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.golden.qformat import QFormat

__all__ = ["Field", "WordLayout", "fuzzy_layouts", "hopfield_layouts", "iterations_width"]


@dataclass(frozen=True)
class Field:
    """One field: ``name``, ``width`` bits, two's complement if ``signed``; ``q`` is its
    Q format string (``"sQ5.6"``) for fixed-point words, ``""`` for codes and flags."""

    name: str
    width: int
    signed: bool = False
    q: str = ""

    @property
    def frac_bits(self) -> int | None:
        return QFormat.parse(self.q).frac_bits if self.q else None

    def to_dict(self) -> dict:
        return {"name": self.name, "width": self.width, "signed": self.signed, "q": self.q}

    @classmethod
    def from_dict(cls, d: dict) -> Field:
        return cls(str(d["name"]), int(d["width"]), bool(d["signed"]), str(d.get("q", "")))


@dataclass(frozen=True)
class WordLayout:
    """Fields packed LSB first into one word of :attr:`width` bits."""

    fields: tuple[Field, ...]

    @property
    def width(self) -> int:
        return sum(f.width for f in self.fields)

    @property
    def hex_digits(self) -> int:
        return (self.width + 3) // 4

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    def offsets(self) -> list[int]:
        out, shift = [], 0
        for f in self.fields:
            out.append(shift)
            shift += f.width
        return out

    def pack(self, values_raw: np.ndarray) -> list[int]:
        """Rows of field values (n, n_fields), signed fields as negative ints -> words."""
        v = np.asarray(values_raw, dtype=np.int64)
        words = [0] * v.shape[0]
        for col, (f, shift) in enumerate(zip(self.fields, self.offsets(), strict=True)):
            mask = (1 << f.width) - 1
            for r, x in enumerate(v[:, col].tolist()):
                words[r] |= (x & mask) << shift
        return words

    def unpack(self, words: Sequence[int]) -> np.ndarray:
        """Words -> field values int64 (n, n_fields), signed fields sign-extended."""
        out = np.zeros((len(words), len(self.fields)), dtype=np.int64)
        for col, (f, shift) in enumerate(zip(self.fields, self.offsets(), strict=True)):
            mask = (1 << f.width) - 1
            half = 1 << (f.width - 1)
            for r, w in enumerate(words):
                x = (int(w) >> shift) & mask
                out[r, col] = x - (1 << f.width) if f.signed and x >= half else x
        return out

    def pack_word(self, values: Mapping[str, int]) -> int:
        """One word (a Python int, any width) from field values by name."""
        word = 0
        for f, shift in zip(self.fields, self.offsets(), strict=True):
            word |= (int(values[f.name]) & ((1 << f.width) - 1)) << shift
        return word

    def unpack_word(self, word: int) -> dict[str, int]:
        """Field values by name from one word (signed fields sign-extended)."""
        out = {}
        for f, shift in zip(self.fields, self.offsets(), strict=True):
            raw = (int(word) >> shift) & ((1 << f.width) - 1)
            out[f.name] = raw - (1 << f.width) if f.signed and raw >> (f.width - 1) else raw
        return out

    @property
    def nbytes(self) -> int:
        """Bytes of one little-endian record (at least 1)."""
        return max(1, (self.width + 7) // 8)

    def pack_records(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        """``(n, nbytes)`` uint8 little-endian records from integer columns (each ``(n,)``,
        any sign; a field keeps its low ``width`` bits). Vectorised: millions of rows."""
        n = len(next(iter(columns.values())))
        lanes = np.zeros((n, (self.width + 63) // 64 + 1), dtype=np.uint64)
        for f, off in zip(self.fields, self.offsets(), strict=True):
            if f.width > 64:
                raise ValueError(f"field {f.name}: {f.width} bits > 64")
            mask = np.uint64((1 << f.width) - 1)
            v = np.asarray(columns[f.name]).astype(np.int64).view(np.uint64) & mask
            lane, sh = divmod(off, 64)
            lanes[:, lane] |= v << np.uint64(sh)
            if sh and sh + f.width > 64:
                lanes[:, lane + 1] |= v >> np.uint64(64 - sh)
        return np.ascontiguousarray(lanes.view(np.uint8)[:, : self.nbytes])

    def unpack_records(self, records: np.ndarray) -> dict[str, np.ndarray]:
        """Integer columns (int64, signed fields sign-extended) from ``(n, nbytes)`` records."""
        records = np.atleast_2d(np.asarray(records, dtype=np.uint8))
        n = records.shape[0]
        nlanes = (self.width + 63) // 64 + 1
        padded = np.zeros((n, nlanes * 8), dtype=np.uint8)
        padded[:, : records.shape[1]] = records
        lanes = padded.view(np.uint64)
        out = {}
        for f, off in zip(self.fields, self.offsets(), strict=True):
            lane, sh = divmod(off, 64)
            v = lanes[:, lane] >> np.uint64(sh)
            if sh and sh + f.width > 64:
                v |= lanes[:, lane + 1] << np.uint64(64 - sh)
            if f.width < 64:
                v &= np.uint64((1 << f.width) - 1)
            s = v.astype(np.int64)
            if f.signed and f.width < 64:
                s = np.where(s >> (f.width - 1), s - (1 << f.width), s)
            out[f.name] = s
        return out

    def describe(self) -> str:
        """``name[hi:lo] ...`` LSB first, for file headers."""
        return " ".join(
            f"{f.name}[{s + f.width - 1}:{s}]"
            for f, s in zip(self.fields, self.offsets(), strict=True)
        )

    def to_list(self) -> list[dict]:
        return [f.to_dict() for f in self.fields]

    @classmethod
    def from_list(cls, items: list[dict]) -> WordLayout:
        return cls(tuple(Field.from_dict(d) for d in items))


def _q_field(name: str, fmt: QFormat) -> Field:
    return Field(name, fmt.width, fmt.signed, str(fmt))


def fuzzy_layouts(constants) -> tuple[WordLayout, WordLayout]:
    """(input, expected) layouts of a fuzzy core from
    :class:`octofuzz.golden.fixed.FixedConstants`."""
    c = constants
    inputs = tuple(_q_field(n, f) for n, f in zip(c.input_names, c.input_formats, strict=True))
    outs = [_q_field(n, f) for n, f in zip(c.output_names, c.output_formats, strict=True)]
    outs += [Field(saturated_name(n), 1) for n in c.input_names]
    outs.append(Field(NO_RULE_FIRED, 1))
    return WordLayout(inputs), WordLayout(tuple(outs))


def iterations_width(max_iterations: int) -> int:
    """Bits of the Hopfield iteration counter: enough for ``max_iterations``."""
    return int(max_iterations).bit_length()


def hopfield_layouts(spec) -> tuple[WordLayout, WordLayout]:
    """(input, expected) layouts of a Hopfield core for a :class:`HopfieldSpec`."""
    n = spec.neurons
    inputs = WordLayout((Field("vector", 2 * n), Field("mode", 1)))
    expected = WordLayout(
        (
            Field("state", 2 * n),
            Field("iterations", iterations_width(spec.max_iterations)),
            Field("converged", 1),
            Field("repaint", n),
            Field("white", n),
            Field("input_invalid", 1),
        )
    )
    return inputs, expected
