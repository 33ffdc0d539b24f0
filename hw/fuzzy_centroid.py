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
taken (``i.ready``); the engine stalls while its finished sums wait for a busy divider; the
output register holds under backpressure (``o.valid`` is a register; no combinational
ready->valid path).
Initiation interval: ``max(B, q_bits + 3, steps + 3)`` (engine, divider, front end; the
front end is sized not to be the largest); ``latency`` is the first inference's
input-to-output clock count.

Options (docs/fixed-point.md, "Hardware notes"): prod implication multiplies per lane slot;
sum aggregation adds in the lanes (and in the front end's group registers for prod, or one
group per rule for min); mom / som / lom replace the num / den chain by a chain of
``(peak, y, count)`` summaries (:func:`merge_extrema`); the bisector runs the samples twice
(``2B`` issues) and finds the crossing at the accumulator stage.
"""

from __future__ import annotations

from dataclasses import dataclass

from amaranth.hdl import Cat, Const, Module, Mux, Signal, Value, signed, unsigned
from amaranth.lib import memory, wiring

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.hw.divider import RoundBitDivider
from octofuzz.hw.fuzzy_common import (
    check_supported,
    clamp_output,
    max_value,
    min_value,
    out_of_range,
    round_shift,
    shape_of,
    stream_signature,
)
from octofuzz.hw.membership_unit import dense_fields, membership_read, sparse_fields
from octofuzz.hw.pipeline import Pipeline, Staged
from octofuzz.hw.plans import CentroidPlan, general_front_end, lane_slots
from octofuzz.hw.rule_ops import combine_terms, negate

__all__ = ["FuzzyCentroidCore"]


def const_table(values: list[int], index: Value, n: int) -> Value:
    """``values[index]`` (constants ``0 .. n-1``) as one bit-select per result bit (a LUT
    each; no case statement, so no overlapping-case lint)."""
    width = max(1, (n - 1).bit_length())
    bits = []
    for b in range(width):
        word = sum(1 << k for k, v in enumerate(values) if (v >> b) & 1)
        bits.append(Const(word, max(1, len(values))).bit_select(index, 1))
    return Cat(*bits)


def _add(a, b):
    return a + b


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


@dataclass
class _FrontEndControl:
    """The front end's control signals: input accepted, BRAM data valid, stepping, the
    step counter ``t``, the update clock after a step, W buffer valid."""

    accept: Signal
    rom_valid: Signal
    stepping: Signal
    t: Signal
    upd: Signal
    wbuf_valid: Signal


@dataclass
class _Hits:
    """Per group, which slots carry one of its rules in the current step (``hits[g][k]``
    for slot ``hit_slots[g][k]``), whether two may at once (``conflicts``), the slot to
    take per step (``sel_of``, dense only); per slot whether a rule is there (``exists``)."""

    hits: list
    exists: list
    conflicts: list
    hit_slots: list
    sel_of: list | None


def _pick(options, table, index):
    """``options[table[index]]`` (table: constants per step)."""
    if len(options) == 1:
        return options[0]
    return mux_tree(options, const_table(table, index, len(options)))


@dataclass
class _Engine:
    """What the engine's stages share: its enable ``en`` and pipeline ``pe``, the held W
    registers (``w_eng``, and as stage-0 values ``w0``), the flags, the control bits
    (valid, first, last issue), the issue counter ``t`` and the first-issue pulse."""

    en: Signal
    pe: Pipeline
    w_eng: list
    w0: list
    flags0: Staged
    ctl0: Staged
    t: Staged
    start: Staged
    n_flags: int
    pass1: Staged


@dataclass
class _Accumulated:
    """Per engine the accumulated numerator / denominator, their flags, the hand-over
    strobe ``take`` and the dividers' busy bit."""

    num: list
    den: list
    flags: Signal
    take: Signal
    div_busy: Signal
    peak: list


class _LaneBuilder:
    """The engine's lanes (per output engine, per lane of B samples): lane ROM -> min per
    slot -> max tree -> ``agg * y`` chained over the lanes (DSP48E1 post-adders).

    Lane ``s`` of an engine (s-th lane with groups) runs ``s`` clocks after lane 0 (its ROM
    address is ``t`` delayed by s), so that the sum over lanes is a chain
    ``P_s = agg_s * y_s + P_(s-1)``: the DSP48E1 post-adders (MREG, PREG), no LUT adders.
    """

    def __init__(self, m: Module, c, plan, eng: _Engine):
        self.m, self.c, self.plan, self.eng = m, c, plan, eng
        self.g_width = c.strength_format.width
        self.g_frac = c.strength_format.frac_bits
        self.block = plan.block
        self._w_copies: dict[tuple[int, int], Value] = {}
        # sample points: one ROM per distinct (y column, skew), shared by the engines (the
        # paper's outputs all have the same sample points)
        self._y_roms: dict[tuple, Staged] = {}

    def w_at(self, g: int, stage: int) -> Value:
        """W_g as seen by a sample in ``stage``: a copy loaded when the issue's first sample
        reaches ``stage`` (W_g holds >= B clocks), else a delay chain."""
        eng, m = self.eng, self.m
        if stage > self.block:
            return eng.pe.at(eng.w0[g], stage)
        if (g, stage) not in self._w_copies:
            pulse = eng.pe.at(eng.start, stage - 1)
            reg = Signal(self.plan.group_widths[g], name=f"weng{g}_c{stage}", reset_less=True)
            with m.If(eng.en & pulse):
                m.d.sync += reg.eq(eng.w_eng[g])
            self._w_copies[(g, stage)] = reg
        return self._w_copies[(g, stage)]

    def lane_y(self, lane: int, ys: list[int], y_fmt, skew: int) -> Staged:
        """Sample points of a lane (ROM, registered output: stage ``skew + 2``)."""
        eng, m = self.eng, self.m
        key = (tuple(ys), y_fmt.width, y_fmt.signed, skew)
        if key not in self._y_roms:
            name = f"y_rom{len(self._y_roms)}_l{lane}"
            mask = (1 << y_fmt.width) - 1
            rom = memory.Memory(
                shape=unsigned(y_fmt.width), depth=self.block, init=[v & mask for v in ys]
            )
            m.submodules[name] = rom
            port = rom.read_port(domain="sync", transparent_for=())
            m.d.comb += [port.addr.eq(eng.pe.at(eng.t, skew)), port.en.eq(eng.en)]
            data = eng.pe.reg(port.data, name=f"{name}_q")  # BRAM out reg
            y = data.as_signed() if y_fmt.signed else data
            self._y_roms[key] = Staged(Value.cast(y), skew + 2, name)
        return self._y_roms[key]

    def aggregate(self, b: int, lane: int, gids: list[int], mems, skew: int) -> Staged:
        """``agg[k] = max_slot min(W_g, mu)`` of one lane: the lane ROM (per slot the sample
        membership and which of the lane's groups), one min per slot, a max tree."""
        eng, m, g_width = self.eng, self.m, self.g_width
        pe = eng.pe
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
        rom = memory.Memory(shape=unsigned(slots_p * slot_w), depth=self.block, init=init)
        m.submodules[f"lane_rom_b{b}_l{lane}"] = rom
        port = rom.read_port(domain="sync", transparent_for=())
        m.d.comb += [port.addr.eq(pe.at(eng.t, skew)), port.en.eq(eng.en)]
        data = pe.reg(port.data, name=f"lane_rom_b{b}_l{lane}_q")  # BRAM out reg
        # stage skew + 2: registered ROM data; W aligned to it. One min per slot
        # (registered), then a max tree with one level per stage.
        mins = []
        for q in range(slots_p):
            word = data[q * slot_w : (q + 1) * slot_w]
            mu_q = word[:g_width]
            w_opts = [self.w_at(gids[q + o], skew + 2) for o in range(n_opt)]
            w_q = mux_tree(w_opts, word[g_width:]) if n_opt > 1 else w_opts[0]
            if self.c.implication == "prod":  # C7'' / C7s: DSP48E1 multiply (MREG), round
                prod = pe.stage(Staged(w_q * mu_q, skew + 2, f"vprod_b{b}_l{lane}_{q}"))
                v = Staged(
                    round_shift(prod.value, self.g_frac, self.c.rounding.implication),
                    prod.stage,
                    f"vimp_b{b}_l{lane}_{q}",
                )
            else:
                v = Staged(min_value(w_q, mu_q), skew + 2, f"vmin_b{b}_l{lane}_{q}")
            mins.append(pe.stage(v))
        if len(mins) == 1:
            return mins[0]
        op = max_value if self.c.aggregation == "max" else _add  # C8' / C8s
        return pe.tree(mins, op, name=f"agg_b{b}_l{lane}", levels_per_stage=1)

    def engine_sums(self, b: int, per_lane) -> tuple[Staged, Staged]:
        """Engine ``b``'s per-issue terms: ``Σ_lanes agg * y`` (num) and ``Σ_lanes agg``
        (den), chained over its active lanes (lane s enters in stage base + s)."""
        pe = self.eng.pe
        y_fmt = self.c.output_formats[self.plan.bases[b]]
        entries = []
        for lane, (gids, mems, ys) in enumerate(per_lane):
            if not gids:
                continue
            skew = len(entries)
            agg_s = self.aggregate(b, lane, gids, mems, skew)
            entries.append((lane, skew, agg_s, self.lane_y(lane, ys, y_fmt, skew)))
        if not entries:
            return Staged(Const(0, 1), 0, f"lnum{b}"), Staged(Const(0, 1), 0, f"lden{b}")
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
        return num, den

    def engine_lanes(self, b: int, per_lane) -> list[tuple[Staged, Staged]]:
        """Bisector (D1): per active lane, in sample order, its ``(agg, y)`` of the issue."""
        y_fmt = self.c.output_formats[self.plan.bases[b]]
        out = []
        for lane, (gids, mems, ys) in enumerate(per_lane):
            if gids:  # a lane without sets has agg == 0: it never holds the crossing
                skew = len(out)
                agg_s = self.aggregate(b, lane, gids, mems, skew)
                out.append((agg_s, self.lane_y(lane, ys, y_fmt, skew)))
        return out

    def engine_extrema(self, b: int, per_lane) -> tuple[Staged, Staged, Staged]:
        """Engine ``b``'s per-issue terms for mom / som / lom (D2-D4): the lanes' samples
        merged by :func:`merge_extrema` in a chain (lane s in stage base + s, one register
        per lane, one more at the end so the terms reach the centroid's accumulator stage).
        Returns ``(peak, num, den)``: the largest aggregate, then mom: the sum of ``y`` and
        the count of the samples reaching it; som / lom: the smallest / largest such ``y``."""
        pe, dz = self.eng.pe, self.c.defuzz
        y_fmt = self.c.output_formats[self.plan.bases[b]]
        entries = []
        for lane, (gids, mems, ys) in enumerate(per_lane):
            if not gids:  # agg == 0 there: never above a fired maximum, and if nothing
                continue  # fired the output is the midpoint anyway
            skew = len(entries)
            agg_s = self.aggregate(b, lane, gids, mems, skew)
            entries.append((lane, skew, agg_s, self.lane_y(lane, ys, y_fmt, skew)))
        if not entries:
            zero = Staged(Const(0, 1), 0, f"lx{b}")
            return zero, zero, zero
        base = max(agg_s.stage - skew for _, skew, agg_s, _ in entries)
        state = None
        for lane, skew, agg_s, y_rom in entries:
            st = base + skew
            term = (pe.at(agg_s, st), pe.at(y_rom, st), Const(1, 1))
            if state is not None:
                term = merge_extrema(state, term, dz)
            state = tuple(
                pe.reg(v, name=f"lx{k}_b{b}_l{lane}") for k, v in enumerate(term)
            )  # stage st + 1
        last = base + entries[-1][1] + 1
        state = tuple(pe.reg(v, name=f"lx{k}_b{b}_out") for k, v in enumerate(state))
        return tuple(Staged(v, last + 1, f"lx{k}_{b}") for k, v in enumerate(state))


def merge_extrema(left, right, defuzz: str):
    """Merge two ``(peak, y, count)`` summaries of disjoint sample sets (D2-D4): the larger
    peak; mom: the sums of ``y`` and of the counts of the sides reaching it; som / lom: the
    smaller / larger ``y`` of those sides (``y`` is non-decreasing in ``k``, so this is the
    first / last maximiser whatever order the samples come in)."""
    (a1, n1, d1), (a2, n2, d2) = left, right
    peak = max_value(a1, a2)
    e1, e2 = a1 >= a2, a2 >= a1
    if defuzz == "mom":
        return peak, Mux(e1, n1, 0) + Mux(e2, n2, 0), Mux(e1, d1, 0) + Mux(e2, d2, 0)
    pick = min_value(n1, n2) if defuzz == "som" else max_value(n1, n2)
    return peak, Mux(e1 & e2, pick, Mux(e1, n1, n2)), Const(1, 1)


class FuzzyCentroidCore(wiring.Component):
    """``centroid`` core for one spec + fixed config (``constants`` from octofuzz.golden.fixed).

    Ports as :class:`octofuzz.hw.fuzzy_wavg.FuzzyWavgCore`
    (:func:`octofuzz.hw.fuzzy_common.stream_signature`).
    ``latency``: clocks from an accepted input to its ``o.valid`` on an idle core;
    ``ii``: clocks between accepted inputs in a full stream without backpressure.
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
        self.latency, self.ii = self.plan.latency, self.plan.ii
        super().__init__(stream_signature(c))

    def _build(self, m: Module) -> None:
        """Front end -> engine (issue counter, lanes, accumulators) -> dividers + output."""
        take_w = Signal(name="take_w")
        wbuf, wflags, wbuf_valid = self._front_end(m, take_w)
        eng = self._engine_issue(m, take_w, wbuf, wflags, wbuf_valid)
        lanes = _LaneBuilder(m, self.constants, self.plan, eng)
        num_terms, den_terms, peak_terms = [], [], []
        for b, per_lane in enumerate(self.plan.lanes):
            if self.constants.defuzz == "centroid":
                num, den = lanes.engine_sums(b, per_lane)
            elif self.constants.defuzz == "bisector":
                peak_terms.append(lanes.engine_lanes(b, per_lane))
                continue
            else:
                peak, num, den = lanes.engine_extrema(b, per_lane)
                peak_terms.append(peak)
            num_terms.append(num)
            den_terms.append(den)
        acc = self._accumulate(m, eng, num_terms, den_terms, peak_terms)
        self._divide_and_output(m, acc)

    def _engine_issue(self, m: Module, take_w, wbuf, wflags, wbuf_valid) -> _Engine:
        """The engine's issue counter: takes the W buffer when free (``take_w``), then issues
        ``t = 0 .. B-1`` (one sample per lane a clock) with the W registers held."""
        widths = self.plan.group_widths
        block = self.plan.block
        n_groups = len(wbuf)
        eng_en = Signal()
        pe = Pipeline(m, eng_en)
        issuing = Signal()
        t = Signal(range(max(block, 2)))
        w_eng = [Signal(widths[g], name=f"w_eng{g}", reset_less=True) for g in range(n_groups)]
        f_eng = Signal(len(wflags), reset_less=True)
        # t_last / t_first are registers (t == B-1 / t == 0), so that the handshake
        # (can_start -> i.ready -> front-end enables) does not wait for a comparator
        t_last = Signal(init=block == 1)
        t_first = Signal(init=1)
        two_pass = self.plan.passes == 2
        pass1 = Signal()  # bisector: the second pass over the samples (same W registers)
        last_issue = issuing & t_last & (pass1 if two_pass else 1)
        can_start = (~issuing | last_issue) & wbuf_valid
        m.d.comb += take_w.eq(eng_en & can_start)
        with m.If(eng_en):
            with m.If(issuing):
                m.d.sync += [t.eq(t + 1), t_last.eq(t == block - 2), t_first.eq(0)]
                if two_pass:
                    with m.If(t_last & ~pass1):
                        m.d.sync += [pass1.eq(1), t.eq(0), t_last.eq(block == 1)]
                with m.If(last_issue):
                    m.d.sync += [
                        issuing.eq(0),
                        t.eq(0),
                        t_last.eq(block == 1),
                        t_first.eq(1),
                        pass1.eq(0),
                    ]
            with m.If(can_start):
                m.d.sync += [
                    issuing.eq(1),
                    t.eq(0),
                    t_last.eq(block == 1),
                    t_first.eq(1),
                    f_eng.eq(wflags),
                    pass1.eq(0),
                ]
                m.d.sync += [w_eng[g].eq(wbuf[g]) for g in range(n_groups)]
        return _Engine(
            en=eng_en,
            pe=pe,
            w_eng=w_eng,
            w0=[Staged(w_eng[g], 0, f"weng{g}") for g in range(n_groups)],
            flags0=Staged(f_eng, 0, "flags"),
            ctl0=Staged(Cat(issuing, issuing & t_first, last_issue), 0, "ctl"),
            t=Staged(t, 0, "t"),
            start=Staged(issuing & t_first, 0, "start"),
            n_flags=len(wflags),
            pass1=Staged(pass1, 0, "pass1"),
        )

    def _accumulate(
        self, m: Module, eng: _Engine, num_terms, den_terms, peak_terms
    ) -> _Accumulated:
        """Per engine, Σ over the B issues of the lanes' num / den terms; the engine stalls
        while a finished sum waits for a busy divider (``take`` hands it over)."""
        c, plan = self.constants, self.plan
        pe, eng_en = eng.pe, eng.en
        bisector = c.defuzz == "bisector"
        extrema = c.defuzz in ("mom", "som", "lom")
        if bisector:  # per lane (agg, y) pairs, taken at the centroid's accumulator stage
            acc_stage = plan.acc_stage
        else:
            acc_stage = max([x.stage for x in num_terms + den_terms + peak_terms] + [1])
        # the control bits must be reset (mid-stream reset drains the engine)
        ctl = eng.ctl0.value
        for k in range(acc_stage):
            nxt = Signal(3, name=f"ctl_s{k + 1}")
            with m.If(eng_en):
                m.d.sync += nxt.eq(ctl)
            ctl = nxt
        valid_a, first_a, last_a = ctl[0], ctl[1], ctl[2]
        flags_a = pe.at(eng.flags0, acc_stage)

        acc_num = [
            Signal(signed(plan.numerator_bits), name=f"acc_num{b}", reset_less=True)
            for b in range(len(plan.bases))
        ]
        acc_den = [
            Signal(unsigned(plan.denominator_bits), name=f"acc_den{b}", reset_less=True)
            for b in range(len(plan.bases))
        ]
        acc_peak = [
            Signal(unsigned(plan.aggregate_bits), name=f"acc_peak{b}", reset_less=True)
            for b in range(len(plan.bases) if extrema else 0)
        ]
        acc_flags = Signal(eng.n_flags, reset_less=True)
        acc_done = Signal()
        div_busy = Signal()
        take = Signal()
        m.d.comb += take.eq(acc_done & ~div_busy)
        m.d.comb += eng_en.eq(~(acc_done & valid_a & ~take))
        with m.If(take):
            m.d.sync += acc_done.eq(0)
        # (delay registers must be created outside the conditional block below)
        if bisector:
            self._accumulate_bisector(
                m, eng, peak_terms, acc_stage, (valid_a, first_a), acc_num, acc_den
            )
            aligned = []
        else:
            aligned = [
                (pe.at(num_terms[b], acc_stage), pe.at(den_terms[b], acc_stage))
                for b in range(len(plan.bases))
            ]
        peaks = [pe.at(peak_terms[b], acc_stage) for b in range(len(acc_peak))]
        with m.If(eng_en & valid_a):
            for b, (nt, dt) in enumerate(aligned):
                if extrema:  # D2-D4: merge the issue's summary into the running one
                    merged = merge_extrema(
                        (acc_peak[b], acc_num[b], acc_den[b]), (peaks[b], nt, dt), c.defuzz
                    )
                    m.d.sync += [
                        reg.eq(Mux(first_a, new, old))
                        for reg, new, old in zip(
                            (acc_peak[b], acc_num[b], acc_den[b]),
                            (peaks[b], nt, dt),
                            merged,
                            strict=True,
                        )
                    ]
                    continue
                m.d.sync += [
                    # (first: 0 + term; the mask folds into the adder's LUTs)
                    acc_num[b].eq(Mux(first_a, 0, acc_num[b]) + nt),
                    acc_den[b].eq(Mux(first_a, 0, acc_den[b]) + dt),
                ]
            with m.If(last_a):
                m.d.sync += [acc_done.eq(1), acc_flags.eq(flags_a)]
        if acc_stage != plan.acc_stage:
            raise AssertionError(
                f"centroid core: accumulator stage {acc_stage}, plan {plan.acc_stage}"
            )
        return _Accumulated(acc_num, acc_den, acc_flags, take, div_busy, acc_peak)

    def _accumulate_bisector(self, m, eng, lanes_of, acc_stage, ctl, acc_num, acc_den):
        """D1 at the accumulator stage. Pass 0: per lane its total ``L_l`` and ``T = Σ L_l``
        (``acc_den``). Pass 1: per lane the running prefix ``p_l``; sample ``(l, t)`` is the
        crossing when ``P = Σ_{l'<l} L_l' + p_l + agg`` has ``2P >= T`` and ``2(P - agg) < T``
        (exactly one sample when ``T > 0``, none when 0), ``acc_num = Σ crossing * y``."""
        c, pe = self.constants, eng.pe
        valid_a, first = ctl
        pass_a = pe.at(eng.pass1, acc_stage)
        for b, pairs in enumerate(lanes_of):
            vals = [(pe.at(a, acc_stage), pe.at(y, acc_stage)) for a, y in pairs]
            if not vals:
                with m.If(eng.en & valid_a):
                    m.d.sync += [acc_num[b].eq(0), acc_den[b].eq(0)]
                continue
            totals = [
                Signal(c.denominator_bits, name=f"bis_total{b}_{k}", reset_less=True)
                for k in range(len(vals))
            ]
            prefix = [
                Signal(c.denominator_bits, name=f"bis_prefix{b}_{k}", reset_less=True)
                for k in range(len(vals))
            ]
            whole = acc_den[b]
            hits = []
            offset = Const(0, 1)
            for k, (a, y) in enumerate(vals):
                before = offset + prefix[k]  # P - agg
                hit = ((before + a) << 1 >= whole) & ((before << 1) < whole)
                hits.append(Mux(hit, y, 0))
                offset = offset + totals[k]
            picked = hits[0]
            for h in hits[1:]:
                picked = picked + h
            issue_sum = vals[0][0]
            for a, _y in vals[1:]:
                issue_sum = issue_sum + a
            with m.If(eng.en & valid_a):
                with m.If(pass_a):
                    m.d.sync += acc_num[b].eq(acc_num[b] + picked)
                    m.d.sync += [p.eq(p + a) for p, (a, _y) in zip(prefix, vals, strict=True)]
                with m.Else():
                    m.d.sync += [acc_num[b].eq(0), acc_den[b].eq(Mux(first, 0, whole) + issue_sum)]
                    m.d.sync += [p.eq(0) for p in prefix]
                    m.d.sync += [
                        tot.eq(Mux(first, 0, tot) + a)
                        for tot, (a, _y) in zip(totals, vals, strict=True)
                    ]

    def _divide_and_output(self, m: Module, acc: _Accumulated) -> None:
        """One sequential divider per engine (|num| / den), then per output sign, clamp or
        midpoint into the output register; ``o.valid`` is a register."""
        c, plan = self.constants, self.plan
        acc_num, acc_den, take, div_busy = acc.num, acc.den, acc.take, acc.div_busy
        divs = []
        neg = []
        zero = []
        res_flags = Signal(len(acc.flags), reset_less=True)
        for b in range(len(plan.bases)):
            div = RoundBitDivider(
                q_bits=plan.q_bits, d_bits=c.denominator_bits, rounding=c.rounding.divide
            )
            if div.cycles != plan.divider_cycles:
                raise AssertionError("centroid core: divider cycles differ from the plan")
            m.submodules[f"div{b}"] = div
            n_neg = acc_num[b][-1]
            # |num| = (num ^ sign) + sign: one LUT per bit in the carry chain
            mag = (acc_num[b].as_unsigned() ^ n_neg.replicate(len(acc_num[b]))) + n_neg
            nb = Signal(name=f"div_neg{b}", reset_less=True)
            zb = Signal(name=f"div_zero{b}", reset_less=True)
            # centroid, mom: num / den; som / lom: the chosen sample point, divided by 1
            # (the divider is kept so the schedule is the centroid's); empty: D5 / C12
            divisor = acc_den[b] if c.defuzz in ("centroid", "mom") else Const(1, 1)
            if c.defuzz in ("centroid", "bisector"):
                empty = acc_den[b] == 0
            else:
                empty = acc.peak[b] == 0
            m.d.comb += [div.start.eq(take), div.n.eq(mag), div.d.eq(divisor)]
            with m.If(take):
                m.d.sync += [nb.eq(n_neg), zb.eq(empty)]
            divs.append(div)
            neg.append(nb)
            zero.append(zb)
        with m.If(take):
            m.d.sync += [div_busy.eq(1), res_flags.eq(acc.flags)]
        load = Signal()
        m.d.comb += load.eq(div_busy & divs[0].done & (~self.o.valid | self.o.ready))
        with m.If(self.o.valid & self.o.ready):
            m.d.sync += self.o.valid.eq(0)
        with m.If(load):
            m.d.sync += [self.o.valid.eq(1), div_busy.eq(0)]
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
            m.d.comb += self.o.payload[name].eq(reg)
        flag_reg = Signal(len(acc.flags), reset_less=True)
        with m.If(load):
            m.d.sync += flag_reg.eq(res_flags)
        m.d.comb += self.o.payload[NO_RULE_FIRED].eq(flag_reg[0])
        for i, name in enumerate(c.input_names):
            m.d.comb += self.o.payload[saturated_name(name)].eq(flag_reg[1 + i])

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
        fe = self.plan.front_end
        ctl = self._fe_control(m, take_w)
        sat, words = self._fe_memberships(m, ctl)
        g_width = self.constants.strength_format.width
        s_reg = [Signal(g_width, name=f"fe_w{j}", reset_less=True) for j in range(fe.slots)]
        t_d = Signal(len(ctl.t), name="fe_step_d", reset_less=True)  # step of s_reg
        t_src = ctl.t
        for k in range(self.plan.combine["stages"]):
            t_k = Signal(len(ctl.t), name=f"fe_step_p{k}", reset_less=True)
            m.d.sync += t_k.eq(t_src)
            t_src = t_k
        m.d.sync += t_d.eq(t_src)
        if fe.sparse is not None:
            hits = self._fe_strengths_sparse(m, ctl, words, s_reg)
        else:
            hits = self._fe_strengths_dense(m, ctl, words, s_reg, t_d)
        w_regs, fired = self._fe_group_max(m, ctl, s_reg, t_d, hits)
        return w_regs, Cat(~fired, sat), ctl.wbuf_valid

    def _fe_control(self, m: Module, take_w: Value) -> _FrontEndControl:
        """Accept, BRAM read, ``steps`` clocks of stepping, the update clock after each, W
        buffer valid (valid bits reset; a mid-stream reset drains the front end)."""
        steps = self.plan.front_end.steps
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
            self.i.ready.eq(~fe_busy & (~wbuf_valid | take_w)),
            accept.eq(self.i.valid & self.i.ready),
        ]
        # the rule combination's pipeline (prod AND, OR, NOT, weights) delays the updates
        stepping_k, last_k = stepping, stepping & step_last
        for k in range(self.plan.combine["stages"]):
            a, b = Signal(name=f"fe_stepping_d{k}"), Signal(name=f"fe_last_d{k}")
            m.d.sync += [a.eq(stepping_k), b.eq(last_k)]
            stepping_k, last_k = a, b
        m.d.sync += [rom_valid.eq(accept), upd.eq(stepping_k), upd_last.eq(last_k)]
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
        return _FrontEndControl(accept, rom_valid, stepping, t, upd, wbuf_valid)

    def _fe_memberships(self, m: Module, ctl: _FrontEndControl):
        """Step 1 (saturation flags) and step 2 (membership ROMs, BRAM output register held
        for the steps): ``(sat, ROM words per input)``."""
        c = self.constants
        sw = self.plan.front_end.sparse
        mu_width = c.membership_format.width
        sat = Signal(len(c.input_names), reset_less=True)
        words = []
        for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
            x = Value.cast(self.i.payload[name])
            xs = x.as_signed() if fmt.signed else x.as_unsigned()
            with m.If(ctl.accept):
                lo, hi = c.input_lo_raw[i], c.input_hi_raw[i]
                m.d.sync += sat[i].eq(out_of_range(xs, fmt, lo, hi))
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
            fields = dense_fields(rom, mu_width) if sw is None else sparse_fields(sw, i, mu_width)
            read = membership_read(m, name, c, i, init, width, fields, x.as_unsigned(), ctl.accept)
            data = Signal(width, name=f"mu_{name}_q", reset_less=True)  # BRAM output reg
            with m.If(ctl.rom_valid):
                m.d.sync += data.eq(read)
            words.append(data)
        return sat, words

    def _strength(self, vals) -> Value:
        """Steps 3a + 4: ``min`` of the memberships, rounded to the strength format."""
        c = self.constants
        v = vals[0]
        for other in vals[1:]:
            v = min_value(v, other)
        g_shift = c.membership_format.frac_bits - c.strength_format.frac_bits
        return round_shift(Value.cast(v), g_shift, c.rounding.strength)

    def _fe_strengths_sparse(self, m: Module, ctl: _FrontEndControl, words, s_reg) -> _Hits:
        """One set combination of the active windows per step; its rule's groups and
        "exists" from the rule table (BRAM read in the step's clock, data in the update)."""
        c, fe = self.constants, self.plan.front_end
        sw = fe.sparse
        mu_width = c.membership_format.width
        firsts, vals = [], []
        for i, data in enumerate(words):
            bb = sw.base_bits[i]
            firsts.append(data[:bb])
            mus = [data[bb + d * mu_width : bb + (d + 1) * mu_width] for d in range(sw.widths[i])]
            vals.append(_pick(mus, [combo[i] for combo in sw.combos], ctl.t))
        m.d.sync += s_reg[0].eq(self._strength(vals))
        step_bits, table = fe.table(c)
        tmem = memory.Memory(shape=unsigned(fe.n_groups + 1), depth=len(table), init=table)
        m.submodules.rule_table = tmem
        tport = tmem.read_port(domain="sync", transparent_for=())
        m.d.comb += [tport.addr.eq(Cat(ctl.t[:step_bits], *firsts)), tport.en.eq(ctl.stepping)]
        return _Hits(
            hits=[[tport.data[g]] for g in range(fe.n_groups)],
            exists=[tport.data[fe.n_groups]],
            conflicts=[False] * fe.n_groups,
            hit_slots=[[0] for _ in range(fe.n_groups)],
            sel_of=None,
        )

    def _fe_strengths_dense(self, m: Module, ctl: _FrontEndControl, words, s_reg, t_d) -> _Hits:
        """Every rule, ``slots`` per step in the plan's order; per group which slots hold
        one of its rules in each step (constant bit tables indexed by the step)."""
        c, fe = self.constants, self.plan.front_end
        steps, slots = fe.steps, fe.slots
        f_bits = c.membership_format.frac_bits
        mu_width = c.membership_format.width
        n_sets = [rom.shape[1] for rom in c.membership_rom]
        opts = []
        for i, data in enumerate(words):
            mus = [data[s_ * mu_width : (s_ + 1) * mu_width] for s_ in range(n_sets[i])]
            opts.append([*mus, Const(1 << f_bits, mu_width)])  # last: don't care -> 1.0
        ante = c.antecedents.tolist()
        if general_front_end(c):
            self._fe_general_slots(m, ctl, words, s_reg)
        for j in range(slots if not general_front_end(c) else 0):
            vals = []
            for i in range(len(words)):
                table = []
                for t_ in range(steps):
                    r = fe.order[t_][j]
                    a = ante[r][i] if r >= 0 else -1
                    table.append(a if a >= 0 else n_sets[i])
                vals.append(_pick(opts[i], table, ctl.t))
            m.d.sync += s_reg[j].eq(self._strength(vals))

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
        exists = [bit_table([fe.order[t_][j] >= 0 for t_ in range(steps)]) for j in range(slots)]
        return _Hits(hits, exists, conflicts, hit_slots, sel_of)

    def _fe_general_slots(self, m: Module, ctl: _FrontEndControl, words, s_reg) -> None:
        """Steps 3b-4 with prod AND, OR, NOT and weights, a rule per step in each slot:
        per step the terms (a don't care is 1.0 in an AND rule, 0 in an OR rule), NOT, the
        connective and the weight come from constant tables indexed by the step; the
        combination (:func:`octofuzz.hw.rule_ops.combine_terms`, free-running registers)
        takes ``plan.combine["stages"]`` clocks before the strength register."""
        c, fe, plan = self.constants, self.plan.front_end, self.plan.combine
        steps = fe.steps
        mu_width = c.membership_format.width
        one = c.one_membership
        n_sets = [rom.shape[1] for rom in c.membership_rom]
        g_shift = c.membership_format.frac_bits - c.strength_format.frac_bits
        ante = c.antecedents.tolist()
        for j in range(fe.slots):
            pe = Pipeline(m, Const(1, 1), prefix=f"fe{j}")
            rules = [fe.order[t_][j] for t_ in range(steps)]
            terms = []
            for i, data in enumerate(words):
                mus = [data[s_ * mu_width : (s_ + 1) * mu_width] for s_ in range(n_sets[i])]
                opts = [*mus, Const(one, mu_width), Const(0, mu_width)]
                table, neg = [], []
                for r in rules:
                    a = ante[r][i] if r >= 0 else -1
                    if a >= 0:
                        table.append(a)
                    else:  # the connective's identity
                        table.append(n_sets[i] + (1 if r >= 0 and c.rule_or[r] else 0))
                    neg.append(int(r >= 0 and a >= 0 and bool(c.negated[r, i])))
                v = _pick(opts, table, ctl.t)
                if any(neg):
                    v = Mux(const_table(neg, ctl.t, 2), negate(c, v), v)
                terms.append(Staged(Value.cast(v), 0, f"fe{j}_term{i}"))
            is_or = plan["uses_or"]
            if plan["uses_or"] and plan["uses_and"]:
                flags = [int(r >= 0 and bool(c.rule_or[r])) for r in rules]
                is_or = Staged(const_table(flags, ctl.t, 2), 0, f"fe{j}_or")
            weight = None
            if plan["weighted"]:
                ws = [int(c.weight_raw[r]) if r >= 0 else one for r in rules]
                weight = Staged(const_table(ws, ctl.t, one + 1), 0, f"fe{j}_weight")
            v = combine_terms(
                pe,
                c,
                terms,
                uses_and=plan["uses_and"],
                uses_or=plan["uses_or"],
                is_or=is_or,
                weight=weight,
                name=f"fe{j}",
            )
            if v.stage != plan["stages"]:
                raise AssertionError(f"centroid front end: {v.stage} stages, plan {plan['stages']}")
            m.d.sync += s_reg[j].eq(round_shift(Value.cast(v.value), g_shift, c.rounding.strength))

    def _fe_group_max(self, m: Module, ctl: _FrontEndControl, s_reg, t_d, h: _Hits):
        """C6': ``W_g <= max(W_g, s)`` for the rules of g (cleared on accept); "fired" for
        step 5. Returns ``(W_g registers, fired)``."""
        fe = self.plan.front_end
        steps, slots = fe.steps, fe.slots
        g_width = self.constants.strength_format.width
        accept, upd = ctl.accept, ctl.upd
        w_regs = [
            Signal(self.plan.group_widths[g], name=f"w_g{g}", reset_less=True)
            for g in range(fe.n_groups)
        ]
        # one strength per step and few steps (sparse): W_g is 0 or the strength of an
        # earlier step, so "s > W_g" is "s beats that step": steps - 1 comparators shared
        # by all groups (each group keeps the step of its maximum) instead of one per group
        rank = slots == 1 and 1 < steps <= 4 and not self.plan.group_sum
        if rank:
            beats = []
            for k in range(steps - 1):
                hist = Signal(g_width, name=f"fe_hist{k}", reset_less=True)
                with m.If(upd & (t_d == k)):
                    m.d.sync += hist.eq(s_reg[0])
                beats.append(s_reg[0] > hist)
            beats_v = Cat(*beats)
        for g, w_g in enumerate(w_regs):
            js = h.hit_slots[g]
            if not js:
                continue
            if rank:
                best = Signal(len(t_d), name=f"w_g{g}_step", reset_less=True)
                seen = Signal(name=f"w_g{g}_seen", reset_less=True)
                ce = h.hits[g][0] & (~seen | beats_v.bit_select(best, 1))
                with m.If(accept):
                    m.d.sync += [w_g.eq(0), seen.eq(0)]
                with m.Elif(upd & ce):
                    m.d.sync += [w_g.eq(s_reg[0]), best.eq(t_d), seen.eq(1)]
                continue
            if self.plan.group_sum:  # C6s: W_g <= W_g + the step's strengths of g's rules
                added = [Mux(hit, s_reg[j], 0) for hit, j in zip(h.hits[g], js, strict=True)]
                total = added[0]
                for other in added[1:]:
                    total = total + other
                with m.If(accept):
                    m.d.sync += w_g.eq(0)
                with m.Elif(upd & Cat(*h.hits[g]).any()):
                    m.d.sync += w_g.eq(w_g + total)
                continue
            if len(js) == 1:
                cand, ce = s_reg[js[0]], h.hits[g][0]
            elif not h.conflicts[g]:
                cand = mux_tree([s_reg[j] for j in js], const_table(h.sel_of[g], t_d, len(js)))
                ce = Cat(*h.hits[g]).any()
            else:
                masked = [Mux(hit, s_reg[j], 0) for hit, j in zip(h.hits[g], js, strict=True)]
                cand = masked[0]
                for other in masked[1:]:
                    cand = max_value(cand, other)
                ce = Cat(*h.hits[g]).any()
            with m.If(accept):
                m.d.sync += w_g.eq(0)
            with m.Elif(upd & ce & (cand > w_g)):
                m.d.sync += w_g.eq(cand)
        fired = Signal(reset_less=True)
        any_fire = Cat(*[e & (s_reg[j] != 0) for j, e in enumerate(h.exists)]).any()
        with m.If(accept):
            m.d.sync += fired.eq(0)
        with m.Elif(upd & any_fire):
            m.d.sync += fired.eq(1)
        return w_regs, fired

    def elaborate(self, platform):
        m = Module()
        self._build(m)
        return m
