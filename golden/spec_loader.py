# SPDX-License-Identifier: MIT
"""Load and validate a fuzzy spec: TOML (``docs/spec-format.md``) or MATLAB ``.fis``.

``load_spec(path_or_name)`` accepts a file path or the name of a built-in spec
(``paper`` = ``golden/specs/fuzzy/paper.toml``, see :mod:`octofuzz.golden.spec_source`). Every
problem is reported as a :class:`octofuzz.golden.errors.SpecError` with one line
``FILE: FIELD: reason``, where FIELD is a TOML path such as ``inputs[0].sets.NS`` or
``rules.rows[12][3]`` (indices count from 0, like TOML arrays).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

from octofuzz.golden.errors import SpecError, shown_key
from octofuzz.golden.names import check_variable_names
from octofuzz.golden.spec import (
    AGGREGATION_METHODS,
    AND_METHODS,
    CONNECTIVES,
    DEFUZZ_METHODS,
    IMPLICATION_METHODS,
    OR_METHODS,
    SHAPES,
    SUGENO_DEFUZZ_METHODS,
    SUGENO_SHAPES,
    SYSTEM_TYPES,
    FisSpec,
    FuzzySet,
    Rule,
    Variable,
)
from octofuzz.golden.spec_source import load_source

__all__ = [
    "DEFAULT_RESOLUTION",
    "DONT_CARE",
    "NOT_PREFIX",
    "WEIGHT_COLUMN",
    "CONNECTIVE_COLUMN",
    "MAX_MAGNITUDE",
    "load_spec",
    "spec_from_mapping",
    "validate_spec",
]

#: Samples per output universe when ``[fis].resolution`` is absent.
DEFAULT_RESOLUTION = 2101
#: Rule cell meaning "don't care" (input) or "no consequent" (output).
DONT_CARE = "-"
#: Rule cell prefix for NOT on an antecedent (``"!NS"``: membership ``1 - mu_NS``).
NOT_PREFIX = "!"
#: Optional ``[rules].columns`` after the outputs (when no variable has that name): the
#: rule's weight (a number in [0, 1], default 1) and its connective (``and`` | ``or``).
WEIGHT_COLUMN = "weight"
CONNECTIVE_COLUMN = "connective"
_MAX_RESOLUTION = 1_000_000
#: Largest magnitude of any number in a spec (ranges and set parameters, the variable's
#: unit): squares and products of two stay far inside float64 (no overflow to inf).
MAX_MAGNITUDE = 1e12
#: Smallest range width, relative to the range's largest end: the output grid of at most
#: ``_MAX_RESOLUTION`` samples keeps distinct float64 points (1e6 * 2.2e-16 < 1e-9).
MIN_RELATIVE_SPAN = 1e-9
#: Smallest gaussian sigma / gbell width ``a``, relative to the range width (below it
#: ``sigma**2`` can underflow to 0 and the membership at the mean be 0/0 = NaN).
MIN_RELATIVE_WIDTH = 1e-9
#: Largest gbell slope ``b`` (beyond it the bell is a step at float64 precision).
MAX_GBELL_SLOPE = 1000.0
_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def load_spec(path_or_name: str | Path) -> FisSpec:
    """Load, validate and return the spec at a path (``.toml`` or ``.fis``) or a built-in name
    (:mod:`octofuzz.golden.spec_source`, kind ``fuzzy``)."""
    src = load_source(path_or_name, "fuzzy")
    if src.path.suffix.lower() == ".fis":
        from octofuzz.golden.fis_matlab import parse_fis  # local import: only .fis users need it

        return parse_fis(src.data, label=src.label, source=src.source, source_sha256=src.sha256)
    return spec_from_mapping(
        src.toml(), label=src.label, source=src.source, source_sha256=src.sha256
    )


# --------------------------------------------------------------------------- validation helpers


class _Ctx:
    """Carries the file label so every error reads ``FILE: FIELD: reason``."""

    def __init__(self, label: str):
        self.label = label

    def fail(self, field: str, reason: str) -> SpecError:
        return SpecError(f"{self.label}: {field}: {reason}")


def _type_name(value: Any) -> str:
    return {dict: "table", list: "array", str: "string", bool: "boolean"}.get(
        type(value), type(value).__name__
    )


def _check_keys(ctx: _Ctx, field: str, table: dict, allowed: tuple[str, ...], required=()):
    for key in table:
        if key not in allowed:
            where = f"{field}.{shown_key(key)}" if field else shown_key(key)
            raise ctx.fail(where, f"unknown key (allowed: {', '.join(allowed)})")
    for key in required:
        if key not in table:
            where = f"{field}.{key}" if field else key
            raise ctx.fail(where, "missing")


def _number(ctx: _Ctx, field: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ctx.fail(field, f"expected a number, got {_type_name(value)} {value!r}")
    try:
        result = float(value)
    except OverflowError:  # a TOML integer beyond float64
        result = math.inf
    if not math.isfinite(result):
        raise ctx.fail(field, f"must be finite, got {value!r:.40}")
    if abs(result) > MAX_MAGNITUDE:
        raise ctx.fail(
            field, f"{result:g} is outside [-{MAX_MAGNITUDE:g}, {MAX_MAGNITUDE:g}] (spec numbers)"
        )
    return result


def _string(ctx: _Ctx, field: str, value: Any) -> str:
    if not isinstance(value, str):
        raise ctx.fail(field, f"expected a string, got {_type_name(value)} {value!r}")
    return value


def _identifier(ctx: _Ctx, field: str, value: Any) -> str:
    name = _string(ctx, field, value)
    if not _NAME_RE.match(name):
        raise ctx.fail(
            field, f"{name!r} is not a valid name (letters, digits, _; not a digit first)"
        )
    return name


def _choice(
    ctx: _Ctx, field: str, value: Any, allowed: tuple[str, ...], what: str = "method"
) -> str:
    text = _string(ctx, field, value)
    if text not in allowed:
        raise ctx.fail(field, f"unknown {what} {text!r} (allowed: {', '.join(allowed)})")
    return text


def _check_set_params(
    ctx: _Ctx, field: str, shape: str, p: tuple[float, ...], span: float | None
) -> None:
    """Shape-specific ordering and positivity checks; widths at least ``MIN_RELATIVE_WIDTH``
    of the variable's range width ``span`` (when known)."""
    least = 0.0 if span is None else MIN_RELATIVE_WIDTH * span
    if shape == "gaussian" and 0 < p[1] < least:
        raise ctx.fail(
            field, f"gaussian sigma {p[1]:g} is below {MIN_RELATIVE_WIDTH:g} of the range width"
        )
    if shape == "gbell" and 0 < p[0] < least:
        raise ctx.fail(
            field, f"gbell width a {p[0]:g} is below {MIN_RELATIVE_WIDTH:g} of the range width"
        )
    if shape == "gbell" and p[1] > MAX_GBELL_SLOPE:
        raise ctx.fail(field, f"gbell slope b must be <= {MAX_GBELL_SLOPE:g}, got {p[1]:g}")
    if shape == "triangle":
        a, b, c = p
        if not a <= b <= c:
            raise ctx.fail(field, f"triangle needs a <= b <= c, got {list(p)}")
        if a == c:
            raise ctx.fail(field, f"triangle has zero width (a == c == {a:g})")
    elif shape == "trapezoid":
        a, b, c, d = p
        if not a <= b <= c <= d:
            raise ctx.fail(field, f"trapezoid needs a <= b <= c <= d, got {list(p)}")
        if a == d:
            raise ctx.fail(field, f"trapezoid has zero width (a == d == {a:g})")
    elif shape == "gaussian":
        if p[1] <= 0:
            raise ctx.fail(field, f"gaussian sigma must be > 0, got {p[1]:g}")
    elif shape == "gbell":
        if p[0] <= 0:
            raise ctx.fail(field, f"gbell width a must be > 0, got {p[0]:g}")
        if p[1] <= 0:
            raise ctx.fail(field, f"gbell slope b must be > 0, got {p[1]:g}")
    elif shape == "gauss2":
        for k, what in ((1, "sigma1"), (3, "sigma2")):
            if p[k] <= 0:
                raise ctx.fail(field, f"gauss2 {what} must be > 0, got {p[k]:g}")
            if p[k] < least:
                raise ctx.fail(
                    field,
                    f"gauss2 {what} {p[k]:g} is below {MIN_RELATIVE_WIDTH:g} of the range width",
                )
    elif shape in ("s", "z"):
        if not p[0] < p[1]:
            raise ctx.fail(field, f"{shape} needs a < b, got {list(p)}")
    elif shape in ("lins", "linz"):
        if not p[0] <= p[1]:
            raise ctx.fail(field, f"{shape} needs a <= b, got {list(p)}")
    elif shape == "pi":
        a, b, c, d = p
        if not (a < b <= c < d):
            raise ctx.fail(field, f"pi needs a < b <= c < d, got {list(p)}")


def _fuzzy_set(
    ctx: _Ctx,
    field: str,
    name: str,
    value: Any,
    span: float | None = None,
    *,
    sugeno_inputs: int | None = None,
    label: str = "",
) -> FuzzySet:
    """One set; ``sugeno_inputs`` (the number of inputs) on a Sugeno output, whose sets are
    ``constant`` / ``linear`` instead of :data:`SHAPES`."""
    if not isinstance(value, list) or not value:
        raise ctx.fail(field, f"expected [shape, params...], got {_type_name(value)} {value!r}")
    shape = _string(ctx, f"{field}[0]", value[0])
    if sugeno_inputs is None:
        if shape not in SHAPES:
            hint = (
                " (constant and linear are Sugeno outputs: set [fis] type = 'sugeno')"
                if shape in SUGENO_SHAPES
                else ""
            )
            raise ctx.fail(
                f"{field}[0]", f"unknown shape {shape!r} (allowed: {', '.join(SHAPES)}){hint}"
            )
        count = SHAPES[shape]
    else:
        if shape not in SUGENO_SHAPES:
            raise ctx.fail(
                f"{field}[0]",
                f"a Sugeno output takes 'constant' or 'linear', got {shape!r}",
            )
        count = 1 if shape == "constant" else sugeno_inputs + 1
    if len(value) - 1 != count:
        extra = " (one coefficient per input, then the constant)" if shape == "linear" else ""
        raise ctx.fail(field, f"{shape} takes {count} parameters{extra}, got {len(value) - 1}")
    params = tuple(_number(ctx, f"{field}[{i}]", v) for i, v in enumerate(value[1:], start=1))
    _check_set_params(ctx, field, shape, params, span)
    return FuzzySet(name=name, shape=shape, params=params, label=label)


def check_span(ctx: _Ctx, field: str, lo: float, hi: float) -> None:
    """Refuse a range too narrow for float64 sampling (``MIN_RELATIVE_SPAN``)."""
    if hi - lo < MIN_RELATIVE_SPAN * max(abs(lo), abs(hi)):
        raise ctx.fail(
            field,
            f"range [{lo:g}, {hi:g}] is narrower than {MIN_RELATIVE_SPAN:g} of its magnitude "
            "(float64 cannot sample it)",
        )


def _variable(
    ctx: _Ctx, field: str, table: Any, is_output: bool, sugeno_inputs: int | None = None
) -> Variable:
    if not isinstance(table, dict):
        raise ctx.fail(field, f"expected a table, got {_type_name(table)}")
    _check_keys(
        ctx,
        field,
        table,
        ("name", "label", "unit", "range", "sets", "labels"),
        ("name", "range", "sets"),
    )
    name = _identifier(ctx, f"{field}.name", table["name"])
    label = _string(ctx, f"{field}.label", table.get("label", ""))
    unit = _string(ctx, f"{field}.unit", table.get("unit", ""))
    rng = table["range"]
    if not isinstance(rng, list) or len(rng) != 2:
        raise ctx.fail(f"{field}.range", f"expected [lo, hi], got {rng!r}")
    lo = _number(ctx, f"{field}.range[0]", rng[0])
    hi = _number(ctx, f"{field}.range[1]", rng[1])
    if not lo < hi:
        kind = "empty" if lo == hi else "reversed"
        raise ctx.fail(f"{field}.range", f"{kind} range [{lo:g}, {hi:g}] (need lo < hi)")
    check_span(ctx, f"{field}.range", lo, hi)
    sets_table = table["sets"]
    if not isinstance(sets_table, dict):
        raise ctx.fail(
            f"{field}.sets",
            f"expected a table SETNAME = [shape, params...], got {_type_name(sets_table)}",
        )
    if not sets_table and is_output:
        raise ctx.fail(f"{field}.sets", "no fuzzy sets")
    labels = table.get("labels", {})
    if not isinstance(labels, dict):
        raise ctx.fail(
            f"{field}.labels", f'expected a table SETNAME = "label", got {_type_name(labels)}'
        )
    for set_name, text in labels.items():
        if set_name not in sets_table:
            raise ctx.fail(f"{field}.labels.{shown_key(set_name)}", "no set of that name")
        _string(ctx, f"{field}.labels.{shown_key(set_name)}", text)
    sets = []
    for set_name, value in sets_table.items():
        sfield = f"{field}.sets.{set_name}"
        if set_name == DONT_CARE or not _NAME_RE.match(set_name):
            raise ctx.fail(sfield, f"{set_name!r} is not a valid set name")
        fs = _fuzzy_set(
            ctx,
            sfield,
            set_name,
            value,
            hi - lo,
            sugeno_inputs=sugeno_inputs if is_output else None,
            label=labels.get(set_name, ""),
        )
        if is_output and fs.shape == "singleton" and not lo <= fs.params[0] <= hi:
            raise ctx.fail(
                sfield, f"singleton {fs.params[0]:g} lies outside range [{lo:g}, {hi:g}]"
            )
        sets.append(fs)
    return Variable(name=name, unit=unit, lo=lo, hi=hi, sets=tuple(sets), label=label)


def _variables(
    ctx: _Ctx, doc: dict, key: str, sugeno_inputs: int | None = None
) -> tuple[Variable, ...]:
    if key not in doc:
        raise ctx.fail(key, "missing (need at least one [[" + key + "]] table)")
    items = doc[key]
    if not isinstance(items, list) or not items:
        raise ctx.fail(key, "expected a non-empty array of tables [[" + key + "]]")
    return tuple(
        _variable(ctx, f"{key}[{i}]", t, key == "outputs", sugeno_inputs)
        for i, t in enumerate(items)
    )


def _weight(ctx: _Ctx, field: str, value: Any) -> float:
    weight = _number(ctx, field, value)
    if not 0.0 <= weight <= 1.0:
        raise ctx.fail(field, f"rule weight must be in [0, 1], got {weight:g}")
    return weight


def _rules(ctx: _Ctx, table: Any, inputs, outputs) -> tuple[Rule, ...]:
    if not isinstance(table, dict):
        raise ctx.fail("rules", f"expected a table, got {_type_name(table)}")
    _check_keys(ctx, "rules", table, ("columns", "rows", "allow_duplicates"), ("columns", "rows"))
    allow_duplicates = table.get("allow_duplicates", False)
    if not isinstance(allow_duplicates, bool):
        raise ctx.fail(
            "rules.allow_duplicates",
            f"expected true or false, got {_type_name(allow_duplicates)} {allow_duplicates!r}",
        )
    columns = table["columns"]
    if not isinstance(columns, list):
        raise ctx.fail("rules.columns", f"expected an array of names, got {_type_name(columns)}")
    in_names = [v.name for v in inputs]
    out_names = [v.name for v in outputs]
    expected = in_names + out_names
    meta = tuple(m for m in (WEIGHT_COLUMN, CONNECTIVE_COLUMN) if m not in expected)
    for j, col in enumerate(columns):
        _string(ctx, f"rules.columns[{j}]", col)
        if col not in expected and col not in meta:
            extra = f"; rule columns: {', '.join(meta)}" if meta else ""
            raise ctx.fail(
                f"rules.columns[{j}]",
                f"unknown variable {col!r} "
                f"(inputs: {', '.join(in_names)}; outputs: {', '.join(out_names)}{extra})",
            )
        if col in columns[:j]:
            raise ctx.fail(f"rules.columns[{j}]", f"variable {col!r} appears twice")
    for name in expected:
        if name not in columns:
            raise ctx.fail("rules.columns", f"variable {name!r} has no column")
    kinds = ["meta" if c in meta else "in" if c in in_names else "out" for c in columns]
    if "in" in kinds[kinds.index("out") :]:
        raise ctx.fail("rules.columns", "input columns must come before output columns")
    if "meta" in kinds and "out" in kinds[kinds.index("meta") :]:
        raise ctx.fail(
            "rules.columns", f"the {' / '.join(meta)} columns come after the output columns"
        )
    rows = table["rows"]
    if not isinstance(rows, list) or not rows:
        raise ctx.fail("rules.rows", "expected a non-empty array of rows")
    variables = {v.name: v for v in (*inputs, *outputs)}
    seen: dict[tuple, int] = {}
    rules = []
    for i, row in enumerate(rows):
        field = f"rules.rows[{i}]"
        if not isinstance(row, list):
            raise ctx.fail(field, f"expected an array of set names, got {_type_name(row)}")
        if len(row) != len(columns):
            raise ctx.fail(
                field, f"has {len(row)} cells, expected {len(columns)} ({', '.join(columns)})"
            )
        index: dict[str, int | None] = {}
        negated: dict[str, bool] = {}
        weight, connective = 1.0, "and"
        for j, (col, cell) in enumerate(zip(columns, row, strict=True)):
            if col == WEIGHT_COLUMN and col in meta:
                weight = _weight(ctx, f"{field}[{j}]", cell)
                continue
            cell = _string(ctx, f"{field}[{j}]", cell)
            if col == CONNECTIVE_COLUMN and col in meta:
                if cell not in CONNECTIVES:
                    raise ctx.fail(
                        f"{field}[{j}]",
                        f"unknown connective {cell!r} (allowed: {', '.join(CONNECTIVES)})",
                    )
                connective = cell
                continue
            negated[col] = cell.startswith(NOT_PREFIX)
            if negated[col]:
                if col in out_names:
                    raise ctx.fail(
                        f"{field}[{j}]",
                        f"NOT ({cell!r}) on a consequent is not supported (only on antecedents)",
                    )
                cell = cell[len(NOT_PREFIX) :]
            if cell == DONT_CARE:
                if negated[col]:
                    raise ctx.fail(f"{field}[{j}]", "NOT of '-' (don't care) means nothing")
                index[col] = None
                continue
            var = variables[col]
            if cell not in var.set_names:
                raise ctx.fail(
                    f"{field}[{j}]",
                    f"unknown set {cell!r} for {col} (sets: {', '.join(var.set_names)})",
                )
            index[col] = var.set_index(cell)
        ante = tuple(index[n] for n in in_names)
        cons = tuple(index[n] for n in out_names)
        neg = tuple(negated[n] for n in in_names)
        if all(a is None for a in ante):
            raise ctx.fail(field, "rule has no antecedent (every input cell is '-')")
        if all(c is None for c in cons):
            raise ctx.fail(field, "rule has no consequent (every output cell is '-')")
        key = (ante, neg, connective)
        if key in seen and not allow_duplicates:
            raise ctx.fail(
                field,
                f"duplicate rule: same antecedents as rules.rows[{seen[key]}] "
                "(set [rules] allow_duplicates = true to keep both, as MATLAB does)",
            )
        seen.setdefault(key, i)
        rules.append(
            Rule(
                antecedents=ante,
                consequents=cons,
                negated=neg,
                weight=weight,
                connective=connective,
            )
        )
    return tuple(rules)


def spec_from_mapping(
    doc: dict, *, label: str, source: str = "", source_sha256: str = ""
) -> FisSpec:
    """Build a validated :class:`FisSpec` from a parsed TOML document; ``label`` names the file."""
    ctx = _Ctx(label)
    _check_keys(
        ctx, "", doc, ("fis", "inputs", "outputs", "rules"), ("fis", "inputs", "outputs", "rules")
    )
    fis = doc["fis"]
    if not isinstance(fis, dict):
        raise ctx.fail("fis", f"expected a table, got {_type_name(fis)}")
    system_type = _choice(ctx, "fis.type", fis.get("type", "mamdani"), SYSTEM_TYPES, "type")
    sugeno = system_type == "sugeno"
    mamdani_only = ("implication", "aggregation", "resolution")
    if sugeno:
        for key in mamdani_only:
            if key in fis:
                raise ctx.fail(
                    f"fis.{key}",
                    "not used by a Sugeno system (its outputs are weighted averages or sums "
                    "of the rules' constants / linear functions)",
                )
    _check_keys(
        ctx,
        "fis",
        fis,
        ("name", "type", "and", "or", "implication", "aggregation", "defuzz", "resolution"),
        ("name",),
    )
    name = _string(ctx, "fis.name", fis["name"])
    if not name.strip():
        raise ctx.fail("fis.name", "empty name")
    and_method = _choice(ctx, "fis.and", fis.get("and", "min"), AND_METHODS)
    or_method = _choice(ctx, "fis.or", fis.get("or", "max"), OR_METHODS)
    implication = _choice(
        ctx,
        "fis.implication",
        fis.get("implication", "prod" if sugeno else "min"),
        IMPLICATION_METHODS,
    )
    aggregation = _choice(
        ctx,
        "fis.aggregation",
        fis.get("aggregation", "sum" if sugeno else "max"),
        AGGREGATION_METHODS,
    )
    defuzz = _choice(
        ctx,
        "fis.defuzz",
        fis.get("defuzz", "wtaver" if sugeno else "centroid"),
        SUGENO_DEFUZZ_METHODS if sugeno else DEFUZZ_METHODS,
    )
    resolution = fis.get("resolution", DEFAULT_RESOLUTION)
    if isinstance(resolution, bool) or not isinstance(resolution, int):
        raise ctx.fail(
            "fis.resolution", f"expected an integer, got {_type_name(resolution)} {resolution!r}"
        )
    if not 2 <= resolution <= _MAX_RESOLUTION:
        raise ctx.fail("fis.resolution", f"must be in [2, {_MAX_RESOLUTION}], got {resolution}")
    inputs = _variables(ctx, doc, "inputs")
    outputs = _variables(ctx, doc, "outputs", len(inputs) if sugeno else None)
    names: dict[str, str] = {}
    for key, variables in (("inputs", inputs), ("outputs", outputs)):
        for i, var in enumerate(variables):
            if var.name in names:
                raise ctx.fail(
                    f"{key}[{i}].name",
                    f"duplicate variable name {var.name!r} (also {names[var.name]})",
                )
            names[var.name] = f"{key}[{i}]"
    check_variable_names(
        label,
        [(f"inputs[{i}].name", v.name, "input") for i, v in enumerate(inputs)]
        + [(f"outputs[{i}].name", v.name, "output") for i, v in enumerate(outputs)],
    )
    rules = _rules(ctx, doc["rules"], inputs, outputs)
    spec = FisSpec(
        name=name,
        and_method=and_method,
        implication=implication,
        aggregation=aggregation,
        defuzz=defuzz,
        resolution=resolution,
        inputs=inputs,
        outputs=outputs,
        rules=rules,
        source=source,
        source_sha256=source_sha256,
        or_method=or_method,
        system_type=system_type,
    )
    return spec


def validate_spec(spec: FisSpec, *, label: str = "<spec>") -> FisSpec:
    """Re-validate a :class:`FisSpec` built in code (e.g. from ``.fis``) through its TOML form."""
    from octofuzz.golden.spec_toml import spec_to_mapping

    checked = spec_from_mapping(
        spec_to_mapping(spec), label=label, source=spec.source, source_sha256=spec.source_sha256
    )
    return checked
