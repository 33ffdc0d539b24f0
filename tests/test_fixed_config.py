# SPDX-License-Identifier: MIT
"""Fixed-point config loading: the shipped configs, and every refusal with its exact text."""

import copy
import tomllib

import numpy as np
import pytest
import tomli_w

from octofuzz.golden.errors import ConfigError
from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.qformat import QFormat
from octofuzz.golden.spec_loader import load_spec
from octofuzz.golden.spec_source import KIND_DIRS

SPEC = load_spec("paper")


def _base(name="paper-q"):
    return tomllib.loads((KIND_DIRS["config"] / f"{name}.toml").read_text())


def _write(tmp_path, doc, name="c.toml"):
    path = tmp_path / name
    path.write_text(tomli_w.dumps(doc))
    return path


def _refused(tmp_path, doc, message):
    path = _write(tmp_path, doc)
    with pytest.raises(ConfigError) as info:
        load_fixed_config(path, SPEC)
    assert str(info.value) == f"{path}: {message}"


@pytest.mark.parametrize("name", ["paper-q", "paper-q-wavg", "paper-q8", "paper-q8-wavg"])
def test_shipped_configs_load(name):
    cfg = load_fixed_config(name, SPEC)
    assert cfg.name == name
    assert cfg.architecture == ("wavg" if name.endswith("wavg") else "centroid")
    same = load_fixed_config(KIND_DIRS["config"] / f"{name}.toml", SPEC)
    assert same.input_formats == cfg.input_formats


def test_default_config_formats():
    cfg = load_fixed_config("paper-q", SPEC)
    assert cfg.input_formats == (QFormat.parse("sQ5.6"),) * 2
    assert [f.width for f in cfg.input_formats] == [12, 12]  # 2 x 12-bit inputs
    assert cfg.output_formats == (QFormat.parse("sQ11.4"),) * 8
    assert (cfg.samples, cfg.lanes) == (256, 4)
    assert [f.width for f in load_fixed_config("paper-q8", SPEC).input_formats] == [8, 8]


def test_wavg_worst_case_denominator_by_hand(tmp_path):
    # Each input's sets sum to at most 1.0 (= 256 in uQ1.8) and every set is the antecedent
    # of 7 rules, so the sum of 49 strengths is at most 7 * 256 = 1792: 11 bits.
    cfg = load_fixed_config("paper-q-wavg", SPEC)
    assert build_constants(SPEC, cfg).denominator_bound == 1792
    doc = _base("paper-q-wavg")
    doc["accumulators"]["denominator_bits"] = 10
    _refused(
        tmp_path,
        doc,
        "accumulators.denominator_bits: 10 bits cannot hold the worst-case "
        "denominator 1792 for spec 'paper' (needs 11)",
    )


def _centroid_numerator_bound_by_interp() -> int:
    """Worst-case centroid numerator of ``paper`` + ``paper-q``, derived apart from golden/:
    every used output set fires fully, so the aggregate at each of the 256 samples of
    [-1050, 1050] rpm is the union (max) of the 7 sets of paper.toml, here evaluated with
    ``np.interp`` on their breakpoints (golden/ evaluates them exactly in ``Fraction``),
    rounded half-up to uQ1.8 (x256); times |y| rounded half-up to sQ11.4 LSBs (x16)."""
    sets = [  # a, b, c, d (rpm): 0 -> 1 on [a, b], 1 on [b, c], 1 -> 0 on [c, d]
        (-1050, -1050, -875, -700),
        (-875, -525, -525, -175),
        (-350, -175, -175, 0),
        (-175, 0, 0, 175),
        (0, 175, 175, 350),
        (175, 525, 525, 875),
        (700, 875, 1050, 1050),
    ]
    y = np.linspace(-1050, 1050, 256)
    mu = [np.interp(y, [a, b, c, d], [float(a == b), 1, 1, float(c == d)]) for a, b, c, d in sets]
    mu_raw = np.floor(np.max(mu, axis=0) * 256 + 0.5).astype(np.int64)
    y_raw = np.floor(y * 16 + 0.5).astype(np.int64)
    return int((mu_raw * np.abs(y_raw)).sum())


def test_numerator_overflow_refused(tmp_path):
    # 426885616 < 2^29: 29 magnitude bits + sign = 30, the width paper-q.toml ships
    bound = _centroid_numerator_bound_by_interp()
    assert bound == 426885616
    assert build_constants(SPEC, load_fixed_config("paper-q", SPEC)).numerator_bound[0] == bound
    doc = _base()
    doc["accumulators"]["numerator_bits"] = 29
    _refused(
        tmp_path,
        doc,
        "accumulators.numerator_bits: 29 bits cannot hold the "
        "worst-case numerator magnitude 426885616 for spec 'paper' (needs 30, signed)",
    )
    doc["accumulators"]["numerator_bits"] = 30
    assert load_fixed_config(_write(tmp_path, doc, "ok.toml"), SPEC).numerator_bits == 30


def test_centroid_bounds_are_sound():
    # the worst cases the widths are checked against really bound the accumulators
    from octofuzz.golden.fixed import model_for

    model = model_for(SPEC, "paper-q8")
    x = [[a, b] for a in range(-128, 128, 3) for b in range(-128, 128, 5)]
    num, den = model.accumulators_raw(x)
    c = model.constants
    assert den.max() <= c.denominator_bound and abs(num).max() <= max(c.numerator_bound)


def test_width_over_64_refused(tmp_path):
    doc = _base()
    doc["formats"]["output"] = "sQ60.10"
    _refused(tmp_path, doc, "formats.output: sQ60.10 is 71 bits wide; the limit is 64")


def test_output_range_not_representable(tmp_path):
    doc = _base()
    doc["formats"]["output"] = "sQ9.6"
    _refused(
        tmp_path,
        doc,
        "formats.output: sQ9.6 holds [-512, 511.984], not the range [-1050, 1050] of 'dW1R'",
    )


def test_input_range_not_representable_per_input(tmp_path):
    doc = _base()
    doc["formats"]["inputs"] = {"dphi": "sQ4.6"}
    _refused(
        tmp_path,
        doc,
        "formats.inputs.dphi: sQ4.6 holds [-16, 15.9844], not the range [-30, 30] of 'dphi'",
    )


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            lambda d: d["fixed"].update(architecture="fir"),
            "fixed.architecture: unknown architecture 'fir' (allowed: centroid, wavg, sugeno)",
        ),
        (
            lambda d: d["fixed"].pop("architecture"),
            "fixed.architecture: missing (one of centroid, wavg, sugeno)",
        ),
        (
            lambda d: d.update(extra={}),
            "extra: unknown key (allowed: fixed, formats, rounding, saturation, accumulators, "
            "centroid, sugeno)",
        ),
        (
            lambda d: d["rounding"].update(divide="nearest"),
            "rounding.divide: unknown rounding 'nearest' (allowed: truncate, half-up, half-even)",
        ),
        (
            lambda d: d["formats"].update(membership="sQ1.8"),
            "formats.membership: sQ1.8: degrees need an unsigned format with >= 1 integer bit "
            "(so that 1.0 is exact), e.g. 'uQ1.8'",
        ),
        (
            lambda d: d["formats"].update(strength="uQ1.9"),
            "formats.strength: uQ1.9 has more fractional bits than the membership format uQ1.8",
        ),
        (
            lambda d: d["formats"].update(input="s5.6"),
            "formats.input: 's5.6' is not a Q format (expected e.g. 'sQ5.10' or 'uQ0.8': s/u, "
            "'Q', integer bits excluding sign, '.', fractional bits)",
        ),
        (
            lambda d: d["formats"].update(inputs={"roll": "sQ5.6"}),
            "formats.inputs.roll: no such input in the spec (has: dtheta, dphi)",
        ),
        (
            lambda d: d["formats"].update(input="sQ5.16"),
            "formats.input: sQ5.16 is 22 bits; inputs are limited to 20 bits (the membership "
            "ROM has 2**width rows)",
        ),
        (
            lambda d: d["formats"].update(membership="uQ1.31", strength="uQ1.31"),
            "formats.membership: uQ1.31 is 32 bits; degrees are limited to 31 bits (a product of "
            "two must fit the int64 model)",
        ),
        (
            lambda d: d["accumulators"].update(denominator_bits=63),
            "accumulators.denominator_bits: 63 is outside [1, 62]",
        ),
        (
            lambda d: d["centroid"].update(lanes=7),
            "centroid.lanes: 7 does not divide samples = 256",
        ),
        (lambda d: d["centroid"].update(samples=1), "centroid.samples: 1 is outside [2, 65536]"),
        (
            lambda d: d.pop("centroid"),
            "centroid: missing table (samples, lanes) for architecture 'centroid'",
        ),
        (
            lambda d: d["saturation"].update(output="wrap"),
            "saturation.output: unsupported 'wrap' (the only behaviour is 'clamp': saturate to "
            "the range; inputs also raise their flag)",
        ),
        (
            lambda d: d["accumulators"].update(numerator_bits="32"),
            "accumulators.numerator_bits: expected an integer, got '32'",
        ),
        (
            lambda d: d["accumulators"].update(numerator_bits=65),
            "accumulators.numerator_bits: 65 is outside [2, 64]",
        ),
    ],
)
def test_refusals(tmp_path, edit, message):
    doc = copy.deepcopy(_base())
    edit(doc)
    _refused(tmp_path, doc, message)


def test_wavg_refuses_centroid_table(tmp_path):
    doc = _base("paper-q-wavg")
    doc["centroid"] = {"samples": 64, "lanes": 4}
    _refused(tmp_path, doc, "centroid: only valid with architecture = 'centroid'")


def test_not_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[fixed\n")
    with pytest.raises(ConfigError, match=rf"^{bad}: toml: "):
        load_fixed_config(bad, SPEC)
    with pytest.raises(
        ConfigError, match=r"^nope\.toml: config: no such file and no built-in config "
    ):
        load_fixed_config("nope.toml", SPEC)


def test_spec_fit_checks(tmp_path):
    spec_text = (KIND_DIRS["fuzzy"] / "paper.toml").read_text()
    mom = tmp_path / "mom.toml"
    mom.write_text(spec_text.replace('defuzz = "centroid"', 'defuzz = "mom"'))
    # the centroid architecture implements every Mamdani defuzzifier on its samples
    assert load_fixed_config("paper-q", load_spec(mom)).architecture == "centroid"
    # wavg is a weighted average of set centroids: it refuses, naming the way out
    with pytest.raises(ConfigError) as info:
        load_fixed_config("paper-q-wavg", load_spec(mom))
    assert str(info.value).endswith(
        "fixed.architecture: 'wavg' is a weighted average of set centroids, not defuzz = "
        "'mom'; use architecture = 'centroid'"
    )
