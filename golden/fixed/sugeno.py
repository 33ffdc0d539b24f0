# SPDX-License-Identifier: MIT
"""Sugeno (Takagi-Sugeno-Kang) systems in fixed point: ``architecture = "sugeno"``.

docs/fixed-point.md, "sugeno". Zero order (``constant`` output sets): each constant is
quantised to the output format; first order (``linear``): per output set
``z = sum_i a_i x_i + c`` on the saturated input words, exact in an accumulator of
``linear_bits[o]`` bits with ``linear_frac[o]`` fractional bits, then rounded
(``rounding.linear``) to the output format and saturated to it. The back end is the wavg
one with one denominator per output (the rules that have a consequent on it):
``wtaver`` divides by it (``rounding.divide``), ``wtsum`` shifts the numerator by ``G``
bits (same rounding) and saturates to the output format; a zero denominator gives the
output's midpoint and raises ``no_rule_fired``.

Kept apart from :mod:`octofuzz.golden.fixed.config` (which imports this module for the
``[sugeno]`` table) and from :mod:`octofuzz.golden.fixed.constants` (which calls
:func:`sugeno_tables`).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from octofuzz.golden.fixed.rounding import divide_round, shift_right_round
from octofuzz.golden.qformat import QFormat, round_fraction

__all__ = [
    "COEFFICIENT_WIDTH",
    "default_coefficient_format",
    "parse_sugeno_table",
    "sugeno_tables",
    "sugeno_levels",
    "sugeno_back_end",
    "sugeno_naive",
]

#: Default coefficient width: the B port of a DSP48E1 (18 x 25 signed multiply).
COEFFICIENT_WIDTH = 18
#: Widest exact level accumulator (int64 model).
MAX_LINEAR_BITS = 62


def _linear_coefficients(var) -> list[float]:
    return [a for fs in var.sets if fs.shape == "linear" for a in fs.params[:-1]]


def default_coefficient_format(var) -> QFormat:
    """``sQi.f`` of :data:`COEFFICIENT_WIDTH` bits with the fewest integer bits that hold
    every coefficient ``a_i`` of the output's linear sets (the constant terms are not
    coefficients: they are quantised at the level accumulator's precision)."""
    biggest = max((abs(Fraction(a)) for a in _linear_coefficients(var)), default=Fraction(0))
    i = 0
    while True:
        fmt = QFormat(True, i, max(COEFFICIENT_WIDTH - 1 - i, 0))
        if fmt.holds(biggest) and fmt.holds(-biggest):
            return fmt
        i += 1


def parse_sugeno_table(fail, doc, spec, arch: str) -> tuple[QFormat, ...]:
    """The ``[sugeno]`` table -> coefficient format per output (defaults computed).

    ``fail(field, reason)`` returns the ``ConfigError`` to raise. Keys: ``coefficient``
    (every output) and ``coefficients`` (a table output name -> format)."""
    table = doc.get("sugeno")
    if arch != "sugeno":
        if table is not None:
            raise fail("sugeno", "only valid with architecture = 'sugeno'")
        return ()
    if not spec.is_sugeno:
        raise fail(
            "fixed.architecture",
            f"'sugeno' needs a Sugeno spec (type = 'sugeno'); spec {spec.name!r} is Mamdani "
            "(use 'centroid' or 'wavg')",
        )
    table = {} if table is None else table
    if not isinstance(table, dict):
        raise fail("sugeno", f"expected a table, got {type(table).__name__}")
    for key in table:
        if key not in ("coefficient", "coefficients"):
            raise fail(f"sugeno.{key}", "unknown key (allowed: coefficient, coefficients)")

    def fmt_of(field, text):
        if not isinstance(text, str):
            raise fail(field, f"expected a Q format string such as 'sQ2.15', got {text!r}")
        try:
            fmt = QFormat.parse(text)
        except ValueError as exc:
            raise fail(field, str(exc)) from None
        if not fmt.signed or fmt.width > 25:
            raise fail(field, f"{fmt}: coefficients need a signed format of at most 25 bits")
        return fmt

    common = fmt_of("sugeno.coefficient", table["coefficient"]) if "coefficient" in table else None
    per = table.get("coefficients", {})
    if not isinstance(per, dict):
        raise fail("sugeno.coefficients", f"expected a table, got {type(per).__name__}")
    names = [v.name for v in spec.outputs]
    for key in per:
        if key not in names:
            raise fail(f"sugeno.coefficients.{key}", f"no such output (has: {', '.join(names)})")
    out = []
    for var in spec.outputs:
        if var.name in per:
            field, fmt = f"sugeno.coefficients.{var.name}", fmt_of("", per[var.name])
        elif common is not None:
            field, fmt = "sugeno.coefficient", common
        else:
            field, fmt = "", default_coefficient_format(var)
        for fs in var.sets:
            if fs.shape != "linear":
                continue
            for a in fs.params[:-1]:
                if not fmt.holds(a):
                    raise fail(
                        field,
                        f"{fmt} holds [{float(fmt.min_real):g}, {float(fmt.max_real):g}], "
                        f"not the coefficient {a:g} of set {fs.name!r} of output {var.name!r}",
                    )
        out.append(fmt)
    return tuple(out)


def sugeno_tables(
    spec, config, *, label, roms, ante, cons, shift, one_s, modes, negated=None, rule_or=None
):
    """The Sugeno constants (fields of ``FixedConstants``) and the worst cases
    ``(fields, denominator_bound, numerator_bound per output)``."""
    from octofuzz.golden.errors import ConfigError

    n_in = len(spec.inputs)
    in_fmts = config.input_formats
    f_max = max(f.frac_bits for f in in_fmts)
    in_mag = []  # largest |saturated input word| per input
    for var, fmt in zip(spec.inputs, in_fmts, strict=True):
        lo = -((-Fraction(var.lo).numerator << fmt.frac_bits) // Fraction(var.lo).denominator)
        hi = (Fraction(var.hi).numerator << fmt.frac_bits) // Fraction(var.hi).denominator
        in_mag.append(max(abs(lo), abs(hi)))
    coef_raw, level_raw, linear, lin_frac, lin_bits, z_mag = [], [], [], [], [], []
    for o, var in enumerate(spec.outputs):
        ofmt = config.output_formats[o]
        afmt = config.coefficient_formats[o]
        has_linear = any(fs.shape == "linear" for fs in var.sets)
        frac = max(ofmt.frac_bits, afmt.frac_bits + f_max) if has_linear else ofmt.frac_bits
        coefs = np.zeros((len(var.sets), n_in), dtype=np.int64)
        levels = np.zeros(len(var.sets), dtype=np.int64)
        is_lin = np.zeros(len(var.sets), dtype=bool)
        mags = np.zeros(len(var.sets), dtype=np.int64)
        acc_bound = 0
        for s, fs in enumerate(var.sets):
            if fs.shape == "constant":
                if not ofmt.holds(fs.params[0]):
                    raise ConfigError(
                        f"{label}: formats.output: {ofmt} holds [{float(ofmt.min_real):g}, "
                        f"{float(ofmt.max_real):g}], not the constant {fs.params[0]:g} of set "
                        f"{fs.name!r} of output {var.name!r}"
                    )
                levels[s] = ofmt.raw_from_fraction(Fraction(fs.params[0]), modes.constants)
                mags[s] = abs(int(levels[s]))
                continue
            is_lin[s] = True
            bound = 0
            for i, a in enumerate(fs.params[:-1]):
                coefs[s, i] = afmt.raw_from_fraction(Fraction(a), modes.constants)
                scale = 1 << (frac - afmt.frac_bits - in_fmts[i].frac_bits)
                bound += abs(int(coefs[s, i])) * in_mag[i] * scale
            levels[s] = round_fraction(Fraction(fs.params[-1]) * (1 << frac), modes.constants)
            bound += abs(int(levels[s]))
            acc_bound = max(acc_bound, bound)
            # |z| after the rounding shift (one more LSB for a rounding up), then saturation
            top = (bound >> (frac - ofmt.frac_bits)) + 1
            mags[s] = min(top, max(-ofmt.min_raw, ofmt.max_raw))
        bits = int(acc_bound).bit_length() + 1
        if bits > MAX_LINEAR_BITS:
            raise ConfigError(
                f"{label}: sugeno.coefficient: the level accumulator of output {var.name!r} "
                f"needs {bits} bits; the model's limit is {MAX_LINEAR_BITS} (fewer "
                "coefficient or input fractional bits)"
            )
        for arr in (coefs, levels, is_lin, mags):
            arr.setflags(write=False)
        coef_raw.append(coefs)
        level_raw.append(levels)
        linear.append(is_lin)
        lin_frac.append(frac)
        lin_bits.append(bits if is_lin.any() else 0)
        z_mag.append(mags)

    # worst cases: w_r <= strength table of input i at x_i, for every i (as wavg), per output
    den_bound, num_bound = [], []
    for o in range(len(spec.outputs)):
        used = cons[:, o] >= 0
        zm = np.where(used, z_mag[o][np.maximum(cons[:, o], 0)], 0)
        d = int(used.sum()) * one_s
        nb = d * int(zm.max(initial=0))
        for i, rom in enumerate(roms):
            srom = shift_right_round(rom, shift, modes.strength)
            srom = np.concatenate([srom, np.full((srom.shape[0], 1), one_s, np.int64)], axis=1)
            t = srom[:, ante[:, i]]  # (addresses, rules); -1 -> ONE
            if negated is not None and rom.shape[1]:  # NOT: <= strength(ONE - mu); OR: <= 1.0
                one_m = 1 << config.membership_format.frac_bits
                t_not = shift_right_round(one_m - rom, shift, modes.strength)[
                    :, np.maximum(ante[:, i], 0)
                ]
                t = np.where(negated[:, i][None, :], t_not, t)
                t = np.where(rule_or[None, :], one_s, t)
            t = t * used[None, :]
            d = min(d, int(t.sum(axis=1).max()))
            nb = min(nb, int((t * zm[None, :]).sum(axis=1).max()))
        den_bound.append(d)
        num_bound.append(nb)
    fields = dict(
        sugeno_defuzz=spec.defuzz,
        coefficient_formats=tuple(config.coefficient_formats),
        coefficient_raw=tuple(coef_raw),
        level_raw=tuple(level_raw),
        level_linear=tuple(linear),
        linear_frac=tuple(lin_frac),
        linear_bits=tuple(lin_bits),
        level_bound=tuple(int(m.max(initial=0)) for m in z_mag),
    )
    return fields, max(den_bound, default=0), num_bound


def _level_shift(c, o: int, i: int) -> int:
    return c.linear_frac[o] - c.coefficient_formats[o].frac_bits - c.input_formats[i].frac_bits


def _saturate(c, o: int, v):
    fmt = c.output_formats[o]
    return np.clip(v, fmt.min_raw, fmt.max_raw)


def sugeno_levels(c, x_sat: np.ndarray, o: int) -> np.ndarray:
    """S1-S3: the level ``z`` of every set of output ``o``, int64 ``(S_o, n)`` (output fmt)."""
    n = x_sat.shape[0]
    levels = np.empty((len(c.level_raw[o]), n), dtype=np.int64)
    shift_out = c.linear_frac[o] - c.output_formats[o].frac_bits
    for s, level in enumerate(c.level_raw[o].tolist()):
        if not c.level_linear[o][s]:
            levels[s] = level
            continue
        acc = np.full(n, level, dtype=np.int64)
        for i in range(x_sat.shape[1]):
            a = int(c.coefficient_raw[o][s, i])
            if a:
                acc += (a * x_sat[:, i]) << _level_shift(c, o, i)
        levels[s] = _saturate(c, o, shift_right_round(acc, shift_out, c.rounding.linear))
    return levels


def _finish(c, o: int, num, den) -> np.ndarray:
    """S6-S7: wtaver divides, wtsum shifts by G; saturate; midpoint where ``den == 0``."""
    if c.sugeno_defuzz == "wtaver":
        q = divide_round(num, np.where(den == 0, 1, den), c.rounding.divide)
    else:
        q = shift_right_round(num, c.strength_format.frac_bits, c.rounding.divide)
    return np.where(den == 0, c.output_mid_raw[o], _saturate(c, o, q))


def sugeno_back_end(c, w_t: np.ndarray, x: np.ndarray):
    """Fast path from the rule strengths ``w_t`` ``(rules, n)``: ``(outputs, fired)``."""
    x_sat = np.clip(x, np.array(c.input_lo_raw), np.array(c.input_hi_raw))
    n = x.shape[0]
    out = np.empty((n, len(c.output_names)), dtype=np.int64)
    empty = np.zeros(n, dtype=bool)
    for o in range(out.shape[1]):
        cons = c.consequents[:, o]
        used = np.flatnonzero(cons >= 0)
        levels = sugeno_levels(c, x_sat, o)
        w = w_t[used]
        den = w.sum(axis=0)
        num = (w * levels[cons[used]]).sum(axis=0)
        out[:, o] = _finish(c, o, num, den)
        empty |= den == 0
    return out, ~empty


def sugeno_naive(c, x_sat: np.ndarray, w: np.ndarray):
    """docs/fixed-point.md S1-S7 rule by rule, input by input: ``(num, den, outputs, empty)``
    with ``w`` the strengths ``(n, rules)``."""
    n, n_out = w.shape[0], len(c.output_names)
    num = np.zeros((n, n_out), dtype=np.int64)
    den = np.zeros((n, n_out), dtype=np.int64)
    out = np.zeros((n, n_out), dtype=np.int64)
    for o in range(n_out):
        fmt = c.output_formats[o]
        for r in range(c.n_rules):
            s = int(c.consequents[r, o])
            if s < 0:
                continue
            if c.level_linear[o][s]:
                acc = np.full(n, int(c.level_raw[o][s]), dtype=np.int64)  # S1: c at L_o bits
                for i in range(x_sat.shape[1]):  # S2: + a_i * x_i aligned to L_o bits
                    term = int(c.coefficient_raw[o][s, i]) * x_sat[:, i]
                    acc = acc + term * (1 << _level_shift(c, o, i))
                z = shift_right_round(acc, c.linear_frac[o] - fmt.frac_bits, c.rounding.linear)
                z = np.minimum(np.maximum(z, fmt.min_raw), fmt.max_raw)  # S3
            else:
                z = np.full(n, int(c.level_raw[o][s]), dtype=np.int64)
            den[:, o] += w[:, r]  # S4
            num[:, o] += w[:, r] * z  # S5
        out[:, o] = _finish(c, o, num[:, o], den[:, o])
    return num, den, out, (den == 0).any(axis=1)
