# SPDX-License-Identifier: MIT
"""Float reference engine (Mamdani and Sugeno): the yardstick for the fixed-point model and
the RTL.

``infer(spec, x)`` evaluates a batch ``x`` (float ``(n, n_inputs)``, the inputs'
units) in float64 and returns an :class:`InferenceResult`.

1. Inputs outside ``[lo, hi]`` are clipped to it and flagged (``input_saturated``).
2. Fuzzify: membership of each input in each of its sets (:mod:`octofuzz.golden.membership`).
3. Firing strength of each rule: ``and`` (min | prod) over an AND rule's antecedents,
   ``or`` (max | probor) over an OR rule's (a ``-`` cell is skipped, a NOT antecedent
   counts ``1 - mu``), times the rule's weight.
4. Per output, implication (min | prod) of each rule's strength with its
   consequent set sampled at ``resolution`` points of the output range, then
   aggregation (max | sum) over the rules that conclude on that output.
5. Defuzzify (:mod:`octofuzz.golden.defuzz`; centroid, bisector, mom, som, lom).

A Sugeno system replaces 4 and 5 by the weighted average (``wtaver``) or sum (``wtsum``)
of its rules' constant / linear consequents. ``mode="matlab"`` evaluates a Mamdani system
as MATLAB's ``evalfis`` does (:func:`infer`).

If an output's aggregated set is empty (no rule with a consequent for it fired),
that output is the midpoint of its range and ``no_rule_fired`` is set for the
row. For specs where every rule concludes on every output (like ``paper``) the
flag means exactly "no rule fired".

Two evaluation paths give the same numbers (to float rounding): the plain
*dense* one (sample every implied set of every rule, chunk by chunk) and the *fast* one,
which covers every spec (:func:`infer` lists how: prefix sums of
:mod:`octofuzz.golden.fast_centroid` for the centroid, block-bounded maximisers of
:mod:`octofuzz.golden.fast_defuzz` for mom / som / lom, the aggregate sampled set by set
for the rest). ``method`` selects one; ``"auto"`` is the fast one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from octofuzz.golden.defuzz import DEFUZZERS, MATLAB_DEFUZZERS, centroid_weights, empty_rows
from octofuzz.golden.fast_centroid import OutputPlan, plan_output
from octofuzz.golden.fast_defuzz import BlockPlan, ChunkAggregate, maximisers, plan_blocks
from octofuzz.golden.membership import grid_memberships, membership, output_grid
from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
from octofuzz.golden.spec import FisSpec

__all__ = [
    "InferenceResult",
    "infer",
    "fuzzify",
    "rule_strengths",
    "aggregate_dense",
    "fast_path_applies",
    "evaluate_reference",
    "MODES",
    "MATLAB_POINTS",
]

_DENSE_CHUNK_CELLS = 1 << 21  # rows * samples per dense chunk (16 MiB of float64)
_FAST_CHUNK_ROWS = 1 << 14
_MAXIMISER_CHUNK_ROWS = 1 << 13  # mom / som / lom: measured best of 2^10..2^14


@dataclass(frozen=True)
class InferenceResult:
    """Outputs float64 ``(n, n_outputs)`` (outputs' units) and the two flag arrays."""

    outputs: np.ndarray
    no_rule_fired: np.ndarray  # bool (n,)
    input_saturated: np.ndarray  # bool (n, n_inputs)


@dataclass(frozen=True)
class _Compiled:
    grids: tuple[np.ndarray, ...]  # per output (G,)
    tables: tuple[np.ndarray, ...]  # per output (n_sets, G)
    plans: tuple[OutputPlan, ...]
    # per output: rule indices with a consequent there, and that consequent's set index
    rules_of: tuple[np.ndarray, ...]
    sets_of: tuple[np.ndarray, ...]
    blocks: tuple[BlockPlan, ...]


@lru_cache(maxsize=32)
def _compile(spec: FisSpec, matlab: bool = False) -> _Compiled:
    """Grids, tables and fast-path plans; ``matlab``: centroid plans for MATLAB's discrete
    ``sum(x mu) / sum(mu)`` instead of the polyline's integrals."""
    grids, tables, plans, rules_of, sets_of, blocks = [], [], [], [], [], []
    for j, var in enumerate(spec.outputs):
        grid = output_grid(var, spec.resolution)
        table = grid_memberships(var, spec.resolution)
        area_w, moment_w = (np.ones(grid.size), grid) if matlab else centroid_weights(grid)
        grids.append(grid)
        tables.append(table)
        plans.append(plan_output(table, area_w, moment_w))
        blocks.append(plan_blocks(table))
        pairs = [
            (r, rule.consequents[j])
            for r, rule in enumerate(spec.rules)
            if rule.consequents[j] is not None
        ]
        rules_of.append(np.array([p[0] for p in pairs], dtype=np.intp))
        sets_of.append(np.array([p[1] for p in pairs], dtype=np.intp))
    return _Compiled(
        tuple(grids), tuple(tables), tuple(plans), tuple(rules_of), tuple(sets_of), tuple(blocks)
    )


def _fuzzify_t(spec: FisSpec, x_clipped: np.ndarray) -> list[np.ndarray]:
    """Per input, memberships float64 ``(n_sets, n)`` (row per set: contiguous for the rules)."""
    return [
        np.stack([membership(fs, x_clipped[:, i]) for fs in var.sets], axis=0)
        if var.sets
        else np.zeros((0, x_clipped.shape[0]))
        for i, var in enumerate(spec.inputs)
    ]


def _probor(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a + b - a * b


def _general_strengths_t(spec: FisSpec, mu_t: list[np.ndarray]) -> np.ndarray:
    """Firing strengths with NOT (``1 - mu``), OR rules and weights, rule by rule."""
    n = mu_t[0].shape[1]
    conj = np.minimum if spec.and_method == "min" else np.multiply
    disj = np.maximum if spec.or_method == "max" else _probor
    out = np.empty((len(spec.rules), n))
    for r, rule in enumerate(spec.rules):
        combine = conj if rule.connective == "and" else disj
        acc = None
        for i, (s, neg) in enumerate(zip(rule.antecedents, rule.negated, strict=True)):
            if s is None:
                continue
            term = 1.0 - mu_t[i][s] if neg else mu_t[i][s]
            acc = term if acc is None else combine(acc, term)
        out[r] = acc if rule.weight == 1.0 else acc * rule.weight
    return out


def _rule_strengths_t(spec: FisSpec, mu_t: list[np.ndarray]) -> np.ndarray:
    """Firing strengths float64 ``(n_rules, n)``."""
    if not spec.plain_rules:
        return _general_strengths_t(spec, mu_t)
    n = mu_t[0].shape[1]
    combine = np.minimum if spec.and_method == "min" else np.multiply
    strengths = None
    for i in range(len(spec.inputs)):
        sets = [rule.antecedents[i] for rule in spec.rules]
        if all(s is not None for s in sets):
            term = mu_t[i][sets]
            strengths = term if strengths is None else combine(strengths, term)
            continue
        if strengths is None:
            strengths = np.ones((len(spec.rules), n))
        cols = [r for r, s in enumerate(sets) if s is not None]
        if cols:
            strengths[cols] = combine(strengths[cols], mu_t[i][[sets[r] for r in cols]])
    return strengths


def fuzzify(spec: FisSpec, x_clipped: np.ndarray) -> list[np.ndarray]:
    """Per input, its memberships float64 ``(n, n_sets)`` at the (already clipped) inputs."""
    return [m.T for m in _fuzzify_t(spec, np.asarray(x_clipped, dtype=np.float64))]


def rule_strengths(spec: FisSpec, mu_in: list[np.ndarray]) -> np.ndarray:
    """Firing strength of every rule, float64 ``(n, n_rules)``: ``and`` over its antecedents."""
    return _rule_strengths_t(spec, [np.ascontiguousarray(m.T) for m in mu_in]).T


def aggregate_dense(spec: FisSpec, strengths: np.ndarray, j: int) -> np.ndarray:
    """Aggregated fuzzy set of output ``j`` sampled on its grid, float64 ``(n, resolution)``.

    The deliberately naive path: one implied set per rule, aggregated one by one.
    """
    compiled = _compile(spec)
    table = compiled.tables[j]
    n = strengths.shape[0]
    agg = np.zeros((n, spec.resolution))
    implicate = np.minimum if spec.implication == "min" else np.multiply
    aggregate = np.maximum if spec.aggregation == "max" else np.add
    for r, s in zip(compiled.rules_of[j], compiled.sets_of[j], strict=True):
        agg = aggregate(agg, implicate(strengths[:, r : r + 1], table[s]))
    return agg


def fast_path_applies(spec: FisSpec) -> bool:
    """True: the fast path covers every spec (every operator, membership shape, defuzzifier,
    both modes, Sugeno). Kept for callers that ask; ``method="fast"`` never refuses."""
    return True


def _centroid_planned(spec: FisSpec, plan: OutputPlan) -> bool:
    """Centroid from :mod:`octofuzz.golden.fast_centroid`'s prefix sums (no sampling): min
    implication, or sum aggregation; with max aggregation, not too many overlapping sets."""
    if spec.defuzz != "centroid":
        return False
    if spec.aggregation == "max":
        return spec.implication == "min" and plan.max_min_ok
    return True


def _needs_full_grid(spec: FisSpec, compiled: _Compiled) -> bool:
    """The fast path samples the aggregate on the whole grid (set by set) for the bisector and
    for a centroid the prefix sums do not cover."""
    if spec.defuzz == "bisector":
        return True
    return spec.defuzz == "centroid" and not all(_centroid_planned(spec, p) for p in compiled.plans)


def _levels_t(strengths_t: np.ndarray, rules: np.ndarray, sets: np.ndarray, n_sets: int):
    """``(n_sets, n)``: strongest rule concluding each set (0 where none)."""
    levels = np.zeros((n_sets, strengths_t.shape[1]))
    for s in range(n_sets):
        cols = rules[sets == s]
        if cols.size == 1:
            levels[s] = strengths_t[cols[0]]
        elif cols.size:
            np.max(strengths_t[cols], axis=0, out=levels[s])
    return levels


def _fast_centroid(spec: FisSpec, compiled: _Compiled, strengths_t: np.ndarray, j: int):
    """Area and moment of output ``j``'s aggregated set (prefix sums, no sampling)."""
    plan = compiled.plans[j]
    rules, sets = compiled.rules_of[j], compiled.sets_of[j]
    n = strengths_t.shape[1]
    if spec.aggregation == "max":  # min implication
        levels = _levels_t(strengths_t, rules, sets, len(spec.outputs[j].sets))
        area, moment = plan.centroid_max_min(levels)
        empty = ~np.any((levels > 0.0) & plan.live[:, None], axis=0)
        return area, moment, empty
    area = np.zeros(n)
    moment = np.zeros(n)
    fired = np.zeros(n, dtype=bool)
    for r, s in zip(rules, sets, strict=True):
        w = strengths_t[r]
        if spec.implication == "min":
            a, m = plan.per_set[s](w)
        else:
            a, m = w * plan.set_area[s], w * plan.set_moment[s]
        area += a
        moment += m
        if plan.live[s]:
            fired |= w > 0.0
    return area, moment, ~fired


def _from_maximisers(defuzz: str, matlab: bool, grid: np.ndarray, m, n: int) -> np.ndarray:
    """mom / som / lom of the rows from their maximisers (as the dense path
    defines them: :mod:`octofuzz.golden.defuzz`)."""
    x = grid[m.idx]
    if defuzz == "mom":
        count = np.bincount(m.rows, minlength=n)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.bincount(m.rows, weights=x, minlength=n) / count
    rows, idx = m.rows, m.idx
    if matlab:  # of the maximisers, smallest / largest |x|; the first in grid order on a tie
        key = np.abs(x)
        best = np.full(n, np.inf if defuzz == "som" else -np.inf)
        (np.minimum if defuzz == "som" else np.maximum).at(best, rows, key)
        tie = key == best[rows]
        rows, idx = rows[tie], idx[tie]
        defuzz = "som"
    if defuzz == "som":
        pick = np.full(n, grid.size - 1)
        np.minimum.at(pick, rows, idx)
    else:
        pick = np.zeros(n, dtype=np.intp)
        np.maximum.at(pick, rows, idx)
    return grid[pick]


def _fast_output(spec: FisSpec, compiled: _Compiled, strengths_t: np.ndarray, j: int, matlab):
    """``(value, empty)`` of output ``j`` on the fast path (see :func:`infer`)."""
    plan = compiled.plans[j]
    if _centroid_planned(spec, plan):
        area, moment, none = _fast_centroid(spec, compiled, strengths_t, j)
        with np.errstate(divide="ignore", invalid="ignore"):
            return moment / area, none
    agg = ChunkAggregate(
        strengths_t,
        compiled.rules_of[j],
        compiled.sets_of[j],
        compiled.tables[j],
        spec.implication,
        spec.aggregation,
    )
    grid = compiled.grids[j]
    defuzz = (MATLAB_DEFUZZERS if matlab else DEFUZZERS)[spec.defuzz]
    if spec.defuzz in ("centroid", "bisector"):
        y = agg.full()
        return defuzz(grid, y), empty_rows(y)
    m = maximisers(agg, compiled.blocks[j])
    return _from_maximisers(spec.defuzz, matlab, grid, m, agg.n), m.empty


def _check_batch(spec: FisSpec, x) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != len(spec.inputs):
        raise ValueError(f"x must have shape (n, {len(spec.inputs)}), got {x.shape}")
    if np.isnan(x).any():
        raise ValueError("x contains NaN")
    return x


def _sugeno_output(spec: FisSpec, strengths_t: np.ndarray, x_clipped: np.ndarray, j: int):
    """Output ``j`` of a Sugeno system: ``(value, empty)`` over the rows.

    Each rule with a consequent on ``j`` gives a level ``z`` (its constant, or
    ``a . x + c`` at the clipped inputs); ``wtaver`` = sum(w z) / sum(w), ``wtsum`` =
    sum(w z); empty where sum(w) == 0.
    """
    var = spec.outputs[j]
    n = strengths_t.shape[1]
    num = np.zeros(n)
    den = np.zeros(n)
    for r, rule in enumerate(spec.rules):
        s = rule.consequents[j]
        if s is None:
            continue
        fs = var.sets[s]
        if fs.shape == "constant":
            z = fs.params[0]
        else:
            z = x_clipped @ np.asarray(fs.params[:-1]) + fs.params[-1]
        w = strengths_t[r]
        num += w * z
        den += w
    empty = ~(den > 0.0)
    if spec.defuzz == "wtsum":
        return num, empty
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / den, empty


#: ``mode`` values of :func:`infer`.
MODES = ("exact", "matlab")
#: Output samples of MATLAB's ``evalfis`` (its default ``NumSamplePoints``).
MATLAB_POINTS = 101


def _sugeno_fast(spec: FisSpec, strengths_t: np.ndarray, x_clipped: np.ndarray, j: int):
    """:func:`_sugeno_output` with each consequent's level computed once per set (not per
    rule) and the sums as matrix products: equal to it within float rounding."""
    var = spec.outputs[j]
    rules = [r for r, rule in enumerate(spec.rules) if rule.consequents[j] is not None]
    n = strengths_t.shape[1]
    if not rules:
        return np.zeros(n), np.ones(n, dtype=bool)
    sets = np.array([spec.rules[r].consequents[j] for r in rules])
    levels = np.empty((len(var.sets), n))
    for k, fs in enumerate(var.sets):
        if fs.shape == "constant":
            levels[k] = fs.params[0]
        else:
            levels[k] = x_clipped @ np.asarray(fs.params[:-1]) + fs.params[-1]
    w = strengths_t[rules]  # (R, n)
    num = np.einsum("rn,rn->n", w, levels[sets])
    den = w.sum(axis=0)
    empty = ~(den > 0.0)
    if spec.defuzz == "wtsum":
        return num, empty
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / den, empty


def infer(spec: FisSpec, x, *, method: str = "auto", mode: str = "exact") -> InferenceResult:
    """Evaluate ``spec`` at the rows of ``x`` (float ``(n, n_inputs)``).

    ``method``: ``"auto"`` and ``"fast"`` (the same: the fast path covers every spec) or
    ``"dense"`` (always the naive sampled path). The fast path:

    - centroid: :mod:`octofuzz.golden.fast_centroid`'s prefix sums (min implication, or sum
      aggregation; no sampling at all), else the aggregate sampled set by set (not rule by
      rule; bit for bit the dense aggregate with max aggregation);
    - bisector: the aggregate sampled set by set, then the dense bisector;
    - mom / som / lom: the maximisers found from block bounds
      (:func:`octofuzz.golden.fast_defuzz.maximisers`), the whole grid only for rows whose
      maximum the bounds cannot isolate;
    - Sugeno: each consequent level once per set, sums as matrix products.

    ``mode="matlab"`` reproduces MATLAB's ``evalfis`` for a Mamdani system: the output
    range sampled at :data:`MATLAB_POINTS` points (whatever ``resolution`` says), the
    discrete centroid ``sum(x mu) / sum(mu)``, MATLAB's bisector, and ``som`` / ``lom``
    as the maximiser smallest / largest in absolute value
    (:data:`octofuzz.golden.defuzz.MATLAB_DEFUZZERS`), on either path. A Sugeno system
    evaluates the same in both modes.
    """
    x = _check_batch(spec, x)
    if method not in ("auto", "fast", "dense"):
        raise ValueError(f"unknown method {method!r}")
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}")
    matlab = mode == "matlab" and not spec.is_sugeno
    if matlab:
        spec = replace(spec, resolution=MATLAB_POINTS)
    use_fast = method != "dense"
    lo = np.array([v.lo for v in spec.inputs])
    hi = np.array([v.hi for v in spec.inputs])
    saturated = (x < lo) | (x > hi)
    clipped = np.clip(x, lo, hi)
    n = x.shape[0]
    outputs = np.empty((n, len(spec.outputs)))
    empty = np.zeros((n, len(spec.outputs)), dtype=bool)
    if spec.is_sugeno:
        chunk = _FAST_CHUNK_ROWS
        compiled = None
    else:
        compiled = _compile(spec, matlab)
        dense_chunk = max(1, _DENSE_CHUNK_CELLS // spec.resolution)
        full = not use_fast or _needs_full_grid(spec, compiled)
        if full:
            chunk = dense_chunk
        elif spec.defuzz in ("mom", "som", "lom"):
            chunk = _MAXIMISER_CHUNK_ROWS
        else:
            chunk = _FAST_CHUNK_ROWS
    defuzzers = MATLAB_DEFUZZERS if matlab else DEFUZZERS
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        strengths_t = _rule_strengths_t(spec, _fuzzify_t(spec, clipped[start:stop]))
        for j, var in enumerate(spec.outputs):
            if spec.is_sugeno:
                sugeno = _sugeno_fast if use_fast else _sugeno_output
                value, none = sugeno(spec, strengths_t, clipped[start:stop], j)
            elif use_fast:
                value, none = _fast_output(spec, compiled, strengths_t, j, matlab)
            else:
                agg = aggregate_dense(spec, strengths_t.T, j)
                none = empty_rows(agg)
                value = defuzzers[spec.defuzz](compiled.grids[j], agg)
            outputs[start:stop, j] = np.where(none, 0.5 * (var.lo + var.hi), value)
            empty[start:stop, j] = none
    return InferenceResult(
        outputs=outputs, no_rule_fired=empty.any(axis=1), input_saturated=saturated
    )


def evaluate_reference(
    spec: FisSpec, x, *, method: str = "auto", mode: str = "exact"
) -> dict[str, np.ndarray]:
    """CSV columns of the float reference at ``x``: output names (float64), then
    ``<input>_saturated`` and ``no_rule_fired`` (0/1 int64), like
    ``octofuzz.golden.fixed.evaluate_fixed`` without the ``_raw`` columns."""
    result = infer(spec, x, method=method, mode=mode)
    cols: dict[str, np.ndarray] = {}
    for j, name in enumerate(spec.output_names):
        cols[name] = result.outputs[:, j]
    for i, name in enumerate(spec.input_names):
        cols[saturated_name(name)] = result.input_saturated[:, i].astype(np.int64)
    cols[NO_RULE_FIRED] = result.no_rule_fired.astype(np.int64)
    return cols
