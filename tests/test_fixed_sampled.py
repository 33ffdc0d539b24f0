# SPDX-License-Identifier: MIT
"""The centroid architecture's sum aggregation and bisector / mom / som / lom
(docs/fixed-point.md C6s-C8s, D1-D5): fast path = literal path, the definitions against
independent oracles (scikit-fuzzy's defuzz, the float reference's MATLAB bisector), the
aggregate bound, and the distance to the float reference."""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hw_fixtures import write_tiny  # noqa: E402

from octofuzz.golden.defuzz import matlab_bisector, matlab_centroid  # noqa: E402
from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config  # noqa: E402
from octofuzz.golden.fixed.sampled_defuzz import aggregate, sampled_sums  # noqa: E402
from octofuzz.golden.reference import infer  # noqa: E402
from octofuzz.golden.spec_loader import load_spec  # noqa: E402

DEFUZZ = ("centroid", "bisector", "mom", "som", "lom")
COMBOS = list(itertools.product(("min", "prod"), ("max", "sum"), DEFUZZ))


def tiny_variant(folder: Path, imp: str, agg: str, dz: str):
    spec_path, config_path = write_tiny(folder, arch="centroid")
    text = spec_path.read_text()
    text = text.replace('implication = "min"', f'implication = "{imp}"')
    text = text.replace('aggregation = "max"', f'aggregation = "{agg}"')
    text = text.replace('defuzz = "centroid"', f'defuzz = "{dz}"')
    path = folder / f"tiny-{imp}-{agg}-{dz}.toml"
    path.write_text(text)
    spec = load_spec(str(path))
    return spec, build_constants(spec, load_fixed_config(str(config_path), spec))


def all_words(c) -> np.ndarray:
    fmt = c.input_formats[0]
    w = np.arange(fmt.min_raw, fmt.max_raw + 1)
    return np.array(list(itertools.product(w, w)), dtype=np.int64)


@pytest.mark.parametrize(("imp", "agg", "dz"), COMBOS)
def test_fast_path_equals_literal_path(tmp_path, imp, agg, dz):
    spec, c = tiny_variant(tmp_path, imp, agg, dz)
    model = FixedModel(c)
    x = all_words(c)
    fast, naive = model.infer_raw(x), model.infer_raw_naive(x)
    assert np.array_equal(fast.outputs_raw, naive.outputs_raw)
    assert np.array_equal(fast.no_rule_fired, naive.no_rule_fired)
    # every output is a sample point (bisector, som, lom) or inside the range
    out = fast.outputs_raw[:, 0]
    assert out.min() >= c.output_lo_raw[0] and out.max() <= c.output_hi_raw[0]
    if dz in ("bisector", "som", "lom"):
        fired = ~fast.no_rule_fired
        assert np.isin(out[fired], c.sample_raw[0]).all()


def _random_aggs(rng, n, m):
    agg = rng.integers(0, 6, size=(n, m))
    agg[rng.random((n, m)) < 0.3] = 0
    agg[0] = 0  # the all-zero aggregate
    agg[1] = 3  # a plateau over every sample
    return agg


def test_definitions_against_independent_oracles():
    skfuzzy = pytest.importorskip("skfuzzy")
    rng = np.random.default_rng(17)
    m = 12
    y = np.sort(rng.integers(-40, 41, size=m))
    agg = _random_aggs(rng, 400, m)
    grid = y.astype(np.float64)
    for dz in DEFUZZ:
        num, den = sampled_sums(agg, y, dz)
        assert den[0] == 0 and (den[1:] > 0).all() == bool((agg[1:].max(axis=1) > 0).all())
        for row in range(1, agg.shape[0]):
            mu = agg[row].astype(np.float64)
            if not mu.any():
                assert den[row] == 0
                continue
            if dz == "centroid":
                assert num[row] / den[row] == pytest.approx(matlab_centroid(grid, mu[None])[0])
            elif dz == "bisector":  # MATLAB's discrete bisector, the float reference's code
                assert num[row] == matlab_bisector(grid, mu[None])[0]
            else:
                want = skfuzzy.defuzz(grid, mu, dz)
                got = num[row] / den[row] if dz == "mom" else num[row]
                assert got == pytest.approx(want)


def test_sum_aggregate_bound_is_sound_and_attained(tmp_path):
    for imp in ("min", "prod"):
        spec, c = tiny_variant(tmp_path, imp, "sum", "centroid")
        x = all_words(c)
        w_t = FixedModel(c).strengths_raw(x).T
        agg = aggregate(
            w_t,
            c.consequents[:, 0],
            c.sample_membership[0],
            method=c.implication,
            aggregation="sum",
            g=c.strength_format.frac_bits,
            mode=c.rounding.implication,
        )
        assert agg.max() <= c.aggregate_bound
        assert agg.max() > c.one_strength  # sum aggregation exceeds 1.0: not clipped
        assert agg.sum(axis=1).max() <= c.denominator_bound


def test_sum_aggregation_refuses_narrow_accumulators(tmp_path):
    spec, c = tiny_variant(tmp_path, "min", "sum", "centroid")
    config_path = tmp_path / "tiny-centroid.toml"
    narrow = tmp_path / "narrow.toml"
    narrow.write_text(
        config_path.read_text().replace("denominator_bits = 12", "denominator_bits = 9")
    )
    from octofuzz.golden.errors import ConfigError

    with pytest.raises(ConfigError, match=r"accumulators.denominator_bits: 9 bits .*needs 10"):
        load_fixed_config(str(narrow), spec)


#: fixed minus float (exact mode) at the same real input, every input word of the tiny spec:
#: centroid and bisector stay within one sample step h = (hi - lo) / (M - 1) of the float
#: reference (the aggregate is sampled at M points instead of the spec's resolution).
@pytest.mark.parametrize(("imp", "agg"), list(itertools.product(("min", "prod"), ("max", "sum"))))
@pytest.mark.parametrize("dz", ["centroid", "bisector"])
def test_tracks_float_reference_within_one_sample_step(tmp_path, imp, agg, dz):
    spec, c = tiny_variant(tmp_path, imp, agg, dz)
    x = all_words(c)
    fixed = FixedModel(c).infer_raw(x).outputs_raw[:, 0] * float(c.output_formats[0].lsb)
    ref = infer(spec, x * float(c.input_formats[0].lsb)).outputs[:, 0]
    var = spec.outputs[0]
    step = (var.hi - var.lo) / (c.samples - 1)
    assert np.abs(fixed - ref).max() <= step
