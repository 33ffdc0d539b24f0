# SPDX-License-Identifier: MIT
"""Fully pipelined Sugeno (TSK) core, ``architecture = "sugeno"``: one inference per clock.

Implements docs/fixed-point.md steps 1-5 and S1-S7 from
:class:`octofuzz.golden.fixed.FixedConstants` (zero and first order, ``wtaver`` / ``wtsum``);
the schedule is :class:`octofuzz.hw.plans.SugenoPlan`, checked while building. Structure:

    ROM (BRAM) -> strengths (:func:`octofuzz.hw.fuzzy_common.build_front_end`) -> per output
    den + one group sum per used set ─┐
    saturated inputs -> per linear set a_i * x_i (DSP48E1, MREG + PREG) -> adder tree + c
    -> |acc| -> round + saturate = level z ─┤
    group sum x level (DSP48E1) -> numerator tree -> wtaver: |num| -> pipelined divider
    (own denominator per output) | wtsum: |num| -> round by G + saturate -> midpoint if
    den == 0 -> output register -> skid buffer

Sharing that keeps the bits (integer sums are exact): ``num[o] = Σ_s z[o, s] Σ_{r in
rules_for(o, s)} w_r``; identical rule groups share one sum. The level units run beside the
membership ROMs (they need the inputs only), so first order costs no latency over zero order
unless its multiply-add tree is the longer path. Handshake and stall behaviour as
:class:`octofuzz.hw.fuzzy_wavg.FuzzyWavgCore` (one enable, registered ``i.ready`` from the skid
buffer).
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Value, signed, unsigned
from amaranth.lib import wiring

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.hw.divider import divide_pipelined
from octofuzz.hw.fuzzy_common import (
    build_front_end,
    check_supported,
    drive_skid_valid,
    round_shift,
    shape_of,
    stream_signature,
)
from octofuzz.hw.pipeline import Pipeline, Staged
from octofuzz.hw.plans import SugenoPlan
from octofuzz.hw.skid import SkidBuffer

__all__ = ["FuzzySugenoCore"]


def _as_signed(v) -> Value:
    v = Value.cast(v)
    return v if v.shape().signed else Cat(v, Const(0, 1)).as_signed()


def _round_saturate(fmt, mag: Value, neg: Value, shift: int, mode: str) -> Value:
    """``clamp(±round_mode(mag / 2**shift), fmt)`` with the rounding on the magnitude."""
    q = Value.cast(round_shift(mag, shift, mode))
    width = max(len(q) + 1, fmt.width) + 1
    lo, hi = Const(fmt.min_raw, signed(width)), Const(fmt.max_raw, signed(width))
    negative = Mux(q > -fmt.min_raw, lo, -q.as_signed())
    positive = Mux(q > fmt.max_raw, hi, q.as_signed())
    return Mux(neg, negative, positive)


class FuzzySugenoCore(wiring.Component):
    """Sugeno core for one spec + fixed config (``constants`` from octofuzz.golden.fixed).

    Ports as :class:`octofuzz.hw.fuzzy_wavg.FuzzyWavgCore`
    (:func:`octofuzz.hw.fuzzy_common.stream_signature`); ``latency`` and ``ii = 1`` from
    :class:`octofuzz.hw.plans.SugenoPlan`.
    """

    def __init__(self, *, constants):
        c = constants
        if c.architecture != "sugeno":
            raise ValueError(f"FuzzySugenoCore needs architecture 'sugeno', not {c.architecture!r}")
        check_supported(c)
        self.constants = c
        self.plan = SugenoPlan(c)
        self.latency, self.ii = self.plan.latency, self.plan.ii
        super().__init__(stream_signature(c))

    def elaborate(self, platform):
        m = Module()
        c, plan = self.constants, self.plan
        m.submodules.out_skid = skid = SkidBuffer(shape=self.o.payload.shape())
        en = skid.i.ready
        m.d.comb += self.i.ready.eq(en)
        p = Pipeline(m, en)
        x = [self.i.payload[n] for n in c.input_names]
        w, sat = build_front_end(m, p, c, x)
        d_bits = c.denominator_bits
        x_sat = []
        for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
            xv = Value.cast(x[i])
            xs = xv.as_signed() if fmt.signed else xv.as_unsigned()
            lo, hi = c.input_lo_raw[i], c.input_hi_raw[i]
            clamped = Mux(xs < lo, lo, Mux(xs > hi, hi, xs))
            x_sat.append(
                Staged(p.reg(clamped, name=f"xsat_{name}", shape=shape_of(fmt)), 1, f"xsat_{name}")
            )

        sums: dict[tuple[int, ...], Staged] = {}

        def group_sum(rules, name):
            rules = tuple(rules)
            if len(rules) == 1:
                return w[rules[0]]
            if rules not in sums:
                sums[rules] = p.tree(
                    [w[r] for r in rules], lambda a, b: a + b, name=name, shape=unsigned(d_bits)
                )
            return sums[rules]

        outs, zeros = [], []
        for o, oname in enumerate(c.output_names):
            fmt = c.output_formats[o]
            used = [r for r in range(c.n_rules) if c.consequents[r, o] >= 0]
            if used:
                den = group_sum(used, f"den_{oname}")
            else:
                den = Staged(Const(0, unsigned(d_bits)), 0, f"den_{oname}")
            zero = p.comb(lambda d: d == 0, den, name=f"den_zero_{oname}")
            zeros.append(zero)
            prods = []
            for s in sorted({int(c.consequents[r, o]) for r in used}):
                g = group_sum(c.rules_for(o, s), f"g_{oname}_{s}")
                if c.level_linear[o][s]:
                    z = self._level(p, o, s, x_sat)
                    prod = p.comb(lambda a, b: _as_signed(a) * b, g, z, name=f"wz_{oname}_{s}")
                elif int(c.level_raw[o][s]) != 0:
                    level = Const(int(c.level_raw[o][s]), shape_of(fmt))
                    prod = p.comb(lambda a, k=level: _as_signed(a) * k, g, name=f"wz_{oname}_{s}")
                else:
                    continue
                prods.append(p.stage(p.stage(prod)))  # MREG + PREG
            n_shape = signed(c.numerator_bits)
            if prods:
                num = p.tree(
                    prods,
                    lambda a, b: a + b,
                    name=f"num_{oname}",
                    levels_per_stage=1,
                    shape=n_shape,
                )
            else:
                num = Staged(Const(0, n_shape), 0, f"num_{oname}")
            neg = p.comb(lambda v: v < 0, num, name=f"neg_{oname}")
            mag = p.comb(lambda v: Mux(v < 0, -v, v), num, name=f"mag_{oname}")
            if c.sugeno_defuzz == "wtaver":
                q_bits = plan.q_bits[o]
                mag_s = p.stage(mag, shape=unsigned(q_bits + d_bits))
                neg_s = p.stage(neg)
                q = divide_pipelined(
                    p,
                    mag_s,
                    den,
                    q_bits=q_bits,
                    d_bits=d_bits,
                    rounding=c.rounding.divide,
                    name=f"div_{oname}",
                )
                value = p.comb(
                    lambda qv, nv: Mux(nv, -_as_signed(qv), _as_signed(qv)),
                    q,
                    neg_s,
                    name=f"q_{oname}",
                )
            else:
                mag_s = p.stage(mag, shape=unsigned(c.numerator_bits))
                neg_s = p.stage(neg)
                g_bits = c.strength_format.frac_bits
                value = p.stage(
                    p.comb(
                        lambda mv, nv, f=fmt, g=g_bits: _round_saturate(
                            f, mv, nv, g, c.rounding.divide
                        ),
                        mag_s,
                        neg_s,
                        name=f"q_{oname}",
                    ),
                    shape=shape_of(fmt),
                )
            mid = Const(c.output_mid_raw[o], shape_of(fmt))
            out = p.comb(lambda v, zz, k=mid: Mux(zz, k, v), value, zero, name=f"res_{oname}")
            outs.append(p.stage(out, name=f"out_{oname}", shape=shape_of(fmt)))

        flag = zeros[0]
        for other in zeros[1:]:
            flag = p.comb(lambda a, b: a | b, flag, other, name="no_rule")
        last = max([o.stage for o in outs] + [flag.stage])
        result = skid.i.payload
        for o, name in enumerate(c.output_names):
            m.d.comb += result[name].eq(p.at(outs[o], last))
        for i, name in enumerate(c.input_names):
            m.d.comb += result[saturated_name(name)].eq(p.at(sat[i], last))
        m.d.comb += result[NO_RULE_FIRED].eq(p.at(flag, last))
        drive_skid_valid(m, en, self.i.valid, last, skid, self.o)
        if last != plan.last or last + 1 != plan.latency:
            raise AssertionError(f"sugeno core: built latency {last + 1}, plan {plan.latency}")
        return m

    def _level(self, p: Pipeline, o: int, s: int, x_sat: list[Staged]) -> Staged:
        """S1-S3: ``z = sat(round_linear((c + Σ a_i x_i 2**k_i) / 2**(L - f_out)))``."""
        c = self.constants
        fmt, afmt = c.output_formats[o], c.coefficient_formats[o]
        bits, frac = c.linear_bits[o], c.linear_frac[o]
        name = f"lvl_{c.output_names[o]}_{s}"
        terms = []
        for i, xs in enumerate(x_sat):
            a = int(c.coefficient_raw[o][s, i])
            if a == 0:
                continue
            k = frac - afmt.frac_bits - c.input_formats[i].frac_bits
            prod = p.comb(lambda v, a=a: v * Const(a, signed(afmt.width)), xs, name=f"{name}_m{i}")
            prod = p.stage(p.stage(prod))  # MREG + PREG
            terms.append(Staged(_as_signed(prod.value).shift_left(k), prod.stage, prod.name))
        # the constant term joins in the products' stage: a constant needs no delay registers
        # (a reset-less register chain loaded with it would not fold away: its initial value
        # differs)
        stage = max((t.stage for t in terms), default=0)
        terms.append(Staged(Const(int(c.level_raw[o][s]), signed(bits)), stage, f"{name}_c"))
        acc = p.tree(terms, lambda a, b: a + b, name=f"{name}_acc", shape=signed(bits))
        neg = p.stage(p.comb(lambda v: v < 0, acc, name=f"{name}_neg"))
        mag = p.stage(
            p.comb(lambda v: Mux(v < 0, -v, v), acc, name=f"{name}_mag"), shape=unsigned(bits)
        )
        z = p.comb(
            lambda mv, nv: _round_saturate(fmt, mv, nv, frac - fmt.frac_bits, c.rounding.linear),
            mag,
            neg,
            name=f"{name}_z",
        )
        return p.stage(z, shape=shape_of(fmt))
