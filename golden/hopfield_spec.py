# SPDX-License-Identifier: MIT
"""Hopfield network spec: neurons, bipolar fundamental memories, iteration cap.

A spec is a small TOML file with one ``[hopfield]`` table::

    [hopfield]
    name = "hopfield-paper"
    description = "..."          # optional
    neurons = 3
    memories = [[1, -1, 1], [-1, 1, -1]]
    max_iterations = 8

Built-in specs live in ``golden/specs/hopfield/`` and are named without the
extension (``hopfield-paper`` is the paper's network, Figure 9).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from octofuzz.golden.errors import SpecError, shown_key
from octofuzz.golden.spec_source import load_source

__all__ = [
    "HopfieldSpec",
    "MAX_ITERATIONS_LIMIT",
    "MAX_NEURONS",
    "load_hopfield_spec",
    "parse_hopfield_spec",
]

#: Largest iteration cap a spec may ask for (the RTL counter is sized from the cap).
MAX_ITERATIONS_LIMIT = 65535
#: Largest network a spec may describe (the RTL is fully parallel: N^2 weight taps).
MAX_NEURONS = 64

_KNOWN_KEYS = {"name", "description", "neurons", "memories", "max_iterations"}


@dataclass(frozen=True)
class HopfieldSpec:
    """A Hopfield network: ``neurons`` bipolar neurons storing ``memories``.

    ``memories`` holds M tuples of N values in {-1, +1}; ``max_iterations`` caps a
    recall (an iteration = one synchronous update of all neurons, or one
    asynchronous sweep over neurons 0..N-1).
    """

    name: str
    neurons: int
    memories: tuple[tuple[int, ...], ...]
    max_iterations: int
    description: str = ""
    source: str = ""
    source_sha256: str = ""


def load_hopfield_spec(path_or_builtin_name: str | Path) -> HopfieldSpec:
    """Load and validate a Hopfield spec from a TOML path or a built-in name
    (:mod:`octofuzz.golden.spec_source`, kind ``hopfield``)."""
    src = load_source(path_or_builtin_name, "hopfield")
    return parse_hopfield_spec(src.toml(), source=src.source, source_sha256=src.sha256)


def _int_field(table: dict, key: str, where: str, lo: int, hi: int) -> int:
    value = table.get(key)
    if value is None:
        raise SpecError(f"{where}: hopfield.{key}: missing")
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"{where}: hopfield.{key}: must be an integer, got {value!r}")
    if not lo <= value <= hi:
        raise SpecError(f"{where}: hopfield.{key}: must be in [{lo}, {hi}], got {value}")
    return value


def parse_hopfield_spec(
    doc: dict, *, source: str = "<dict>", source_sha256: str = ""
) -> HopfieldSpec:
    """Validate a parsed TOML document; every error names the source and the field."""
    where = source
    table = doc.get("hopfield")
    if not isinstance(table, dict):
        raise SpecError(f"{where}: hopfield: missing [hopfield] table")
    extra = set(doc) - {"hopfield"}
    if extra:
        first = shown_key(sorted(extra)[0])
        raise SpecError(f"{where}: {first}: unknown table (only [hopfield] is allowed)")
    unknown = set(table) - _KNOWN_KEYS
    if unknown:
        raise SpecError(f"{where}: hopfield.{shown_key(sorted(unknown)[0])}: unknown key")
    name = table.get("name")
    if not isinstance(name, str) or not name.strip():
        raise SpecError(f"{where}: hopfield.name: must be a non-empty string")
    description = table.get("description", "")
    if not isinstance(description, str):
        raise SpecError(f"{where}: hopfield.description: must be a string")
    neurons = _int_field(table, "neurons", where, 2, MAX_NEURONS)
    max_iterations = _int_field(table, "max_iterations", where, 1, MAX_ITERATIONS_LIMIT)
    memories = table.get("memories")
    if not isinstance(memories, list) or not memories:
        raise SpecError(f"{where}: hopfield.memories: must be a non-empty list of vectors")
    parsed: list[tuple[int, ...]] = []
    for m, memory in enumerate(memories):
        field = f"hopfield.memories[{m}]"
        if not isinstance(memory, list) or len(memory) != neurons:
            raise SpecError(
                f"{where}: {field}: must be a list of {neurons} values (one per neuron)"
            )
        for i, v in enumerate(memory):
            if isinstance(v, bool) or v not in (-1, 1) or not isinstance(v, int):
                raise SpecError(f"{where}: {field}[{i}]: must be 1 or -1 (bipolar), got {v!r}")
        vector = tuple(memory)
        if vector in parsed:
            raise SpecError(f"{where}: {field}: duplicates memories[{parsed.index(vector)}]")
        parsed.append(vector)
    return HopfieldSpec(
        name=name,
        neurons=neurons,
        memories=tuple(parsed),
        max_iterations=max_iterations,
        description=description,
        source=source,
        source_sha256=source_sha256,
    )
