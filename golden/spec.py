# SPDX-License-Identifier: MIT
"""Data model of a fuzzy inference system (FIS) spec.

This is the contract every stage reads (float reference, fixed-point model,
RTL generator, reports). Loading and validation of TOML and MATLAB ``.fis``
files live in :mod:`octofuzz.golden.spec_loader`; this module only defines the
immutable objects they produce.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "SHAPES",
    "AND_METHODS",
    "IMPLICATION_METHODS",
    "AGGREGATION_METHODS",
    "DEFUZZ_METHODS",
    "FuzzySet",
    "Variable",
    "Rule",
    "FisSpec",
]

#: Membership shapes and the number of parameters each takes.
SHAPES: dict[str, int] = {"triangle": 3, "trapezoid": 4, "gaussian": 2, "gbell": 3, "singleton": 1}
AND_METHODS = ("min", "prod")
IMPLICATION_METHODS = ("min", "prod")
AGGREGATION_METHODS = ("max", "sum")
DEFUZZ_METHODS = ("centroid", "bisector", "mom", "som", "lom")


@dataclass(frozen=True)
class FuzzySet:
    """One linguistic value: ``shape`` in :data:`SHAPES` with its parameters (variable's unit)."""

    name: str
    shape: str
    params: tuple[float, ...]


@dataclass(frozen=True)
class Variable:
    """An input or output: name, unit, universe ``[lo, hi]`` and its ordered fuzzy sets."""

    name: str
    unit: str
    lo: float
    hi: float
    sets: tuple[FuzzySet, ...]

    @property
    def set_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sets)

    def set_index(self, name: str) -> int:
        return self.set_names.index(name)


@dataclass(frozen=True)
class Rule:
    """One rule: a set index per input and per output; ``None`` = don't care / no consequent."""

    antecedents: tuple[int | None, ...]
    consequents: tuple[int | None, ...]


@dataclass(frozen=True)
class FisSpec:
    """A Mamdani FIS. ``resolution`` = samples per output universe in the float reference.

    ``source`` names where it came from (path or ``builtin:NAME``) and
    ``source_sha256`` is the SHA-256 of that file's bytes, for manifests.
    """

    name: str
    and_method: str
    implication: str
    aggregation: str
    defuzz: str
    resolution: int
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    rules: tuple[Rule, ...]
    source: str = ""
    source_sha256: str = field(default="", compare=False)

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.outputs)
