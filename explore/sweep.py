# SPDX-License-Identifier: MIT
"""Word-width exploration: sweeps over fixed-point configs, Pareto front, error-budget search.

A sweep varies named parameters of a base config (``--vary input.width=8:16``) and, for every
combination, builds the config (accumulators always sized to the exact worst case of the spec,
:func:`variant_doc`), measures its error against the float reference with
:func:`octofuzz.golden.fixed.quant.quant_errors` and, when an estimator is given
(:class:`octofuzz.explore.resources.ResourceEstimator`), its resources.
Each row is appended to a CSV as soon as it is known, so an interrupted sweep keeps its rows and a
rerun with the same arguments resumes where it stopped (rows are keyed by the sweep's setup hash and
the parameter values).

Parameters (``PARAMETERS``): ``input.width`` / ``input.frac`` (every input; integer bits = the
fewest that hold the input's range), ``membership.width`` / ``membership.frac`` (``uQ1.F``),
``strength.width`` / ``strength.frac`` (``uQ1.G``; follows the membership format unless varied),
``output.width`` / ``output.frac`` (every output, integer bits from its range), ``samples`` and
``lanes`` (centroid), ``architecture``, ``membership_unit`` (``rom`` | ``pwl``), ``rounding``
(every operation) and ``rounding.<op>``.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import io
import itertools
import json
import math
import re
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from octofuzz.golden.errors import ConfigError, UserError
from octofuzz.golden.fixed.config import ARCHITECTURES, MEMBERSHIP_UNITS, parse_fixed_config
from octofuzz.golden.fixed.constants import build_constants
from octofuzz.golden.fixed.quant import QuantReport, quant_errors
from octofuzz.golden.qformat import MAX_WIDTH, ROUNDING_MODES, QFormat
from octofuzz.golden.source_digest import python_sources_digest
from octofuzz.golden.spec import FisSpec
from octofuzz.golden.spec_source import load_source

__all__ = [
    "PARAMETERS",
    "DEVICE_XC7Z020",
    "Axis",
    "Budget",
    "SweepRow",
    "parse_vary",
    "parse_budget",
    "load_base_doc",
    "variant_doc",
    "make_config",
    "combinations",
    "sweep",
    "measure_point",
    "read_rows",
    "device_cost",
    "device_overflows",
    "pareto_front",
    "minimal_candidates",
    "size_order",
    "combination_count",
    "check_resumable",
    "config_toml",
    "write_config",
    "format_table",
]

_ROUNDING_OPS = ("constants", "and_prod", "strength", "implication", "divide", "linear")
PARAMETERS: dict[str, str] = {
    "input.width": "bits of every input word (sign included); integer bits from the range",
    "input.frac": "fractional bits of every input word",
    "membership.width": "bits of the membership degree uQ1.F (= 1 + F)",
    "membership.frac": "fractional bits F of the membership degree",
    "strength.width": "bits of the rule strength uQ1.G (default: follows membership)",
    "strength.frac": "fractional bits G of the rule strength",
    "output.width": "bits of every output word (sign included); integer bits from the range",
    "output.frac": "fractional bits of every output word",
    "samples": "centroid: output sample points M",
    "lanes": "centroid: samples per clock (must divide M; default the base's, or the largest "
    "divisor of M not above it)",
    "architecture": "centroid | wavg | sugeno (a Sugeno spec)",
    "membership_unit": "rom | pwl (default: rom up to 12-bit inputs, pwl above)",
    "rounding": "every rounding mode at once: truncate | half-up | half-even",
    **{f"rounding.{op}": f"rounding of {op}" for op in _ROUNDING_OPS},
}
_INT_PARAMS = {k for k in PARAMETERS if k.endswith((".width", ".frac"))} | {"samples", "lanes"}

#: Resources of the Zynq-7000 xc7z020 (cost = summed fraction of the device used).
DEVICE_XC7Z020 = {"lut": 53_200, "ff": 106_400, "dsp48e1": 220, "ramb36": 140}


@dataclass(frozen=True)
class Axis:
    """One ``--vary`` parameter and its values, in sweep order."""

    name: str
    values: tuple


#: Values an integer parameter may take in a sweep (the fixed-point config's own limits are
#: checked per config; these keep a typo such as 1000000000000 from allocating anything).
INT_PARAM_RANGES = {"samples": (2, 65536), "lanes": (1, 65536)}
_WIDTH_RANGE = (1, MAX_WIDTH)  # the widest word golden/qformat.py models
_FRAC_RANGE = (0, MAX_WIDTH)
#: Most values one ``--vary`` axis may list.
MAX_AXIS_VALUES = 4096


def _int_range(name: str) -> tuple[int, int]:
    if name in INT_PARAM_RANGES:
        return INT_PARAM_RANGES[name]
    return _WIDTH_RANGE if name.endswith(".width") else _FRAC_RANGE


def _int_values(name: str, text: str) -> tuple[int, ...]:
    m = re.fullmatch(r"\s*(-?\d{1,20})\s*:\s*(-?\d{1,20})\s*(?::\s*(\d{1,20})\s*)?", text)
    try:
        if m:
            lo, hi, step = int(m.group(1)), int(m.group(2)), int(m.group(3) or 1)
            if step < 1 or hi < lo:
                raise ValueError
            values = range(lo, hi + 1, step)  # a range: its length is known before any list
        else:
            items = text.split(",")
            if len(items) > MAX_AXIS_VALUES or any(len(v.strip()) > 20 for v in items):
                raise ValueError
            values = [int(v) for v in items]
    except ValueError:
        raise UserError(
            f"--vary {name}={text}: expected LO:HI[:STEP] (inclusive) or a comma list of integers"
        ) from None
    a, b = _int_range(name)
    if len(values) > MAX_AXIS_VALUES:
        raise UserError(f"--vary {name}={text}: {len(values)} values, at most {MAX_AXIS_VALUES}")
    bad = [v for v in (min(values), max(values)) if not a <= v <= b]
    if bad:
        raise UserError(f"--vary {name}={text}: {bad[0]} is outside {a}..{b}")
    return tuple(values)


def parse_vary(text: str) -> Axis:
    """``NAME=LO:HI[:STEP]`` (inclusive) or ``NAME=V1,V2,...`` -> :class:`Axis`."""
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not values.strip():
        raise UserError(f"--vary {text}: expected NAME=VALUES, e.g. input.width=8:16")
    if name not in PARAMETERS:
        raise UserError(
            f"--vary {text}: unknown parameter {name!r} (known: {', '.join(PARAMETERS)})"
        )
    if name in _INT_PARAMS:
        vals: tuple = _int_values(name, values)
    else:
        vals = tuple(v.strip() for v in values.split(","))
        allowed = {"architecture": ARCHITECTURES, "membership_unit": MEMBERSHIP_UNITS}.get(
            name, ROUNDING_MODES
        )
        for v in vals:
            if v not in allowed:
                raise UserError(f"--vary {text}: {v!r} is not one of {', '.join(allowed)}")
    if len(set(vals)) != len(vals):
        raise UserError(f"--vary {text}: a value is repeated")
    return Axis(name, vals)


@dataclass(frozen=True)
class Budget:
    """Largest allowed max |error| on every output: in the outputs' unit or in % of range."""

    value: float
    unit: str  # an output unit such as "rpm", or "%"
    text: str

    def limit(self, span: float) -> float:
        """The budget in the output's unit for an output of range ``span``."""
        return self.value * span / 100.0 if self.unit == "%" else self.value

    def met_by(self, report: QuantReport) -> bool:
        return all(o.max_abs <= self.limit(o.span) for o in report.outputs)


def parse_budget(text: str, spec: FisSpec) -> Budget:
    """``1rpm`` (the outputs' unit) or ``0.1%`` (of each output's range)."""
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?\d+)?)\s*(%|[A-Za-z/_]+)\s*", text)
    if not m:
        raise UserError(
            f"--budget {text}: expected a positive number and a unit, e.g. 1rpm or 0.1%"
        )
    value, unit = float(m.group(1)), m.group(2)
    if value <= 0:
        raise UserError(f"--budget {text}: must be positive")
    if unit != "%":
        units = sorted({v.unit for v in spec.outputs})
        if len(units) != 1 or unit.lower() != units[0].lower():
            raise UserError(
                f"--budget {text}: unit {unit!r} is not the outputs' unit "
                f"({', '.join(units)}); give the budget in that unit or in %"
            )
        unit = units[0]
    return Budget(value, unit, text.strip())


def load_base_doc(path_or_name) -> tuple[dict, Path]:
    """The base config's TOML document (a file or built-in config name) and its path."""
    src = load_source(path_or_name, "config")
    return src.toml(), src.path


def _range_format(signed: bool, width: int, lo: float, hi: float) -> QFormat | None:
    """The format of ``width`` bits with the fewest integer bits that holds ``[lo, hi]``."""
    for int_bits in range(0, width - int(signed) + 1):
        fmt = QFormat(signed, int_bits, width - int(signed) - int_bits)
        if fmt.holds(lo) and fmt.holds(hi):
            return fmt
    return None


def _span(var) -> tuple[float, float]:
    """The values a word of ``var`` must hold: its range, widened by the constants of a
    Sugeno output (a level may lie outside the range; the fixed model refuses a format
    that cannot hold it)."""
    lo, hi = var.lo, var.hi
    for fs in var.sets:
        if fs.shape == "constant":
            lo, hi = min(lo, fs.params[0]), max(hi, fs.params[0])
    return lo, hi


def _word_formats(
    variables, base_fmt: QFormat, width: int | None, frac: int | None, what: str
) -> list[QFormat]:
    out = []
    for var in variables:
        lo, hi = _span(var)
        signed = base_fmt.signed or lo < 0
        if frac is not None:
            fmt = None
            for int_bits in range(0, MAX_WIDTH):
                cand = QFormat(signed, int_bits, frac)
                if cand.holds(lo) and cand.holds(hi):
                    fmt = cand
                    break
        else:
            fmt = _range_format(signed, width, lo, hi)
        if fmt is None:
            raise ConfigError(
                f"{what}: {width} bits cannot hold the range [{lo:g}, {hi:g}] of {var.name!r}"
            )
        out.append(fmt)
    return out


def _set_word_formats(formats: dict, key: str, plural: str, variables, fmts) -> None:
    formats.pop(plural, None)
    if len({str(f) for f in fmts}) == 1:
        formats[key] = str(fmts[0])
    else:
        formats.pop(key, None)
        formats[plural] = {v.name: str(f) for v, f in zip(variables, fmts, strict=True)}


def _base_word_format(formats: dict, key: str, plural: str, name: str) -> QFormat:
    text = formats.get(plural, {}).get(name, formats.get(key))
    return QFormat.parse(text) if text else QFormat(True, 0, 0)


def _largest_divisor_at_most(n: int, limit: int) -> int:
    return max(d for d in range(1, max(1, min(n, limit)) + 1) if n % d == 0)


def variant_doc(base: dict, spec: FisSpec, assignment: dict) -> dict:
    """The base TOML document with ``assignment`` ({parameter: value}) applied.

    Accumulator widths are replaced by the exact minimum for the resulting formats (so a swept
    config is always valid and as narrow as the model allows). Raises :class:`ConfigError`
    for an impossible combination (e.g. strength wider than membership).
    """
    doc = copy.deepcopy(base)
    fixed = doc.setdefault("fixed", {})
    formats = doc.setdefault("formats", {})
    a = dict(assignment)
    if "architecture" in a:
        fixed["architecture"] = a["architecture"]
    if "membership_unit" in a:
        fixed["membership_unit"] = a["membership_unit"]
    arch = fixed.get("architecture")
    for what, key, plural, variables in (
        ("input", "input", "inputs", spec.inputs),
        ("output", "output", "outputs", spec.outputs),
    ):
        width, frac = a.get(f"{what}.width"), a.get(f"{what}.frac")
        if width is None and frac is None:
            continue
        if width is not None and frac is not None:
            raise ConfigError(f"{what}.width and {what}.frac: vary one of them, not both")
        base_fmt = _base_word_format(formats, key, plural, variables[0].name)
        fmts = _word_formats(
            variables,
            base_fmt,
            width,
            frac,
            f"{what}.width={width}" if width is not None else f"{what}.frac={frac}",
        )
        _set_word_formats(formats, key, plural, variables, fmts)
    for what in ("membership", "strength"):
        width, frac = a.get(f"{what}.width"), a.get(f"{what}.frac")
        if width is not None and frac is not None:
            raise ConfigError(f"{what}.width and {what}.frac: vary one of them, not both")
        if width is not None:
            if width < 2:
                raise ConfigError(f"{what}.width={width}: needs >= 2 bits (uQ1.F)")
            formats[what] = f"uQ1.{width - 1}"
        elif frac is not None:
            formats[what] = f"uQ1.{frac}"
        elif what == "strength" and ("membership.width" in a or "membership.frac" in a):
            # strength follows the membership format unless it is varied itself
            formats["strength"] = formats["membership"]
    strength_frac = QFormat.parse(formats["strength"]).frac_bits
    if strength_frac > QFormat.parse(formats["membership"]).frac_bits:
        raise ConfigError(
            f"strength {formats['strength']} is finer than membership {formats['membership']}"
        )
    rounding = doc.setdefault("rounding", {})
    if "rounding" in a:
        for op in _ROUNDING_OPS:
            rounding[op] = a["rounding"]
    for op in _ROUNDING_OPS:
        if f"rounding.{op}" in a:
            rounding[op] = a[f"rounding.{op}"]
    if arch != "centroid":
        if "samples" in a or "lanes" in a:
            raise ConfigError("samples/lanes apply to architecture 'centroid' only")
        doc.pop("centroid", None)
    else:
        cen = doc.setdefault("centroid", {})
        if "samples" in a:
            cen["samples"] = a["samples"]
        if "samples" not in cen:
            raise ConfigError("architecture 'centroid' needs samples (vary samples=...)")
        if "lanes" in a:
            cen["lanes"] = a["lanes"]
        else:
            cen["lanes"] = _largest_divisor_at_most(cen["samples"], cen.get("lanes", 1))
    doc["accumulators"] = {"numerator_bits": MAX_WIDTH, "denominator_bits": MAX_WIDTH - 2}
    config = parse_fixed_config(doc, spec, label="<sweep>")
    c = build_constants(spec, config)
    doc["accumulators"] = {
        "numerator_bits": int(max(c.numerator_bound)).bit_length() + 1,
        "denominator_bits": max(1, int(c.denominator_bound).bit_length()),
    }
    return doc


def _tag(assignment: dict) -> str:
    short = {
        "input.width": "i",
        "input.frac": "if",
        "membership.width": "m",
        "membership.frac": "mf",
        "strength.width": "s",
        "strength.frac": "sf",
        "output.width": "o",
        "output.frac": "of",
        "samples": "M",
        "lanes": "L",
    }
    parts = []
    for k, v in assignment.items():
        if k in short:
            parts.append(f"{short[k]}{v}")
        else:
            parts.append(str(v))
    return "-".join(parts)


def make_config(spec: FisSpec, base: dict, assignment: dict, *, name: str | None = None):
    """``(FixedConfig, doc)`` of one sweep point; ``name`` defaults to spec + parameter tag."""
    doc = variant_doc(base, spec, assignment)
    doc["fixed"]["name"] = name or (
        f"{spec.name}-{_tag(assignment)}" if assignment else doc["fixed"].get("name", spec.name)
    )
    label = f"<sweep {doc['fixed']['name']}>"
    return parse_fixed_config(doc, spec, label=label, default_name=doc["fixed"]["name"]), doc


#: Most configs one sweep may hold (its list of assignments is built in memory).
MAX_COMBINATIONS = 10_000_000


def combination_count(axes: Iterable[Axis]) -> int:
    """How many configs :func:`combinations` would give (without building them)."""
    return math.prod(len(a.values) for a in axes)


def combinations(axes: Iterable[Axis]) -> list[dict]:
    """Every combination of the axes' values (the last axis varies fastest)."""
    axes = list(axes)
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise UserError("--vary: a parameter is given twice")
    n = combination_count(axes)
    if n > MAX_COMBINATIONS:
        raise UserError(f"--vary: {n:,} configs in the sweep, at most {MAX_COMBINATIONS:,}")
    return [
        dict(zip(names, vals, strict=True)) for vals in itertools.product(*(a.values for a in axes))
    ]


# ------------------------------------------------------------------------------- sweep rows

_RESOURCE_COLUMNS = (
    "lut",
    "ff",
    "dsp48e1",
    "ramb18",
    "ramb36",
    "carry4",
    "fmax_mhz_est",
    "latency",
    "ii",
)


@dataclass
class SweepRow:
    """One sweep point: its parameters, measured error and (optional) resource estimate."""

    params: dict
    config: str = ""
    architecture: str = ""
    status: str = "ok"  # "ok" or "invalid: reason"
    max_abs: dict = field(default_factory=dict)  # output -> max |error| (output unit)
    max_pct: dict = field(default_factory=dict)  # output -> max |error| (% of range)
    worst_rms_pct: float = math.nan
    worst_p999_pct: float = math.nan
    budget_ok: str = ""  # "yes" | "no" | ""
    resources: dict = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def worst_max_pct(self) -> float:
        return max(self.max_pct.values()) if self.max_pct else math.nan

    @property
    def worst_max_abs(self) -> float:
        return max(self.max_abs.values()) if self.max_abs else math.nan

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def _columns(param_names, output_names) -> list[str]:
    return [
        "setup",
        *param_names,
        "config",
        "architecture",
        "status",
        "worst_max",
        "worst_max_pct",
        "worst_rms_pct",
        "worst_p999_pct",
        *(f"{o}_max" for o in output_names),
        "budget_ok",
        *_RESOURCE_COLUMNS,
        "seconds",
    ]


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _row_dict(row: SweepRow, setup: str, output_names) -> dict:
    d = {
        "setup": setup,
        **{k: v for k, v in row.params.items()},
        "config": row.config,
        "architecture": row.architecture,
        "status": row.status,
        "worst_max": row.worst_max_abs,
        "worst_max_pct": row.worst_max_pct,
        "worst_rms_pct": row.worst_rms_pct,
        "worst_p999_pct": row.worst_p999_pct,
        "budget_ok": row.budget_ok,
        "seconds": round(row.seconds, 2),
    }
    for o in output_names:
        d[f"{o}_max"] = row.max_abs.get(o)
    for k in _RESOURCE_COLUMNS:
        d[k] = row.resources.get(k)
    return {k: _fmt(v) for k, v in d.items()}


def _parse_value(name: str, text: str):
    return int(text) if name in _INT_PARAMS else text


def read_rows(csv_path, param_names, spec: FisSpec, *, setup: str | None = None) -> list[SweepRow]:
    """Rows of a sweep CSV (those of ``setup`` only, when given); [] if the file is missing."""
    path = Path(csv_path)
    if not path.exists():
        return []
    outs = list(spec.output_names)
    rows = []
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            if reader.fieldnames != _columns(param_names, outs):
                return []
            for d in reader:
                if setup is not None and d.get("setup") != setup:
                    continue
                row = _parse_row(d, param_names, spec)
                if row is not None:
                    rows.append(row)
    except IsADirectoryError:
        raise UserError(f"{path}: is a folder, not a sweep CSV") from None
    except UnicodeDecodeError as exc:
        raise UserError(
            f"{path}: not UTF-8 text (byte {exc.start}); remove it or run with --fresh"
        ) from None
    except csv.Error as exc:
        raise UserError(f"{path}: not a sweep CSV ({exc}); remove it or run with --fresh") from None
    except OSError as exc:
        raise UserError(f"{path}: cannot read: {exc.strerror or exc}") from None
    return rows


def _parse_row(d: dict, param_names, spec: FisSpec) -> SweepRow | None:
    """One CSV row as a :class:`SweepRow`; None for a row to measure again (cut short by an
    interrupted write, edited, or holding a non-finite error)."""
    if None in d or any(v is None for v in d.values()):
        return None  # too many or too few cells: a truncated or edited line
    spans = {v.name: v.hi - v.lo for v in spec.outputs}
    try:
        row = SweepRow(
            params={n: _parse_value(n, d[n]) for n in param_names},
            config=d["config"],
            architecture=d["architecture"],
            status=d["status"],
            budget_ok=d["budget_ok"],
            seconds=float(d["seconds"] or 0),
        )
        for o in spec.output_names:
            if d[f"{o}_max"]:
                row.max_abs[o] = float(d[f"{o}_max"])
                row.max_pct[o] = 100.0 * row.max_abs[o] / spans[o]
        row.worst_rms_pct = float(d["worst_rms_pct"] or "nan")
        row.worst_p999_pct = float(d["worst_p999_pct"] or "nan")
        for k in _RESOURCE_COLUMNS:
            if d[k]:
                row.resources[k] = float(d[k]) if k == "fmax_mhz_est" else int(d[k])
    except (ValueError, KeyError):
        return None
    measured = [*row.max_abs.values()] + (
        [row.worst_rms_pct, row.worst_p999_pct] if row.max_abs else []
    )
    if not all(math.isfinite(v) for v in measured + [row.seconds, *row.resources.values()]):
        return None  # e.g. a "nan" cell: measured again, never reported
    return row


def _golden_digest() -> str:
    """SHA-256 of golden/'s and explore/'s Python sources: the code that computes a row's
    errors (the bit-accurate model and this sweep)."""
    rooms = Path(__file__).resolve().parents[1]
    return python_sources_digest(rooms, ["golden", "explore"], recursive=True)


def _setup_hash(
    spec: FisSpec,
    base: dict,
    grid: int,
    screen: int | None,
    budget: Budget | None,
    extra: str = "",
) -> str:
    """Key of the rows a resumed sweep may reuse: same spec, base, grid, screen, budget, the
    same golden/ code and ``extra`` (the caller's, e.g. the RTL generator's digest)."""
    doc = {
        "spec": repr(spec),
        "base": base,
        "grid": grid,
        "screen": screen,
        "budget": None if budget is None else [budget.value, budget.unit],
        "golden": _golden_digest(),
        "extra": extra,
    }
    return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _append(path: Path, columns: list[str], row: dict) -> None:
    new = not path.exists() or path.stat().st_size == 0
    with path.open("a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        if new:
            writer.writeheader()
        writer.writerow(row)
        fh.flush()


def check_resumable(csv_path, param_names, spec: FisSpec) -> None:
    """Refuse (UserError naming the file) a sweep CSV that cannot be resumed, before a run."""
    _prepare_csv(Path(csv_path), _columns(list(param_names), list(spec.output_names)), dry=True)
    read_rows(csv_path, param_names, spec)


def _prepare_csv(path: Path, columns: list[str], *, dry: bool = False) -> None:
    """Resume an existing CSV only if it has this sweep's columns (else refuse: it is another
    sweep's record); cut a last line an interrupted write left without its newline (that row
    is measured again)."""
    if not path.exists():
        return
    if not path.is_file():
        raise UserError(f"{path}: is not a regular file; remove it or give another --out")
    data = path.read_bytes()
    try:
        header = next(csv.reader(io.StringIO(data.decode("utf-8"))), None)
    except UnicodeDecodeError as exc:
        raise UserError(
            f"{path}: not UTF-8 text (byte {exc.start}); remove it or run with --fresh"
        ) from None
    except csv.Error as exc:
        raise UserError(f"{path}: not a sweep CSV ({exc}); remove it or run with --fresh") from None
    if header != columns:
        raise UserError(
            f"{path}: holds another sweep's columns ({', '.join((header or [])[:4])}...); "
            "run with --fresh to replace it, or give another --out"
        )
    if data and not data.endswith(b"\n") and not dry:
        with path.open("r+b") as fh:
            fh.truncate(data.rfind(b"\n") + 1)


def sweep(
    spec: FisSpec,
    base: dict,
    assignments: list[dict],
    *,
    csv_path,
    grid: int = 601,
    estimate: Callable | None = None,
    budget: Budget | None = None,
    screen: int | None = None,
    estimate_if: Callable[[SweepRow], bool] | None = None,
    prune: bool = False,
    progress: Callable[[int, int, SweepRow], None] | None = None,
    setup_extra: str = "",
    backend=None,
) -> list[SweepRow]:
    """Measure every assignment; append each row to ``csv_path`` as soon as it is done.

    ``grid`` points per input (as ``octofuzz quant``); with ``budget`` and ``screen``, a point is
    first measured on a ``screen``-point grid whose points are a subset of the full grid (so a
    failure there is a failure on the full grid) and only measured fully if it passes.
    ``estimate(config) -> dict`` adds resources (to every valid row, or to those for which
    ``estimate_if(row)`` is true). Rows already in the CSV for the same setup (spec, base,
    grid, screen, budget, golden/ and explore/ sources, the estimator's ``setup_key`` (the RTL
    generator's digest) and ``setup_extra``) are reused (resume); a ``KeyboardInterrupt``
    leaves every finished row in the file.

    ``prune`` (budget searches): points are visited from the narrowest up (:func:`size_order`)
    and a point that is at least as wide in every width as a point already meeting the budget
    is not measured (status ``skipped: ...``): it cannot be a cheaper answer if resources never
    shrink when a width grows.

    ``backend`` (an :class:`octofuzz.sim.backends.Backend`): the points not in the CSV are
    measured there at once, :func:`measure_point` per task, each row appended as its task
    finishes (completion order; the returned list is in sweep order). Pruning needs the
    narrow points' answers first, so a backend measures every point (``prune`` is ignored).
    ``estimate`` and ``estimate_if`` must then pickle (a
    :class:`~octofuzz.explore.resources.ResourceEstimator` does).
    """
    if screen is not None and (screen < 2 or (grid - 1) % (screen - 1)):
        raise UserError(
            f"--screen {screen}: (grid - 1) = {grid - 1} must be a multiple of "
            f"(screen - 1) so that the screen's points lie on the full grid"
        )
    path = Path(csv_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(assignments[0]) if assignments else []
    outs = list(spec.output_names)
    columns = _columns(names, outs)
    extra = " ".join(filter(None, [getattr(estimate, "setup_key", ""), setup_extra]))
    setup = _setup_hash(spec, base, grid, screen, budget, extra)
    _prepare_csv(path, columns)
    done = {
        tuple(str(r.params[n]) for n in names): r for r in read_rows(path, names, spec, setup=setup)
    }
    rows: list[SweepRow] = []
    total = len(assignments)
    if backend is not None:
        return _sweep_on(
            backend,
            spec,
            base,
            assignments,
            done=done,
            names=names,
            path=path,
            columns=columns,
            setup=setup,
            grid=grid,
            estimate=estimate,
            budget=budget,
            screen=screen,
            estimate_if=estimate_if,
            progress=progress,
        )
    if prune:
        assignments = size_order(assignments)
    for k, assignment in enumerate(assignments, start=1):
        key = tuple(str(assignment[n]) for n in names)
        if key in done:
            row = done[key]
            rows.append(row)
            if progress:
                progress(k, total, row)
            continue
        t0 = time.monotonic()
        row = SweepRow(params=dict(assignment))
        wider = (
            _dominated_by(assignment, [r for r in rows if r.budget_ok == "yes"]) if prune else None
        )
        if wider is not None:
            row.status = f"skipped: as wide as {wider.config} (meets the budget) or wider"
            row.seconds = time.monotonic() - t0
            _append(path, columns, _row_dict(row, setup, outs))
            rows.append(row)
            if progress:
                progress(k, total, row)
            continue
        row = measure_point((spec, base, assignment, grid, budget, screen, estimate, estimate_if))
        _append(path, columns, _row_dict(row, setup, outs))
        rows.append(row)
        if progress:
            progress(k, total, row)
    return rows


def measure_point(item) -> SweepRow:
    """One sweep point ``(spec, base, assignment, grid, budget, screen, estimate,
    estimate_if)``: its config, errors and (optional) resources (a backend task)."""
    spec, base, assignment, grid, budget, screen, estimate, estimate_if = item
    t0 = time.monotonic()
    row = SweepRow(params=dict(assignment))
    try:
        config, _doc = make_config(spec, base, assignment)
    except ConfigError as exc:
        row.status = f"invalid: {exc}"
        config = None
    if config is not None:
        row.config, row.architecture = config.name, config.architecture
        report = None
        if budget is not None and screen is not None:
            quick = quant_errors(spec, config, points_per_input=screen)
            if not budget.met_by(quick):
                report, row.budget_ok = quick, "no"
                row.status = f"ok (screened on {screen} points per input)"
        if report is None:
            report = quant_errors(spec, config, points_per_input=grid)
            if budget is not None:
                row.budget_ok = "yes" if budget.met_by(report) else "no"
        _fill_errors(row, report)
        if estimate is not None and (estimate_if is None or estimate_if(row)):
            est = estimate(config)
            row.resources = {k: est[k] for k in _RESOURCE_COLUMNS}
    row.seconds = time.monotonic() - t0
    return row


def _sweep_on(backend, spec, base, assignments, *, done, names, path, columns, setup, **kw):
    outs = list(spec.output_names)
    total = len(assignments)
    keys = [tuple(str(a[n]) for n in names) for a in assignments]
    rows: dict[tuple, SweepRow] = {key: done[key] for key in keys if key in done}
    progress = kw.pop("progress")
    k = 0
    for key in keys:
        if key in rows:
            k += 1
            if progress:
                progress(k, total, rows[key])
    todo = [
        (spec, base, a, kw["grid"], kw["budget"], kw["screen"], kw["estimate"], kw["estimate_if"])
        for a, key in zip(assignments, keys, strict=True)
        if key not in rows
    ]
    for item, row in backend.map_unordered(measure_point, todo):
        key = tuple(str(item[2][n]) for n in names)
        _append(path, columns, _row_dict(row, setup, outs))
        rows[key] = row
        k += 1
        if progress:
            progress(k, total, row)
    return [rows[key] for key in keys]


def _split(params: dict) -> tuple[dict, tuple]:
    """(numeric widths, the other parameters) of a sweep point; lanes counts as 'other'."""
    num = {k: v for k, v in params.items() if k in _INT_PARAMS and k != "lanes"}
    cat = tuple(sorted((k, str(v)) for k, v in params.items() if k not in num))
    return num, cat


def _dominates(a: dict, b: dict) -> bool:
    """True when point ``a`` is at least as wide as ``b`` in every width (same others)."""
    anum, acat = _split(a)
    bnum, bcat = _split(b)
    return acat == bcat and all(anum[k] >= bnum[k] for k in anum)


def _dominated_by(assignment: dict, passing: list[SweepRow]) -> SweepRow | None:
    return next((r for r in passing if _dominates(assignment, r.params)), None)


def size_order(assignments: list[dict]) -> list[dict]:
    """Narrowest first: by the sum of each width's rank on its axis (stable)."""
    if not assignments:
        return []
    ranks = {}
    for name in assignments[0]:
        if name in _INT_PARAMS and name != "lanes":
            values = sorted({a[name] for a in assignments})
            ranks[name] = {v: i for i, v in enumerate(values)}
    return sorted(assignments, key=lambda a: sum(r[a[n]] for n, r in ranks.items()))


def _fill_errors(row: SweepRow, report: QuantReport) -> None:
    for o in report.outputs:
        row.max_abs[o.name] = o.max_abs
        row.max_pct[o.name] = o.pct(o.max_abs)
    row.worst_rms_pct = max(o.pct(o.rms) for o in report.outputs)
    row.worst_p999_pct = max(o.pct(o.p999) for o in report.outputs)


def add_estimates(spec: FisSpec, base: dict, rows: list[SweepRow], estimate: Callable) -> None:
    """Fill ``resources`` of ``rows`` (in place) with ``estimate(config)``."""
    for row in rows:
        config, _ = make_config(spec, base, row.params)
        est = estimate(config)
        row.resources = {k: est[k] for k in _RESOURCE_COLUMNS}


# ------------------------------------------------------------------------------- selection


def _ramb36_equivalent(resources: dict) -> float:
    """Block RAM in RAMB36 units (a RAMB18 is half of one)."""
    return resources.get("ramb36", 0) + 0.5 * resources.get("ramb18", 0)


def device_cost(resources: dict, device: dict = DEVICE_XC7Z020) -> float:
    """Summed fraction of the device: LUT, FF, DSP48E1 and block RAM (RAMB18 = half a RAMB36)."""
    bram = _ramb36_equivalent(resources)
    return (
        resources.get("lut", 0) / device["lut"]
        + resources.get("ff", 0) / device["ff"]
        + resources.get("dsp48e1", 0) / device["dsp48e1"]
        + bram / device["ramb36"]
    )


def device_overflows(resources: dict, device: dict = DEVICE_XC7Z020) -> list[str]:
    """What of ``resources`` exceeds ``device`` (``"RAMB36 153 > 140"``, ...); empty if it fits.

    Block RAM counts RAMB18 as half a RAMB36, as :func:`device_cost` does.
    """
    bram = _ramb36_equivalent(resources)
    used = {
        "LUT": (resources.get("lut", 0), device["lut"]),
        "FF": (resources.get("ff", 0), device["ff"]),
        "DSP48E1": (resources.get("dsp48e1", 0), device["dsp48e1"]),
        "RAMB36 (equivalent)": (bram, device["ramb36"]),
    }
    return [f"{name} {n:g} > {cap:g}" for name, (n, cap) in used.items() if n > cap]


def pareto_front(rows: list[SweepRow], cost: str = "lut") -> list[SweepRow]:
    """Rows not dominated in (``resources[cost]``, worst max |error| %), sorted by cost."""
    pts = [r for r in rows if r.resources.get(cost) is not None and not math.isnan(r.worst_max_pct)]
    pts.sort(key=lambda r: (r.resources[cost], r.worst_max_pct))
    front, best = [], math.inf
    for r in pts:
        if r.worst_max_pct < best:
            front.append(r)
            best = r.worst_max_pct
    return front


def minimal_candidates(rows: list[SweepRow]) -> list[SweepRow]:
    """Passing rows with no other passing row that is narrower or equal in every numeric
    parameter (same non-numeric ones): the only ones worth synthesising if resources never
    shrink when a width or M grows. ``lanes`` is not treated as a width (it trades area for
    speed), so rows differing in lanes are all kept."""
    passing = [r for r in rows if r.budget_ok == "yes"]
    return [
        r
        for r in passing
        if not any(
            o is not r and o.params != r.params and _dominates(r.params, o.params) for o in passing
        )
    ]


# ------------------------------------------------------------------------------- outputs


def config_toml(doc: dict, header_lines: Iterable[str] = ()) -> str:
    """TOML text of a config document, with ``# `` comment lines first."""
    import tomli_w

    head = ["SPDX-License-Identifier: MIT", *header_lines]
    order = ("fixed", "formats", "rounding", "saturation", "accumulators", "centroid", "sugeno")
    ordered = {k: doc[k] for k in order if k in doc}
    return "".join(f"# {line}\n" for line in head) + tomli_w.dumps(ordered)


def write_config(path, doc: dict, spec: FisSpec, header_lines: Iterable[str] = ()):
    """Write ``doc`` as TOML (atomically) after checking that it loads for ``spec``."""
    from octofuzz.golden.atomic_write import write_text_atomic
    from octofuzz.golden.fixed.config import load_fixed_config

    text = config_toml(doc, header_lines)
    import tomllib

    parse_fixed_config(tomllib.loads(text), spec, label=str(path))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, text)
    return load_fixed_config(path, spec)


def format_table(rows: list[SweepRow], param_names: list[str], *, markdown: bool = True) -> str:
    """The sweep as a Markdown table (one line per row)."""
    head = [
        *param_names,
        "config",
        "max err %",
        "rms %",
        "p99.9 %",
        "budget",
        "LUT",
        "FF",
        "DSP",
        "BRAM18eq",
        "Fmax est MHz",
        "status",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        res = r.resources
        bram = (res.get("ramb36", 0) * 2 + res.get("ramb18", 0)) if res else ""
        cells = [
            *(str(r.params[n]) for n in param_names),
            r.config,
            _fmt(r.worst_max_pct),
            _fmt(r.worst_rms_pct),
            _fmt(r.worst_p999_pct),
            r.budget_ok,
            _fmt(res.get("lut")),
            _fmt(res.get("ff")),
            _fmt(res.get("dsp48e1")),
            _fmt(bram),
            _fmt(res.get("fmax_mhz_est")),
            r.status.replace("|", "/"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    del markdown
    return "\n".join(lines)
