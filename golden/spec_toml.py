# SPDX-License-Identifier: MIT
"""Write a :class:`octofuzz.golden.spec.FisSpec` back as spec TOML (the format of
``docs/spec-format.md``).

Used by ``octofuzz spec convert`` (MATLAB ``.fis`` -> TOML). The text is laid
out by hand (one rule per line, aligned cells) so it stays readable and diffs
well; :func:`spec_to_mapping` gives the same content as plain dicts.
"""

from __future__ import annotations

import json

from octofuzz.golden.spec import FisSpec, Variable

__all__ = ["spec_to_mapping", "dumps_spec"]

_DONT_CARE = "-"


def _rule_rows(spec: FisSpec) -> list[list[str]]:
    rows = []
    for rule in spec.rules:
        cells = [
            _DONT_CARE if idx is None else var.sets[idx].name
            for var, idx in zip(
                (*spec.inputs, *spec.outputs), (*rule.antecedents, *rule.consequents), strict=True
            )
        ]
        rows.append(cells)
    return rows


def _variable_mapping(var: Variable) -> dict:
    return {
        "name": var.name,
        "unit": var.unit,
        "range": [var.lo, var.hi],
        "sets": {s.name: [s.shape, *s.params] for s in var.sets},
    }


def spec_to_mapping(spec: FisSpec) -> dict:
    """The spec as the dict ``tomllib`` would return for its TOML file."""
    return {
        "fis": {
            "name": spec.name,
            "and": spec.and_method,
            "implication": spec.implication,
            "aggregation": spec.aggregation,
            "defuzz": spec.defuzz,
            "resolution": spec.resolution,
        },
        "inputs": [_variable_mapping(v) for v in spec.inputs],
        "outputs": [_variable_mapping(v) for v in spec.outputs],
        "rules": {
            "columns": [*spec.input_names, *spec.output_names],
            "rows": _rule_rows(spec),
        },
    }


def _num(value: float) -> str:
    """Shortest TOML number that reads back as the same float (integers without ``.0``)."""
    if float(value).is_integer() and abs(value) < 2**53:
        return str(int(value))
    return repr(float(value))


def _str(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)  # JSON strings are valid TOML basic strings


def dumps_spec(spec: FisSpec, *, comment: str = "") -> str:
    """Spec TOML text; ``comment`` lines (e.g. provenance) go on top as ``#`` comments."""
    out = ["# SPDX-License-Identifier: MIT"]
    out += [f"# {line}".rstrip() for line in comment.splitlines()]
    out += [
        "",
        "[fis]",
        f"name = {_str(spec.name)}",
        f"and = {_str(spec.and_method)}",
        f"implication = {_str(spec.implication)}",
        f"aggregation = {_str(spec.aggregation)}",
        f"defuzz = {_str(spec.defuzz)}",
        f"resolution = {spec.resolution}",
    ]
    for kind, variables in (("inputs", spec.inputs), ("outputs", spec.outputs)):
        for var in variables:
            out += [
                "",
                f"[[{kind}]]",
                f"name = {_str(var.name)}",
                f"unit = {_str(var.unit)}",
                f"range = [{_num(var.lo)}, {_num(var.hi)}]",
                "",
                f"[{kind}.sets]",
            ]
            width = max(len(s.name) for s in var.sets)
            for s in var.sets:
                params = ", ".join([_str(s.shape), *(_num(p) for p in s.params)])
                out.append(f"{s.name.ljust(width)} = [{params}]")
    columns = [*spec.input_names, *spec.output_names]
    rows = _rule_rows(spec)
    widths = [max(len(_str(c)) + 1 for c in col) for col in zip(*rows, strict=True)]
    out += ["", "[rules]", "columns = [" + ", ".join(_str(c) for c in columns) + "]", "rows = ["]
    for row in rows:
        cells = [(_str(c) + ",").ljust(w + 1) for c, w in zip(row, widths, strict=True)]
        out.append("  [" + "".join(cells).rstrip().rstrip(",") + "],")
    out.append("]")
    return "\n".join(out) + "\n"
