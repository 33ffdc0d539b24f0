# SPDX-License-Identifier: MIT
"""The piecewise-linear membership unit (docs/fixed-point.md step 2, ``membership_unit``):
config, exactness against the ROM for the linear shapes, the segment table's error against
the float shapes, the model's two paths, the RTL unit in Amaranth's simulator."""

from __future__ import annotations

import tomllib
from fractions import Fraction

import numpy as np
import pytest
import tomli_w
from pwl_fixtures import planted_pwl, write_mixed

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.fixed.exact_shapes import membership_table
from octofuzz.golden.fixed.pwl import approximation_error, evaluate_pwl, pwl_rows
from octofuzz.golden.fixed.quant import format_report, quant_errors
from octofuzz.golden.membership import membership as float_membership
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.spec_source import KIND_DIRS

PAPER = load_spec("paper")


def _paper(name, **fixed):
    doc = tomllib.loads((KIND_DIRS["config"] / f"{name}.toml").read_text())
    doc["fixed"].update(fixed)
    return doc


def _load(tmp_path, doc, spec=PAPER):
    path = tmp_path / "c.toml"
    path.write_text(tomli_w.dumps(doc))
    return load_fixed_config(path, spec)


@pytest.mark.slow
def test_default_unit_by_input_width(tmp_path):
    assert load_fixed_config("paper-q", PAPER).membership_unit == "rom"  # 12-bit inputs
    assert load_fixed_config("paper-q8", PAPER).membership_unit == "rom"
    assert load_fixed_config("paper-q16", PAPER).membership_unit == "pwl"
    doc = _paper("paper-q")
    doc["formats"]["input"] = "sQ5.8"  # 14 bits, no membership_unit key
    assert _load(tmp_path, doc).membership_unit == "pwl"
    doc["formats"]["input"] = "sQ5.7"  # 13 bits
    assert _load(tmp_path, doc).membership_unit == "pwl"
    doc["formats"]["input"] = "sQ5.6"
    assert _load(tmp_path, doc).membership_unit == "rom"
    assert _load(tmp_path, _paper("paper-q", membership_unit="pwl")).membership_unit == "pwl"
    assert _load(tmp_path, _paper("paper-q16", membership_unit="rom")).membership_unit == "rom"


def test_unknown_unit_refused_naming_the_field(tmp_path):
    with pytest.raises(ConfigError) as info:
        _load(tmp_path, _paper("paper-q", membership_unit="cordic"))
    assert str(info.value) == (
        f"{tmp_path / 'c.toml'}: fixed.membership_unit: unknown unit 'cordic' (allowed: rom, pwl)"
    )


@pytest.mark.parametrize("mode", ["half-up", "truncate", "half-even"])
@pytest.mark.parametrize(
    "input_fmt",
    [
        "sQ5.6",
        pytest.param("sQ5.10", marks=pytest.mark.slow),
        pytest.param("sQ6.9", marks=pytest.mark.slow),
    ],
)
def test_linear_shapes_equal_the_rom_at_every_word(tmp_path, mode, input_fmt):
    doc = _paper("paper-q", membership_unit="pwl")
    doc["formats"]["input"] = input_fmt
    doc["rounding"]["constants"] = mode
    c = build_constants(PAPER, _load(tmp_path, doc))
    fmt = c.input_formats[0]
    raw = fmt.from_address(np.arange(1 << fmt.width, dtype=np.int64))
    sat = np.clip(raw, c.input_lo_raw[0], c.input_hi_raw[0])
    den = 1 << fmt.frac_bits
    for i, var in enumerate(PAPER.inputs):
        for s, fs in enumerate(var.sets):
            table = c.membership_pwl[i][s]
            assert table.exact
            # the ROM's definition, computed here independently of build_constants
            rom = np.array(membership_table(fs, sat.tolist(), den, 256, mode))
            assert np.array_equal(evaluate_pwl(table, raw), rom), (input_fmt, mode, fs.name)
            if mode != "half-even":
                assert table.segments <= 8  # a handful of breakpoints, not 2**W rows
            # half-even: exact too, but every tie rounded down splits a piece (docs)
        assert approximation_error(c, i).max() == 0


def test_paper_q16_segments_and_multiplier_widths():
    c = build_constants(PAPER, load_fixed_config("paper-q16", PAPER))
    for tables in c.membership_pwl:
        for t in tables:
            # sets on an input of 16 bits: slope x (16-bit d) fits one DSP48E1 (25 x 18)
            assert t.segments <= 5
            assert max(abs(k) for k in t.slopes).bit_length() + 1 <= 25
            assert t.shift <= 20


def _gauss_bound(fs, var, c, i) -> float:
    """Interpolation error bound of a gaussian, in membership LSBs: h**2 / 8 * max|f''|
    (max|f''| = 1 / sigma**2) times 2**F, plus three half-LSB roundings (endpoint values,
    the interpolation, the ROM's own)."""
    t = c.membership_pwl[i][[s.name for s in var.sets].index(fs.name)]
    h = float((1 << t.shift) * c.input_formats[i].lsb)
    sigma = fs.params[1]
    return h * h / 8 / sigma**2 * (1 << c.membership_format.frac_bits) + 1.5


@pytest.mark.parametrize(
    "input_fmt", ["sQ3.4", "sQ3.8", pytest.param("sQ3.12", marks=pytest.mark.slow)]
)
def test_segment_table_error_within_the_interpolation_bound(tmp_path, input_fmt):
    spec_path, config_path = write_mixed(tmp_path, input_fmt=input_fmt)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(config_path), spec))
    one = 1 << c.membership_format.frac_bits
    for i, var in enumerate(spec.inputs):
        fmt = c.input_formats[i]
        raw = np.arange(c.input_lo_raw[i], c.input_hi_raw[i] + 1)
        x = raw * float(fmt.lsb)
        errs = approximation_error(c, i)
        for s, fs in enumerate(var.sets):
            t = c.membership_pwl[i][s]
            if fs.shape in ("triangle", "trapezoid"):
                assert t.exact and errs[s] == 0
                continue
            assert not t.exact
            assert t.segments <= 2**6 + 2  # from the input format: <= 64 over the range
            got = evaluate_pwl(t, raw) / one
            true = float_membership(fs, x)
            worst = float(np.abs(got - true).max()) * one  # against the float shape
            if fs.shape == "gaussian":
                assert worst <= _gauss_bound(fs, var, c, i)
            assert worst <= 2.0  # measured: 1 LSB of uQ1.6 at every width here
            assert errs[s] <= 2


def test_fast_and_literal_model_agree(tmp_path):
    spec_path, config_path = write_mixed(tmp_path)
    spec = load_spec(str(spec_path))
    for arch in ("wavg", "centroid"):
        spec_path, config_path = write_mixed(tmp_path, arch=arch)
        c = build_constants(spec, load_fixed_config(str(config_path), spec))
        grid = np.stack(np.meshgrid(np.arange(-128, 128), np.arange(-128, 128)), -1)
        x = grid.reshape(-1, 2)
        model = FixedModel(c)
        a, b = model.infer_raw(x), model.infer_raw_naive(x)
        assert np.array_equal(a.outputs_raw, b.outputs_raw)
        assert np.array_equal(a.input_saturated, b.input_saturated)
    c16 = build_constants(PAPER, load_fixed_config("paper-q16", PAPER))
    x = np.random.default_rng(4).integers(-32768, 32768, size=(4000, 2))
    m16 = FixedModel(c16)
    assert np.array_equal(m16.infer_raw(x).outputs_raw, m16.infer_raw_naive(x).outputs_raw)


def test_planted_pwl_lsb_changes_the_model(tmp_path):
    spec_path, config_path = write_mixed(tmp_path)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(config_path), spec))
    bad = planted_pwl(c)
    diff = pwl_rows(bad.membership_pwl[0], c.input_formats[0]) - pwl_rows(
        c.membership_pwl[0], c.input_formats[0]
    )
    assert set(np.unique(diff).tolist()) == {0, 1}  # one LSB, one set, one segment
    x = np.stack(np.meshgrid(np.arange(-128, 128), np.arange(-128, 128)), -1).reshape(-1, 2)
    good_out = FixedModel(c).infer_raw(x).outputs_raw
    assert (FixedModel(bad).infer_raw(x).outputs_raw != good_out).any()
    assert (FixedModel(bad).infer_raw_naive(x).outputs_raw != good_out).any()


def test_quant_report_counts_the_segment_table(tmp_path):
    spec_path, config_path = write_mixed(tmp_path)
    spec = load_spec(str(spec_path))
    report = quant_errors(spec, str(config_path), points_per_input=41)
    assert report.membership_unit == "pwl"
    assert [(i, s, shape) for i, s, shape, _ in report.pwl_errors] == [
        ("a", "Z", "gaussian"),
        ("b", "Z", "gbell"),
    ]
    text = format_report(report)
    assert "membership unit pwl: segment-table sets" in text
    assert "a.Z (gaussian)" in text
    rom = quant_errors(PAPER, "paper-q", points_per_input=11)
    assert rom.membership_unit == "rom" and rom.pwl_errors == ()
    assert "membership unit" not in format_report(rom)


def _sim_unit(c, i, words, width, fields, addrs):
    from amaranth.hdl import Module
    from amaranth.sim import Simulator

    from octofuzz.hw.membership_unit import PwlMembershipUnit

    dut = PwlMembershipUnit(c, i, words, width, fields)
    got = []

    async def bench(ctx):
        for a in addrs:
            ctx.set(dut.addr, a)
            ctx.set(dut.en, 1)
            await ctx.tick()
            ctx.set(dut.en, 0)
            ctx.set(dut.addr, (a + 1) % (1 << c.input_formats[i].width))  # en low: held
            await ctx.tick()
            got.append(ctx.get(dut.data))

    m = Module()
    m.submodules.dut = dut
    sim = Simulator(m)
    sim.add_clock(1e-6)
    sim.add_testbench(bench)
    sim.run()
    return got


def test_rtl_unit_gives_the_rom_word_one_clock_after_en(tmp_path):
    from octofuzz.hw.membership_unit import dense_fields

    spec_path, config_path = write_mixed(tmp_path)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(config_path), spec))
    mu_w = c.membership_format.width
    for i in range(2):
        rom = c.membership_rom[i]
        words = [sum(int(v) << (s * mu_w) for s, v in enumerate(row)) for row in rom.tolist()]
        addrs = list(range(0, 256, 3))
        got = _sim_unit(c, i, words, 3 * mu_w, dense_fields(rom, mu_w), addrs)
        assert got == [words[a] for a in addrs]


def test_rtl_unit_refuses_a_word_its_pieces_cannot_give(tmp_path):
    from octofuzz.hw.membership_unit import dense_fields, field_pieces

    spec_path, config_path = write_mixed(tmp_path)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(config_path), spec))
    mu_w = c.membership_format.width
    rom = c.membership_rom[0]
    words = [sum(int(v) << (s * mu_w) for s, v in enumerate(row)) for row in rom.tolist()]
    words[5] ^= 1  # one bit of set 0 at address 5
    with pytest.raises(AssertionError, match="field at bit 0 gives"):
        field_pieces(c, 0, words, dense_fields(rom, mu_w)[0])  # what the unit builds from


def test_exact_fit_is_checked_against_fractions():
    """A triangle whose slope needs a large shift (feet off the LSB grid) still fits exactly."""
    from octofuzz.golden.fixed.exact_shapes import exact_membership
    from octofuzz.golden.qformat import round_fraction

    c = build_constants(PAPER, load_fixed_config("paper-q16", PAPER))
    fmt = c.input_formats[0]
    fs = PAPER.inputs[0].sets[1]  # NM (-25, -15, -5)
    t = c.membership_pwl[0][1]
    for w in (-25 * 1024, -25 * 1024 + 1, -15 * 1024 - 1, -15 * 1024, -7777, -5 * 1024 - 1):
        want = round_fraction(exact_membership(fs, Fraction(w) * fmt.lsb) * 256, "half-up")
        assert int(evaluate_pwl(t, np.array([w]))[0]) == want


def test_every_shape_linear_ones_exact_smooth_ones_close(tmp_path):
    from pwl_fixtures import MIXED_SPEC

    text = MIXED_SPEC
    for old, new in (
        ('N = ["trapezoid", -4, -4, -2.3, 0.1]', 'N = ["z", -3, 0]'),
        ('Z = ["gaussian", 0.2, 1.1]', 'Z = ["gauss2", -0.5, 0.6, 0.5, 0.9]'),
        ('P = ["triangle", -0.3, 2.05, 4]', 'P = ["sigmoid", 3, 1.5]'),
        ('N = ["triangle", -4, -3, 0.7]', 'N = ["linz", -3, 0.3]'),
        ('Z = ["gbell", 1.3, 2.5, -0.1]', 'Z = ["pi", -2, -0.5, 0.5, 2]'),
        ('P = ["trapezoid", 0, 1.9, 3.1, 4]', 'P = ["lins", 1, 1]'),  # a step
    ):
        assert old in text
        text = text.replace(old, new)
    spec_path, config_path = write_mixed(tmp_path, input_fmt="sQ3.8")
    spec_path.write_text(text)
    spec = load_spec(str(spec_path))
    c = build_constants(spec, load_fixed_config(str(config_path), spec))
    exact = {(i, s) for i in range(2) for s in range(3) if c.membership_pwl[i][s].exact}
    assert exact == {(1, 0), (1, 2)}  # linz, lins
    errs = [approximation_error(c, i) for i in range(2)]
    assert errs[1][0] == errs[1][2] == 0
    assert c.membership_pwl[1][2].segments <= 3  # the step: two constants
    assert max(int(e.max()) for e in errs) <= 2
