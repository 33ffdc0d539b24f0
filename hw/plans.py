# SPDX-License-Identifier: MIT
"""Plans of the fuzzy cores: what to build and when each result is valid (pure Python).

A plan is computed from :class:`octofuzz.golden.fixed.FixedConstants` alone, with no Amaranth
import: the sums, products, dividers and ROM tables a core needs, and its schedule —
``latency`` (clocks from an accepted input to its output valid, never stalled) and ``ii``
(clocks between accepted inputs at full rate). Everything that only needs the schedule
(register maps, the AXI4-Stream top's tlast FIFO, the benches) reads the plan; the cores
build from it and check, while elaborating, that the netlist's last stage is the plan's.

Stage arithmetic mirrors :class:`octofuzz.hw.pipeline.Pipeline`: a register adds one stage,
:func:`tree_stage` / :func:`signed_tree_stage` count the registered levels of a reduction.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ROM_STAGE",
    "FE_LEAD",
    "MEMBERSHIP_READ_LATENCY",
    "SparseWindows",
    "sparse_windows",
    "per_rule_terms",
    "strength_groups",
    "share_pair_sums",
    "tree_stage",
    "signed_tree_stage",
    "general_front_end",
    "combine_stages",
    "rule_stages",
    "centroid_combine",
    "WavgPlan",
    "FrontEndPlan",
    "lane_slots",
    "CentroidPlan",
    "HopfieldPlan",
    "SugenoPlan",
    "plan_for",
]

#: Clocks from the membership unit's address (and enable) to its data, per
#: ``membership_unit``: the BRAM's registered read, or the pwl unit's register after its
#: breakpoint comparators (its multiply-add runs into the front end's output register).
MEMBERSHIP_READ_LATENCY = {"rom": 1, "pwl": 1}

#: Stage in which ROM words are valid: address in stage s, BRAM read + output register -> s + 2
#: (the same for the pwl unit: ``MEMBERSHIP_READ_LATENCY`` is 1 for both).
ROM_STAGE = 1 + MEMBERSHIP_READ_LATENCY["rom"]
assert MEMBERSHIP_READ_LATENCY["pwl"] == MEMBERSHIP_READ_LATENCY["rom"]

#: Clocks from an accepted input to the first rule step of the centroid front end (membership
#: BRAM read + its output register); the W buffer is valid ``FE_LEAD + steps + 1`` clocks
#: after the input.
FE_LEAD = 2


def tree_stage(stages: list[int], levels_per_stage: int = 2) -> int:
    """Stage of :meth:`octofuzz.hw.pipeline.Pipeline.tree` over operands valid in ``stages``: a
    register every ``levels_per_stage`` levels while more than one value is left, and the
    registered result."""
    stage, n, depth = max(stages), len(stages), 0
    while n > 1:
        n = (n + 1) // 2
        depth += 1
        if depth % levels_per_stage == 0 and n > 1:
            stage += 1
    return stage + 1


def signed_tree_stage(stages: list[int]) -> int:
    """Stage of the wavg core's add/sub tree (one level per stage, registered result);
    0 for no terms (a constant)."""
    if not stages:
        return 0
    return tree_stage(stages, levels_per_stage=1)


def general_front_end(c) -> bool:
    """True when the rule front end needs :mod:`octofuzz.hw.rule_ops` (prod AND, OR, NOT or
    weights); plain min-AND rules keep the original min tree (the paper's netlist)."""
    return c.and_method != "min" or not c.plain_rules


def combine_stages(c, n_terms: int, *, uses_and: bool, uses_or: bool, weighted: bool) -> int:
    """Stages :func:`octofuzz.hw.rule_ops.combine_terms` adds: 2 per product of two degrees
    (MREG + PREG), min / max none."""
    product = (uses_and and c.and_method == "prod") or (uses_or and c.or_method == "probor")
    return max(0, n_terms - 1) * (2 if product else 0) + (2 if weighted else 0)


def rule_stages(c) -> list[int]:
    """Stage of each rule strength ``w_r`` in the wavg core's dense front end: the ROM words
    in ``ROM_STAGE``, the rule's combination, the strength register."""
    if not general_front_end(c):
        return [ROM_STAGE + 1] * c.n_rules
    out = []
    for r in range(c.n_rules):
        n = int((c.antecedents[r] >= 0).sum())
        is_or = bool(c.rule_or[r])
        extra = combine_stages(
            c,
            n,
            uses_and=not is_or,
            uses_or=is_or,
            weighted=int(c.weight_raw[r]) != c.one_membership,
        )
        out.append(ROM_STAGE + (extra if n else 0) + 1)
    return out


def centroid_combine(c) -> dict[str, bool | int]:
    """The folded centroid front end's rule combination (every slot alike, a rule per
    step): which connectives occur, whether any rule is weighted, and the stages it adds
    (0 for plain min-AND rules)."""
    if not general_front_end(c):
        return {"uses_and": True, "uses_or": False, "weighted": False, "stages": 0}
    uses_or = bool(c.rule_or.any())
    uses_and = bool((~c.rule_or).any())
    weighted = bool((c.weight_raw != c.one_membership).any())
    n = len(c.input_names)
    stages = combine_stages(c, n, uses_and=uses_and, uses_or=uses_or, weighted=weighted)
    return {"uses_and": uses_and, "uses_or": uses_or, "weighted": weighted, "stages": stages}


class SparseWindows:
    """Per input, the window of ``width[i]`` consecutive sets that holds every non-zero
    membership of any input word (``first[i][word]`` = its first set), and the rule of each
    set combination. Built only when every rule names a set for every input, no two rules
    share their antecedents, and the windows are narrow (``combos`` < rules / 2)."""

    def __init__(self, c, widths, firsts, rule_at):
        self.widths = widths
        self.firsts = firsts
        self.rule_at = rule_at
        self.combos = []
        n = len(widths)

        def walk(i, prefix):
            if i == n:
                self.combos.append(tuple(prefix))
                return
            for d in range(widths[i]):
                walk(i + 1, [*prefix, d])

        walk(0, [])
        self.base_bits = [
            max(0, (len(c.membership_rom[i][0]) - widths[i]).bit_length()) for i in range(n)
        ]

    def rule_for(self, bases, offsets):
        return self.rule_at.get(tuple(b + d for b, d in zip(bases, offsets, strict=True)))


def sparse_windows(c) -> SparseWindows | None:
    """:class:`SparseWindows` for ``c`` if the sparse evaluation applies, else ``None``."""
    ante = c.antecedents
    if c.and_method != "min" or (ante < 0).any() or general_front_end(c):
        return None
    rule_at = {}
    for r, row in enumerate(ante.tolist()):
        key = tuple(int(v) for v in row)
        if key in rule_at:
            return None
        rule_at[key] = r
    widths, firsts = [], []
    for rom in c.membership_rom:
        n_sets = rom.shape[1]
        nz = rom > 0
        any_nz = nz.any(axis=1)
        lo = np.where(any_nz, nz.argmax(axis=1), 0)
        hi = np.where(any_nz, n_sets - 1 - nz[:, ::-1].argmax(axis=1), 0)
        width = int((hi - lo + 1)[any_nz].max(initial=1))
        widths.append(width)
        firsts.append(np.minimum(lo, n_sets - width).astype(np.int64))
    combos = int(np.prod(widths))
    if combos * 2 >= len(ante):
        return None
    return SparseWindows(c, widths, firsts, rule_at)


def per_rule_terms(c) -> bool:
    """Centroid with sum aggregation and min implication: ``Σ_r min(w_r, T)`` has one term
    per rule (min does not distribute over the sum), so every rule is its own group."""
    return c.architecture == "centroid" and c.aggregation == "sum" and c.implication == "min"


def strength_groups(c) -> dict[tuple[int, ...], int]:
    """Distinct non-empty ``rules_for(o, s)`` tuples → group id (first-seen order); one
    group ``(r,)`` per rule when :func:`per_rule_terms`."""
    groups: dict[tuple[int, ...], int] = {}
    for o in range(len(c.output_names)):
        for s in sorted({int(v) for v in c.consequents[:, o].tolist() if v >= 0}):
            rules = c.rules_for(o, s)
            for key in [(r,) for r in rules] if per_rule_terms(c) else [rules]:
                if key not in groups:
                    groups[key] = len(groups)
    return groups


def share_pair_sums(groups: list[tuple[int, ...]]) -> tuple[list[tuple[int, int]], list[list[int]]]:
    """Common-subexpression elimination for many sums over subsets of the same terms.

    ``groups`` are tuples of term ids ``0..n-1``. Greedily, the pair of ids that occurs in
    most groups (at least two) becomes a new id ``n, n+1, ...`` (its sum), replacing the pair
    in every group holding both. Returns the new ids' ``(a, b)`` pairs in creation order and
    each group's remaining ids. Deterministic (ties broken by the smallest pair).
    """
    work = [sorted(set(g)) for g in groups]
    next_id = 1 + max((i for g in work for i in g), default=-1)
    pairs: list[tuple[int, int]] = []
    while True:
        counts: dict[tuple[int, int], int] = {}
        for g in work:
            for i in range(len(g)):
                for j in range(i + 1, len(g)):
                    key = (g[i], g[j])
                    counts[key] = counts.get(key, 0) + 1
        if not counts:
            break
        best = min(counts, key=lambda k: (-counts[k], k))
        if counts[best] < 2:
            break
        a, b = best
        pairs.append(best)
        for g in work:
            if a in g and b in g:
                g.remove(a)
                g.remove(b)
                g.append(next_id)
        next_id += 1
    return pairs, work


class WavgPlan:
    """Which sums, products and dividers the constants need (pure Python, no HDL)."""

    def __init__(self, c):
        self.groups = strength_groups(c)  # rule tuple -> gid
        self.products: dict[tuple[int, int], int] = {}  # (gid, |centroid|) -> pid
        keys: dict[tuple, int] = {}
        self.bases: list[list[tuple[int, int]]] = []  # base -> [(pid, sign)]
        self.output_base: list[tuple[int, int]] = []  # output -> (base, sign)
        self.base_rep: list[tuple[int, int]] = []  # base -> (first output, its sign)
        for o in range(len(c.output_names)):
            terms: dict[int, int] = {}
            for s in sorted({int(v) for v in c.consequents[:, o].tolist() if v >= 0}):
                value = int(c.centroid_raw[o][s])
                if value:
                    terms[self.groups[c.rules_for(o, s)]] = value
            key = tuple(sorted(terms.items()))
            sign = -1 if key and key[0][1] < 0 else 1
            key = tuple((g, sign * v) for g, v in key)
            if key not in keys:
                keys[key] = len(self.bases)
                self.base_rep.append((o, sign))
                base_terms = []
                for g, v in key:
                    pid = self.products.setdefault((g, abs(v)), len(self.products))
                    base_terms.append((pid, 1 if v > 0 else -1))
                self.bases.append(base_terms)
            self.output_base.append((keys[key], sign))
        #: quotient bits: |num| <= den * max|centroid| (a weighted mean of the centroids)
        biggest = max((abs(int(v)) for arr in c.centroid_raw for v in arr), default=1)
        self.q_bits = max(1, biggest.bit_length())
        self.sparse = sparse_windows(c)
        self.ii = 1
        self.latency = self._schedule(c)

    def _sum_stages(self, c) -> tuple[int, list[int]]:
        """Stages of ``den`` and of each base numerator's signed sum."""
        if self.sparse is not None:
            # combo strengths in ROM_STAGE + 1; the rule ROM, addressed by the first sets
            # (ROM_STAGE), is read in ROM_STAGE + 2; products registered twice (MREG, PREG)
            combos = len(self.sparse.combos)
            rule_stage = ROM_STAGE + 2
            den = tree_stage([rule_stage] * combos)
            return den, [signed_tree_stage([rule_stage + 2] * combos) for _ in self.bases]
        # dense: rule strengths (ROM_STAGE + 1 for min-AND rules), shared pair sums, one
        # tree per group
        nodes = rule_stages(c)
        pairs, reduced = share_pair_sums([tuple(range(c.n_rules)), *self.groups])
        for a, b in pairs:
            nodes.append(max(nodes[a], nodes[b]) + 1)

        def group_sum(ids):
            return nodes[ids[0]] if len(ids) == 1 else tree_stage([nodes[i] for i in ids])

        sums = {gid: group_sum(reduced[1 + k]) for k, gid in enumerate(self.groups.values())}
        prods = {pid: sums[gid] + 2 for (gid, _), pid in self.products.items()}
        nums = [signed_tree_stage([prods[pid] for pid, _ in terms]) for terms in self.bases]
        return group_sum(reduced[0]), nums

    def _schedule(self, c) -> int:
        """|num| and its sign registered, the pipelined divider (q_bits + 3 stages), the
        output register, then the skid buffer's output register."""
        den, nums = self._sum_stages(c)
        quotients = [max(num + 1, den) + self.q_bits + 3 for num in nums]
        outs = [max(quotients[b], nums[b] + 1, den) + 1 for b, _ in self.output_base]
        return max(outs) + 1

    def coefficient(self, c, base: int, rule: int) -> int:
        """Base numerator's coefficient of ``rule`` (a signed centroid_raw value)."""
        o, sign = self.base_rep[base]
        return sign * int(c.centroid_raw[o][int(c.consequents[rule, o])])

    def summary(self) -> dict[str, object]:
        if self.sparse is not None:
            combos = len(self.sparse.combos)
            return {
                "front_end": "sparse",
                "combos": combos,
                "multipliers": combos * len(self.bases),
                "dividers": len(self.bases),
            }
        return {
            "front_end": "dense",
            "groups": len(self.groups),
            "multipliers": len(self.products),
            "dividers": len(self.bases),
        }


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
            elif mirror in keys and c.defuzz in ("centroid", "mom"):  # som(-y) = -lom(y)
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
        #: issues per inference: B, or 2B for the bisector (pass 0 sums the aggregate, pass 1
        #: recomputes it and finds where its running sum passes half the total, D1)
        self.passes = 2 if c.defuzz == "bisector" else 1
        self.issues = self.block * self.passes
        self.engine_ii = max(self.issues, self.q_bits + 3)
        #: the rule combination's pipeline (prod AND, OR, NOT, weights; 0 for min-AND)
        self.combine = centroid_combine(c)
        fe_extra = self.combine["stages"]
        self.front_end = FrontEndPlan(c, self.groups, self.engine_ii - FE_LEAD - 1 - fe_extra)
        #: RoundBitDivider: q_bits + 1 clocks
        self.divider_cycles = self.q_bits + 1
        #: group register W_g: a max (or one rule) fits the strength format; the sum of the
        #: rules of a set (prod implication, sum aggregation, C6s) needs n_g * ONE
        self.group_sum = c.aggregation == "sum" and not per_rule_terms(c)
        width = c.strength_format.width
        self.group_widths = [
            (len(rules) * c.one_strength).bit_length() if self.group_sum else width
            for rules in self.groups
        ]
        #: implication in the lanes: min (one registered stage) or a DSP multiply (product
        #: registered, then rounded and registered)
        self.imp_stages = 2 if c.implication == "prod" else 1
        self.acc_stage = self._accumulator_stage()
        #: accumulator widths: the config's for centroid / mom (validated against the
        #: bounds); som / lom hold a sample point in ``num`` and the peak aggregate
        y_bits = max(f.width for f in c.output_formats)
        self.aggregate_bits = max(1, int(c.aggregate_bound).bit_length())
        if c.defuzz == "bisector":  # num: the one sample point where the sum passes half
            self.numerator_bits, self.denominator_bits = y_bits + 1, c.denominator_bits
        elif c.defuzz in ("som", "lom"):
            self.numerator_bits, self.denominator_bits = y_bits + 1, 1
        else:
            self.numerator_bits = c.numerator_bits
            self.denominator_bits = c.denominator_bits
        # input accepted (clock 0) -> W buffer after wstage clocks -> engine start next clock
        # -> B issues -> accumulator after acc_stage more -> take -> divider -> load -> valid
        wstage = FE_LEAD + self.front_end.steps + 1 + fe_extra
        self.latency = (
            wstage + 1 + (self.issues - 1) + self.acc_stage + 1 + 1 + self.divider_cycles + 1
        )
        # front end: input -> W buffer (wstage clocks), the next input is taken with it
        self.ii = max(self.issues, self.divider_cycles + 2, wstage)

    def _accumulator_stage(self) -> int:
        """Engine stage in which the last lane's num / den terms reach the accumulators.

        Per active lane (skew s = its rank among the engine's lanes with groups): ROM word
        registered in s + 2, one ``min`` per slot registered (s + 3; prod implication: the
        product in s + 3, rounded in s + 4), a max (sum aggregation: add) tree of one level
        per stage; lane s enters the post-adder chain in ``base + s`` (num + 2, den + 1).
        """
        stages = [1]
        for per_lane in self.lanes:
            aggs = []
            for gids, mems, _ys in per_lane:
                if not gids:
                    continue
                skew = len(aggs)
                slots, _rows = lane_slots(mems)
                v = skew + 2 + self.imp_stages
                agg = v if slots == 1 else tree_stage([v] * slots, 1)
                aggs.append((skew, agg))
            if not aggs:
                stages.append(0)
                continue
            base = max(agg - skew for skew, agg in aggs)
            last = base + aggs[-1][0]
            stages += [last + 2, last + 1]
        return max(stages)

    def _curve(self, c, o):
        """Per sample: sorted (group id, membership) of the sets that can contribute."""
        sets = sorted({int(v) for v in c.consequents[:, o].tolist() if v >= 0})
        if per_rule_terms(c):
            group_of = {s: [self.groups[(r,)] for r in c.rules_for(o, s)] for s in sets}
        else:
            group_of = {s: [self.groups[c.rules_for(o, s)]] for s in sets}
        sm = c.sample_membership[o]
        return tuple(
            tuple(
                sorted((g, int(sm[k, s])) for s in sets if int(sm[k, s]) > 0 for g in group_of[s])
            )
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


class HopfieldPlan:
    """Schedule of :class:`octofuzz.hw.hopfield.HopfieldCore` (one vector at a time, data
    dependent): ``o.valid`` rises ``latency(I)`` clocks after the accepting edge for ``I``
    iterations run; back to back with ``o.ready`` high a vector takes ``ii(I)`` clocks."""

    def __init__(self, spec):
        self.neurons = spec.neurons
        self.max_iterations = spec.max_iterations

    def latency(self, iterations: int, mode: str = "sync") -> int:
        """Clocks from the accepting edge to ``o.valid``: one per iteration (sync) or per
        neuron update (async: N a sweep)."""
        return iterations * (self.neurons if mode == "async" else 1)

    def ii(self, iterations: int, mode: str = "sync") -> int:
        """Clocks per vector back to back: the recall, the output handshake, the accept."""
        return self.latency(iterations, mode) + 2


class SugenoPlan:
    """The Sugeno core's sums, level units, multipliers and schedule (pure Python, no HDL;
    :class:`octofuzz.hw.fuzzy_sugeno.FuzzySugenoCore` builds exactly this).

    Per output ``o``: ``den[o]`` = a tree over the rules with a consequent on ``o``; per used
    set ``s`` a group sum of its rules' strengths (identical rule tuples shared); per used
    linear set a level unit (saturated inputs registered in stage 1, one ``a_i x_i`` multiply
    per nonzero coefficient registered twice (MREG, PREG), an adder tree with the constant
    term, ``|acc|`` and its sign registered, rounding + saturation registered); one
    ``group x level`` multiply per used set with a nonzero level (registered twice); the
    numerator as an adder tree (one level per stage); ``wtaver``: ``|num|`` registered and the
    pipelined divider (``q_bits + 3`` stages), ``wtsum``: ``|num|`` registered and rounding +
    saturation registered; the output register; the skid buffer's register. ``ii = 1``.
    """

    def __init__(self, c):
        self.ii = 1
        #: stage of each rule strength: ROM_STAGE + 1, later for the general front end's
        #: rules (prod AND, probor, weights: :func:`rule_stages`)
        w_stages = rule_stages(c)
        n_out = len(c.output_names)
        self.groups: dict[tuple[int, ...], int] = {}
        self.level_units: list[tuple[int, int]] = []  # (o, s) of the linear sets in use
        self.coefficient_multipliers = 0
        self.level_multipliers = 0
        self.q_bits = [max(1, int(c.level_bound[o]).bit_length()) for o in range(n_out)]

        def group_stage(rules):
            if not rules:
                return 0
            if len(rules) > 1:
                self.groups.setdefault(tuple(rules), len(self.groups))
            stages = [w_stages[r] for r in rules]
            return stages[0] if len(rules) == 1 else tree_stage(stages)

        outs = []
        self.den_stage: list[int] = []
        for o in range(n_out):
            used = [r for r in range(c.n_rules) if c.consequents[r, o] >= 0]
            den = group_stage(used)
            self.den_stage.append(den)
            prods = []
            for s in sorted({int(c.consequents[r, o]) for r in used}):
                if not c.level_linear[o][s] and int(c.level_raw[o][s]) == 0:
                    continue  # a zero level: no group sum, no multiplier
                g = group_stage(list(c.rules_for(o, s)))
                if c.level_linear[o][s]:
                    self.level_units.append((o, s))
                    n_coef = int(np.count_nonzero(c.coefficient_raw[o][s]))
                    self.coefficient_multipliers += n_coef
                    acc = tree_stage([3] * n_coef + [0])
                    prods.append(max(g, acc + 2) + 2)
                else:
                    prods.append(g + 2)
                self.level_multipliers += 1
            num = tree_stage(prods, levels_per_stage=1) if prods else 0
            if c.sugeno_defuzz == "wtaver":
                q = max(num + 1, den) + self.q_bits[o] + 3
                out = max(q, num + 1, den) + 1
            else:
                out = max(num + 2, den) + 1
            outs.append(out)
        self.dividers = n_out if c.sugeno_defuzz == "wtaver" else 0
        self.last = max([*outs, *self.den_stage])
        self.latency = self.last + 1

    def summary(self) -> dict[str, object]:
        return {
            "groups": len(self.groups),
            "level_units": len(self.level_units),
            "multipliers": self.coefficient_multipliers + self.level_multipliers,
            "dividers": self.dividers,
        }


def plan_for(source):
    """The plan of the core for ``source``: :class:`octofuzz.golden.fixed.FixedConstants` (by its
    ``architecture``) or a :class:`octofuzz.golden.hopfield_spec.HopfieldSpec`."""
    arch = getattr(source, "architecture", None)
    if arch == "wavg":
        return WavgPlan(source)
    if arch == "centroid":
        return CentroidPlan(source)
    if arch == "sugeno":
        return SugenoPlan(source)
    if arch is None and hasattr(source, "neurons"):
        return HopfieldPlan(source)
    raise ValueError(f"no core for architecture {arch!r}")
