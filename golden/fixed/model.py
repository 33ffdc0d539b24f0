# SPDX-License-Identifier: MIT
"""The integer-only fuzzy controller model (docs/fixed-point.md), on int64 numpy arrays.

:class:`FixedModel` is built from a :class:`~octofuzz.golden.fixed.constants.FixedConstants`
object, so any constant can be overridden (``dataclasses.replace``) to plant an error.
``infer_raw`` is the fast path; ``infer_raw_naive`` follows the doc line by line and
exists to check it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from octofuzz.golden.fixed.centroid_tables import CentroidSums, implication
from octofuzz.golden.fixed.constants import FixedConstants, build_constants
from octofuzz.golden.fixed.pwl import evaluate_pwl, membership_rows
from octofuzz.golden.fixed.rounding import divide_round, shift_right_round
from octofuzz.golden.fixed.sampled_defuzz import aggregate, finish_sampled, sampled_sums
from octofuzz.golden.fixed.sugeno import sugeno_back_end, sugeno_naive

__all__ = ["FixedResult", "FixedModel"]

#: Rows per chunk of the fast path (small enough for the arrays to stay in cache).
CHUNK = 1 << 12


@dataclass(frozen=True)
class FixedResult:
    """Raw outputs (output formats) and flags of ``n`` inferences."""

    outputs_raw: np.ndarray  # int64 (n, n_outputs)
    input_saturated: np.ndarray  # bool (n, n_inputs)
    no_rule_fired: np.ndarray  # bool (n,)


class FixedModel:
    """Bit-accurate model of one (spec, config); see ``octofuzz.golden.fixed`` for the API."""

    def __init__(self, constants: FixedConstants):
        self.constants = constants
        c = constants
        # ONE column appended to every ROM: a don't-care antecedent reads 1.0
        one_m = c.one_membership
        self._roms_t = [  # (S_i + 1, 2**W_i): one contiguous row per set
            np.ascontiguousarray(
                np.concatenate([rom, np.full((rom.shape[0], 1), one_m, np.int64)], axis=1).T
            )
            for rom in (membership_rows(c, i) for i in range(len(c.input_names)))
        ]
        self._shift = c.membership_format.frac_bits - c.strength_format.frac_bits
        self._centroid_sums = None
        #: max aggregation + centroid: the table-driven sums; otherwise the sampled aggregate
        self._sampled = c.architecture == "centroid" and (
            c.aggregation != "max" or c.defuzz != "centroid"
        )
        if c.architecture == "centroid" and not self._sampled:
            self._plan_set_strengths()
            cache: dict[bytes, CentroidSums] = {}
            sums = []
            for o in range(len(c.output_names)):
                key = c.sample_membership[o].tobytes() + b"|" + c.sample_raw[o].tobytes()
                if key not in cache:
                    cache[key] = CentroidSums(
                        c.sample_membership[o],
                        c.sample_raw[o],
                        one=c.one_strength,
                        method=c.implication,
                        frac_bits=c.strength_format.frac_bits,
                        mode=c.rounding.implication,
                    )
                sums.append(cache[key])
            self._centroid_sums = sums
        elif c.architecture == "wavg":
            self._cmat_t = np.stack(
                [c.centroid_raw[o][c.consequents[:, o]] for o in range(len(c.output_names))], axis=0
            ).astype(np.int64)  # (outputs, rules)

    @classmethod
    def from_spec(cls, spec, config) -> FixedModel:
        """Model from a spec and a config (path, built-in name or ``FixedConfig``)."""
        from octofuzz.golden.fixed.config import load_fixed_config

        return cls(build_constants(spec, load_fixed_config(config, spec)))

    # -- helpers -----------------------------------------------------------
    def _plan_set_strengths(self) -> None:
        """Rules of every max tree ``W[o, s]``; identical rule groups are computed once."""
        c = self.constants
        self._w_groups: list[tuple[int, ...]] = []
        self._w_targets: list[list[tuple[int, int]]] = []
        seen: dict[tuple[int, ...], int] = {}
        for o in range(len(c.output_names)):
            for s in range(c.sample_membership[o].shape[1]):
                rules = tuple(int(r) for r in np.flatnonzero(c.consequents[:, o] == s))
                if not rules:
                    continue
                if rules not in seen:
                    seen[rules] = len(self._w_groups)
                    self._w_groups.append(rules)
                    self._w_targets.append([])
                self._w_targets[seen[rules]].append((o, s))

    def _check_words(self, x_raw) -> np.ndarray:
        x = np.asarray(x_raw)
        if x.ndim != 2 or x.shape[1] != len(self.constants.input_names):
            raise ValueError(f"x_raw must be (n, {len(self.constants.input_names)}), got {x.shape}")
        if x.dtype.kind not in "iu":
            raise ValueError(f"x_raw must hold integers, got {x.dtype}")
        x = x.astype(np.int64)
        for i, fmt in enumerate(self.constants.input_formats):
            col = x[:, i]
            if col.size and (col.min() < fmt.min_raw or col.max() > fmt.max_raw):
                raise ValueError(
                    f"input {self.constants.input_names[i]!r}: raw word outside "
                    f"{fmt} [{fmt.min_raw}, {fmt.max_raw}]"
                )
        return x

    def _saturation(self, x: np.ndarray) -> np.ndarray:
        c = self.constants
        lo = np.array(c.input_lo_raw, dtype=np.int64)
        hi = np.array(c.input_hi_raw, dtype=np.int64)
        return (x < lo) | (x > hi)

    def _strengths_t(self, x: np.ndarray) -> np.ndarray:
        """Steps 2-4: rule strengths ``w`` int64 ``(rules, n)`` in the strength format."""
        c = self.constants
        if not c.plain_rules:
            return self._general_strengths_t(x)
        f = c.membership_format.frac_bits
        m = None
        for i, rom_t in enumerate(self._roms_t):
            mu_t = rom_t[:, c.input_formats[i].to_address(x[:, i])]  # (S_i + 1, n)
            rows = mu_t[c.antecedents[:, i]]  # (rules, n); -1 -> the ONE row
            if m is None:
                m = (
                    rows
                    if c.and_method == "min"
                    else shift_right_round(
                        np.int64(c.one_membership) * rows, f, c.rounding.and_prod
                    )
                )
            elif c.and_method == "min":
                np.minimum(m, rows, out=m)
            else:
                m = shift_right_round(m * rows, f, c.rounding.and_prod)
        if m is None:  # a spec without inputs cannot load; keep the shape right anyway
            m = np.full((c.n_rules, x.shape[0]), c.one_membership, np.int64)
        return shift_right_round(m, self._shift, c.rounding.strength)

    def _general_strengths_t(self, x: np.ndarray) -> np.ndarray:
        """Steps 2-4 with NOT, OR rules and weights, every rule at once per input: a
        don't-care term is the identity of the rule's connective (1.0 for AND, 0 for OR),
        which leaves min / max / the rounded products unchanged bit for bit."""
        c = self.constants
        f = c.membership_format.frac_bits
        one = np.int64(c.one_membership)
        is_or = c.rule_or[:, None]
        acc = None
        for i, rom_t in enumerate(self._roms_t):
            mu_t = rom_t[:, c.input_formats[i].to_address(x[:, i])]  # (S_i + 1, n)
            rows = mu_t[c.antecedents[:, i]]  # (rules, n); -1 -> the ONE row
            rows = np.where(c.negated[:, i][:, None], one - rows, rows)  # 3c NOT, exact
            rows = np.where(is_or & (c.antecedents[:, i] < 0)[:, None], 0, rows)
            if acc is None:
                acc = rows.copy()
                continue
            if c.and_method == "min":
                conj = np.minimum(acc, rows)
            else:
                conj = shift_right_round(acc * rows, f, c.rounding.and_prod)
            if c.or_method == "max":
                disj = np.maximum(acc, rows)
            else:  # probor: a + b - round(a * b / ONE), same rounding as the AND product
                disj = acc + rows - shift_right_round(acc * rows, f, c.rounding.and_prod)
            acc = np.where(is_or, disj, conj)
        weighted = shift_right_round(acc * c.weight_raw[:, None], f, c.rounding.weight)
        acc = np.where((c.weight_raw == one)[:, None], acc, weighted)  # 3e; weight 1 exact
        return shift_right_round(acc, self._shift, c.rounding.strength)

    def _finish(self, num, den, o: int) -> np.ndarray:
        """Steps W8-W9 / C11-C12: divide, clamp, midpoint when ``den == 0``."""
        c = self.constants
        q = divide_round(num, np.where(den == 0, 1, den), c.rounding.divide)
        q = np.clip(q, c.output_lo_raw[o], c.output_hi_raw[o])
        return np.where(den == 0, c.output_mid_raw[o], q)

    # -- fast path ---------------------------------------------------------
    def infer_raw(self, x_raw) -> FixedResult:
        """Raw input words ``(n, n_inputs)`` -> :class:`FixedResult` (fast, chunked)."""
        x = self._check_words(x_raw)
        n = x.shape[0]
        n_out = len(self.constants.output_names)
        out = np.empty((n, n_out), dtype=np.int64)
        fired = np.empty(n, dtype=bool)
        for start in range(0, n, CHUNK):
            stop = min(start + CHUNK, n)
            out[start:stop], fired[start:stop] = self._infer_chunk(x[start:stop])
        return FixedResult(
            outputs_raw=out, input_saturated=self._saturation(x), no_rule_fired=~fired
        )

    def _infer_chunk(self, x: np.ndarray):
        c = self.constants
        w_t = self._strengths_t(x)
        fired = (w_t > 0).any(axis=0)
        n = x.shape[0]
        out = np.empty((n, len(c.output_names)), dtype=np.int64)
        if c.architecture == "sugeno":
            return sugeno_back_end(c, w_t, x)
        if c.architecture == "wavg":
            den = w_t.sum(axis=0)
            num_t = self._cmat_t @ w_t  # (outputs, n)
            for o in range(out.shape[1]):
                out[:, o] = self._finish(num_t[o], den, o)
            return out, fired
        if self._sampled:
            for o in range(out.shape[1]):
                agg = aggregate(
                    w_t,
                    c.consequents[:, o],
                    c.sample_membership[o],
                    method=c.implication,
                    aggregation=c.aggregation,
                    g=c.strength_format.frac_bits,
                    mode=c.rounding.implication,
                )
                num, den = sampled_sums(agg, c.sample_raw[o], c.defuzz)
                out[:, o] = finish_sampled(
                    num,
                    den,
                    c.defuzz,
                    c.rounding.divide,
                    c.output_lo_raw[o],
                    c.output_hi_raw[o],
                    c.output_mid_raw[o],
                )
            return out, fired
        strengths = [
            np.zeros((c.sample_membership[o].shape[1], n), dtype=np.int64)
            for o in range(out.shape[1])
        ]
        for rules, targets in zip(self._w_groups, self._w_targets, strict=True):
            o0, s0 = targets[0]
            tree = strengths[o0][s0]  # C6': a max tree over the group's rules
            tree[:] = w_t[rules[0]]
            for r in rules[1:]:
                np.maximum(tree, w_t[r], out=tree)
            for o, s in targets[1:]:
                strengths[o][s] = tree
        for o in range(out.shape[1]):
            num, den = self._centroid_sums[o].sums(strengths[o])
            out[:, o] = self._finish(num, den, o)
        return out, fired

    # -- literal path ------------------------------------------------------
    def infer_raw_naive(self, x_raw) -> FixedResult:
        """docs/fixed-point.md step by step, rule by rule, sample by sample (slow)."""
        c = self.constants
        if c.architecture == "sugeno":
            x = self._check_words(x_raw)
            x_sat = np.clip(x, np.array(c.input_lo_raw), np.array(c.input_hi_raw))
            _, w, _, _ = self._naive_stages(x_raw)
            _, _, out, empty = sugeno_naive(c, x_sat, w)
            return FixedResult(outputs_raw=out, input_saturated=x_sat != x, no_rule_fired=empty)
        saturated, w, num, den = self._naive_stages(x_raw)
        no_rule = (w == 0).all(axis=1)  # step 5
        out = np.zeros(num.shape, dtype=np.int64)
        divides = c.architecture == "wavg" or c.defuzz in ("centroid", "mom")
        for o in range(len(c.output_names)):  # W8-W9 / C11-C12 / D5
            q = np.zeros(num.shape[0], dtype=np.int64)
            nz = den[:, o] != 0
            if divides:
                q[nz] = divide_round(num[nz, o], den[nz, o], c.rounding.divide)
            else:  # bisector, som, lom: num is the chosen sample point
                q[nz] = num[nz, o]
            q = np.clip(q, c.output_lo_raw[o], c.output_hi_raw[o])
            out[:, o] = np.where(nz, q, c.output_mid_raw[o])
        return FixedResult(outputs_raw=out, input_saturated=saturated, no_rule_fired=no_rule)

    def strengths_raw(self, x_raw) -> np.ndarray:
        """Rule strengths ``w`` int64 ``(n, rules)`` (step 4, strength format), literal path."""
        return self._naive_stages(x_raw)[1]

    def accumulators_raw(self, x_raw) -> tuple[np.ndarray, np.ndarray]:
        """``(num, den)`` int64 ``(n, outputs)`` before the division (W6-W7 / C9'-C10; for
        the other defuzzifiers the pair of D1-D4: bisector ``(y[j], Σ agg)``, mom
        ``(Σ y over the maximisers, their count)``, som / lom ``(y[first / last], max agg)``)."""
        _, _, num, den = self._naive_stages(x_raw)
        return num, den

    def _naive_stages(self, x_raw):
        c = self.constants
        x = self._check_words(x_raw)
        n = x.shape[0]
        f, g = c.membership_format.frac_bits, c.strength_format.frac_bits
        lo = np.array(c.input_lo_raw)
        hi = np.array(c.input_hi_raw)
        x_sat = np.clip(x, lo, hi)  # step 1
        saturated = x_sat != x
        mu = []  # step 2 (the ROM row of the clamped word)
        for i, rom in enumerate(c.membership_rom):
            if c.membership_unit == "pwl":  # the segments at the raw word (no ROM, no clamp)
                mu.append(np.stack([evaluate_pwl(t, x[:, i]) for t in c.membership_pwl[i]], 1))
                continue
            mu.append(rom[c.input_formats[i].to_address(x_sat[:, i])])
        w = np.zeros((n, c.n_rules), dtype=np.int64)
        one = 1 << f
        for r in range(c.n_rules):  # steps 3-4
            terms = []
            for i in range(len(mu)):
                a = c.antecedents[r, i]
                if a < 0:
                    continue
                terms.append(one - mu[i][:, a] if c.negated[r, i] else mu[i][:, a])  # 3c
            if c.rule_or[r]:  # 3d: left to right from the first term
                m = terms[0]
                for t in terms[1:]:
                    if c.or_method == "max":
                        m = np.maximum(m, t)
                    else:
                        m = m + t - shift_right_round(m * t, f, c.rounding.and_prod)
            else:
                m = np.full(n, one, dtype=np.int64)
                for t in terms:
                    if c.and_method == "min":
                        m = np.minimum(m, t)
                    else:
                        m = shift_right_round(m * t, f, c.rounding.and_prod)
            if c.weight_raw[r] != one:  # 3e
                m = shift_right_round(m * c.weight_raw[r], f, c.rounding.weight)
            w[:, r] = shift_right_round(m, f - g, c.rounding.strength)
        n_out = len(c.output_names)
        num = np.zeros((n, n_out), dtype=np.int64)
        den = np.zeros((n, n_out), dtype=np.int64)
        if c.architecture == "sugeno":
            num, den, _, _ = sugeno_naive(c, x_sat, w)
            return saturated, w, num, den
        for o in range(n_out):
            if c.architecture == "wavg":
                for r in range(c.n_rules):  # W6-W7
                    den[:, o] += w[:, r]
                    num[:, o] += w[:, r] * c.centroid_raw[o][c.consequents[r, o]]
            else:
                table = c.sample_membership[o]
                big_w = np.zeros((n, table.shape[1]), dtype=np.int64)
                for r in range(c.n_rules):  # C6' (max) / C6s (sum)
                    s = c.consequents[r, o]
                    if s >= 0:
                        if c.aggregation == "max":
                            big_w[:, s] = np.maximum(big_w[:, s], w[:, r])
                        else:
                            big_w[:, s] += w[:, r]
                aggs = np.zeros((n, c.samples), dtype=np.int64)
                for k in range(c.samples):  # C7'-C8' / C7s-C8s
                    if c.aggregation == "sum" and c.implication == "min":
                        agg = np.zeros(n, dtype=np.int64)
                        for r in range(c.n_rules):
                            s = c.consequents[r, o]
                            if s >= 0:
                                agg += np.minimum(w[:, r], table[k, s])
                    else:
                        v = implication(
                            big_w, table[k][None, :], c.implication, g, c.rounding.implication
                        )
                        agg = v.max(axis=1) if c.aggregation == "max" else v.sum(axis=1)
                    aggs[:, k] = agg
                num[:, o], den[:, o] = _naive_defuzz(aggs, c.sample_raw[o], c.defuzz)
        return saturated, w, num, den


def _naive_defuzz(aggs: np.ndarray, y: np.ndarray, defuzz: str):
    """C9'-C10 / D1-D4 sample by sample, with the running registers of the doc."""
    n, m_samples = aggs.shape
    num = np.zeros(n, dtype=np.int64)
    den = np.zeros(n, dtype=np.int64)
    if defuzz == "centroid":
        for k in range(m_samples):
            den += aggs[:, k]
            num += aggs[:, k] * y[k]
        return num, den
    if defuzz == "bisector":  # pass 1: the total; pass 2: the first k with 2 * P_k >= total
        for k in range(m_samples):
            den += aggs[:, k]
        prefix = np.zeros(n, dtype=np.int64)
        found = np.zeros(n, dtype=bool)
        for k in range(m_samples):
            prefix += aggs[:, k]
            hit = ~found & (2 * prefix >= den)
            num[hit] = y[k]
            found |= hit
        return num, den
    peak = np.zeros(n, dtype=np.int64)  # running max, its first / last sample, count, sum
    first = np.zeros(n, dtype=np.int64)
    last = np.zeros(n, dtype=np.int64)
    count = np.zeros(n, dtype=np.int64)
    total_y = np.zeros(n, dtype=np.int64)
    for k in range(m_samples):
        a = aggs[:, k]
        above = a > peak
        tie = a == peak
        peak = np.where(above, a, peak)
        first = np.where(above, k, first)
        last = np.where(above | tie, k, last)
        count = np.where(above, 1, count + tie)
        total_y = np.where(above, y[k], total_y + tie * y[k])
    if defuzz == "mom":
        return total_y, np.where(peak > 0, count, 0)
    if defuzz == "som":
        return y[first], peak
    if defuzz == "lom":
        return y[last], peak
    raise ValueError(f"unknown defuzzifier {defuzz!r}")
