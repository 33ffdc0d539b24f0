# SPDX-License-Identifier: MIT
"""Every constant of the fixed-point datapath, computed once (docs/fixed-point.md, C1..C9).

hw/ reads a :class:`FixedConstants` and never recomputes a number. The model
(:class:`octofuzz.golden.fixed.model.FixedModel`) is built from the same object, so a
planted error in one constant changes the golden bits (for the cosim's
"the check can fail" test).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed.config import FixedConfig, RoundingModes, refuse_float_only
from octofuzz.golden.fixed.exact_shapes import (
    exact_grid,
    grid_membership_exact,
    membership_table,
    set_centroid_exact,
)
from octofuzz.golden.fixed.pwl import PwlTable, build_pwl_table, pwl_rows
from octofuzz.golden.fixed.rounding import shift_right_round
from octofuzz.golden.qformat import QFormat, round_fraction
from octofuzz.golden.spec import FisSpec

__all__ = ["FixedConstants", "build_constants"]


def _ceil(v: Fraction) -> int:
    return -((-v.numerator) // v.denominator)


def _floor(v: Fraction) -> int:
    return v.numerator // v.denominator


@dataclass(frozen=True, eq=False)
class FixedConstants:
    """Constants of one (spec, config) pair; field meanings in ``octofuzz.golden.fixed`` and the
    doc."""

    architecture: str
    spec_name: str
    config_name: str
    and_method: str
    implication: str
    rounding: RoundingModes
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    input_formats: tuple[QFormat, ...]
    input_lo_raw: tuple[int, ...]
    input_hi_raw: tuple[int, ...]
    membership_format: QFormat
    strength_format: QFormat
    membership_rom: tuple[np.ndarray, ...]
    antecedents: np.ndarray
    consequents: np.ndarray
    output_formats: tuple[QFormat, ...]
    output_lo_raw: tuple[int, ...]
    output_hi_raw: tuple[int, ...]
    output_mid_raw: tuple[int, ...]
    centroid_raw: tuple[np.ndarray, ...]
    samples: int
    lanes: int
    sample_raw: tuple[np.ndarray, ...]
    sample_membership: tuple[np.ndarray, ...]
    numerator_bits: int
    denominator_bits: int
    numerator_bound: tuple[int, ...]
    denominator_bound: int
    # rule front end beyond plain AND (steps 3c-3e): per rule NOT flags, OR, weight
    or_method: str
    negated: np.ndarray  # bool (n_rules, n_inputs); only where the antecedent is a set
    rule_or: np.ndarray  # bool (n_rules,): an OR over >= 2 antecedents
    weight_raw: np.ndarray  # int64 (n_rules,): the weight in the membership format

    #: spec ``aggregation`` ("max" | "sum") and ``defuzz`` (centroid architecture: "centroid",
    #: "bisector", "mom", "som", "lom"); steps C8'/C8s and C9'-C11 / D1-D4 of the doc
    aggregation: str = "max"
    defuzz: str = "centroid"
    #: centroid: worst case of one sample of the aggregate, ``max_o max_k agg[o, k]``
    #: (``ONE`` for max aggregation, up to ``n_rules * ONE`` for sum)
    aggregate_bound: int = 0

    # architecture "sugeno" (golden/fixed/sugeno.py; docs/fixed-point.md "sugeno"), per output
    sugeno_defuzz: str = ""  # "wtaver" | "wtsum"
    coefficient_formats: tuple[QFormat, ...] = ()
    coefficient_raw: tuple[np.ndarray, ...] = ()  # (S_o, n_inputs), 0 for constant sets
    level_raw: tuple[np.ndarray, ...] = ()  # (S_o,): constant in output fmt | c at linear_frac
    level_linear: tuple[np.ndarray, ...] = ()  # (S_o,) bool: linear set
    linear_frac: tuple[int, ...] = ()  # fractional bits of the level accumulator
    linear_bits: tuple[int, ...] = ()  # its width, sign included (0: no linear set)
    level_bound: tuple[int, ...] = ()  # max |z| over the sets (output fmt)

    #: step 2's unit: "rom" (``membership_rom`` is the table) or "pwl" (``membership_pwl``
    #: per input and set; ``membership_rom`` then holds the pwl values at every word and
    #: ``membership_rom_exact`` the ROM a "rom" unit would hold, for the approximation error)
    membership_unit: str = "rom"
    membership_pwl: tuple[tuple[PwlTable, ...], ...] = ()
    membership_rom_exact: tuple[np.ndarray, ...] = ()

    @property
    def plain_rules(self) -> bool:
        """No NOT, no OR, every weight 1.0: the paper's front end (steps 3a / 3b, 4)."""
        one = self.one_membership
        return not (self.negated.any() or self.rule_or.any() or (self.weight_raw != one).any())

    @property
    def n_rules(self) -> int:
        return int(self.antecedents.shape[0])

    @property
    def one_membership(self) -> int:
        """Raw value of 1.0 in the membership format."""
        return 1 << self.membership_format.frac_bits

    @property
    def one_strength(self) -> int:
        """Raw value of 1.0 in the strength format."""
        return 1 << self.strength_format.frac_bits

    def rules_for(self, output: int, set_index: int) -> tuple[int, ...]:
        """Rules whose consequent for ``output`` is ``set_index`` (one max tree / partial sum)."""
        return tuple(int(r) for r in np.flatnonzero(self.consequents[:, output] == set_index))


def _membership_rom(var, fmt: QFormat, mfmt: QFormat, mode: str) -> tuple[np.ndarray, int, int]:
    lsb = fmt.lsb
    lo_raw = _ceil(Fraction(var.lo) / lsb)
    hi_raw = _floor(Fraction(var.hi) / lsb)
    one = 1 << mfmt.frac_bits
    rows = np.zeros((hi_raw - lo_raw + 1, len(var.sets)), dtype=np.int64)
    raws = list(range(lo_raw, hi_raw + 1))
    for s, fs in enumerate(var.sets):
        rows[:, s] = _cached_table(fs, tuple(raws), 1 << fmt.frac_bits, one, mode)
    address = np.arange(1 << fmt.width, dtype=np.int64)
    raw = fmt.from_address(address)
    index = np.clip(raw, lo_raw, hi_raw) - lo_raw
    return rows[index], lo_raw, hi_raw


@functools.lru_cache(maxsize=256)
def _cached_table(fs, nums: tuple[int, ...], den: int, one: int, mode: str) -> tuple[int, ...]:
    return tuple(membership_table(fs, list(nums), den, one, mode))


def _bits_unsigned(v: int) -> int:
    return max(int(v).bit_length(), 1)


def _bits_signed(v: int) -> int:
    return int(v).bit_length() + 1


@functools.lru_cache(maxsize=16)
def _build(spec: FisSpec, config: FixedConfig) -> FixedConstants:
    label = config.source
    if len(config.input_formats) != len(spec.inputs) or len(config.output_formats) != len(
        spec.outputs
    ):
        raise ConfigError(f"{label}: formats: config does not match spec {spec.name!r}")
    modes = config.rounding
    mfmt, sfmt = config.membership_format, config.strength_format
    shift = mfmt.frac_bits - sfmt.frac_bits
    one_s = 1 << sfmt.frac_bits

    roms, in_lo, in_hi = [], [], []
    pwl, exact_roms = [], []
    unit = getattr(config, "membership_unit", "rom")
    for var, fmt in zip(spec.inputs, config.input_formats, strict=True):
        rom, lo, hi = _membership_rom(var, fmt, mfmt, modes.constants)
        if unit == "pwl":
            tables = tuple(
                build_pwl_table(fs, var, fmt, mfmt, modes.constants, rom[:, s])
                for s, fs in enumerate(var.sets)
            )
            pwl.append(tables)
            exact_roms.append(rom)
            rom = pwl_rows(tables, fmt)
        roms.append(rom)
        in_lo.append(lo)
        in_hi.append(hi)

    ante = np.array(
        [[-1 if a is None else a for a in r.antecedents] for r in spec.rules], dtype=np.int64
    ).reshape(len(spec.rules), len(spec.inputs))
    cons = np.array(
        [[-1 if c is None else c for c in r.consequents] for r in spec.rules], dtype=np.int64
    ).reshape(len(spec.rules), len(spec.outputs))

    negated = np.array(
        [
            [bool(n) and a is not None for a, n in zip(r.antecedents, r.negated, strict=True)]
            for r in spec.rules
        ],
        dtype=bool,
    ).reshape(len(spec.rules), len(spec.inputs))
    rule_or = np.array(
        [
            r.connective == "or" and sum(a is not None for a in r.antecedents) >= 2
            for r in spec.rules
        ],
        dtype=bool,
    )
    one_m = 1 << mfmt.frac_bits
    weight_raw = np.array(
        [
            one_m
            if r.weight == 1.0
            else round_fraction(Fraction(r.weight) * one_m, modes.constants)
            for r in spec.rules
        ],
        dtype=np.int64,
    )

    out_lo, out_hi, out_mid = [], [], []
    for var, fmt in zip(spec.outputs, config.output_formats, strict=True):
        out_lo.append(_ceil(Fraction(var.lo) / fmt.lsb))
        out_hi.append(_floor(Fraction(var.hi) / fmt.lsb))
        mid = round_fraction((Fraction(var.lo) + Fraction(var.hi)) / 2 / fmt.lsb, modes.constants)
        out_mid.append(min(max(mid, out_lo[-1]), out_hi[-1]))

    def out_raw(o: int, value: Fraction) -> int:
        raw = round_fraction(value / config.output_formats[o].lsb, modes.constants)
        return min(max(raw, out_lo[o]), out_hi[o])

    centroid_raw: list[np.ndarray] = []
    sample_raw: list[np.ndarray] = []
    sample_mu: list[np.ndarray] = []
    num_bound: list[int] = []
    agg_bound = 0
    sugeno_fields: dict = {}
    if config.architecture == "sugeno":
        from octofuzz.golden.fixed.sugeno import sugeno_tables

        sugeno_fields, den_bound, num_bound = sugeno_tables(
            spec,
            config,
            label=label,
            roms=roms,
            ante=ante,
            cons=cons,
            shift=shift,
            one_s=one_s,
            modes=modes,
            negated=negated,
            rule_or=rule_or,
        )
    elif config.architecture == "wavg":
        for o, var in enumerate(spec.outputs):
            cents = np.zeros(len(var.sets), dtype=np.int64)
            used = set(int(c) for c in cons[:, o] if c >= 0)
            for s, fs in enumerate(var.sets):
                c = set_centroid_exact(fs, var)
                if c is None:
                    if s in used:
                        raise ConfigError(
                            f"{label}: fixed.architecture: 'wavg' needs the "
                            f"centroid of set {fs.name!r} of output {var.name!r}, "
                            "which has no area inside the output range"
                        )
                    c = Fraction(0)
                cents[s] = out_raw(o, c)
            centroid_raw.append(cents)
        # worst cases: w_r <= strength table of input i at x_i, for every i
        den_bound = len(spec.rules) * one_s
        per_out = [den_bound * max(int(np.abs(c).max()), 0) for c in centroid_raw]
        for i, rom in enumerate(roms):
            srom = shift_right_round(rom, shift, modes.strength)
            srom = np.concatenate([srom, np.full((srom.shape[0], 1), one_s, np.int64)], axis=1)
            t = srom[:, ante[:, i]]  # (addresses, rules); -1 -> the ONE column
            # NOT: w_r <= strength(ONE - mu); an OR rule is bounded by 1.0 only
            t_not = shift_right_round(one_m - rom, shift, modes.strength)[
                :, np.maximum(ante[:, i], 0)
            ]
            t = np.where(negated[:, i][None, :], t_not, t)
            t = np.where(rule_or[None, :], one_s, t)
            den_bound = min(den_bound, int(t.sum(axis=1).max()))
            for o in range(len(spec.outputs)):
                mag = np.abs(centroid_raw[o][cons[:, o]])
                per_out[o] = min(per_out[o], int((t * mag).sum(axis=1).max()))
        num_bound = per_out
    else:
        den_bound = 0
        for o, var in enumerate(spec.outputs):
            ys = exact_grid(var, config.samples)
            sample_raw.append(np.array([out_raw(o, y) for y in ys], dtype=np.int64))
            mu = np.array(
                grid_membership_exact(var, config.samples, one_s, modes.constants), dtype=np.int64
            )
            sample_mu.append(mu)
            used = sorted(set(int(c) for c in cons[:, o] if c >= 0))
            if spec.aggregation == "sum":
                # C8s: every rule adds at most its set's sample membership (w_r <= ONE; the
                # rounded product of a sum of strengths W_s <= n_s * ONE is <= n_s * T)
                rules_per_set = np.bincount(cons[:, o][cons[:, o] >= 0], minlength=mu.shape[1])
                peak = mu @ rules_per_set if used else np.zeros(config.samples, np.int64)
            else:
                peak = mu[:, used].max(axis=1) if used else np.zeros(config.samples, np.int64)
            agg_bound = max(agg_bound, int(peak.max(initial=0)))
            y_abs = np.abs(sample_raw[-1])
            if spec.defuzz == "mom":  # D2: count and sum of the maximising samples
                den_bound = max(den_bound, config.samples)
                num_bound.append(int(y_abs.sum()))
            elif spec.defuzz in ("som", "lom"):  # D3: no sum, only the all-zero test
                num_bound.append(0)
            else:  # centroid C9'-C10; bisector D1 needs the total (den) only
                den_bound = max(den_bound, int(peak.sum()))
                num_bound.append(int((peak * y_abs).sum()) if spec.defuzz == "centroid" else 0)

    need_den = _bits_unsigned(den_bound)
    if config.denominator_bits < need_den:
        raise ConfigError(
            f"{label}: accumulators.denominator_bits: {config.denominator_bits} "
            f"bits cannot hold the worst-case denominator {den_bound} for spec "
            f"{spec.name!r} (needs {need_den})"
        )
    need_num = _bits_signed(max(num_bound))
    if config.numerator_bits < need_num:
        raise ConfigError(
            f"{label}: accumulators.numerator_bits: {config.numerator_bits} bits "
            f"cannot hold the worst-case numerator magnitude {max(num_bound)} for "
            f"spec {spec.name!r} (needs {need_num}, signed)"
        )

    for arr in (
        *roms,
        *exact_roms,
        ante,
        cons,
        negated,
        rule_or,
        weight_raw,
        *centroid_raw,
        *sample_raw,
        *sample_mu,
    ):
        arr.setflags(write=False)
    return FixedConstants(
        architecture=config.architecture,
        spec_name=spec.name,
        config_name=config.name,
        and_method=spec.and_method,
        implication=spec.implication,
        rounding=modes,
        input_names=spec.input_names,
        output_names=spec.output_names,
        input_formats=config.input_formats,
        input_lo_raw=tuple(in_lo),
        input_hi_raw=tuple(in_hi),
        membership_format=mfmt,
        strength_format=sfmt,
        membership_rom=tuple(roms),
        antecedents=ante,
        consequents=cons,
        output_formats=config.output_formats,
        output_lo_raw=tuple(out_lo),
        output_hi_raw=tuple(out_hi),
        output_mid_raw=tuple(out_mid),
        centroid_raw=tuple(centroid_raw),
        samples=config.samples,
        lanes=config.lanes,
        sample_raw=tuple(sample_raw),
        sample_membership=tuple(sample_mu),
        numerator_bits=config.numerator_bits,
        denominator_bits=config.denominator_bits,
        numerator_bound=tuple(num_bound),
        denominator_bound=den_bound,
        or_method=spec.or_method,
        negated=negated,
        rule_or=rule_or,
        weight_raw=weight_raw,
        aggregation=spec.aggregation,
        defuzz=spec.defuzz,
        aggregate_bound=0 if config.architecture == "wavg" else agg_bound,
        **sugeno_fields,
        membership_unit=unit,
        membership_pwl=tuple(pwl),
        membership_rom_exact=tuple(exact_roms),
    )


def build_constants(spec: FisSpec, config: FixedConfig) -> FixedConstants:
    """All constants for ``spec`` + ``config`` (cached); ``ConfigError`` if widths can overflow
    or the spec has what only the float reference evaluates (Sugeno off the sugeno
    architecture, inputs without sets)."""
    refuse_float_only(spec, config.source, architecture=config.architecture)
    return _build(spec, config)
