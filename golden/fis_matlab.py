# SPDX-License-Identifier: MIT
"""MATLAB Fuzzy Logic Toolbox ``.fis`` files (Mamdani) as specs, both ways.

Reading (:func:`parse_fis`, used by :func:`octofuzz.golden.spec_loader.load_spec`):

- ``[System]``: ``Type='mamdani'``; ``AndMethod`` min | prod; ``ImpMethod``
  min | prod; ``AggMethod`` max | sum; ``DefuzzMethod`` centroid | bisector |
  mom | som | lom. ``OrMethod`` is read but only matters for OR rules (below).
  Other keys (``Version``, ``DisableStructuralChecks``...) are ignored.
- ``[InputN]`` / ``[OutputN]``: ``Name``, ``Range=[lo hi]``, ``NumMFs``, and
  ``MFk='name':'type',[params]`` with ``trimf`` [a b c], ``trapmf`` [a b c d],
  ``gaussmf`` [sigma mean] (MATLAB's order; the spec stores mean, sigma) and
  ``gbellmf`` [a b c].
- ``[Rules]``: ``i1 i2 ..., o1 o2 ... (weight) : connective`` with 1-based set
  indices, ``0`` = don't care / no consequent.

What a ``.fis`` can say and the spec cannot is refused with the line named:
negative indices (NOT), weights other than 1, OR (connective 2) between two or
more antecedents (an OR rule with a single antecedent is the same rule as an AND
one and is accepted), other membership types, Sugeno systems, ``probor``
aggregation. Names that are not identifiers (``'very good'``) become
identifiers (``very_good``). The float resolution is not part of a ``.fis``:
it is :data:`octofuzz.golden.spec_loader.DEFAULT_RESOLUTION` (MATLAB's ``evalfis``
samples 101 points by default).

Writing (:func:`dumps_fis`) produces a file MATLAB's ``readfis`` accepts;
singleton sets have no Mamdani ``.fis`` equivalent and are refused.
"""

from __future__ import annotations

import math
import re

from octofuzz.golden.errors import SpecError
from octofuzz.golden.names import clean_identifier
from octofuzz.golden.spec import FisSpec, FuzzySet, Variable
from octofuzz.golden.spec_loader import DEFAULT_RESOLUTION, MAX_MAGNITUDE, spec_from_mapping
from octofuzz.golden.spec_toml import spec_to_mapping

__all__ = ["parse_fis", "dumps_fis"]

_MF_TO_SHAPE = {
    "trimf": "triangle",
    "trapmf": "trapezoid",
    "gaussmf": "gaussian",
    "gbellmf": "gbell",
}
_SHAPE_TO_MF = {v: k for k, v in _MF_TO_SHAPE.items()}
_SYSTEM_METHODS = {
    "andmethod": ("and", ("min", "prod")),
    "impmethod": ("implication", ("min", "prod")),
    "aggmethod": ("aggregation", ("max", "sum")),
    "defuzzmethod": ("defuzz", ("centroid", "bisector", "mom", "som", "lom")),
}
_RULE_RE = re.compile(
    r"^\s*(?P<ante>[-\d\s.]+?)\s*,\s*(?P<cons>[-\d\s.]+?)\s*"
    r"\(\s*(?P<weight>[-+\d.eE]+)\s*\)\s*:\s*(?P<conn>\d+)\s*$"
)
_MF_RE = re.compile(
    r"^\s*'(?P<name>[^']*)'\s*:\s*'(?P<type>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]\s*$"
)


class _Lines:
    def __init__(self, label: str):
        self.label = label

    def fail(self, line_no: int, reason: str) -> SpecError:
        return SpecError(f"{self.label}: line {line_no}: {reason}")


def _identifier(text: str) -> str:
    return clean_identifier(text.strip())


def _unquote(ctx: _Lines, line_no: int, text: str) -> str:
    """``'text'`` -> ``text``; a value with an unbalanced quote is refused."""
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == "'":
        inner = text[1:-1]
    else:
        inner = text
    if "'" in inner:
        raise ctx.fail(line_no, f"unterminated or stray quote in {text[:60]!r}")
    return inner


def _numbers(ctx: _Lines, line_no: int, text: str, what: str) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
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
        line = raw.split("%", 1)[0].strip() if not raw.lstrip().startswith("[") else raw.strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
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


def _variable(ctx: _Lines, section: str, line_no: int, entries) -> tuple[dict, list[int]]:
    keys = {key.lower(): (n, value) for n, key, value in entries}
    for required in ("name", "range"):
        if required not in keys:
            raise ctx.fail(line_no, f"[{section}] has no {required.capitalize()}=")
    n, rng = keys["range"]
    bounds = _numbers(ctx, n, rng.strip("[] "), "Range")
    if len(bounds) != 2:
        raise ctx.fail(n, f"Range needs [lo hi], got {rng!r}")
    if not bounds[0] < bounds[1]:
        raise ctx.fail(n, f"empty or reversed Range {rng} (need lo < hi)")
    from octofuzz.golden.spec_loader import _Ctx, check_span

    check_span(_Ctx(ctx.label), f"line {n}: Range", *bounds)
    sets: dict[str, list] = {}
    mf_lines = []
    mfs = sorted(
        (
            (int(k[2:]), n, v)
            for n, k, v in entries
            if k.lower().startswith("mf") and k[2:].isdigit()
        ),
        key=lambda t: t[0],
    )
    for expected, (index, n, value) in enumerate(mfs, start=1):
        if index != expected:
            raise ctx.fail(n, f"MF{index}: expected MF{expected} (MFs must be numbered 1..N)")
        match = _MF_RE.match(value)
        if not match:
            raise ctx.fail(n, f"MF{index}: expected 'name':'type',[params], got {value!r}")
        mf_type = match["type"].strip()
        if mf_type not in _MF_TO_SHAPE:
            raise ctx.fail(
                n,
                f"MF{index}: membership type {mf_type!r} is not supported "
                f"(supported: {', '.join(_MF_TO_SHAPE)})",
            )
        params = _numbers(ctx, n, match["params"], f"MF{index}")
        if mf_type == "gaussmf" and len(params) == 2:
            params = [params[1], params[0]]  # MATLAB [sigma mean] -> spec (mean, sigma)
        name = _identifier(match["name"])
        if name in sets:
            raise ctx.fail(n, f"MF{index}: duplicate set name {name!r}")
        sets[name] = [_MF_TO_SHAPE[mf_type], *params]
        mf_lines.append(n)
    if "nummfs" in keys:
        n, count = keys["nummfs"]
        if count.strip() != str(len(sets)):
            raise ctx.fail(n, f"NumMFs={count} but {len(sets)} MF lines follow")
    if not sets:
        raise ctx.fail(line_no, f"[{section}] has no MF lines")
    var = {
        "name": _identifier(_unquote(ctx, keys["name"][0], keys["name"][1])),
        "unit": "",
        "range": bounds,
        "sets": sets,
    }
    return var, mf_lines


def _check_sets(ctx: _Lines, var: dict, mf_lines: list[int]) -> None:
    """Run the spec's set checks now, so an error names the .fis line."""
    from octofuzz.golden.spec_loader import _Ctx, _fuzzy_set  # shared validation, file-local labels

    lo, hi = var["range"]
    for (name, value), n in zip(var["sets"].items(), mf_lines, strict=True):
        _fuzzy_set(_Ctx(ctx.label), f"line {n}", name, value, hi - lo)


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
    if any(v < 0 for v in ante_i + cons_i):
        raise ctx.fail(line_no, "rule uses NOT (negative set index): not supported by the spec")
    if weight != 1.0:
        raise ctx.fail(line_no, f"rule weight {match['weight']} is not supported (only 1)")
    if match["conn"] not in ("1", "2"):
        raise ctx.fail(line_no, f"rule connective {match['conn']} (expected 1 = AND or 2 = OR)")
    if match["conn"] == "2" and sum(v != 0 for v in ante_i) > 1:
        raise ctx.fail(
            line_no,
            "OR rule (connective 2) with several antecedents: not supported "
            "by the spec (split it into one rule per antecedent)",
        )
    for k, v in enumerate(ante_i):
        if v > len(in_sets[k]):
            raise ctx.fail(
                line_no, f"rule: input {k + 1} has no set {v} (it has {len(in_sets[k])})"
            )
    for k, v in enumerate(cons_i):
        if v > len(out_sets[k]):
            raise ctx.fail(
                line_no, f"rule: output {k + 1} has no set {v} (it has {len(out_sets[k])})"
            )
    cells = [in_sets[k][v - 1] if v else "-" for k, v in enumerate(ante_i)]
    cells += [out_sets[k][v - 1] if v else "-" for k, v in enumerate(cons_i)]
    return cells


def parse_fis(data: bytes, *, label: str, source: str = "", source_sha256: str = "") -> FisSpec:
    """Parse the bytes of a Mamdani ``.fis`` file; ``label`` names it in errors."""
    ctx = _Lines(label)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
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
    fis: dict = {
        "name": system.get("name", (sys_line, "fis"))[1] or "fis",
        "resolution": DEFAULT_RESOLUTION,
    }
    n, kind = system.get("type", (sys_line, "mamdani"))
    if kind.lower() != "mamdani":
        raise ctx.fail(n, f"Type={kind!r}: only Mamdani systems are supported")
    for key, (field, allowed) in _SYSTEM_METHODS.items():
        if key in system:
            n, value = system[key]
            if value not in allowed:
                raise ctx.fail(
                    n,
                    f"{spelling[key]}={value!r} is not supported (supported: {', '.join(allowed)})",
                )
            fis[field] = value
    inputs, outputs = [], []
    for kind_name, target in (("input", inputs), ("output", outputs)):
        k = 1
        while f"{kind_name}{k}" in by_name:
            name, line_no, entries = by_name[f"{kind_name}{k}"]
            var, mf_lines = _variable(ctx, name, line_no, entries)
            _check_sets(ctx, var, mf_lines)
            target.append(var)
            k += 1
        count_key = f"num{kind_name}s"
        if count_key in system and system[count_key][1] != str(len(target)):
            raise ctx.fail(
                system[count_key][0],
                f"Num{kind_name.capitalize()}s="
                f"{system[count_key][1]} but {len(target)} [{kind_name.capitalize()}N] "
                "sections found",
            )
    if not inputs or not outputs:
        raise ctx.fail(sys_line, "needs at least one [Input1] and one [Output1]")
    if "rules" not in by_name:
        raise ctx.fail(sys_line, "no [Rules] section")
    in_sets = [list(v["sets"]) for v in inputs]
    out_sets = [list(v["sets"]) for v in outputs]
    rows = [
        _rule(ctx, n, line, len(inputs), len(outputs), in_sets, out_sets)
        for n, _, line in by_name["rules"][2]
    ]
    if "numrules" in system and system["numrules"][1] != str(len(rows)):
        raise ctx.fail(
            system["numrules"][0],
            f"NumRules={system['numrules'][1][:20]} but {len(rows)} rule lines follow [Rules]",
        )
    doc = {
        "fis": fis,
        "inputs": inputs,
        "outputs": outputs,
        "rules": {"columns": [v["name"] for v in inputs + outputs], "rows": rows},
    }
    return spec_from_mapping(doc, label=label, source=source, source_sha256=source_sha256)


def _vector(values) -> str:
    return "[" + " ".join(f"{float(v):.17g}" for v in values) + "]"


def _mf_params(fs: FuzzySet) -> tuple[float, ...]:
    if fs.shape == "gaussian":
        return (fs.params[1], fs.params[0])
    return fs.params


def _fis_variable(kind: str, index: int, var: Variable) -> list[str]:
    lines = [
        f"[{kind}{index}]",
        f"Name='{var.name}'",
        f"Range={_vector((var.lo, var.hi))}",
        f"NumMFs={len(var.sets)}",
    ]
    for k, fs in enumerate(var.sets, start=1):
        if fs.shape not in _SHAPE_TO_MF:
            raise SpecError(
                f"{var.name}.{fs.name}: {fs.shape} sets have no MATLAB Mamdani .fis equivalent"
            )
        lines.append(f"MF{k}='{fs.name}':'{_SHAPE_TO_MF[fs.shape]}',{_vector(_mf_params(fs))}")
    return [*lines, ""]


def dumps_fis(spec: FisSpec) -> str:
    """The spec as MATLAB ``.fis`` text (refuses singleton sets)."""
    spec_to_mapping(spec)  # fails early on a malformed spec object
    lines = [
        "[System]",
        f"Name='{spec.name}'",
        "Type='mamdani'",
        "Version=2.0",
        f"NumInputs={len(spec.inputs)}",
        f"NumOutputs={len(spec.outputs)}",
        f"NumRules={len(spec.rules)}",
        f"AndMethod='{spec.and_method}'",
        "OrMethod='max'",
        f"ImpMethod='{spec.implication}'",
        f"AggMethod='{spec.aggregation}'",
        f"DefuzzMethod='{spec.defuzz}'",
        "",
    ]
    for k, var in enumerate(spec.inputs, start=1):
        lines += _fis_variable("Input", k, var)
    for k, var in enumerate(spec.outputs, start=1):
        lines += _fis_variable("Output", k, var)
    lines.append("[Rules]")
    for rule in spec.rules:
        ante = " ".join(str(0 if s is None else s + 1) for s in rule.antecedents)
        cons = " ".join(str(0 if s is None else s + 1) for s in rule.consequents)
        lines.append(f"{ante}, {cons} (1) : 1")
    return "\n".join(lines) + "\n"
