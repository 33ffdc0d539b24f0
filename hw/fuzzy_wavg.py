# SPDX-License-Identifier: MIT
"""Fully pipelined ``wavg`` fuzzy controller core: one inference accepted per clock.

Implements docs/fixed-point.md steps 1-5 and W6-W9 from
:class:`octofuzz.golden.fixed.FixedConstants`. Structure (all widths and tables from the constants):

    ROM (BRAM, 1 clk) -> min per rule -> adder trees (den, one sum per distinct rule group)
    -> constant multiplies (DSP48) -> signed sum per distinct numerator -> |num|
    -> pipelined restoring divider (q_bits + 1 stages, shared den) -> sign/clamp/midpoint

Sharing that keeps the bits (integer sums are exact, the division rounds the magnitude):
``num[o] = Σ_s centroid_raw[o][s] * (Σ_{r in rules_for(o, s)} w_r)``; identical rule groups
share one sum; equal ``(group, |centroid|)`` products share one multiplier; outputs whose
per-rule coefficient vectors are equal or opposite (``dW3R = -dW1R`` in the paper) share one
numerator and one divider, the sign being applied per output before its clamp.

Handshake: the last stage feeds a :class:`octofuzz.hw.skid.SkidBuffer` whose registered ``i.ready``
is the pipeline enable ``en`` (every stage advances at once, ``i.ready = en``): ``en`` is one
flip-flop driving the clock enables of the whole datapath (no logic between ``o.ready`` and them, so
a consumer's ready never lands on that high fan-out net), and ``o.valid``, ``o.payload`` and
``i.ready`` are registers (no combinational path from ``o.ready`` to ``i.ready`` or ``o.valid``). A
stall holds every stage; the skid register catches the result that was already on its way.
Synchronous reset clears the valid bits only.
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Value, unsigned
from amaranth.lib import memory, wiring

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.hw.divider import divide_pipelined
from octofuzz.hw.fuzzy_common import (
    build_front_end,
    build_sparse_front_end,
    check_supported,
    drive_skid_valid,
    finish_output,
    stream_signature,
)
from octofuzz.hw.pipeline import Pipeline, Staged
from octofuzz.hw.plans import WavgPlan, share_pair_sums
from octofuzz.hw.skid import SkidBuffer

__all__ = ["FuzzyWavgCore"]


def _signed_tree(p: Pipeline, terms: list[tuple[Staged, int]], *, name: str):
    """Σ sign_i * term_i as an add/sub tree (1 level per stage); returns (Staged, sign)."""
    if not terms:
        return Staged(Const(0, 2).as_signed(), 0, name), 1
    stage, vals = p.align([t for t, _ in terms])

    def as_signed(v):
        v = Value.cast(v)
        return v if v.shape().signed else Cat(v, Const(0, 1)).as_signed()

    level = [(as_signed(v), s) for v, (_, s) in zip(vals, terms, strict=True)]
    depth = 0
    while len(level) > 1:
        nxt = []
        for i in range(0, len(level) - 1, 2):
            (a, sa), (b, sb) = level[i], level[i + 1]
            if sa == sb:
                nxt.append((a + b, sa))
            elif sa > 0:
                nxt.append((a - b, 1))
            else:
                nxt.append((b - a, 1))
        if len(level) % 2:
            nxt.append(level[-1])
        level = nxt
        depth += 1
        if len(level) > 1:
            level = [(p.reg(v, name=f"{name}_t{depth}_{i}"), s) for i, (v, s) in enumerate(level)]
            stage += 1
    v, s = level[0]
    return Staged(p.reg(v, name=f"{name}_sum"), stage + 1, name), s


class FuzzyWavgCore(wiring.Component):
    """``wavg`` core for one spec + fixed config (``constants`` from octofuzz.golden.fixed).

    Ports (:func:`octofuzz.hw.fuzzy_common.stream_signature`): ``i`` (payload: the raw input words)
    and ``o`` (payload: raw outputs, ``<input>_saturated``, ``no_rule_fired``), streams of
    ``amaranth.lib.stream``. ``latency`` = clocks from an accepted input to its ``o.valid``
    when never stalled, ``ii = 1``: from :class:`octofuzz.hw.plans.WavgPlan`, checked while
    building.
    """

    def __init__(self, *, constants):
        c = constants
        if c.architecture != "wavg":
            raise ValueError(f"FuzzyWavgCore needs architecture 'wavg', not {c.architecture!r}")
        check_supported(c)
        self.constants = c
        self.plan = WavgPlan(c)
        self.latency, self.ii = self.plan.latency, self.plan.ii
        super().__init__(stream_signature(c))

    def _build(self, m: Module) -> None:
        """Sums (dense or sparse front end) -> dividers -> outputs -> skid buffer."""
        c, plan = self.constants, self.plan
        m.submodules.out_skid = skid = SkidBuffer(shape=self.o.payload.shape())
        en = skid.i.ready
        m.d.comb += self.i.ready.eq(en)
        p = Pipeline(m, en)
        x = [self.i.payload[n] for n in c.input_names]
        if plan.sparse is not None:
            den, nums, sat = self._sparse_sums(m, p, x)
        else:
            den, nums, sat = self._dense_sums(m, p, x)
        quotients = self._quotients(p, den, nums)
        last = self._outputs(m, p, skid.i.payload, den, quotients, sat)
        drive_skid_valid(m, en, self.i.valid, last, skid, self.o)
        if last + 1 != plan.latency:  # + the skid buffer's output register
            raise AssertionError(f"wavg core: built latency {last + 1}, plan {plan.latency}")

    def _quotients(self, p: Pipeline, den: Staged, nums) -> list[tuple[Staged, Staged]]:
        """Per base numerator: ``|num|`` and its sign registered, then the pipelined divider
        (``q_bits + 3`` stages): ``(quotient, negative)``."""
        c, q_bits, d_bits = self.constants, self.plan.q_bits, self.constants.denominator_bits
        quotients = []
        for b, (num, tsign) in enumerate(nums):
            neg = num.value < 0
            mag = Mux(neg, -num.value, num.value)
            mag_s = Staged(
                p.reg(mag, name=f"mag{b}", shape=q_bits + d_bits), num.stage + 1, f"mag{b}"
            )
            neg_s = Staged(p.reg(neg ^ (tsign < 0), name=f"neg{b}"), num.stage + 1, f"neg{b}")
            q = divide_pipelined(
                p,
                mag_s,
                den,
                q_bits=q_bits,
                d_bits=d_bits,
                rounding=c.rounding.divide,
                name=f"div{b}",
            )
            quotients.append((q, neg_s))
        return quotients

    def _outputs(self, m: Module, p: Pipeline, result, den, quotients, sat) -> int:
        """Sign, clamp and midpoint per output (W9), the flags, all aligned to the last
        stage and driven onto ``result`` (the skid buffer's input); returns that stage."""
        c, plan = self.constants, self.plan
        zero = p.comb(lambda d: d == 0, den, name="den_zero")
        outs = []
        for o, (b, sign) in enumerate(plan.output_base):
            q, neg = quotients[b]
            if sign < 0:
                neg = p.comb(lambda v: ~v, neg, name=f"neg_o{o}")
            outs.append(finish_output(p, c, o, q, neg, zero))
        last = max(s.stage for s in outs)
        for o, name in enumerate(c.output_names):
            m.d.comb += result[name].eq(p.at(outs[o], last))
        for i, name in enumerate(c.input_names):
            m.d.comb += result[saturated_name(name)].eq(p.at(sat[i], last))
        m.d.comb += result[NO_RULE_FIRED].eq(p.at(zero, last))
        return last

    def _dense_sums(self, m, p, x):
        """All rules: den, one sum per distinct group, products, signed sums per base."""
        c, plan = self.constants, self.plan
        d_bits = c.denominator_bits
        w, sat = build_front_end(m, p, c, x)

        # den and every distinct rule-group sum, with shared pair sums (exact integer adds)
        group_rules = [tuple(range(len(w)))] + list(plan.groups)
        pairs, reduced = share_pair_sums(group_rules)
        nodes = list(w)
        for a, b in pairs:
            nodes.append(
                p.stage(
                    p.comb(lambda x, y: x + y, nodes[a], nodes[b], name=f"pair{len(nodes)}"),
                    shape=unsigned(d_bits),  # a partial sum of strengths <= den < 2**d_bits
                )
            )

        def group_sum(ids, name):
            terms = [nodes[i] for i in ids]
            if len(terms) == 1:
                return terms[0]
            return p.tree(terms, lambda a, b: a + b, name=name, shape=unsigned(d_bits))

        den = group_sum(reduced[0], "den")
        sums = {
            gid: group_sum(reduced[1 + k], f"gsum{gid}")
            for k, gid in enumerate(plan.groups.values())
        }
        prods = {}
        for (gid, mag), pid in plan.products.items():
            # unsigned group sum x unsigned constant (<= 25 x 18: one DSP48E1), registered
            # twice so that Yosys can pack MREG and PREG
            prod = p.comb(lambda v, mag=mag: v * mag, sums[gid], name=f"prod{pid}")
            prods[pid] = p.stage(p.stage(prod))

        nums = [
            _signed_tree(p, [(prods[pid], s) for pid, s in terms], name=f"num{b}")
            for b, terms in enumerate(plan.bases)
        ]
        return den, nums, sat

    def _sparse_sums(self, m, p, x):
        """Active window only: per set combination its strength, and from a ROM addressed
        by the windows' first sets the rule's coefficient per base and whether it exists."""
        c, plan = self.constants, self.plan
        sw = plan.sparse
        d_bits = c.denominator_bits
        w, firsts, sat = build_sparse_front_end(m, p, c, x, sw)
        n_bases = len(plan.bases)
        cw = plan.q_bits + 1  # signed coefficient: |centroid_raw| < 2**q_bits
        entry = 1 + n_bases * cw
        depth_bits = sum(sw.base_bits)
        init = []
        for address in range(1 << depth_bits):
            bases, shift = [], 0
            for bb in sw.base_bits:
                bases.append((address >> shift) & ((1 << bb) - 1))
                shift += bb
            word = 0
            for k, offs in enumerate(sw.combos):
                r = sw.rule_for(bases, offs)
                field = 0
                if r is not None:
                    field = 1
                    for b in range(n_bases):
                        coef = plan.coefficient(c, b, r)
                        field |= (coef & ((1 << cw) - 1)) << (1 + b * cw)
                word |= field << (k * entry)
            init.append(word)
        rom = memory.Memory(shape=unsigned(len(sw.combos) * entry), depth=len(init), init=init)
        m.submodules.rule_rom = rom
        port = rom.read_port(domain="sync", transparent_for=())
        first_stage, addr_parts = p.align(firsts)
        m.d.comb += [port.addr.eq(Cat(*addr_parts)), port.en.eq(p.en)]
        data = p.reg(port.data, name="rule_rom_q")  # BRAM output register
        stage = first_stage + 2
        den_terms, prods = [], [[] for _ in range(n_bases)]
        for k, wk in enumerate(w):
            field = data[k * entry : (k + 1) * entry]
            exists = Staged(field[0], stage, f"exists{k}")
            den_terms.append(p.comb(lambda e, v: Mux(e, v, 0), exists, wk, name=f"dterm{k}"))
            for b in range(n_bases):
                coef = Staged(
                    field[1 + b * cw : 1 + (b + 1) * cw].as_signed(), stage, f"coef{k}_{b}"
                )
                prod = p.comb(
                    lambda v, cf: Cat(v, Const(0, 1)).as_signed() * cf,
                    wk,
                    coef,
                    name=f"prod{k}_{b}",
                )
                prods[b].append(p.stage(p.stage(prod)))  # MREG + PREG
        den = p.tree(den_terms, lambda a, bb: a + bb, name="den", shape=unsigned(d_bits))
        nums = [_signed_tree(p, [(t, 1) for t in prods[b]], name=f"num{b}") for b in range(n_bases)]
        return den, nums, sat

    def elaborate(self, platform):
        m = Module()
        self._build(m)
        return m
