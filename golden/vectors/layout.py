# SPDX-License-Identifier: MIT
"""Bit layout of one vector word: named fields packed LSB first.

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

from collections.abc import Sequence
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
