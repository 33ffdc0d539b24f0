# SPDX-License-Identifier: MIT
"""Sugeno (TSK) fixed point, ``architecture = "sugeno"`` (docs/fixed-point.md "sugeno"):
fast path = literal path on every 8-bit input pair, hand-derived points, the stated bound
against the float reference at every pair, the saturation of wtsum, config refusals."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from sugeno_fixtures import SPECS, write_sugeno

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

WORDS = np.arange(-128, 128)
GRID = np.stack(np.meshgrid(WORDS, WORDS, indexing="ij"), -1).reshape(-1, 2)


def _load(tmp_path, name, extra=""):
    spec_path, cfg_path = write_sugeno(tmp_path, name, extra)
    spec = load_spec(str(spec_path))
    return spec, build_constants(spec, load_fixed_config(str(cfg_path), spec))


@pytest.mark.parametrize("name", [*sorted(SPECS), "sug1b"])
def test_fast_path_equals_the_literal_one_on_every_pair(tmp_path, name):
    _, c = _load(tmp_path, name)
    model = FixedModel(c)
    fast, naive = model.infer_raw(GRID), model.infer_raw_naive(GRID)
    assert np.array_equal(fast.outputs_raw, naive.outputs_raw)
    assert np.array_equal(fast.no_rule_fired, naive.no_rule_fired)
    assert np.array_equal(fast.input_saturated, naive.input_saturated)
    num, den = model.accumulators_raw(GRID)
    assert num.shape == den.shape == (GRID.shape[0], 1)


def _half_up(v: Fraction) -> int:
    mag = abs(v)
    q = mag.numerator // mag.denominator + (2 * (mag % 1) >= 1)
    return int(q if v >= 0 else -q)


def test_hand_derived_points(tmp_path):
    """Points where one rule alone fires with strength 1.0 (trapezoid plateaus, the Z peak):
    the output is that rule's level, rounded by hand (sQ4.3: 8 LSB per unit)."""
    _, c0 = _load(tmp_path, "sug0")
    _, c1 = _load(tmp_path, "sug1")
    m0, m1 = FixedModel(c0), FixedModel(c1)
    corner = np.array([[-64, -64]])  # a = b = -4: rule (N, N) only
    assert m0.infer_raw(corner).outputs_raw[0, 0] == -48  # NB = -6
    # L1 = 1.5 a - 0.75 b + 1 at (-4, -4) = -2
    assert m1.infer_raw(corner).outputs_raw[0, 0] == -16
    centre = np.array([[0, 0]])  # rule (Z, Z) only: C = 3.1 -> 24.8 LSB -> 25
    assert m1.infer_raw(centre).outputs_raw[0, 0] == 25
    assert m0.infer_raw(centre).outputs_raw[0, 0] == 0
    # a = 4, b = -4 (P, N): L2 = -0.5 * 4 + 2 * -4 + 0.3 = -9.7 -> -77.6 LSB -> -78 (outside
    # the range [-8, 8] but inside sQ4.3: not clamped, as the float reference)
    assert m1.infer_raw(np.array([[64, -64]])).outputs_raw[0, 0] == -78
    one = 1 << c1.strength_format.frac_bits
    num, den = FixedModel(c1).accumulators_raw(centre)
    assert (num[0, 0], den[0, 0]) == (25 * one, one)
    # level of L2 at (4, -4), exact in the accumulator: c at linear_frac bits + a_i x_i
    lf = c1.linear_frac[0]
    assert lf == 15 + 4  # coefficient sQ2.15 (|a| <= 2) + input frac 4
    assert int(c1.level_raw[0][1]) == _half_up(Fraction(3, 10) * 2**lf)


def _float_levels(spec, x):
    """Per rule the float level z_r (output 0) and its quantised-constant error bound."""
    var = spec.outputs[0]
    out = []
    for rule in spec.rules:
        fs = var.sets[rule.consequents[0]]
        if fs.shape == "constant":
            out.append(np.full(x.shape[0], fs.params[0]))
        else:
            out.append(x @ np.asarray(fs.params[:-1]) + fs.params[-1])
    return np.stack(out, axis=1)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_tracks_the_float_reference_within_the_stated_bound(tmp_path, name):
    """docs/fixed-point.md, "sugeno", bound: with ``y`` the float output at the exact input
    (the word's value), ``d = 2**-(F+1)`` (+ ``2**-(G+1)`` when G < F) the strength error and
    ``e_z`` the level error (``1/2`` output LSB for a constant, ``|sum (a'_i - a_i) x_i +
    (c' - c)| + 1/2`` output LSB for a linear set):
    wtaver ``|y' - y| <= 1/2 LSB + max e_z + d sum_r |z_r - y| / W'``, ``W'`` the fixed
    strength sum; wtsum ``|y' - y| <= 1/2 LSB + W' max e_z + d sum_r |z_r|``, where no
    level and no output saturates."""
    spec, c = _load(tmp_path, name)
    res = FixedModel(c).infer_raw(GRID)
    fmt = c.output_formats[0]
    lsb = float(fmt.lsb)
    x = GRID / 16.0
    y = infer(spec, x).outputs[:, 0]
    got = res.outputs_raw[:, 0] * lsb
    f_bits, g_bits = c.membership_format.frac_bits, c.strength_format.frac_bits
    d = 2.0 ** -(f_bits + 1) + (2.0 ** -(g_bits + 1) if g_bits < f_bits else 0.0) + 1e-12
    xc = np.clip(x, -4.0, 4.0)  # the levels use the clipped inputs (both models)
    z = _float_levels(spec, xc)
    # level error bound per rule, from the quantised coefficients
    var = spec.outputs[0]
    e_z = np.empty_like(z)
    for r, rule in enumerate(spec.rules):
        s = rule.consequents[0]
        fs = var.sets[s]
        if fs.shape == "constant":
            e_z[:, r] = lsb / 2
            continue
        a_q = c.coefficient_raw[0][s] * float(c.coefficient_formats[0].lsb)
        c_q = int(c.level_raw[0][s]) * 2.0 ** -c.linear_frac[0]
        e_z[:, r] = np.abs(xc @ (a_q - np.asarray(fs.params[:-1])) + c_q - fs.params[-1])
        e_z[:, r] += lsb / 2
    _, den = FixedModel(c).accumulators_raw(GRID)
    w_sum = den[:, 0] / 2.0**g_bits
    if spec.defuzz == "wtaver":
        bound = lsb / 2 + e_z.max(axis=1) + d * np.abs(z - y[:, None]).sum(axis=1) / w_sum
    else:
        bound = lsb / 2 + w_sum * e_z.max(axis=1) + d * np.abs(z).sum(axis=1)
    top = float(fmt.max_real)
    inside = (np.abs(z) < top).all(axis=1) & (np.abs(y) + bound < top)
    assert inside.sum() > 0.3 * GRID.shape[0]
    err = np.abs(got - y)
    assert (err[inside] <= bound[inside] + 1e-9).all(), float((err - bound)[inside].max())
    if name == "sug1sum":  # where the float is beyond the format, the fixed saturates
        # the sum of w z goes below -8 (and some levels saturate): the output saturates
        low = res.outputs_raw[:, 0] == fmt.min_raw
        assert low.any() and (y[low] <= float(fmt.min_real) + bound[low]).all()


def test_no_rule_fired_takes_the_midpoint_and_the_flag(tmp_path):
    spec_path, cfg_path = write_sugeno(tmp_path, "sug1")
    text = spec_path.read_text()
    # narrow input sets leave a gap around |a| ~ 1 where no rule fires
    text = text.replace('Z = ["triangle", -2, 0, 2]', 'Z = ["triangle", -0.5, 0, 0.5]', 1)
    text = text.replace(
        'N = ["trapezoid", -4, -4, -2, 0]', 'N = ["trapezoid", -4, -4, -2, -1.5]', 1
    )
    spec_path.write_text(text)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(cfg_path), spec))
    res = FixedModel(c).infer_raw(GRID)
    gap = res.no_rule_fired
    assert gap.sum() == 256 * len(range(-24, -7))  # a in [-1.5, -0.5]: words -24 .. -8
    assert (res.outputs_raw[gap, 0] == c.output_mid_raw[0]).all() and c.output_mid_raw[0] == 0
    ref = infer(spec, GRID / 16.0)
    assert np.array_equal(ref.no_rule_fired, gap)


def test_default_coefficient_format_and_an_explicit_one(tmp_path):
    _, c = _load(tmp_path, "sug1")
    # |a| <= 2: sQ1.16 stops at 2 - 2**-16, so 2 integer bits, 18 bits in all (DSP48E1 B port)
    assert str(c.coefficient_formats[0]) == "sQ2.15"
    # level accumulator: L2 = -0.5 a + 2 b + 0.3 is the largest: (16384 + 65536) * 64 (|x| <=
    # 4.0 = 64 words) + round(0.3 * 2**19) = 5400166 < 2**23, so 23 bits + sign
    assert c.linear_bits[0] == 24
    _, c2 = _load(tmp_path, "sug1", '\n[sugeno]\ncoefficient = "sQ2.5"\n')
    assert str(c2.coefficient_formats[0]) == "sQ2.5" and c2.linear_frac[0] == 9
    # -0.75 and 0.125 are exact in 5 fractional bits: -24, 4
    assert c2.coefficient_raw[0][0].tolist() == [48, -24] and c2.coefficient_raw[0][2][1] == 4


@pytest.mark.parametrize(
    "extra, arch, message",
    [
        ('\n[sugeno]\ncoefficient = "sQ0.8"\n', "sugeno", "sugeno.coefficient: sQ0.8 holds"),
        ('\n[sugeno]\ncoefficient = "uQ2.8"\n', "sugeno", "need a signed format"),
        ("\n[sugeno]\nfoo = 1\n", "sugeno", "sugeno.foo: unknown key"),
        ('\n[sugeno.coefficients]\nz = "sQ2.8"\n', "sugeno", "sugeno.coefficients.z: no such"),
        ("", "wavg", "fixed.architecture: spec 'sug1' is a Sugeno system"),
    ],
)
def test_config_refusals(tmp_path, extra, arch, message):
    spec_path, cfg_path = write_sugeno(tmp_path, "sug1", extra)
    cfg_path.write_text(cfg_path.read_text().replace('"sugeno"', f'"{arch}"'))
    spec = load_spec(str(spec_path))
    with pytest.raises(ConfigError, match="^" + str(cfg_path).replace(".", r"\.") + ": ") as info:
        load_fixed_config(str(cfg_path), spec)
    assert message in str(info.value)


def test_sugeno_architecture_needs_a_sugeno_spec_and_constants_in_format(tmp_path):
    from octofuzz.golden.spec_source import KIND_DIRS

    text = (KIND_DIRS["config"] / "paper-q8-wavg.toml").read_text()
    cfg_path = tmp_path / "paper-sugeno.toml"
    cfg_path.write_text(text.replace('"wavg"', '"sugeno"'))
    with pytest.raises(ConfigError, match="'sugeno' needs a Sugeno spec"):
        load_fixed_config(str(cfg_path), load_spec("paper"))
    spec_path, cfg_path = write_sugeno(tmp_path, "sug0")
    spec_path.write_text(spec_path.read_text().replace('"constant", 7]', '"constant", 17]'))
    spec = load_spec(str(spec_path))
    with pytest.raises(ConfigError, match="formats.output: sQ4.3 holds .* not the constant 17"):
        load_fixed_config(str(cfg_path), spec)


def test_an_input_without_sets_feeds_the_linear_levels_only(tmp_path):
    """sug1b: input b has no sets (only ``-`` in the rules) but is in every linear level:
    at a = -4 only rule (N, -) fires with strength 1 and y = L1 = 1.5 a - 0.75 b + 1."""
    spec, c = _load(tmp_path, "sug1b")
    assert c.membership_rom[1].shape == (256, 0)
    model = FixedModel(c)
    # b = 1.5 (word 24): -6 - 1.125 + 1 = -6.125 -> -49 LSB of sQ4.3 exactly
    assert model.infer_raw(np.array([[-64, 24]])).outputs_raw[0, 0] == -49
    # b = 3 is outside [-2, 2]: clipped to 2 in the level (-6 - 1.5 + 1 = -6.5), flagged
    res = model.infer_raw(np.array([[-64, 48]]))
    assert res.outputs_raw[0, 0] == -52 and res.input_saturated[0].tolist() == [False, True]
    y = infer(spec, GRID / 16.0).outputs[:, 0]
    # min over no antecedents of b: the strengths are a's memberships alone (1/2 LSB of F),
    # levels within 1/2 LSB + coefficient error: measured 0.121 (< 1 LSB of sQ4.3)
    assert np.abs(model.infer_raw(GRID).outputs_raw[:, 0] / 8 - y).max() <= 0.125
