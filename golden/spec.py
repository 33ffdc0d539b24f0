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
    "SUGENO_SHAPES",
    "SYSTEM_TYPES",
    "AND_METHODS",
    "OR_METHODS",
    "CONNECTIVES",
    "IMPLICATION_METHODS",
    "AGGREGATION_METHODS",
    "DEFUZZ_METHODS",
    "SUGENO_DEFUZZ_METHODS",
    "FuzzySet",
    "Variable",
    "Rule",
    "FisSpec",
]

#: Membership shapes (Mamdani sets, every input set) and the number of parameters each takes;
#: every MATLAB membership function has one (``golden/fis_matlab.py`` maps the names).
SHAPES: dict[str, int] = {
    "triangle": 3,
    "trapezoid": 4,
    "gaussian": 2,
    "gbell": 3,
    "singleton": 1,
    "gauss2": 4,
    "sigmoid": 2,
    "dsigmoid": 4,
    "psigmoid": 4,
    "pi": 4,
    "s": 2,
    "z": 2,
    "lins": 2,
    "linz": 2,
}
#: Output "sets" of a Sugeno system: a constant (1 parameter) or a linear function of the
#: inputs (one coefficient per input, then the constant term: ``n_inputs + 1``, ``None`` here).
SUGENO_SHAPES: dict[str, int | None] = {"constant": 1, "linear": None}
SYSTEM_TYPES = ("mamdani", "sugeno")
AND_METHODS = ("min", "prod")
OR_METHODS = ("max", "probor")
IMPLICATION_METHODS = ("min", "prod")
AGGREGATION_METHODS = ("max", "sum")
DEFUZZ_METHODS = ("centroid", "bisector", "mom", "som", "lom")
SUGENO_DEFUZZ_METHODS = ("wtaver", "wtsum")
#: How a rule combines its antecedents.
CONNECTIVES = ("and", "or")


@dataclass(frozen=True)
class FuzzySet:
    """One linguistic value: ``shape`` in :data:`SHAPES` (or :data:`SUGENO_SHAPES` on a
    Sugeno output) with its parameters (variable's unit). ``label``: the name as written in
    the source when it was not an identifier (a ``.fis`` name with spaces or accents)."""

    name: str
    shape: str
    params: tuple[float, ...]
    label: str = ""


@dataclass(frozen=True)
class Variable:
    """An input or output: name, unit, universe ``[lo, hi]`` and its ordered fuzzy sets
    (``label`` as for :class:`FuzzySet`)."""

    name: str
    unit: str
    lo: float
    hi: float
    sets: tuple[FuzzySet, ...]
    label: str = ""

    @property
    def set_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.sets)

    def set_index(self, name: str) -> int:
        return self.set_names.index(name)


@dataclass(frozen=True)
class Rule:
    """One rule: a set index per input and per output; ``None`` = don't care / no consequent.

    ``negated[i]``: the antecedent on input ``i`` is NOT (membership ``1 - mu``); ``()`` (the
    default) means none. ``connective``: ``and`` / ``or`` over the antecedents (the spec's
    ``and`` / ``or`` method). ``weight`` in [0, 1] multiplies the firing strength.
    """

    antecedents: tuple[int | None, ...]
    consequents: tuple[int | None, ...]
    negated: tuple[bool, ...] = ()
    weight: float = 1.0
    connective: str = "and"

    def __post_init__(self) -> None:
        if not self.negated:
            object.__setattr__(self, "negated", (False,) * len(self.antecedents))

    @property
    def is_plain(self) -> bool:
        """No NOT, weight 1, and AND (or OR over at most one antecedent: the same rule)."""
        used = sum(a is not None for a in self.antecedents)
        return (
            not any(self.negated) and self.weight == 1.0 and (self.connective == "and" or used <= 1)
        )


@dataclass(frozen=True)
class FisSpec:
    """A Mamdani or Sugeno FIS. ``resolution`` = samples per output universe in the float
    reference (Mamdani). ``system_type``: ``mamdani`` | ``sugeno``; a Sugeno system's
    ``defuzz`` is ``wtaver`` | ``wtsum`` and its ``implication`` / ``aggregation`` are not
    used (kept at ``prod`` / ``sum``, what MATLAB writes).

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
    or_method: str = "max"
    system_type: str = "mamdani"

    @property
    def is_sugeno(self) -> bool:
        return self.system_type == "sugeno"

    @property
    def plain_rules(self) -> bool:
        """Every rule plain (:attr:`Rule.is_plain`): what the fixed-point path builds."""
        return all(r.is_plain for r in self.rules)

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.outputs)
