# SPDX-License-Identifier: MIT
"""Integer model: hand-derived outputs, flags, overrides, other widths and methods."""

import dataclasses
import tomllib
from fractions import Fraction

import numpy as np
import pytest
import tomli_w

from octofuzz.golden.fixed import FixedModel, evaluate_fixed, model_for
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.spec_source import KIND_DIRS

SPEC = load_spec("paper")
PL = SPEC.outputs[0].set_index("PL")


def _half_up(v: Fraction) -> int:
    """Nearest integer, ties away from zero (independent of octofuzz.golden.qformat)."""
    mag = abs(v)
    q = mag.numerator // mag.denominator
    q += 1 if 2 * (mag - q) >= 1 else 0
    return q if v >= 0 else -q


def _trapezoid_centroid(a, b, c, d) -> Fraction:
    a, b, c, d = map(Fraction, (a, b, c, d))
    return ((d * d + c * d + c * c) - (a * a + a * b + b * b)) / (3 * ((d + c) - (a + b)))


def _row(model, x_raw):
    res = model.infer_raw(np.array([x_raw]))
    return res.outputs_raw[0].tolist(), res.input_saturated[0].tolist(), bool(res.no_rule_fired[0])


def test_wavg_single_rule_by_hand():
    # dtheta = -30 (raw -1920): only NL; dphi = 0: only Z -> rule (NL, Z) alone, strength 1.0:
    # PL PL Z Z NL Z Z Z (Table 2). Each output = its consequent's centroid.
    pl = _half_up(_trapezoid_centroid(700, 875, 1050, 1050) * 16)
    assert pl == 14622  # 913.889 rpm in sQ11.4
    out, sat, none = _row(model_for(SPEC, "paper-q-wavg"), [-1920, 0])
    assert out == [pl, pl, 0, 0, -pl, 0, 0, 0]
    assert sat == [False, False] and not none


def test_centroid_single_rule_by_hand():
    # same input; centroid over 256 samples of the (unclipped) PL set, uQ1.8 degrees, sQ11.4
    ys = [Fraction(-1050) + Fraction(2100 * k, 255) for k in range(256)]

    def mu_pl(y):
        return Fraction(0) if y <= 700 else min(Fraction(1), (y - 700) / 175)

    t = [_half_up(mu_pl(y) * 256) for y in ys]
    yr = [_half_up(y * 16) for y in ys]
    q = _half_up(Fraction(sum(a * b for a, b in zip(t, yr, strict=True)), sum(t)))
    out, _, _ = _row(model_for(SPEC, "paper-q"), [-1920, 0])
    assert out == [q, q, 0, 0, -q, 0, 0, 0]


def test_table4_point_close_to_float_reference():
    x = np.array([[-3.2, 1.7]])
    ref = infer(SPEC, x).outputs[0]
    cols = evaluate_fixed(SPEC, "paper-q", x)
    got = np.array([cols[n][0] for n in SPEC.output_names])
    assert np.all(np.abs(got - ref) <= 0.005 * 2100)


def test_evaluate_fixed_columns_and_flags():
    x = np.array([[-3.2, 1.7], [30.004, -30.0], [45.0, 0.0]])
    cols = evaluate_fixed(SPEC, "paper-q", x)
    names = list(SPEC.output_names)
    assert list(cols) == (
        names
        + [f"{n}_raw" for n in names]
        + ["dtheta_saturated", "dphi_saturated", "no_rule_fired"]
    )
    assert cols["dW1R_raw"].dtype == np.int64 and cols["dW1R"].dtype == np.float64
    assert np.array_equal(cols["dW1R"], cols["dW1R_raw"] / 16.0)
    # 30.004 rounds to the in-range word 1920 but is outside the range as a real value
    assert cols["dtheta_saturated"].tolist() == [0, 1, 1]
    assert cols["dphi_saturated"].tolist() == [0, 0, 0]
    assert cols["no_rule_fired"].tolist() == [0, 0, 0]


def test_raw_saturation_and_word_check():
    model = model_for(SPEC, "paper-q")
    res = model.infer_raw(np.array([[-1921, 1920], [-2048, 2047], [-1920, 1921]]))
    assert res.input_saturated.tolist() == [[True, False], [True, True], [False, True]]
    # a saturated word gives the output of the range end it clamps to
    ends = model.infer_raw(np.array([[-1920, 1920], [-1920, 1920], [-1920, 1920]]))
    assert np.array_equal(res.outputs_raw, ends.outputs_raw)
    with pytest.raises(ValueError, match=r"input 'dphi': raw word outside sQ5.6"):
        model.infer_raw(np.array([[0, 2048]]))


def test_planted_constant_error_changes_output():
    model = model_for(SPEC, "paper-q-wavg")
    c = model.constants
    bad = [arr.copy() for arr in c.centroid_raw]
    bad[0][PL] += 1  # one LSB in one consequent centroid of dW1R
    planted = FixedModel(dataclasses.replace(c, centroid_raw=tuple(bad)))
    good_out, _, _ = _row(model, [-1920, 0])
    bad_out, _, _ = _row(planted, [-1920, 0])
    assert bad_out[0] == good_out[0] + 1 and bad_out[1:] == good_out[1:]


GAP_SPEC = """
[fis]
name = "gap"
and = "min"
implication = "min"
aggregation = "max"
defuzz = "centroid"
resolution = 161

[[inputs]]
name = "x"
unit = "u"
range = [0, 10]
[inputs.sets]
A = ["triangle", 0, 2, 4]
B = ["triangle", 6, 8, 10]

[[outputs]]
name = "y"
unit = "v"
range = [-4, 12]
[outputs.sets]
LO = ["triangle", -4, 0, 4]
HI = ["triangle", 4, 8, 12]

[rules]
columns = ["x", "y"]
rows = [["A", "LO"], ["B", "HI"]]
"""


def _gap_config(arch):
    doc = {
        "fixed": {"name": f"gap-{arch}", "architecture": arch},
        "formats": {
            "input": "uQ4.4",
            "membership": "uQ1.6",
            "strength": "uQ1.6",
            "output": "sQ4.4",
        },
        "accumulators": {"numerator_bits": 24, "denominator_bits": 14},
    }
    if arch == "centroid":
        doc["centroid"] = {"samples": 17, "lanes": 1}
    return doc


@pytest.mark.parametrize("arch", ["centroid", "wavg"])
def test_no_rule_fired_gives_midpoint_and_flag(tmp_path, arch):
    (tmp_path / "gap.toml").write_text(GAP_SPEC)
    spec = load_spec(tmp_path / "gap.toml")
    (tmp_path / "c.toml").write_text(tomli_w.dumps(_gap_config(arch)))
    model = model_for(spec, tmp_path / "c.toml")
    # x = 5 (raw 80): in the gap; x = 7 (raw 112): B = 0.5, HI clipped at 0.5 (centroid 8);
    # x = 2 (raw 32): A = 1, LO (centroid 0); raw 200 (12.5) saturates to 10, where B = 0
    res = model.infer_raw(np.array([[80], [112], [32], [200]]))
    assert res.outputs_raw[:, 0].tolist() == [64, 128, 0, 64]  # midpoint (−4+12)/2 = 4 = 64
    assert res.no_rule_fired.tolist() == [True, False, False, True]
    assert res.input_saturated[:, 0].tolist() == [False, False, False, True]


def _variant(tmp_path, replacements, name="variant.toml"):
    text = (KIND_DIRS["fuzzy"] / "paper.toml").read_text()
    for old, new in replacements:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text)
    return load_spec(path)


def _config(tmp_path, edits, base="paper-q"):
    doc = tomllib.loads((KIND_DIRS["config"] / f"{base}.toml").read_text())
    for table, values in edits.items():
        doc.setdefault(table, {}).update(values)
    path = tmp_path / "cfg.toml"
    path.write_text(tomli_w.dumps(doc))
    return path


def _random_words(model, n, seed):
    rng = np.random.default_rng(seed)
    cols = [rng.integers(f.min_raw, f.max_raw + 1, size=n) for f in model.constants.input_formats]
    return np.stack(cols, axis=1)


def _max_error_pct(spec, config, points=61):
    g = [np.linspace(v.lo, v.hi, points) for v in spec.inputs]
    x = np.stack([m.ravel() for m in np.meshgrid(*g, indexing="ij")], axis=1)
    cols = evaluate_fixed(spec, config, x)
    got = np.stack([cols[n] for n in spec.output_names], axis=1)
    return 100 * np.abs(got - infer(spec, x).outputs).max() / 2100


def test_other_widths_work_without_code_changes(tmp_path):
    # 15-bit inputs, 10-bit degrees reduced to 9-bit strengths, sQ12.6 outputs, 128 samples
    path = _config(
        tmp_path,
        {
            "fixed": {"name": "wide"},
            "formats": {
                "input": "sQ6.8",
                "membership": "uQ1.10",
                "strength": "uQ1.9",
                "output": "sQ12.6",
            },
            "rounding": {"strength": "half-even", "divide": "half-even"},
            "accumulators": {"numerator_bits": 34, "denominator_bits": 17},
            "centroid": {"samples": 128, "lanes": 16},
        },
    )
    model = model_for(SPEC, path)
    c = model.constants
    assert c.membership_rom[0].shape == (1 << 15, 7) and c.sample_raw[0].shape == (128,)
    x = _random_words(model, 3000, 1)
    fast, naive = model.infer_raw(x), model.infer_raw_naive(x)
    assert np.array_equal(fast.outputs_raw, naive.outputs_raw)
    assert _max_error_pct(SPEC, path) <= 0.5


@pytest.mark.slow
@pytest.mark.parametrize("arch", ["centroid", "wavg"])
def test_product_and_implication(tmp_path, arch):
    spec = _variant(
        tmp_path, [('and = "min"', 'and = "prod"'), ('implication = "min"', 'implication = "prod"')]
    )
    base = "paper-q" if arch == "centroid" else "paper-q-wavg"
    model = model_for(spec, _config(tmp_path, {}, base))
    x = _random_words(model, 3000, 2)
    fast, naive = model.infer_raw(x), model.infer_raw_naive(x)
    assert np.array_equal(fast.outputs_raw, naive.outputs_raw)
    assert np.array_equal(fast.no_rule_fired, naive.no_rule_fired)
    if arch == "centroid":  # the float reference's dense (prod) path is slow: a coarse grid
        assert _max_error_pct(spec, _config(tmp_path, {}, base), points=11) <= 0.5


def test_strengths_and_accumulators_by_hand():
    model = model_for(SPEC, "paper-q-wavg")
    # dtheta = -3.2 deg -> raw round(-204.8) = -205 -> -3.203125: NS = 0.640625, Z = 0.359375
    # (exact: NS = 164/256, Z = 92/256); dphi = 1.7 -> raw 109 -> 1.703125: Z = 0.659375
    # -> 168.8 -> 169, PS = 0.340625 -> 87.2 -> 87
    w = model.strengths_raw(np.array([[-205, 109]]))[0]
    names = SPEC.inputs[0].set_names
    fired = {
        (names[a], names[b]): int(w[r])
        for r, (a, b) in enumerate(rule.antecedents for rule in SPEC.rules)
        if w[r]
    }
    assert fired == {("NS", "Z"): 164, ("NS", "PS"): 87, ("Z", "Z"): 92, ("Z", "PS"): 87}
    num, den = model.accumulators_raw(np.array([[-205, 109]]))
    assert den[0].tolist() == [164 + 87 + 92 + 87] * 8
    # dW1L: (NS, Z) and (NS, PS) conclude PS (centroid 175 rpm = 2800), the others Z (0)
    assert num[0][1] == (164 + 87) * 2800
    out, _, _ = _row(model, [-205, 109])
    assert out[1] == _half_up(Fraction((164 + 87) * 2800, 430))
