# SPDX-License-Identifier: MIT
"""Stream payloads of the cores as Amaranth ``StructLayout``\\ s, from the one definition.

Each core's payload layout is defined once, in :mod:`octofuzz.golden.vectors.layout` (the vector
files' word layout: fields LSB first, signed fields in two's complement); this module only
turns a :class:`~octofuzz.golden.vectors.layout.WordLayout` into the equivalent ``StructLayout``
(same names, widths, signedness and order), so the core's ``i`` / ``o`` stream ports, the
vector files and the cosimulation records cannot disagree.
"""

from __future__ import annotations

from amaranth.hdl import signed, unsigned
from amaranth.lib import data, stream
from amaranth.lib.wiring import In, Out, Signature

from octofuzz.golden.vectors.layout import WordLayout, fuzzy_layouts, hopfield_layouts

__all__ = [
    "struct_layout",
    "stream_core_signature",
    "fuzzy_payload_layouts",
    "hopfield_payload_layouts",
]


def struct_layout(word: WordLayout) -> data.StructLayout:
    """The ``StructLayout`` of ``word`` (fields LSB first, ``signed`` fields signed)."""
    return data.StructLayout(
        {f.name: (signed(f.width) if f.signed else unsigned(f.width)) for f in word.fields}
    )


def stream_core_signature(in_layout: data.StructLayout, out_layout: data.StructLayout) -> Signature:
    """A core's ports: ``i`` (stream in, ``in_layout`` payload), ``o`` (stream out)."""
    return Signature({"i": In(stream.Signature(in_layout)), "o": Out(stream.Signature(out_layout))})


def fuzzy_payload_layouts(constants) -> tuple[data.StructLayout, data.StructLayout]:
    """(input, output) payloads of a fuzzy core
    (:func:`octofuzz.golden.vectors.layout.fuzzy_layouts`)."""
    word_in, word_out = fuzzy_layouts(constants)
    return struct_layout(word_in), struct_layout(word_out)


def hopfield_payload_layouts(spec) -> tuple[data.StructLayout, data.StructLayout]:
    """(input, output) payloads of a Hopfield core
    (:func:`octofuzz.golden.vectors.layout.hopfield_layouts`)."""
    word_in, word_out = hopfield_layouts(spec)
    return struct_layout(word_in), struct_layout(word_out)
