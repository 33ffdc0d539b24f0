# SPDX-License-Identifier: MIT
"""MATLAB Fuzzy Logic Toolbox ``.fis`` files (Mamdani and Sugeno) as specs, both ways.

Reading (:func:`parse_fis`, used by :func:`octofuzz.golden.spec_loader.load_spec`) is as
forgiving as MATLAB's ``readfis`` where MATLAB is, and strict elsewhere; every refusal names
the ``.fis`` line (``FILE: line N: reason``):

- ``[System]``: ``Type`` mamdani | sugeno; ``AndMethod`` min | prod; ``OrMethod`` max |
  probor; Mamdani ``ImpMethod`` min | prod, ``AggMethod`` max | sum, ``DefuzzMethod``
  centroid | bisector | mom | som | lom; Sugeno ``DefuzzMethod`` wtaver | wtsum (a Sugeno
  system's ``ImpMethod`` / ``AggMethod`` are not used by MATLAB and are ignored here too).
  Other keys (``Version``, ``DisableStructuralChecks``...) are ignored; ``KEY = VALUE`` may
  have blanks around ``=``.
- ``[InputN]`` / ``[OutputN]``: ``Name``, ``Range=[lo hi]``, ``NumMFs``, and
  ``MFk='name':'type',[params]`` for every MATLAB membership function (:data:`MF_TO_SHAPE`;
  ``gaussmf`` [sigma mean] and ``gauss2mf`` [sigma1 mean1 sigma2 mean2] are stored
  mean first, like the spec's ``gaussian``), ``constant`` [c] / ``linear`` [a1 .. an c]
  on Sugeno outputs. MF lines may come in any order (they are sorted by k). Old files pad
  every parameter list to the same length with zeros (``'trimf',[0 1 2 0]``): trailing
  zeros beyond the MF's count are dropped.
- ``[Rules]``: ``i1 i2 ..., o1 o2 ... (weight) : connective`` with 1-based set indices,
  ``0`` = don't care / no consequent, a negative index = NOT on that antecedent, the
  weight in [0, 1], connective 1 = AND, 2 = OR.
- ``%`` and ``#`` start a comment outside quotes (Octave's ``##`` headers included).
- Names that are not identifiers (``'very good'``, ``'Température'``, ``'ΔΕ'``) become
  identifiers (``very_good``, ``Temperature``, ``DeltaEpsilon``; a reserved word gets a
  trailing ``_``) and the original is kept as the variable's or set's ``label``.

Refused, naming the line: user-defined membership functions and methods (custom names),
NOT on a consequent, weights outside [0, 1], ``probor`` aggregation, type-2 systems, and
whatever the spec itself refuses (duplicate rules, bad parameters, clashing names...).

The float resolution is not part of a ``.fis``: it is
:data:`octofuzz.golden.spec_loader.DEFAULT_RESOLUTION`; MATLAB's ``evalfis`` samples 101
points (``octofuzz eval --matlab`` reproduces that, :func:`octofuzz.golden.reference.infer`).

Writing (:func:`dumps_fis`) produces a file MATLAB's ``readfis`` accepts; singleton sets
have no ``.fis`` equivalent and are refused.
"""

from __future__ import annotations

import math
import re
import unicodedata
import warnings

from octofuzz.golden.errors import SpecError
from octofuzz.golden.names import RESERVED_WORDS, check_variable_names, clean_identifier
from octofuzz.golden.spec import FisSpec, FuzzySet, Variable
from octofuzz.golden.spec_loader import (
    DEFAULT_RESOLUTION,
    MAX_MAGNITUDE,
    NOT_PREFIX,
    spec_from_mapping,
)
from octofuzz.golden.spec_toml import spec_to_mapping

__all__ = ["MF_TO_SHAPE", "parse_fis", "dumps_fis", "fis_identifier"]

#: MATLAB membership function -> spec shape (same parameters except the gaussians' order).
MF_TO_SHAPE = {
    "trimf": "triangle",
    "trapmf": "trapezoid",
    "gaussmf": "gaussian",
    "gauss2mf": "gauss2",
    "gbellmf": "gbell",
    "sigmf": "sigmoid",
    "dsigmf": "dsigmoid",
    "psigmf": "psigmoid",
    "pimf": "pi",
    "smf": "s",
    "zmf": "z",
    "linsmf": "lins",
    "linzmf": "linz",
}
_SHAPE_TO_MF = {v: k for k, v in MF_TO_SHAPE.items()}
_SUGENO_MFS = ("constant", "linear")
_MAMDANI_METHODS = {
    "andmethod": ("and", ("min", "prod")),
    "ormethod": ("or", ("max", "probor")),
    "impmethod": ("implication", ("min", "prod")),
    "aggmethod": ("aggregation", ("max", "sum")),
    "defuzzmethod": ("defuzz", ("centroid", "bisector", "mom", "som", "lom")),
}
_SUGENO_METHODS = {
    "andmethod": ("and", ("min", "prod")),
    "ormethod": ("or", ("max", "probor")),
    "defuzzmethod": ("defuzz", ("wtaver", "wtsum")),
}
_RULE_RE = re.compile(
    r"^\s*(?P<ante>[-+\d\s.]+?)\s*,\s*(?P<cons>[-+\d\s.]+?)\s*"
    r"\(\s*(?P<weight>[-+\d.eE]+)\s*\)\s*:\s*(?P<conn>\d+)\s*$"
)
_MF_RE = re.compile(
    r"^\s*'(?P<name>[^']*)'\s*:\s*'(?P<type>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]\s*$"
)
# a field of spec_from_mapping's errors -> the .fis line that made it
_FIELD_RE = re.compile(r"^(?P<field>[A-Za-z_]+(?:\[\d+\])?(?:\.[A-Za-z_]+)?(?:\[\d+\])?)")


class _Lines:
    def __init__(self, label: str):
        self.label = label

    def fail(self, line_no: int, reason: str) -> SpecError:
        return SpecError(f"{self.label}: line {line_no}: {reason}")


def _ascii_word(ch: str) -> str:
    """A non-ASCII letter as ASCII: its decomposition without accents (``é`` -> ``e``), else
    its letter's name in Unicode (``Δ`` -> ``Delta``, ``ε`` -> ``epsilon``, ``ł`` -> ``l``);
    ``_`` for anything else."""
    base = "".join(c for c in unicodedata.normalize("NFKD", ch) if not unicodedata.combining(c))
    if base and base.isascii():
        return base
    if base and base[0].isalpha():
        try:
            words = unicodedata.name(base[0]).split()
        except ValueError:
            return "_"
        # LATIN SMALL LETTER L WITH STROKE -> L, LATIN SMALL LETTER DOTLESS I -> I,
        # GREEK CAPITAL LETTER DELTA -> DELTA
        after = words[words.index("LETTER") + 1 :] if "LETTER" in words[:-1] else words[-1:]
        word = next((w for w in after if len(w) == 1), after[0])
        if word.isascii() and word.isalpha():
            return word.capitalize() if base[0].isupper() else word.lower()
    return "_"


def fis_identifier(text: str) -> str:
    """A ``.fis`` name as a spec identifier: spaces and punctuation -> ``_``, non-ASCII
    letters transliterated (:func:`_ascii_word`), a leading digit prefixed with ``_``, a
    reserved word (SystemVerilog, C, Python) suffixed with ``_``."""
    text = text.strip()
    ascii_text = "".join(ch if ch.isascii() else _ascii_word(ch) for ch in text)
    name = clean_identifier(ascii_text)
    while name in RESERVED_WORDS:
        name += "_"
    return name


def _strip_comment(raw: str) -> str:
    """The line without its ``%`` / ``#`` comment (outside single quotes)."""
    quoted = False
    for k, ch in enumerate(raw):
        if ch == "'":
            quoted = not quoted
        elif ch in "%#" and not quoted:
            return raw[:k]
    return raw


def _unquote(ctx: _Lines, line_no: int, text: str) -> str:
    """``'text'`` -> ``text``; a value with an unbalanced quote is refused."""
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == "'":
        inner = text[1:-1]
    else:
        inner = text
    if "'" in inner or inner.startswith("'"):
        raise ctx.fail(line_no, f"unterminated or stray quote in {text[:60]!r}")
    return inner


_CONSTANTS = {"pi": math.pi}


def _constant_expression(text: str) -> float:
    """A number or a constant arithmetic expression MATLAB's ``readfis`` would evaluate
    (``-pi/4``, ``2*pi``): numbers, ``pi``, ``+ - * / ^`` and parentheses only."""
    import ast

    def value(node):
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = value(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp) and isinstance(
            node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
        ):
            a, b = value(node.left), value(node.right)
            if isinstance(node.op, ast.Add):
                return a + b
            if isinstance(node.op, ast.Sub):
                return a - b
            if isinstance(node.op, ast.Mult):
                return a * b
            if isinstance(node.op, ast.Div):
                return a / b
            if abs(b) > 64:
                raise ValueError(text)
            return a**b
        raise ValueError(text)

    try:
        return float(text)
    except ValueError:
        pass
    if len(text) > 40:
        raise ValueError(text)
    try:
        with warnings.catch_warnings():  # "1e5pi": no SyntaxWarning on the user's terminal
            warnings.simplefilter("ignore")
            tree = ast.parse(text.replace("^", "**"), mode="eval")
        return value(tree.body)
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError, RecursionError):
        raise ValueError(text) from None


def _numbers(ctx: _Lines, line_no: int, text: str, what: str) -> list[float]:
    try:
        values = [_constant_expression(v) for v in text.replace(",", " ").replace(";", " ").split()]
    except ValueError:
        raise ctx.fail(line_no, f"{what}: {text.strip()[:60]!r} is not a list of numbers") from None
    for v in values:
        if not math.isfinite(v) or abs(v) > MAX_MAGNITUDE:
            raise ctx.fail(
                line_no,
                f"{what}: {v:g} is not a finite number in [-{MAX_MAGNITUDE:g}, {MAX_MAGNITUDE:g}]",
            )
    return values


def _sections(ctx: _Lines, text: str):
    """``[(section name, line no, [(line no, key, value) | (line no, None, raw line)])]``."""
    sections: list[tuple[str, int, list]] = []
    for line_no, raw in enumerate(text.splitlines(), start=1):
        line = _strip_comment(raw).strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]") and "=" not in line:
            sections.append((line[1:-1].strip(), line_no, []))
            continue
        if not sections:
            raise ctx.fail(line_no, "text before the first [Section]")
        name = sections[-1][0]
        if name.lower() == "rules":
            sections[-1][2].append((line_no, None, line))
            continue
        key, sep, value = line.partition("=")
        if not sep:
            raise ctx.fail(line_no, f"expected KEY=VALUE in [{name}], got {line!r}")
        sections[-1][2].append((line_no, key.strip(), value.strip()))
    return sections


def _param_count(mf_type: str, n_inputs: int) -> int:
    if mf_type == "constant":
        return 1
    if mf_type == "linear":
        return n_inputs + 1
    from octofuzz.golden.spec import SHAPES

    return SHAPES[MF_TO_SHAPE[mf_type]]


def _mf(ctx: _Lines, n: int, index: int, value: str, kind: str, sugeno: bool, n_inputs: int):
    """One MF line -> ``(name, label, [shape, params...])``."""
    match = _MF_RE.match(value)
    if not match:
        raise ctx.fail(n, f"MF{index}: expected 'name':'type',[params], got {value!r}")
    mf_type = match["type"].strip()
    sugeno_output = sugeno and kind == "output"
    allowed = _SUGENO_MFS if sugeno_output else tuple(MF_TO_SHAPE)
    if mf_type not in allowed:
        if mf_type in _SUGENO_MFS:
            reason = f"{mf_type!r} is a Sugeno output function; this {kind} is not one"
        elif mf_type in MF_TO_SHAPE:
            reason = f"{mf_type!r} on a Sugeno output (expected constant or linear)"
        else:
            reason = (
                f"membership type {mf_type!r} is not a MATLAB built-in "
                "(a user-defined membership function): not supported"
            )
        raise ctx.fail(n, f"MF{index}: {reason} (supported: {', '.join(allowed)})")
    params = _numbers(ctx, n, match["params"], f"MF{index}")
    count = _param_count(mf_type, n_inputs)
    if len(params) > count and not any(params[count:]):
        params = params[:count]  # old-format zero padding
    if len(params) != count:
        raise ctx.fail(n, f"MF{index}: {mf_type} takes {count} parameters, got {len(params)}")
    if mf_type == "gaussmf":
        params = [params[1], params[0]]  # MATLAB [sigma mean] -> spec (mean, sigma)
    elif mf_type == "gauss2mf":
        params = [params[1], params[0], params[3], params[2]]
    shape = mf_type if sugeno_output else MF_TO_SHAPE[mf_type]
    if kind == "input" and mf_type in ("trimf", "trapmf") and len(set(params)) == 1:
        # MATLAB's trimf [v v v] / trapmf [v v v v] is 1 at x == v only: a singleton (on an
        # input; an output is sampled, where the spec's singleton snaps to the grid instead)
        shape, params = "singleton", params[:1]
    original = match["name"].strip()
    name = fis_identifier(original)
    if not any(c.isalnum() for c in name):
        name = f"mf{index}"
    return name, (original if original != name else ""), [shape, *params]


def _variable(ctx: _Lines, section: str, line_no: int, entries, sugeno: bool, n_inputs: int):
    """``(variable mapping, {set name: line}, name line)``."""
    kind = "output" if section.lower().startswith("output") else "input"
    keys = {key.lower(): (n, value) for n, key, value in entries}
    for required in ("name", "range"):
        if required not in keys:
            raise ctx.fail(line_no, f"[{section}] has no {required.capitalize()}=")
    n, rng = keys["range"]
    bounds = _numbers(ctx, n, rng.strip().strip("[]"), "Range")
    if len(bounds) != 2:
        raise ctx.fail(n, f"Range needs [lo hi], got {rng!r}")
    sugeno_output = sugeno and kind == "output"
    if sugeno_output and bounds[0] == bounds[1]:
        # MATLAB does not use a Sugeno output's range (files say [0 0]); the spec's is only
        # the no-rule-fired value (its midpoint): widen it by 1 around that point.
        bounds = [bounds[0] - 0.5, bounds[1] + 0.5]
    if not bounds[0] < bounds[1]:
        raise ctx.fail(n, f"empty or reversed Range {rng} (need lo < hi)")
    from octofuzz.golden.spec_loader import _Ctx, check_span

    check_span(_Ctx(ctx.label), f"line {n}: Range", *bounds)
    mfs = sorted(
        (
            (int(k[2:]), n, v)
            for n, k, v in entries
            if k.lower().startswith("mf") and k[2:].isdigit()
        ),
        key=lambda t: t[0],
    )
    sets: dict[str, list] = {}
    labels: dict[str, str] = {}
    set_lines: dict[str, int] = {}
    for (i1, n1, _), (i2, n2, _) in zip(mfs, mfs[1:], strict=False):
        if i1 == i2:
            raise ctx.fail(n2, f"MF{i2} appears twice (lines {n1} and {n2})")
    for expected, (index, n, value) in enumerate(mfs, start=1):
        if index != expected:
            raise ctx.fail(n, f"MF{index}: expected MF{expected} (MFs must be numbered 1..N)")
        name, label, mf = _mf(ctx, n, index, value, kind, sugeno, n_inputs)
        if name in sets:  # MATLAB allows equal MF names (rules use indices): number them
            label = label or name
            name = f"{name}_{index}"
            if name in sets:
                raise ctx.fail(
                    n, f"MF{index}: duplicate set name {name!r} (also line {set_lines[name]})"
                )
        sets[name] = mf
        set_lines[name] = n
        if label:
            labels[name] = label
    if "nummfs" in keys:
        n, count = keys["nummfs"]
        if count.strip() != str(len(sets)):
            raise ctx.fail(n, f"NumMFs={count} but {len(sets)} MF lines follow")
    if not sets and kind == "output":
        raise ctx.fail(line_no, f"[{section}] has no MF lines")
    name_line, raw_name = keys["name"]
    original = _unquote(ctx, name_line, raw_name).strip()
    name = fis_identifier(original)
    if not any(c.isalnum() for c in name):
        name = section.lower()  # nothing to keep (e.g. CJK): input1, output2...
    var = {"name": name, "unit": "", "range": bounds, "sets": sets}
    if original != name:
        var["label"] = original
    if labels:
        var["labels"] = labels
    return var, set_lines, name_line


def _check_sets(ctx: _Lines, var: dict, set_lines: dict[str, int], sugeno_inputs) -> None:
    """Run the spec's set checks now, so an error names the .fis line."""
    from octofuzz.golden.spec_loader import _Ctx, _fuzzy_set  # shared validation, file-local labels

    lo, hi = var["range"]
    for name, value in var["sets"].items():
        _fuzzy_set(
            _Ctx(ctx.label),
            f"line {set_lines[name]}",
            name,
            value,
            hi - lo,
            sugeno_inputs=sugeno_inputs,
        )


def _set_index(ctx: _Lines, line_no: int, text: str) -> int:
    """A rule cell: a whole number (``2`` or ``2.0``); ``1.5`` is refused."""
    value = float(text)
    if not value.is_integer():
        raise ctx.fail(line_no, f"rule: set index {text!r} is not a whole number")
    return int(value)


def _rule(ctx: _Lines, line_no: int, line: str, n_in: int, n_out: int, in_sets, out_sets):
    match = _RULE_RE.match(line)
    if not match:
        raise ctx.fail(line_no, f"rule: expected 'i1 i2 ..., o1 ... (weight) : 1|2', got {line!r}")
    ante = match["ante"].split()
    cons = match["cons"].split()
    if len(ante) != n_in or len(cons) != n_out:
        raise ctx.fail(
            line_no,
            f"rule has {len(ante)} antecedents and {len(cons)} consequents, "
            f"expected {n_in} and {n_out}",
        )
    try:
        ante_i = [_set_index(ctx, line_no, v) for v in ante]
        cons_i = [_set_index(ctx, line_no, v) for v in cons]
        weight = float(match["weight"])
    except ValueError:
        raise ctx.fail(line_no, f"rule: not numbers: {line[:80]!r}") from None
    if any(v < 0 for v in cons_i):
        raise ctx.fail(
            line_no, "rule uses NOT on a consequent (negative output index): not supported"
        )
    if not 0.0 <= weight <= 1.0:
        raise ctx.fail(line_no, f"rule weight {match['weight']} is outside [0, 1]")
    if match["conn"] not in ("1", "2"):
        raise ctx.fail(line_no, f"rule connective {match['conn']} (expected 1 = AND or 2 = OR)")
    for k, v in enumerate(ante_i):
        if abs(v) > len(in_sets[k]):
            raise ctx.fail(
                line_no, f"rule: input {k + 1} has no set {abs(v)} (it has {len(in_sets[k])})"
            )
    for k, v in enumerate(cons_i):
        if v > len(out_sets[k]):
            raise ctx.fail(
                line_no, f"rule: output {k + 1} has no set {v} (it has {len(out_sets[k])})"
            )
    cells: list = [
        (NOT_PREFIX if v < 0 else "") + in_sets[k][abs(v) - 1] if v else "-"
        for k, v in enumerate(ante_i)
    ]
    cells += [out_sets[k][v - 1] if v else "-" for k, v in enumerate(cons_i)]
    return cells + [weight, "and" if match["conn"] == "1" else "or"]


def _field_lines(inputs_lines, outputs_lines, rule_lines) -> dict[str, int]:
    """TOML field prefixes of the mapping built here -> their ``.fis`` lines."""
    lines: dict[str, int] = {}
    for key, per_var in (("inputs", inputs_lines), ("outputs", outputs_lines)):
        for i, (name_line, set_lines) in enumerate(per_var):
            lines[f"{key}[{i}]"] = name_line
            lines[f"{key}[{i}].name"] = name_line
            for set_name, n in set_lines.items():
                lines[f"{key}[{i}].sets.{set_name}"] = n
    for r, n in enumerate(rule_lines):
        lines[f"rules.rows[{r}]"] = n
    return lines


def _relabel(ctx: _Lines, error: SpecError, lines: dict[str, int], fallback: int) -> SpecError:
    """An error of :func:`spec_from_mapping` (``LABEL: FIELD: reason``) with the ``.fis`` line
    instead of the TOML field."""
    text = str(error)
    prefix = f"{ctx.label}: "
    if not text.startswith(prefix):
        return error
    rest = text[len(prefix) :]
    field, sep, reason = rest.partition(": ")
    best = max((k for k in lines if field == k or field.startswith(k)), key=len, default=None)
    line = lines[best] if best else fallback
    reason = re.sub(
        r"rules\.rows\[(\d+)\]",
        lambda m: f"line {lines.get(f'rules.rows[{m[1]}]', '?')}",
        reason if sep else rest,
    )
    return ctx.fail(line, reason)


def parse_fis(data: bytes, *, label: str, source: str = "", source_sha256: str = "") -> FisSpec:
    """Parse the bytes of a MATLAB ``.fis`` file; ``label`` names it in errors."""
    ctx = _Lines(label)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    text = text.lstrip("\ufeff")
    sections = _sections(ctx, text)
    by_name = {}
    for name, line_no, entries in sections:
        if name.lower() in by_name:
            raise ctx.fail(line_no, f"section [{name}] appears twice")
        by_name[name.lower()] = (name, line_no, entries)
    if "system" not in by_name:
        raise ctx.fail(1, "no [System] section (not a MATLAB .fis file?)")
    _, sys_line, sys_entries = by_name["system"]
    system = {key.lower(): (n, _unquote(ctx, n, value)) for n, key, value in sys_entries}
    spelling = {key.lower(): key for _, key, _ in sys_entries}
    fis: dict = {"name": system.get("name", (sys_line, "fis"))[1] or "fis"}
    n, kind = system.get("type", (sys_line, "mamdani"))
    if kind.lower() not in ("mamdani", "sugeno"):
        raise ctx.fail(
            n, f"Type={kind!r}: only Mamdani and Sugeno systems are supported (not type-2)"
        )
    sugeno = kind.lower() == "sugeno"
    if sugeno:
        fis["type"] = "sugeno"
    else:
        fis["resolution"] = DEFAULT_RESOLUTION
    for key, (field, allowed) in (_SUGENO_METHODS if sugeno else _MAMDANI_METHODS).items():
        if key in system:
            n, value = system[key]
            if value not in allowed:
                known = {m for _, ms in _MAMDANI_METHODS.values() for m in ms} | {"wtaver", "wtsum"}
                what = "" if value in known else " (a user-defined function?)"
                raise ctx.fail(
                    n,
                    f"{spelling[key]}={value!r} is not supported{what} "
                    f"(supported: {', '.join(allowed)})",
                )
            fis[field] = value
    n_inputs = 0
    while f"input{n_inputs + 1}" in by_name:
        n_inputs += 1
    inputs, outputs = [], []
    var_lines: dict[str, list] = {"input": [], "output": []}
    for kind_name, target in (("input", inputs), ("output", outputs)):
        k = 1
        while f"{kind_name}{k}" in by_name:
            name, line_no, entries = by_name[f"{kind_name}{k}"]
            var, set_lines, name_line = _variable(ctx, name, line_no, entries, sugeno, n_inputs)
            _check_sets(ctx, var, set_lines, n_inputs if sugeno and kind_name == "output" else None)
            target.append(var)
            var_lines[kind_name].append((name_line, set_lines))
            k += 1
        count_key = f"num{kind_name}s"
        if count_key in system and system[count_key][1].strip() != str(len(target)):
            raise ctx.fail(
                system[count_key][0],
                f"Num{kind_name.capitalize()}s="
                f"{system[count_key][1]} but {len(target)} [{kind_name.capitalize()}N] "
                "sections found",
            )
    if not inputs or not outputs:
        raise ctx.fail(sys_line, "needs at least one [Input1] and one [Output1]")
    check_variable_names(
        label,
        [
            (f"line {ln}", v["name"], "input")
            for v, (ln, _) in zip(inputs, var_lines["input"], strict=True)
        ]
        + [
            (f"line {ln}", v["name"], "output")
            for v, (ln, _) in zip(outputs, var_lines["output"], strict=True)
        ],
    )
    seen: dict[str, int] = {}
    for v, (ln, _) in zip(inputs + outputs, var_lines["input"] + var_lines["output"], strict=True):
        if v["name"] in seen:
            raise ctx.fail(
                ln, f"duplicate variable name {v['name']!r} (also line {seen[v['name']]})"
            )
        seen[v["name"]] = ln
    if "rules" not in by_name:
        raise ctx.fail(sys_line, "no [Rules] section")
    in_sets = [list(v["sets"]) for v in inputs]
    out_sets = [list(v["sets"]) for v in outputs]
    rule_entries = by_name["rules"][2]
    rows = [
        _rule(ctx, n, line, len(inputs), len(outputs), in_sets, out_sets)
        for n, _, line in rule_entries
    ]
    if "numrules" in system and system["numrules"][1].strip() != str(len(rows)):
        raise ctx.fail(
            system["numrules"][0],
            f"NumRules={system['numrules'][1][:20]} but {len(rows)} rule lines follow [Rules]",
        )
    if not rows:
        raise ctx.fail(by_name["rules"][1], "no rules follow [Rules]")
    columns = [v["name"] for v in inputs + outputs] + ["weight", "connective"]
    meta_clash = [c for c in ("weight", "connective") if c in seen]
    if meta_clash:  # a variable named weight / connective: keep plain rules only
        if any(row[-2] != 1.0 or row[-1] != "and" for row in rows):
            raise ctx.fail(
                seen[meta_clash[0]],
                f"a variable named {meta_clash[0]!r} leaves no column for rule weights or "
                "connectives (rename it)",
            )
        columns = columns[:-2]
        rows = [row[:-2] for row in rows]
    doc = {
        "fis": fis,
        "inputs": inputs,
        "outputs": outputs,
        "rules": {"columns": columns, "rows": rows, "allow_duplicates": True},
    }
    lines = _field_lines(var_lines["input"], var_lines["output"], [n for n, _, _ in rule_entries])
    try:
        return spec_from_mapping(doc, label=label, source=source, source_sha256=source_sha256)
    except SpecError as exc:
        raise _relabel(ctx, exc, lines, sys_line) from None


def _vector(values) -> str:
    return "[" + " ".join(f"{float(v):.17g}" for v in values) + "]"


def _mf_params(fs: FuzzySet) -> tuple[float, ...]:
    p = fs.params
    if fs.shape == "gaussian":
        return (p[1], p[0])
    if fs.shape == "gauss2":
        return (p[1], p[0], p[3], p[2])
    return p


def _fis_name(name: str, label: str, index: int = 0) -> str:
    """The name to write: the original label when it survives quoting and reads back as
    the same identifier (``index``: an MF's number, for the ``name_k`` of equal names)."""
    if label and "'" not in label and "%" not in label and "#" not in label:
        if name in (fis_identifier(label), f"{fis_identifier(label)}_{index}"):
            return label
    return name


def _fis_variable(kind: str, index: int, var: Variable) -> list[str]:
    lines = [
        f"[{kind}{index}]",
        f"Name='{_fis_name(var.name, var.label)}'",
        f"Range={_vector((var.lo, var.hi))}",
        f"NumMFs={len(var.sets)}",
    ]
    for k, fs in enumerate(var.sets, start=1):
        params = _mf_params(fs)
        if fs.shape in _SUGENO_MFS:
            mf = fs.shape
        elif fs.shape == "singleton" and kind == "Input":
            mf, params = "trimf", fs.params * 3
        elif fs.shape in _SHAPE_TO_MF:
            mf = _SHAPE_TO_MF[fs.shape]
        else:
            raise SpecError(f"{var.name}.{fs.name}: {fs.shape} sets have no MATLAB .fis equivalent")
        lines.append(f"MF{k}='{_fis_name(fs.name, fs.label, k)}':'{mf}',{_vector(params)}")
    return [*lines, ""]


def dumps_fis(spec: FisSpec) -> str:
    """The spec as MATLAB ``.fis`` text (refuses singleton sets)."""
    spec_to_mapping(spec)  # fails early on a malformed spec object
    lines = [
        "[System]",
        f"Name='{spec.name}'",
        f"Type='{spec.system_type}'",
        "Version=2.0",
        f"NumInputs={len(spec.inputs)}",
        f"NumOutputs={len(spec.outputs)}",
        f"NumRules={len(spec.rules)}",
        f"AndMethod='{spec.and_method}'",
        f"OrMethod='{spec.or_method}'",
        f"ImpMethod='{'prod' if spec.is_sugeno else spec.implication}'",
        f"AggMethod='{'sum' if spec.is_sugeno else spec.aggregation}'",
        f"DefuzzMethod='{spec.defuzz}'",
        "",
    ]
    for k, var in enumerate(spec.inputs, start=1):
        lines += _fis_variable("Input", k, var)
    for k, var in enumerate(spec.outputs, start=1):
        lines += _fis_variable("Output", k, var)
    lines.append("[Rules]")
    for rule in spec.rules:
        ante = " ".join(
            str(0 if s is None else (-(s + 1) if neg else s + 1))
            for s, neg in zip(rule.antecedents, rule.negated, strict=True)
        )
        cons = " ".join(str(0 if s is None else s + 1) for s in rule.consequents)
        weight = f"{rule.weight:.17g}"
        lines.append(f"{ante}, {cons} ({weight}) : {1 if rule.connective == 'and' else 2}")
    return "\n".join(lines) + "\n"
