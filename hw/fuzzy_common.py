# SPDX-License-Identifier: MIT
"""Parts shared by the two fuzzy controller cores (docs/fixed-point.md steps 1-5 and W9/C12).

* :func:`stream_signature` — the cores' ports: ``i`` / ``o`` streams (``amaranth.lib.stream``,
  AXI-Stream style valid/ready) with the payloads of :mod:`octofuzz.hw.payload`.
* :func:`build_front_end` — saturation flags (step 1), membership ROMs (step 2, one
  BRAM-friendly ROM per input with a non-transparent, enabled read port), rule strengths
  (steps 3a + 4, ``and = "min"``).
* :func:`finish_output` — sign, clamp and no-rule midpoint of one output (W9 / C12).
* :func:`build_sparse_front_end` — steps 1-4 for the active windows only
  (:class:`octofuzz.hw.plans.SparseWindows`).

Every number comes from :class:`octofuzz.golden.fixed.FixedConstants`; nothing is recomputed here.
"""

from __future__ import annotations

from amaranth.hdl import Const, Module, Mux, Signal, Value, signed, unsigned
from amaranth.lib import wiring
from amaranth.lib.wiring import Signature

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.qformat import QFormat
from octofuzz.hw.membership_unit import dense_fields, membership_read, sparse_fields
from octofuzz.hw.payload import fuzzy_payload_layouts, stream_core_signature
from octofuzz.hw.pipeline import Pipeline, Staged
from octofuzz.hw.plans import ROM_STAGE, SparseWindows, general_front_end
from octofuzz.hw.rule_ops import combine_terms, negate

__all__ = [
    "ROM_STAGE",
    "drive_skid_valid",
    "shape_of",
    "stream_signature",
    "check_supported",
    "build_front_end",
    "round_shift",
    "clamp_needed",
    "clamp_output",
    "finish_output",
    "build_sparse_front_end",
    "min_value",
    "max_value",
    "out_of_range",
]


def shape_of(fmt: QFormat):
    """Amaranth shape of a raw word in ``fmt``."""
    return signed(fmt.width) if fmt.signed else unsigned(fmt.width)


def stream_signature(c) -> Signature:
    """Ports: ``i`` (stream in, payload = the raw input words) and ``o`` (stream out,
    payload = the raw output words, ``<input>_saturated`` per input, ``no_rule_fired``);
    both payloads are :func:`octofuzz.hw.payload.fuzzy_payload_layouts` (fields LSB first)."""
    return stream_core_signature(*fuzzy_payload_layouts(c))


def drive_skid_valid(m: Module, en, valid_in, stages: int, skid, o) -> None:
    """The one-inference-per-clock cores' valid path: ``valid_in`` delayed by ``stages``
    registers (``valid_s1`` ...) that advance with ``en``, into the output skid buffer,
    whose output stream is connected to the core's ``o`` port."""
    valid = valid_in
    for k in range(stages):
        nxt = Signal(name=f"valid_s{k + 1}")
        with m.If(en):
            m.d.sync += nxt.eq(valid)
        valid = nxt
    m.d.comb += skid.i.valid.eq(valid)
    wiring.connect(m, skid.o, wiring.flipped(o))


def check_supported(c) -> None:
    """Refuse what the RTL does not implement yet (one line, the field and the reason).

    The rule front end (min / prod AND, OR max / probor, NOT, weights) is built for both
    architectures, and the centroid back end takes min / prod implication, max / sum
    aggregation and every Mamdani defuzzifier, since issue 17."""
    if c.and_method not in ("min", "prod"):
        raise ConfigError(f"{c.config_name}: and: the RTL has no and = {c.and_method!r}")
    if c.architecture == "centroid" and c.defuzz not in (
        "centroid",
        "bisector",
        "mom",
        "som",
        "lom",
    ):
        raise ConfigError(
            f"{c.config_name}: defuzz: the centroid RTL implements centroid, bisector, "
            f"mom, som and lom, not {c.defuzz!r}"
        )


def out_of_range(xs: Value, fmt: QFormat, lo: int, hi: int) -> Value:
    """Step 1's flag ``xs < lo or xs > hi``, leaving out a comparison that cannot be true
    (an unsigned input whose range starts at 0: Verilator -Wall calls ``x < 0`` constant)."""
    terms = []
    if lo > fmt.min_raw:
        terms.append(xs < lo)
    if hi < fmt.max_raw:
        terms.append(xs > hi)
    if not terms:
        return Const(0, 1)
    return terms[0] if len(terms) == 1 else terms[0] | terms[1]


def min_value(a, b):
    return Mux(a < b, a, b)


def max_value(a, b):
    return Mux(a > b, a, b)


def round_shift(v: Value, shift: int, mode: str) -> Value:
    """Non-negative ``v / 2**shift`` rounded with ``mode`` (docs: strength, step 4)."""
    if shift == 0:
        return v
    q = v >> shift
    rem = v[:shift]
    half = 1 << (shift - 1)
    if mode == "truncate":
        return q
    if mode == "half-up":
        return q + (rem >= half)
    return q + ((rem > half) | ((rem == half) & q[0]))


def build_front_end(m: Module, p: Pipeline, c, x_ports) -> tuple[list[Staged], list[Staged]]:
    """Steps 1-4: per-rule strengths ``w_r`` (``uQ1.G``) and per-input saturation flags."""
    f_bits = c.membership_format.frac_bits
    g_bits = c.strength_format.frac_bits
    mu_width = c.membership_format.width
    sat = []
    mu = []
    for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
        x = Value.cast(x_ports[i])
        lo, hi = c.input_lo_raw[i], c.input_hi_raw[i]
        xs = x.as_signed() if fmt.signed else x.as_unsigned()
        sat.append(Staged(out_of_range(xs, fmt, lo, hi), 0, f"sat_{name}"))
        rom = c.membership_rom[i]
        n_sets = rom.shape[1]
        if n_sets == 0:  # a Sugeno input used by linear levels only: no ROM
            mu.append([])
            continue
        init = []
        for row in rom.tolist():
            word = 0
            for s, v in enumerate(row):
                word |= int(v) << (s * mu_width)
            init.append(word)
        read = membership_read(
            m,
            name,
            c,
            i,
            init,
            n_sets * mu_width,
            dense_fields(rom, mu_width),
            x.as_unsigned(),
            p.en,
        )
        data = p.reg(read, name=f"mu_{name}_q")  # BRAM output register (DOA_REG)
        mu.append(
            [
                Staged(data[s * mu_width : (s + 1) * mu_width], ROM_STAGE, f"mu_{name}_{s}")
                for s in range(n_sets)
            ]
        )
    if general_front_end(c):
        return _general_strengths(p, c, mu), sat
    strengths = []
    one_f = Const(1 << f_bits, mu_width)
    for r, ante in enumerate(c.antecedents.tolist()):
        terms = [mu[i][s] for i, s in enumerate(ante) if s >= 0]
        if terms:
            stage, vals = p.align(terms)
            v = vals[0]
            for other in vals[1:]:
                v = min_value(v, other)
        else:
            stage, v = ROM_STAGE, one_f
        w = round_shift(Value.cast(v), f_bits - g_bits, c.rounding.strength)
        strengths.append(
            Staged(
                p.reg(w, name=f"w{r}", shape=unsigned(c.strength_format.width)), stage + 1, f"w{r}"
            )
        )
    return strengths, sat


def _general_strengths(p: Pipeline, c, mu) -> list[Staged]:
    """Steps 3b-4 with prod AND, OR, NOT and weights (:mod:`octofuzz.hw.rule_ops`), one
    pipelined combination per rule; each ``w_r`` valid in ``plans.rule_stages(c)[r]``."""
    f_bits = c.membership_format.frac_bits
    g_bits = c.strength_format.frac_bits
    one = c.one_membership
    strengths = []
    for r, ante in enumerate(c.antecedents.tolist()):
        terms = []
        for i, s in enumerate(ante):
            if s < 0:
                continue
            t = mu[i][s]
            if c.negated[r, i]:
                t = p.comb(lambda v: negate(c, v), t, name=f"not{r}_{i}")
            terms.append(t)
        weight = int(c.weight_raw[r])
        if terms:
            is_or = bool(c.rule_or[r])
            v = combine_terms(
                p,
                c,
                terms,
                uses_and=not is_or,
                uses_or=is_or,
                is_or=is_or,
                weight=None if weight == one else weight,
                name=f"r{r}",
            )
        else:  # all don't care: 1.0, times the weight (exact: round(ONE * w / ONE) = w)
            v = Staged(Const(weight, c.membership_format.width), ROM_STAGE, f"r{r}_one")
        w = p.comb(lambda x: round_shift(x, f_bits - g_bits, c.rounding.strength), v, name=f"w{r}")
        strengths.append(p.stage(w, name=f"w{r}", shape=unsigned(c.strength_format.width)))
    return strengths


def clamp_needed(c, o: int) -> bool:
    """Whether the output clamp of W9 / C12 can ever act for output ``o``.

    The quotient is the magnitude-rounded weighted mean of the output's constants
    (``centroid_raw[o]`` for wavg, ``sample_raw[o]`` for centroid), so it lies within
    ``[min, max]`` of them; when that interval is inside ``[lo, hi]`` the clamp is the
    identity and the RTL leaves it out (same bits, fewer LUTs).
    """
    table = c.centroid_raw[o] if c.architecture == "wavg" else c.sample_raw[o]
    return not (c.output_lo_raw[o] <= int(min(table)) and int(max(table)) <= c.output_hi_raw[o])


def clamp_output(c, o: int, q: Value, negative: Value, zero: Value) -> Value:
    """``clamp(±q, lo, hi)``, or the midpoint when ``zero`` (W9 / C12), combinational."""
    fmt = c.output_formats[o]
    q = Value.cast(q)
    width = max(len(q) + 1, fmt.width) + 1
    v = Mux(negative, -q.as_signed(), q.as_signed())
    v = Value.cast(v).as_signed()
    lo, hi, mid = c.output_lo_raw[o], c.output_hi_raw[o], c.output_mid_raw[o]
    if clamp_needed(c, o):
        v = Mux(v < lo, Const(lo, signed(width)), Mux(v > hi, Const(hi, signed(width)), v))
    return Mux(zero, Const(mid, signed(width)), v)


def finish_output(p: Pipeline, c, o: int, q: Staged, negative: Staged, zero: Staged) -> Staged:
    """:func:`clamp_output` registered (the core's output register)."""
    stage, (qv, neg, z) = p.align([q, negative, zero])
    name = c.output_names[o]
    out = p.reg(
        clamp_output(c, o, qv, neg, z), name=f"out_{name}", shape=shape_of(c.output_formats[o])
    )
    return Staged(out, stage + 1, f"out_{name}")


def build_sparse_front_end(m: Module, p: Pipeline, c, x_ports, sw: SparseWindows):
    """Steps 1-4 for the rules of the active window only: per input a ROM holding the
    window's first set and its memberships; one ``min`` per set combination.

    Returns ``(strengths per combo, first-set words per input (ROM_STAGE), sat)``.
    Every rule outside the window has a zero membership, hence ``w_r = 0``: sums over the
    combos equal the sums over all rules, bit for bit.
    """
    f_bits = c.membership_format.frac_bits
    g_bits = c.strength_format.frac_bits
    mu_width = c.membership_format.width
    sat, firsts, mus = [], [], []
    for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
        x = Value.cast(x_ports[i])
        xs = x.as_signed() if fmt.signed else x.as_unsigned()
        lo, hi = c.input_lo_raw[i], c.input_hi_raw[i]
        sat.append(Staged(out_of_range(xs, fmt, lo, hi), 0, f"sat_{name}"))
        rom = c.membership_rom[i]
        width, bb = sw.widths[i], sw.base_bits[i]
        init = []
        for word, row in enumerate(rom.tolist()):
            first = int(sw.firsts[i][word])
            value = first
            for d in range(width):
                value |= int(row[first + d]) << (bb + d * mu_width)
            init.append(value)
        fields = sparse_fields(sw, i, mu_width)
        read = membership_read(
            m, name, c, i, init, bb + width * mu_width, fields, x.as_unsigned(), p.en
        )
        data = p.reg(read, name=f"mu_{name}_q")  # BRAM output register (DOA_REG)
        firsts.append(Staged(data[:bb], ROM_STAGE, f"first_{name}"))
        mus.append([data[bb + d * mu_width : bb + (d + 1) * mu_width] for d in range(width)])
    strengths = []
    for k, offs in enumerate(sw.combos):
        v = mus[0][offs[0]]
        for i in range(1, len(offs)):
            v = min_value(v, mus[i][offs[i]])
        w = round_shift(Value.cast(v), f_bits - g_bits, c.rounding.strength)
        strengths.append(
            Staged(
                p.reg(w, name=f"wc{k}", shape=unsigned(c.strength_format.width)),
                ROM_STAGE + 1,
                f"wc{k}",
            )
        )
    return strengths, firsts, sat
