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
        if c.architecture == "centroid":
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
        else:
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
        if c.architecture == "wavg":
            den = w_t.sum(axis=0)
            num_t = self._cmat_t @ w_t  # (outputs, n)
            for o in range(out.shape[1]):
                out[:, o] = self._finish(num_t[o], den, o)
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
        saturated, w, num, den = self._naive_stages(x_raw)
        no_rule = (w == 0).all(axis=1)  # step 5
        out = np.zeros(num.shape, dtype=np.int64)
        for o in range(len(c.output_names)):  # W8-W9 / C11-C12
            q = np.zeros(num.shape[0], dtype=np.int64)
            nz = den[:, o] != 0
            q[nz] = divide_round(num[nz, o], den[nz, o], c.rounding.divide)
            q = np.clip(q, c.output_lo_raw[o], c.output_hi_raw[o])
            out[:, o] = np.where(nz, q, c.output_mid_raw[o])
        return FixedResult(outputs_raw=out, input_saturated=saturated, no_rule_fired=no_rule)

    def strengths_raw(self, x_raw) -> np.ndarray:
        """Rule strengths ``w`` int64 ``(n, rules)`` (step 4, strength format), literal path."""
        return self._naive_stages(x_raw)[1]

    def accumulators_raw(self, x_raw) -> tuple[np.ndarray, np.ndarray]:
        """``(num, den)`` int64 ``(n, outputs)`` before the division (W6-W7 / C9'-C10)."""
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
        for r in range(c.n_rules):  # steps 3-4
            m = np.full(n, 1 << f, dtype=np.int64)
            for i in range(len(mu)):
                a = c.antecedents[r, i]
                if a < 0:
                    continue
                if c.and_method == "min":
                    m = np.minimum(m, mu[i][:, a])
                else:
                    m = shift_right_round(m * mu[i][:, a], f, c.rounding.and_prod)
            w[:, r] = shift_right_round(m, f - g, c.rounding.strength)
        n_out = len(c.output_names)
        num = np.zeros((n, n_out), dtype=np.int64)
        den = np.zeros((n, n_out), dtype=np.int64)
        for o in range(n_out):
            if c.architecture == "wavg":
                for r in range(c.n_rules):  # W6-W7
                    den[:, o] += w[:, r]
                    num[:, o] += w[:, r] * c.centroid_raw[o][c.consequents[r, o]]
            else:
                table = c.sample_membership[o]
                big_w = np.zeros((n, table.shape[1]), dtype=np.int64)
                for r in range(c.n_rules):  # C6'
                    s = c.consequents[r, o]
                    if s >= 0:
                        big_w[:, s] = np.maximum(big_w[:, s], w[:, r])
                for k in range(c.samples):  # C7'-C10
                    v = implication(
                        big_w, table[k][None, :], c.implication, g, c.rounding.implication
                    )
                    agg = v.max(axis=1)
                    den[:, o] += agg
                    num[:, o] += agg * c.sample_raw[o][k]
        return saturated, w, num, den
