# SPDX-License-Identifier: MIT
"""Fixed-point config TOML: loading and validation (schema in docs/fixed-point.md).

Every refusal is a :class:`octofuzz.golden.errors.ConfigError` ``FILE: FIELD: reason``.
Checks that need the constants (accumulator worst cases) run in
:func:`octofuzz.golden.fixed.constants.build_constants`, which :func:`load_fixed_config` calls.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from octofuzz.golden.errors import ConfigError, shown_key
from octofuzz.golden.qformat import MAX_WIDTH, ROUNDING_MODES, QFormat
from octofuzz.golden.spec import FisSpec
from octofuzz.golden.spec_source import load_source

__all__ = [
    "ARCHITECTURES",
    "CENTROID_DEFUZZERS",
    "RoundingModes",
    "FixedConfig",
    "parse_fixed_config",
    "load_fixed_config",
    "refuse_float_only",
]

ARCHITECTURES = ("centroid", "wavg", "sugeno")
#: Defuzzifiers of the centroid architecture, on the M-sample aggregate (docs/fixed-point.md).
CENTROID_DEFUZZERS = ("centroid", "bisector", "mom", "som", "lom")
#: Step 2's unit (docs/fixed-point.md): the membership ROM or the piecewise-linear unit.
MEMBERSHIP_UNITS = ("rom", "pwl")
#: Default unit: "rom" while every input is at most this wide, else "pwl" (docs/hardware.md,
#: "Membership unit": measured cost of both).
ROM_DEFAULT_MAX_WIDTH = 12
#: Widest input word: its membership ROM has 2**width rows.
MAX_INPUT_WIDTH = 20
MAX_SAMPLES = 65536
#: Widest membership / strength word: a product of two degrees must fit int64.
MAX_DEGREE_WIDTH = 31
#: Widest denominator: the divider's 2 * remainder must fit int64.
MAX_DENOMINATOR_BITS = 62

_TOP_KEYS = ("fixed", "formats", "rounding", "saturation", "accumulators", "centroid", "sugeno")
_ROUNDING_KEYS = (
    "constants",
    "and_prod",
    "strength",
    "implication",
    "divide",
    "weight",
    "linear",
)


@dataclass(frozen=True)
class RoundingModes:
    """Rounding mode per operation (each in ``ROUNDING_MODES``); see docs/fixed-point.md."""

    constants: str = "half-up"
    and_prod: str = "half-up"
    strength: str = "half-up"
    implication: str = "half-up"
    divide: str = "half-up"
    weight: str = "half-up"  # rule weight product (docs/fixed-point.md step 3e)
    linear: str = "half-up"  # Sugeno first order: level accumulator -> output format


@dataclass(frozen=True)
class FixedConfig:
    """A validated fixed-point config, bound to one spec (formats ordered like the spec)."""

    name: str
    architecture: str
    input_formats: tuple[QFormat, ...]
    membership_format: QFormat
    strength_format: QFormat
    output_formats: tuple[QFormat, ...]
    rounding: RoundingModes
    numerator_bits: int
    denominator_bits: int
    samples: int = 0
    lanes: int = 0
    spec_name: str = ""
    source: str = "<config>"
    source_sha256: str = ""
    #: architecture "sugeno": coefficient format per output (``[sugeno]``, defaults computed)
    coefficient_formats: tuple[QFormat, ...] = ()
    membership_unit: str = "rom"


class _Ctx:
    def __init__(self, label: str):
        self.label = label

    def fail(self, field: str, reason: str) -> ConfigError:
        return ConfigError(f"{self.label}: {field}: {reason}")


def _table(ctx: _Ctx, field: str, value: Any, allowed: tuple[str, ...] | None) -> dict:
    if not isinstance(value, dict):
        raise ctx.fail(field, f"expected a table, got {type(value).__name__}")
    if allowed is not None:
        for key in value:
            if key not in allowed:
                raise ctx.fail(
                    f"{field}.{shown_key(key)}" if field else shown_key(key),
                    f"unknown key (allowed: {', '.join(allowed)})",
                )
    return value


def _int(ctx: _Ctx, field: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ctx.fail(field, f"expected an integer, got {value!r}")
    if not lo <= value <= hi:
        raise ctx.fail(field, f"{value} is outside [{lo}, {hi}]")
    return value


def _qformat(ctx: _Ctx, field: str, value: Any) -> QFormat:
    if not isinstance(value, str):
        raise ctx.fail(field, f"expected a Q format string such as 'sQ5.10', got {value!r}")
    try:
        fmt = QFormat.parse(value)
    except ValueError as exc:
        raise ctx.fail(field, str(exc)) from None
    if fmt.width > MAX_WIDTH:
        raise ctx.fail(field, f"{fmt} is {fmt.width} bits wide; the limit is {MAX_WIDTH}")
    if not fmt.signed and fmt.width > MAX_WIDTH - 1:
        raise ctx.fail(field, f"{fmt}: unsigned words are limited to 63 bits (int64 model)")
    return fmt


def _degree_format(ctx: _Ctx, field: str, value: Any) -> QFormat:
    fmt = _qformat(ctx, field, value)
    if fmt.signed or fmt.int_bits < 1:
        raise ctx.fail(
            field,
            f"{fmt}: degrees need an unsigned format with >= 1 integer bit "
            "(so that 1.0 is exact), e.g. 'uQ1.8'",
        )
    if fmt.width > MAX_DEGREE_WIDTH:
        raise ctx.fail(
            field,
            f"{fmt} is {fmt.width} bits; degrees are limited to "
            f"{MAX_DEGREE_WIDTH} bits (a product of two must fit the int64 model)",
        )
    return fmt


def _per_variable_formats(ctx, field, table, variables, default, is_input) -> tuple[QFormat, ...]:
    names = [v.name for v in variables]
    overrides = {}
    if table is not None:
        table = _table(ctx, field, table, None)
        for key, value in table.items():
            if key not in names:
                raise ctx.fail(
                    f"{field}.{key}",
                    f"no such {'input' if is_input else 'output'} "
                    f"in the spec (has: {', '.join(names)})",
                )
            overrides[key] = _qformat(ctx, f"{field}.{key}", value)
    out = []
    single = "formats.input" if is_input else "formats.output"
    for var in variables:
        fmt = overrides.get(var.name, default)
        where = f"{field}.{var.name}" if var.name in overrides else single
        if fmt is None:
            raise ctx.fail(single, f"missing (no format for {var.name!r})")
        if not (fmt.holds(var.lo) and fmt.holds(var.hi)):
            span = f"[{float(fmt.min_real):g}, {float(fmt.max_real):g}]"
            raise ctx.fail(
                where, f"{fmt} holds {span}, not the range [{var.lo:g}, {var.hi:g}] of {var.name!r}"
            )
        if is_input and fmt.width > MAX_INPUT_WIDTH:
            raise ctx.fail(
                where,
                f"{fmt} is {fmt.width} bits; inputs are limited to "
                f"{MAX_INPUT_WIDTH} bits (the membership ROM has 2**width rows)",
            )
        out.append(fmt)
    return tuple(out)


def parse_fixed_config(
    doc: dict,
    spec: FisSpec,
    *,
    label: str = "<config>",
    sha256: str = "",
    default_name: str = "config",
) -> FixedConfig:
    """Validate a parsed TOML document against ``spec`` (structure, formats, spec fit)."""
    ctx = _Ctx(label)
    _table(ctx, "", doc, _TOP_KEYS)
    fixed = _table(ctx, "fixed", doc.get("fixed", {}), ("name", "architecture", "membership_unit"))
    name = fixed.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise ctx.fail("fixed.name", f"expected a non-empty string, got {name!r}")
    if "architecture" not in fixed:
        raise ctx.fail("fixed.architecture", f"missing (one of {', '.join(ARCHITECTURES)})")
    arch = fixed["architecture"]
    if arch not in ARCHITECTURES:
        raise ctx.fail(
            "fixed.architecture",
            f"unknown architecture {arch!r} (allowed: {', '.join(ARCHITECTURES)})",
        )

    if "formats" not in doc:
        raise ctx.fail("formats", "missing table")
    formats = _table(
        ctx,
        "formats",
        doc["formats"],
        ("input", "membership", "strength", "output", "inputs", "outputs"),
    )
    for key in ("membership", "strength"):
        if key not in formats:
            raise ctx.fail(f"formats.{key}", "missing")
    default_in = _qformat(ctx, "formats.input", formats["input"]) if "input" in formats else None
    default_out = (
        _qformat(ctx, "formats.output", formats["output"]) if "output" in formats else None
    )
    input_formats = _per_variable_formats(
        ctx, "formats.inputs", formats.get("inputs"), spec.inputs, default_in, True
    )
    output_formats = _per_variable_formats(
        ctx, "formats.outputs", formats.get("outputs"), spec.outputs, default_out, False
    )
    membership = _degree_format(ctx, "formats.membership", formats["membership"])
    strength = _degree_format(ctx, "formats.strength", formats["strength"])
    if strength.frac_bits > membership.frac_bits:
        raise ctx.fail(
            "formats.strength",
            f"{strength} has more fractional bits than the membership format {membership}",
        )

    rounding_doc = _table(ctx, "rounding", doc.get("rounding", {}), _ROUNDING_KEYS)
    modes = {}
    for key, value in rounding_doc.items():
        if value not in ROUNDING_MODES:
            raise ctx.fail(
                f"rounding.{key}",
                f"unknown rounding {value!r} (allowed: {', '.join(ROUNDING_MODES)})",
            )
        modes[key] = value
    rounding = RoundingModes(**modes)

    saturation = _table(ctx, "saturation", doc.get("saturation", {}), ("input", "output"))
    for key, value in saturation.items():
        if value != "clamp":
            raise ctx.fail(
                f"saturation.{key}",
                f"unsupported {value!r} (the only behaviour is "
                "'clamp': saturate to the range; inputs also raise their flag)",
            )

    if "accumulators" not in doc:
        raise ctx.fail("accumulators", "missing table (numerator_bits, denominator_bits)")
    acc = _table(ctx, "accumulators", doc["accumulators"], ("numerator_bits", "denominator_bits"))
    for key in ("numerator_bits", "denominator_bits"):
        if key not in acc:
            raise ctx.fail(f"accumulators.{key}", "missing")
    num_bits = _int(ctx, "accumulators.numerator_bits", acc["numerator_bits"], 2, MAX_WIDTH)
    den_bits = _int(
        ctx, "accumulators.denominator_bits", acc["denominator_bits"], 1, MAX_DENOMINATOR_BITS
    )

    if spec.and_method not in ("min", "prod"):
        raise ctx.fail("fixed.architecture", f"spec and = {spec.and_method!r} is not supported")
    if spec.or_method not in ("max", "probor"):
        raise ctx.fail("fixed.architecture", f"spec or = {spec.or_method!r} is not supported")
    refuse_float_only(spec, label, architecture=arch)
    from octofuzz.golden.fixed.sugeno import parse_sugeno_table

    coefficient_formats = parse_sugeno_table(ctx.fail, doc, spec, arch)
    samples = lanes = 0
    if arch == "centroid":
        if "centroid" not in doc:
            raise ctx.fail("centroid", "missing table (samples, lanes) for architecture 'centroid'")
        cen = _table(ctx, "centroid", doc["centroid"], ("samples", "lanes"))
        for key in ("samples", "lanes"):
            if key not in cen:
                raise ctx.fail(f"centroid.{key}", "missing")
        samples = _int(ctx, "centroid.samples", cen["samples"], 2, MAX_SAMPLES)
        lanes = _int(ctx, "centroid.lanes", cen["lanes"], 1, samples)
        if samples % lanes:
            raise ctx.fail("centroid.lanes", f"{lanes} does not divide samples = {samples}")
        if spec.defuzz not in CENTROID_DEFUZZERS:
            raise ctx.fail(
                "fixed.architecture",
                f"'centroid' implements the defuzzifiers {', '.join(CENTROID_DEFUZZERS)}; "
                f"the spec asks for {spec.defuzz!r}",
            )
        if spec.aggregation not in ("max", "sum"):
            raise ctx.fail(
                "fixed.architecture",
                f"'centroid' supports aggregation 'max' or 'sum'; "
                f"the spec asks for {spec.aggregation!r}",
            )
        if spec.implication not in ("min", "prod"):
            raise ctx.fail(
                "fixed.architecture", f"spec implication {spec.implication!r} is not supported"
            )
    elif arch == "sugeno":
        if "centroid" in doc:
            raise ctx.fail("centroid", "only valid with architecture = 'centroid'")
    else:
        if "centroid" in doc:
            raise ctx.fail("centroid", "only valid with architecture = 'centroid'")
        if spec.defuzz != "centroid":
            raise ctx.fail(
                "fixed.architecture",
                f"'wavg' is a weighted average of set centroids, not defuzz = "
                f"{spec.defuzz!r}; use architecture = 'centroid'",
            )
        for r, rule in enumerate(spec.rules, start=1):
            for o, c in enumerate(rule.consequents):
                if c is None:
                    raise ctx.fail(
                        "fixed.architecture",
                        f"'wavg' shares one denominator over "
                        f"all rules, but rule {r} has no consequent for output "
                        f"{spec.outputs[o].name!r}",
                    )

    unit = fixed.get("membership_unit")
    if unit is None:
        widest = max((f.width for f in input_formats), default=0)
        unit = "rom" if widest <= ROM_DEFAULT_MAX_WIDTH else "pwl"
    elif unit not in MEMBERSHIP_UNITS:
        raise ctx.fail(
            "fixed.membership_unit",
            f"unknown unit {unit!r} (allowed: {', '.join(MEMBERSHIP_UNITS)})",
        )

    return FixedConfig(
        name=name,
        architecture=arch,
        input_formats=input_formats,
        membership_format=membership,
        strength_format=strength,
        output_formats=output_formats,
        rounding=rounding,
        numerator_bits=num_bits,
        denominator_bits=den_bits,
        samples=samples,
        lanes=lanes,
        spec_name=spec.name,
        source=label,
        source_sha256=sha256,
        coefficient_formats=coefficient_formats,
        membership_unit=unit,
    )


def refuse_float_only(spec: FisSpec, label: str, *, architecture: str = "") -> None:
    """Refuse, naming the exact feature, what only the float reference evaluates so far:
    Sugeno systems, inputs without sets (``ConfigError`` ``LABEL: fixed.architecture: reason``)."""
    ctx = _Ctx(label)
    if spec.is_sugeno and architecture != "sugeno":
        raise ctx.fail(
            "fixed.architecture",
            f"spec {spec.name!r} is a Sugeno system (type = 'sugeno', defuzz = "
            f"{spec.defuzz!r}): use architecture = 'sugeno'",
        )
    for var in spec.inputs:
        if not var.sets and architecture != "sugeno":  # sugeno: an input of linear terms only
            raise ctx.fail(
                "fixed.architecture",
                f"spec input {var.name!r} has no fuzzy sets: the fixed-point model needs "
                "at least one per input (float reference only)",
            )
    # OR rules (max / probor), NOT and rule weights are built since issue 17 (steps 3c-3e)


def load_fixed_config(path_or_name: str | Path | FixedConfig, spec: FisSpec) -> FixedConfig:
    """Load, validate and check a config against ``spec`` (including accumulator widths)."""
    if isinstance(path_or_name, FixedConfig):
        config = path_or_name
    else:
        src = load_source(path_or_name, "config")
        config = parse_fixed_config(
            src.toml(), spec, label=src.source, sha256=src.sha256, default_name=src.path.stem
        )
    if config.spec_name != spec.name:
        raise ConfigError(
            f"{config.source}: config was validated for spec {config.spec_name!r}, "
            f"not {spec.name!r}"
        )
    from octofuzz.golden.fixed.constants import build_constants  # checks accumulator worst cases

    build_constants(spec, config)
    return config
