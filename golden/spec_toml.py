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
_NOT = "!"
_WEIGHT, _CONNECTIVE = "weight", "connective"


def _meta_columns(spec: FisSpec) -> list[str]:
    """The weight / connective columns the rules need (none for plain AND rules of weight 1)."""
    meta = []
    if any(r.weight != 1.0 for r in spec.rules):
        meta.append(_WEIGHT)
    if any(r.connective != "and" for r in spec.rules):
        meta.append(_CONNECTIVE)
    return meta


def _has_duplicates(spec: FisSpec) -> bool:
    keys = [(r.antecedents, r.negated, r.connective) for r in spec.rules]
    return len(set(keys)) != len(keys)


def _rule_rows(spec: FisSpec) -> list[list]:
    meta = _meta_columns(spec)
    rows = []
    for rule in spec.rules:
        cells: list = [
            _DONT_CARE if idx is None else (_NOT if neg else "") + var.sets[idx].name
            for var, idx, neg in zip(
                (*spec.inputs, *spec.outputs),
                (*rule.antecedents, *rule.consequents),
                (*rule.negated, *(False,) * len(spec.outputs)),
                strict=True,
            )
        ]
        if _WEIGHT in meta:
            cells.append(rule.weight)
        if _CONNECTIVE in meta:
            cells.append(rule.connective)
        rows.append(cells)
    return rows


def _variable_mapping(var: Variable) -> dict:
    table: dict = {"name": var.name}
    if var.label:
        table["label"] = var.label
    table |= {
        "unit": var.unit,
        "range": [var.lo, var.hi],
        "sets": {s.name: [s.shape, *s.params] for s in var.sets},
    }
    labels = {s.name: s.label for s in var.sets if s.label}
    if labels:
        table["labels"] = labels
    return table


def _fis_table(spec: FisSpec) -> dict:
    fis: dict = {"name": spec.name}
    if spec.is_sugeno:
        fis["type"] = "sugeno"
    fis["and"] = spec.and_method
    if spec.or_method != "max":
        fis["or"] = spec.or_method
    if not spec.is_sugeno:
        fis["implication"] = spec.implication
        fis["aggregation"] = spec.aggregation
    fis["defuzz"] = spec.defuzz
    if not spec.is_sugeno:
        fis["resolution"] = spec.resolution
    return fis


def spec_to_mapping(spec: FisSpec) -> dict:
    """The spec as the dict ``tomllib`` would return for its TOML file."""
    return {
        "fis": _fis_table(spec),
        "inputs": [_variable_mapping(v) for v in spec.inputs],
        "outputs": [_variable_mapping(v) for v in spec.outputs],
        "rules": {
            "columns": [*spec.input_names, *spec.output_names, *_meta_columns(spec)],
            "rows": _rule_rows(spec),
        }
        | ({"allow_duplicates": True} if _has_duplicates(spec) else {}),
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
    out += ["", "[fis]"]
    for key, value in _fis_table(spec).items():
        out.append(f"{key} = {value}" if key == "resolution" else f"{key} = {_str(value)}")
    for kind, variables in (("inputs", spec.inputs), ("outputs", spec.outputs)):
        for var in variables:
            out += ["", f"[[{kind}]]", f"name = {_str(var.name)}"]
            if var.label:
                out.append(f"label = {_str(var.label)}")
            out += [
                f"unit = {_str(var.unit)}",
                f"range = [{_num(var.lo)}, {_num(var.hi)}]",
                "",
                f"[{kind}.sets]",
            ]
            width = max((len(s.name) for s in var.sets), default=0)
            for s in var.sets:
                params = ", ".join([_str(s.shape), *(_num(p) for p in s.params)])
                out.append(f"{s.name.ljust(width)} = [{params}]")
            if any(s.label for s in var.sets):
                out += ["", f"[{kind}.labels]"]
                out += [f"{s.name.ljust(width)} = {_str(s.label)}" for s in var.sets if s.label]
    columns = [*spec.input_names, *spec.output_names, *_meta_columns(spec)]
    rows = [[_num(c) if isinstance(c, float) else _str(c) for c in row] for row in _rule_rows(spec)]
    widths = [max(len(c) + 1 for c in col) for col in zip(*rows, strict=True)]
    out += ["", "[rules]"]
    if _has_duplicates(spec):
        out.append("allow_duplicates = true  # rules with the same antecedents (as MATLAB allows)")
    out += ["columns = [" + ", ".join(_str(c) for c in columns) + "]", "rows = ["]
    for row in rows:
        cells = [(c + ",").ljust(w + 1) for c, w in zip(row, widths, strict=True)]
        out.append("  [" + "".join(cells).rstrip().rstrip(",") + "],")
    out.append("]")
    return "\n".join(out) + "\n"
