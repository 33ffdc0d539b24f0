# SPDX-License-Identifier: MIT
"""Folded ``centroid`` fuzzy controller core (discretised Mamdani, docs/fixed-point.md C6'-C12).

Structure, all from :class:`octofuzz.golden.fixed.FixedConstants`:

    front end (folded, :class:`FrontEndPlan`): ROM (BRAM, output register held) -> one step
        per clock: the step's rule strength(s) (memberships muxed from the held ROM words,
        min, rounding) -> W_g <= max(W_g, w) for the groups of the rule -> W buffer
    engine (folded): M samples per output, ``lanes`` per clock, M / lanes clocks:
        lane ROM (per slot: sample membership + which of the lane's groups; sample points
        shared) -> agg = max_slot min(W_g, mu) -> agg * y + P(previous lane) (DSP48
        post-adder chain: lane s runs s clocks after lane 0) -> accumulate
    sequential dividers (q_bits + 1 clocks, one per distinct output) -> sign/clamp/midpoint
        -> output register

Lane ``l`` handles the contiguous samples ``k = l*B .. l*B + B - 1`` (``B = M / lanes``), so
it only needs the few output sets that are non-zero there (the sums are exact integers: the
order never changes the bits). Outputs whose aggregated curves are equal or mirrored
(``agg_o'[k] = agg_o[M-1-k]`` and ``y_o'[k] = -y_o[M-1-k]``, e.g. ``dW3R = -dW1R``) share one
engine and one divider, the sign being applied per output before its clamp.

Handshake: the front end takes an input when it is idle and the W buffer is free or being
taken (``s_ready``); the engine stalls while its finished sums wait for a busy divider; the
output register holds under backpressure (``m_valid`` is a register; no combinational
ready->valid path).
Initiation interval: ``max(B, q_bits + 3, steps + 3)`` (engine, divider, front end; the
front end is sized not to be the largest); ``latency`` is the first inference's
input-to-output clock count.
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Signal, Value, signed, unsigned
from amaranth.lib import memory, wiring

from octofuzz.hw.divider import RoundBitDivider
from octofuzz.hw.fuzzy_common import (
    check_supported,
    clamp_output,
    max_value,
    min_value,
    round_shift,
    shape_of,
    sparse_windows,
    stream_signature,
    strength_groups,
)
from octofuzz.hw.pipeline import Pipeline, Staged, discard

__all__ = ["CentroidPlan", "FrontEndPlan", "FuzzyCentroidCore", "FE_LEAD"]

#: Clocks from an accepted input to the first rule step (membership BRAM read + its output
#: register); the W buffer is valid ``FE_LEAD + steps + 1`` clocks after the input.
FE_LEAD = 2


class FrontEndPlan:
    """Serial (folded) rule evaluation of the centroid front end (pure Python, no HDL).

    ``steps`` clocks per inference, ``slots`` rule strengths per clock.

    * ``sparse`` (:func:`octofuzz.hw.fuzzy_common.sparse_windows` applies, e.g. the paper): one set
      combination of the active windows per step (``slots = 1``, ``steps`` = combinations);
      its rule and that rule's groups come from a table ROM addressed by (step, first sets).
      A rule outside the windows has a zero membership, so ``w_r = 0`` adds nothing to a max.
      Used only while the combinations fit in ``budget`` steps.
    * ``dense`` (don't-care antecedents, wide windows, duplicated antecedents): every rule,
      ``order[t][j]`` (-1 = none) in slot ``j`` of step ``t``; ``slots`` is the fewest that
      keep ``steps <= budget`` (so the front end never sets the initiation interval); the
      greedy order avoids two rules of one group in the same step where it can.
    """

    def __init__(self, c, groups: dict[tuple[int, ...], int], budget: int):
        self.n_groups = len(groups)
        self.rule_groups: list[list[int]] = [[] for _ in range(c.n_rules)]
        for rules, gid in groups.items():
            for r in rules:
                self.rule_groups[r].append(gid)
        self.sparse = sparse_windows(c)
        if self.sparse is not None and len(self.sparse.combos) > max(1, budget):
            self.sparse = None  # one combination per clock would set the II: dense instead
        self.order: list[list[int]] | None = None
        if self.sparse is not None:
            self.slots = 1
            self.steps = len(self.sparse.combos)
            return
        n = c.n_rules
        self.slots = max(1, -(-n // max(1, budget)))
        self.steps = max(1, -(-n // self.slots))
        order = [[-1] * self.slots for _ in range(self.steps)]
        used: list[set[int]] = [set() for _ in range(self.steps)]
        fill = [0] * self.steps
        for r in sorted(range(n), key=lambda r: -len(self.rule_groups[r])):
            free = [t for t in range(self.steps) if fill[t] < self.slots]
            clean = [t for t in free if not used[t] & set(self.rule_groups[r])]
            t = (clean or free)[0]
            order[t][fill[t]] = r
            fill[t] += 1
            used[t] |= set(self.rule_groups[r])
        self.order = order

    @property
    def mode(self) -> str:
        return "sparse" if self.sparse is not None else "dense"

    def table(self, c) -> tuple[int, list[int]]:
        """sparse: ``(step bits, words)``; word at ``step | first_0 << sb | first_1 << ...``
        holds the group bits of that combination's rule and, above them, "rule exists"."""
        sw = self.sparse
        step_bits = max(1, (self.steps - 1).bit_length())
        base_bits = sw.base_bits
        words = []
        for addr in range(1 << (step_bits + sum(base_bits))):
            t = addr & ((1 << step_bits) - 1)
            rest = addr >> step_bits
            bases = []
            for bb in base_bits:
                bases.append(rest & ((1 << bb) - 1))
                rest >>= bb
            rule = sw.rule_for(bases, sw.combos[t]) if t < self.steps else None
            word = 0
            if rule is not None:
                for g in self.rule_groups[rule]:
                    word |= 1 << g
                word |= 1 << self.n_groups
            words.append(word)
        return step_bits, words


def const_table(values: list[int], index: Value, n: int) -> Value:
    """``values[index]`` (constants ``0 .. n-1``) as one bit-select per result bit (a LUT
    each; no case statement, so no overlapping-case lint)."""
    width = max(1, (n - 1).bit_length())
    bits = []
    for b in range(width):
        word = sum(1 << k for k, v in enumerate(values) if (v >> b) & 1)
        bits.append(Const(word, max(1, len(values))).bit_select(index, 1))
    return Cat(*bits)


def mux_tree(options: list, sel: Value) -> Value:
    """``options[sel]`` as a binary tree of 2:1 muxes on the bits of ``sel``."""
    level = [Value.cast(v) for v in options]
    bit = 0
    while len(level) > 1:
        level = [
            Mux(sel[bit], level[i + 1], level[i]) if i + 1 < len(level) else level[i]
            for i in range(0, len(level), 2)
        ]
        bit += 1
    return level[0]


def lane_slots(mems: list[list[int]]) -> tuple[int, list[list[tuple[int, int]]]]:
    """Slots of a lane: ``(P, rows)``; ``rows[k][q] = (sel, mu)``: slot ``q`` of sample ``k``
    holds the membership of the lane's group ``q + sel`` (``0 <= sel <= groups - P``).

    ``P`` = the most non-zero memberships of one sample (at least 1). With P = groups
    (or only 2 groups) every group has its slot (``sel = 0``). A group with a zero
    membership adds ``min(W, 0) = 0`` to the max, so leaving it out changes no bit.
    """
    n = len(mems[0]) if mems else 0
    p_max = max((sum(1 for v in row if v) for row in mems), default=0)
    if n <= 2 or p_max >= n:
        return n, [[(0, v) for v in row] for row in mems]
    p = max(1, p_max)
    rows = []
    for row in mems:
        nz = [j for j, v in enumerate(row) if v]
        slots = [(0, 0)] * p
        q_prev = -1
        for j in nz:
            q = max(q_prev + 1, j - (n - p))
            assert q <= j and q < p
            slots[q] = (j - q, row[j])
            q_prev = q
        rows.append(slots)
    return p, rows


class CentroidPlan:
    """Groups, shared output engines and per-lane tables (pure Python, no HDL)."""

    def __init__(self, c):
        self.groups = strength_groups(c)
        m_samples, lanes = c.samples, c.lanes
        self.block = m_samples // lanes
        keys: dict[tuple, int] = {}
        self.bases: list[int] = []  # base -> representative output
        self.output_base: list[tuple[int, int]] = []
        for o in range(len(c.output_names)):
            curve = self._curve(c, o)
            y = tuple(int(v) for v in c.sample_raw[o])
            key = (curve, y)
            mirror = (curve[::-1], tuple(-v for v in y[::-1]))
            if key in keys:
                self.output_base.append((keys[key], 1))
            elif mirror in keys:
                self.output_base.append((keys[mirror], -1))
            else:
                keys[key] = len(self.bases)
                self.bases.append(o)
                self.output_base.append((keys[key], 1))
        # per base, per lane: (group ids, rows of memberships, rows of sample points)
        self.lanes: list[list[tuple[list[int], list[list[int]], list[int]]]] = []
        for o in self.bases:
            curve = self._curve(c, o)
            per_lane = []
            for lane in range(lanes):
                ks = range(lane * self.block, (lane + 1) * self.block)
                gids = sorted({g for k in ks for g, _ in curve[k]})
                mems = [[dict(curve[k]).get(g, 0) for g in gids] for k in ks]
                ys = [int(c.sample_raw[o][k]) for k in ks]
                per_lane.append((gids, mems, ys))
            self.lanes.append(per_lane)
        biggest = max((abs(int(v)) for arr in c.sample_raw for v in arr), default=1)
        self.q_bits = max(1, biggest.bit_length())
        #: engine + divider initiation interval (RoundBitDivider: q_bits + 1 clocks,
        #: + take + load); the front end gets the rest: FE_LEAD + steps + 1 <= it
        self.engine_ii = max(self.block, self.q_bits + 3)
        self.front_end = FrontEndPlan(c, self.groups, self.engine_ii - FE_LEAD - 1)

    def _curve(self, c, o):
        """Per sample: sorted (group id, membership) of the sets that can contribute."""
        sets = sorted({int(v) for v in c.consequents[:, o].tolist() if v >= 0})
        group_of = {s: self.groups[c.rules_for(o, s)] for s in sets}
        sm = c.sample_membership[o]
        return tuple(
            tuple(sorted((group_of[s], int(sm[k, s])) for s in sets if int(sm[k, s]) > 0))
            for k in range(sm.shape[0])
        )

    def summary(self) -> dict[str, int]:
        return {
            "groups": len(self.groups),
            "engines": len(self.bases),
            "active_lanes": sum(1 for b in self.lanes for lane in b if lane[0]),
            "front_end": self.front_end.mode,
            "steps": self.front_end.steps,
            "slots": self.front_end.slots,
        }


class FuzzyCentroidCore(wiring.Component):
    """``centroid`` core for one spec + fixed config (``constants`` from octofuzz.golden.fixed).

    Ports as :class:`octofuzz.hw.fuzzy_wavg.FuzzyWavgCore`
    (:func:`octofuzz.hw.fuzzy_common.stream_signature`). ``latency``: clocks from an accepted input
    to its ``m_valid`` on an idle core; ``ii``: clocks between accepted inputs in a full stream
    without backpressure.
    """

    def __init__(self, *, constants):
        c = constants
        if c.architecture != "centroid":
            raise ValueError(
                f"FuzzyCentroidCore needs architecture 'centroid', not {c.architecture!r}"
            )
        check_supported(c)
        self.constants = c
        self.plan = CentroidPlan(c)
        super().__init__(stream_signature(c))
        dry = Module()
        self.latency, self.ii = self._build(dry)
        discard(dry)

    def _build(self, m: Module):
        c, plan = self.constants, self.plan
        g_width = c.strength_format.width
        d_bits = c.denominator_bits
        q_bits = plan.q_bits

        # ------------------------------------------------------------ front end + W buffer
        take_w = Signal()
        wbuf, wflags, wbuf_valid = self._front_end(m, take_w)
        n_groups = len(wbuf)

        # ------------------------------------------------------------ engine
        eng_en = Signal()
        pe = Pipeline(m, eng_en)
        block = plan.block
        issuing = Signal()
        t = Signal(range(max(block, 2)))
        w_eng = [Signal(g_width, name=f"w_eng{g}", reset_less=True) for g in range(n_groups)]
        f_eng = Signal(len(wflags), reset_less=True)
        # t_last / t_first are registers (t == B-1 / t == 0), so that the handshake
        # (can_start -> s_ready -> front-end enables) does not wait for a comparator
        t_last = Signal(init=block == 1)
        t_first = Signal(init=1)
        last_issue = issuing & t_last
        can_start = (~issuing | last_issue) & wbuf_valid
        m.d.comb += take_w.eq(eng_en & can_start)
        with m.If(eng_en):
            with m.If(issuing):
                m.d.sync += [t.eq(t + 1), t_last.eq(t == block - 2), t_first.eq(0)]
                with m.If(last_issue):
                    m.d.sync += [issuing.eq(0), t.eq(0), t_last.eq(block == 1), t_first.eq(1)]
            with m.If(can_start):
                m.d.sync += [
                    issuing.eq(1),
                    t.eq(0),
                    t_last.eq(block == 1),
                    t_first.eq(1),
                    f_eng.eq(wflags),
                ]
                m.d.sync += [w_eng[g].eq(wbuf[g]) for g in range(n_groups)]
        w0 = [Staged(w_eng[g], 0, f"weng{g}") for g in range(n_groups)]
        flags0 = Staged(f_eng, 0, "flags")
        ctl0 = Staged(Cat(issuing, issuing & t_first, last_issue), 0, "ctl")

        num_terms, den_terms = [], []
        # Lane ``s`` of an engine (s-th lane with groups) runs ``s`` clocks after lane 0 (its
        # ROM address is ``t`` delayed by s), so that the sum over lanes is a chain
        # P_s = agg_s * y_s + P_(s-1): the DSP48E1 post-adders (MREG, PREG), no LUT adders.
        t_st = Staged(t, 0, "t")
        start_st = Staged(issuing & t_first, 0, "start")
        w_copies: dict[tuple[int, int], Value] = {}

        def w_at(g, stage):
            """W_g as seen by a sample in ``stage``: a copy loaded when the issue's first
            sample reaches ``stage`` (W_g holds >= B clocks), else a delay chain."""
            if stage > block:
                return pe.at(w0[g], stage)
            if (g, stage) not in w_copies:
                pulse = pe.at(start_st, stage - 1)
                reg = Signal(g_width, name=f"weng{g}_c{stage}", reset_less=True)
                with m.If(eng_en & pulse):
                    m.d.sync += reg.eq(w_eng[g])
                w_copies[(g, stage)] = reg
            return w_copies[(g, stage)]

        # sample points: one ROM per distinct (y column, skew), shared by the engines (the
        # paper's outputs all have the same sample points)
        y_roms: dict[tuple, Staged] = {}

        def lane_y(lane, ys, y_fmt, skew):
            key = (tuple(ys), y_fmt.width, y_fmt.signed, skew)
            if key not in y_roms:
                name = f"y_rom{len(y_roms)}_l{lane}"
                mask = (1 << y_fmt.width) - 1
                rom = memory.Memory(
                    shape=unsigned(y_fmt.width), depth=block, init=[v & mask for v in ys]
                )
                m.submodules[name] = rom
                port = rom.read_port(domain="sync", transparent_for=())
                m.d.comb += [port.addr.eq(pe.at(t_st, skew)), port.en.eq(eng_en)]
                data = pe.reg(port.data, name=f"{name}_q")  # BRAM out reg
                y = data.as_signed() if y_fmt.signed else data
                y_roms[key] = Staged(Value.cast(y), skew + 2, name)
            return y_roms[key]

        for b, per_lane in enumerate(plan.lanes):
            entries = []
            for lane, (gids, mems, ys) in enumerate(per_lane):
                if not gids:
                    continue
                skew = len(entries)
                y_fmt = c.output_formats[plan.bases[b]]
                # one slot per group, or (at most P < groups non-zero per sample) P slots,
                # slot q holding group q + sel (sel from the ROM word, 0 .. groups - P)
                slots_p, rows = lane_slots(mems)
                n_opt = len(gids) - slots_p + 1
                sel_w = (n_opt - 1).bit_length()
                slot_w = g_width + sel_w
                init = []
                for row in rows:
                    word = 0
                    for q, (off, v) in enumerate(row):
                        word |= (v | (off << g_width)) << (q * slot_w)
                    init.append(word)
                rom = memory.Memory(shape=unsigned(slots_p * slot_w), depth=block, init=init)
                m.submodules[f"lane_rom_b{b}_l{lane}"] = rom
                port = rom.read_port(domain="sync", transparent_for=())
                m.d.comb += [port.addr.eq(pe.at(t_st, skew)), port.en.eq(eng_en)]
                data = pe.reg(port.data, name=f"lane_rom_b{b}_l{lane}_q")  # BRAM out reg
                # stage skew + 2: registered ROM data; W aligned to it. One min per slot
                # (registered), then a max tree with one level per stage.
                mins = []
                for q in range(slots_p):
                    word = data[q * slot_w : (q + 1) * slot_w]
                    mu_q = word[:g_width]
                    w_opts = [w_at(gids[q + o], skew + 2) for o in range(n_opt)]
                    w_q = mux_tree(w_opts, word[g_width:]) if n_opt > 1 else w_opts[0]
                    v = Staged(min_value(w_q, mu_q), skew + 2, f"vmin_b{b}_l{lane}_{q}")
                    mins.append(pe.stage(v))
                if len(mins) == 1:
                    agg_s = mins[0]
                else:
                    agg_s = pe.tree(mins, max_value, name=f"agg_b{b}_l{lane}", levels_per_stage=1)
                entries.append((lane, skew, agg_s, lane_y(lane, ys, y_fmt, skew)))
            if not entries:
                num_terms.append(Staged(Const(0, 1), 0, f"lnum{b}"))
                den_terms.append(Staged(Const(0, 1), 0, f"lden{b}"))
                continue
            # lane s enters the chains in stage base + s
            base = max(agg_s.stage - skew for _, skew, agg_s, _ in entries)
            num = den = None
            for lane, skew, agg_s, y_rom in entries:
                st = base + skew
                a = pe.at(agg_s, st)
                prod = Cat(a, Const(0, 1)).as_signed() * pe.at(y_rom, st)
                mreg = pe.reg(prod, name=f"prod_b{b}_l{lane}_m")  # MREG, stage st + 1
                total = mreg if num is None else mreg + num.value  # num: stage st + 1
                num = Staged(pe.reg(total, name=f"lnum_b{b}_l{lane}"), st + 2, f"lnum{b}")
                dsum = a if den is None else a + den.value  # den: stage st
                den = Staged(pe.reg(dsum, name=f"lden_b{b}_l{lane}"), st + 1, f"lden{b}")
            num_terms.append(num)
            den_terms.append(den)
        acc_stage = max([x.stage for x in num_terms + den_terms] + [1])
        # the control bits must be reset (mid-stream reset drains the engine)
        ctl = ctl0.value
        for k in range(acc_stage):
            nxt = Signal(3, name=f"ctl_s{k + 1}")
            with m.If(eng_en):
                m.d.sync += nxt.eq(ctl)
            ctl = nxt
        valid_a, first_a, last_a = ctl[0], ctl[1], ctl[2]
        flags_a = pe.at(flags0, acc_stage)

        acc_num = [
            Signal(signed(c.numerator_bits), name=f"acc_num{b}", reset_less=True)
            for b in range(len(plan.bases))
        ]
        acc_den = [
            Signal(unsigned(d_bits), name=f"acc_den{b}", reset_less=True)
            for b in range(len(plan.bases))
        ]
        acc_flags = Signal(len(wflags), reset_less=True)
        acc_done = Signal()
        div_busy = Signal()
        take = Signal()
        m.d.comb += take.eq(acc_done & ~div_busy)
        m.d.comb += eng_en.eq(~(acc_done & valid_a & ~take))
        with m.If(take):
            m.d.sync += acc_done.eq(0)
        # (delay registers must be created outside the conditional block below)
        aligned = [
            (pe.at(num_terms[b], acc_stage), pe.at(den_terms[b], acc_stage))
            for b in range(len(plan.bases))
        ]
        with m.If(eng_en & valid_a):
            for b, (nt, dt) in enumerate(aligned):
                m.d.sync += [
                    # (first: 0 + term; the mask folds into the adder's LUTs)
                    acc_num[b].eq(Mux(first_a, 0, acc_num[b]) + nt),
                    acc_den[b].eq(Mux(first_a, 0, acc_den[b]) + dt),
                ]
            with m.If(last_a):
                m.d.sync += [acc_done.eq(1), acc_flags.eq(flags_a)]

        # ------------------------------------------------------------ dividers + output
        divs = []
        neg = []
        zero = []
        res_flags = Signal(len(wflags), reset_less=True)
        for b in range(len(plan.bases)):
            div = RoundBitDivider(q_bits=q_bits, d_bits=d_bits, rounding=c.rounding.divide)
            m.submodules[f"div{b}"] = div
            n_neg = acc_num[b][-1]
            # |num| = (num ^ sign) + sign: one LUT per bit in the carry chain
            mag = (acc_num[b].as_unsigned() ^ n_neg.replicate(c.numerator_bits)) + n_neg
            nb = Signal(name=f"div_neg{b}", reset_less=True)
            zb = Signal(name=f"div_zero{b}", reset_less=True)
            m.d.comb += [div.start.eq(take), div.n.eq(mag), div.d.eq(acc_den[b])]
            with m.If(take):
                m.d.sync += [nb.eq(n_neg), zb.eq(acc_den[b] == 0)]
            divs.append(div)
            neg.append(nb)
            zero.append(zb)
        with m.If(take):
            m.d.sync += [div_busy.eq(1), res_flags.eq(acc_flags)]
        load = Signal()
        m.d.comb += load.eq(div_busy & divs[0].done & (~self.m_valid | self.m_ready))
        with m.If(self.m_valid & self.m_ready):
            m.d.sync += self.m_valid.eq(0)
        with m.If(load):
            m.d.sync += [self.m_valid.eq(1), div_busy.eq(0)]
        for o, name in enumerate(c.output_names):
            b, sgn = plan.output_base[o]
            negative = ~neg[b] if sgn < 0 else neg[b]
            reg = Signal(shape_of(c.output_formats[o]), name=f"out_{name}", reset_less=True)
            # ±(quo + inc) = (quo ^ sign) + (inc ^ sign): one adder (a LUT per bit), then
            # clamp / midpoint
            q_ext = Cat(divs[b].quo, Const(0, 2))
            signed_q = ((q_ext ^ negative.replicate(len(q_ext))) + (divs[b].inc ^ negative))[
                : len(q_ext)
            ]
            signed_q = signed_q.as_signed()
            with m.If(load):
                m.d.sync += reg.eq(clamp_output(c, o, signed_q, Const(0, 1), zero[b]))
            m.d.comb += getattr(self, f"m_{name}").eq(reg)
        flag_reg = Signal(len(wflags), reset_less=True)
        with m.If(load):
            m.d.sync += flag_reg.eq(res_flags)
        m.d.comb += self.m_no_rule_fired.eq(flag_reg[0])
        for i, name in enumerate(c.input_names):
            m.d.comb += getattr(self, f"m_{name}_saturated").eq(flag_reg[1 + i])

        # input accepted (cycle 0) -> W buffer after wstage clocks -> start next clock ->
        # B issues -> accumulator after acc_stage more -> take -> divider -> load -> m_valid
        cycles = divs[0].cycles if divs else 1
        fe = plan.front_end
        wstage = FE_LEAD + fe.steps + 1
        latency = wstage + 1 + (block - 1) + acc_stage + 1 + 1 + cycles + 1
        # front end: input -> W buffer (wstage clocks), the next input is taken with it
        ii = max(block, cycles + 2, wstage)
        return latency, ii

    def _front_end(self, m: Module, take_w: Value):
        """Steps 1-4 + C6' folded: membership ROMs, then ``steps`` clocks of ``slots`` rule
        strengths each, every group register ``W_g`` updated with ``max`` by the rules of g.

        Input accepted in clock 0 (only when the W registers are free or being taken);
        clock 1 BRAM read, clock 2 BRAM output register (held), clocks 2 .. steps + 1 one
        step each: memberships muxed from the held ROM words, ``min``, strength rounding ->
        register; clocks 3 .. steps + 2: ``W_g <= s`` where the rule is in g and
        ``s > W_g`` (W cleared when the input is accepted). W buffer valid in clock
        ``steps + 3``. Returns ``(W_g signals, [no_rule, sat...] flags, wbuf_valid)``.
        """
        c, plan = self.constants, self.plan
        fe = plan.front_end
        sw = fe.sparse
        f_bits = c.membership_format.frac_bits
        g_width = c.strength_format.width
        g_shift = f_bits - c.strength_format.frac_bits
        mu_width = c.membership_format.width
        steps, slots = fe.steps, fe.slots

        # ---- control (valid bits reset; a mid-stream reset drains the front end)
        accept = Signal()
        fe_busy = Signal()
        rom_valid = Signal()  # BRAM data valid (clock 1): load the output register
        stepping = Signal()
        step_last = Signal()
        t = Signal(range(max(steps, 2)))
        upd = Signal()
        upd_last = Signal()
        wbuf_valid = Signal()
        m.d.comb += [
            self.s_ready.eq(~fe_busy & (~wbuf_valid | take_w)),
            accept.eq(self.s_valid & self.s_ready),
        ]
        m.d.sync += [rom_valid.eq(accept), upd.eq(stepping), upd_last.eq(stepping & step_last)]
        with m.If(accept):
            m.d.sync += fe_busy.eq(1)
        with m.If(rom_valid):
            m.d.sync += [stepping.eq(1), t.eq(0), step_last.eq(steps == 1)]
        with m.If(stepping):
            m.d.sync += [t.eq(t + 1), step_last.eq(t == steps - 2)]
            with m.If(step_last):
                m.d.sync += stepping.eq(0)
        with m.If(take_w):
            m.d.sync += wbuf_valid.eq(0)
        with m.If(upd_last):
            m.d.sync += [fe_busy.eq(0), wbuf_valid.eq(1)]

        # ---- step 1 (saturation flags) and step 2 (membership ROMs, held BRAM output)
        sat = Signal(len(c.input_names), reset_less=True)
        words = []
        for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
            x = Value.cast(getattr(self, f"s_{name}"))
            xs = x.as_signed() if fmt.signed else x.as_unsigned()
            with m.If(accept):
                m.d.sync += sat[i].eq((xs < c.input_lo_raw[i]) | (xs > c.input_hi_raw[i]))
            rom = c.membership_rom[i]
            init = []
            for word, row in enumerate(rom.tolist()):
                if sw is None:
                    value = 0
                    for s_, v in enumerate(row):
                        value |= int(v) << (s_ * mu_width)
                else:
                    first = int(sw.firsts[i][word])
                    value = first
                    for d in range(sw.widths[i]):
                        value |= int(row[first + d]) << (sw.base_bits[i] + d * mu_width)
                init.append(value)
            width = (
                rom.shape[1] * mu_width if sw is None else sw.base_bits[i] + sw.widths[i] * mu_width
            )
            mem = memory.Memory(shape=unsigned(width), depth=rom.shape[0], init=init)
            m.submodules[f"mu_rom_{name}"] = mem
            port = mem.read_port(domain="sync", transparent_for=())
            m.d.comb += [port.addr.eq(x.as_unsigned()), port.en.eq(accept)]
            data = Signal(width, name=f"mu_{name}_q", reset_less=True)  # BRAM output reg
            with m.If(rom_valid):
                m.d.sync += data.eq(port.data)
            words.append(data)

        # ---- steps 3a + 4, one step per clock: memberships of the step's rule(s), min
        def pick(options, table, index):
            """``options[table[index]]`` (table: constants per step)."""
            if len(options) == 1:
                return options[0]
            return mux_tree(options, const_table(table, index, len(options)))

        def strength(vals):
            v = vals[0]
            for other in vals[1:]:
                v = min_value(v, other)
            return round_shift(Value.cast(v), g_shift, c.rounding.strength)

        s_reg = [Signal(g_width, name=f"fe_w{j}", reset_less=True) for j in range(slots)]
        t_d = Signal(len(t), name="fe_step_d", reset_less=True)  # step of s_reg
        m.d.sync += t_d.eq(t)
        if sw is not None:
            firsts, vals = [], []
            for i, data in enumerate(words):
                bb = sw.base_bits[i]
                firsts.append(data[:bb])
                mus = [
                    data[bb + d * mu_width : bb + (d + 1) * mu_width] for d in range(sw.widths[i])
                ]
                vals.append(pick(mus, [combo[i] for combo in sw.combos], t))
            m.d.sync += s_reg[0].eq(strength(vals))
            # rule of this combination -> its groups + "exists" (BRAM, read in the step's
            # clock, data in the update clock)
            step_bits, table = fe.table(c)
            tmem = memory.Memory(shape=unsigned(fe.n_groups + 1), depth=len(table), init=table)
            m.submodules.rule_table = tmem
            tport = tmem.read_port(domain="sync", transparent_for=())
            m.d.comb += [tport.addr.eq(Cat(t[:step_bits], *firsts)), tport.en.eq(stepping)]
            hits = [[tport.data[g]] for g in range(fe.n_groups)]
            exists = [tport.data[fe.n_groups]]
            conflicts = [False] * fe.n_groups
            hit_slots = [[0] for _ in range(fe.n_groups)]
            sel_of = None
        else:
            n_sets = [rom.shape[1] for rom in c.membership_rom]
            opts = []
            for i, data in enumerate(words):
                mus = [data[s_ * mu_width : (s_ + 1) * mu_width] for s_ in range(n_sets[i])]
                opts.append([*mus, Const(1 << f_bits, mu_width)])  # last: don't care -> 1.0
            ante = c.antecedents.tolist()
            for j in range(slots):
                vals = []
                for i in range(len(words)):
                    table = []
                    for t_ in range(steps):
                        r = fe.order[t_][j]
                        a = ante[r][i] if r >= 0 else -1
                        table.append(a if a >= 0 else n_sets[i])
                    vals.append(pick(opts[i], table, t))
                m.d.sync += s_reg[j].eq(strength(vals))

            def bit_table(bits):
                return Const(sum(1 << k for k, b in enumerate(bits) if b), steps).bit_select(t_d, 1)

            hits, hit_slots, conflicts, sel_of = [], [], [], []
            for g in range(fe.n_groups):
                per_t = [
                    [
                        j
                        for j in range(slots)
                        if fe.order[t_][j] >= 0 and g in fe.rule_groups[fe.order[t_][j]]
                    ]
                    for t_ in range(steps)
                ]
                js = sorted({j for row in per_t for j in row})
                hit_slots.append(js)
                conflicts.append(any(len(row) > 1 for row in per_t))
                hits.append([bit_table([j in row for row in per_t]) for j in js])
                sel_of.append([js.index(row[0]) if row else 0 for row in per_t])
            exists = [
                bit_table([fe.order[t_][j] >= 0 for t_ in range(steps)]) for j in range(slots)
            ]

        # ---- C6': W_g <= max(W_g, s) for the rules of g; "fired" for step 5
        w_regs = [Signal(g_width, name=f"w_g{g}", reset_less=True) for g in range(fe.n_groups)]
        # one strength per step and few steps (sparse): W_g is 0 or the strength of an
        # earlier step, so "s > W_g" is "s beats that step": steps - 1 comparators shared
        # by all groups (each group keeps the step of its maximum) instead of one per group
        rank = slots == 1 and 1 < steps <= 4
        if rank:
            beats = []
            for k in range(steps - 1):
                hist = Signal(g_width, name=f"fe_hist{k}", reset_less=True)
                with m.If(upd & (t_d == k)):
                    m.d.sync += hist.eq(s_reg[0])
                beats.append(s_reg[0] > hist)
            beats_v = Cat(*beats)
        for g, w_g in enumerate(w_regs):
            js = hit_slots[g]
            if not js:
                continue
            if rank:
                best = Signal(len(t_d), name=f"w_g{g}_step", reset_less=True)
                seen = Signal(name=f"w_g{g}_seen", reset_less=True)
                ce = hits[g][0] & (~seen | beats_v.bit_select(best, 1))
                with m.If(accept):
                    m.d.sync += [w_g.eq(0), seen.eq(0)]
                with m.Elif(upd & ce):
                    m.d.sync += [w_g.eq(s_reg[0]), best.eq(t_d), seen.eq(1)]
                continue
            if len(js) == 1:
                cand, ce = s_reg[js[0]], hits[g][0]
            elif not conflicts[g]:
                cand = mux_tree([s_reg[j] for j in js], const_table(sel_of[g], t_d, len(js)))
                ce = Cat(*hits[g]).any()
            else:
                masked = [Mux(h, s_reg[j], 0) for h, j in zip(hits[g], js, strict=True)]
                cand = masked[0]
                for other in masked[1:]:
                    cand = max_value(cand, other)
                ce = Cat(*hits[g]).any()
            with m.If(accept):
                m.d.sync += w_g.eq(0)
            with m.Elif(upd & ce & (cand > w_g)):
                m.d.sync += w_g.eq(cand)
        fired = Signal(reset_less=True)
        any_fire = Cat(*[e & (s_reg[j] != 0) for j, e in enumerate(exists)]).any()
        with m.If(accept):
            m.d.sync += fired.eq(0)
        with m.Elif(upd & any_fire):
            m.d.sync += fired.eq(1)
        return w_regs, Cat(~fired, sat), wbuf_valid

    def elaborate(self, platform):
        m = Module()
        self._build(m)
        return m
