# SPDX-License-Identifier: MIT
"""Properties of the fixed model (hypothesis): exact antisymmetry, zero in -> zero out,
outputs in range, saturation flags, fast path == literal path (exhaustive for 8-bit inputs)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from octofuzz.golden.fixed import evaluate_fixed, model_for
from octofuzz.golden.spec_loader import load_spec

SPEC = load_spec("paper")
CONFIGS = ["paper-q", "paper-q-wavg", "paper-q8", "paper-q8-wavg"]
#: (mirror, original): the paper's symmetric rotor pairs
PAIRS = [("dW3R", "dW1R"), ("dW3L", "dW1L"), ("dW4R", "dW2R"), ("dW4L", "dW2L")]
#: raw words of +-30 deg, by hand: sQ5.6 -> 30 * 64, sQ5.2 -> 30 * 4
RANGE_RAW = {"paper-q": 1920, "paper-q-wavg": 1920, "paper-q8": 120, "paper-q8-wavg": 120}
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _words(config):
    fmt = model_for(SPEC, config).constants.input_formats[0]
    word = st.integers(fmt.min_raw, fmt.max_raw)
    return st.lists(st.tuples(word, word), min_size=1, max_size=40).map(np.array)


def _mirror_index(var, s):
    return len(var.sets) - 1 - s


def test_output_sets_are_mirror_images():
    # precondition of the antisymmetry property: set s of every output mirrors set S-1-s
    for var in SPEC.outputs:
        for s, fs in enumerate(var.sets):
            m = var.sets[_mirror_index(var, s)]
            assert fs.shape == m.shape
            assert tuple(-p for p in reversed(fs.params)) == m.params


def _mirrored_rules(a, b):
    """Rules whose consequent for output b is the mirror of the one for output a."""
    ia, ib = SPEC.output_names.index(a), SPEC.output_names.index(b)
    var = SPEC.outputs[ia]
    return np.array(
        [r.consequents[ib] == _mirror_index(var, r.consequents[ia]) for r in SPEC.rules]
    )


def test_antisymmetry_holds_in_spec_where_expected():
    # dW3R/dW1R, dW4R/dW2R, dW4L/dW2L mirror in all 49 rules; Table 2 breaks dW3L/dW1L
    # in one row: dtheta NL, dphi Z gives dW1L = PL but dW3L = Z (not NL)
    counts = {pair: int(_mirrored_rules(pair[1], pair[0]).sum()) for pair in PAIRS}
    assert counts == {PAIRS[0]: 49, PAIRS[1]: 48, PAIRS[2]: 49, PAIRS[3]: 49}


@pytest.mark.parametrize("config", CONFIGS)
def test_antisymmetry_exact(config):
    model = model_for(SPEC, config)
    names = SPEC.output_names

    @SETTINGS
    @given(_words(config))
    def check(x):
        out = model.infer_raw(x).outputs_raw
        fired = model.strengths_raw(x) > 0
        for mirror, orig in PAIRS:
            ok_rules = _mirrored_rules(orig, mirror)
            holds = ~(fired & ~ok_rules).any(axis=1)  # every fired rule is mirrored
            a, b = names.index(orig), names.index(mirror)
            assert np.array_equal(out[holds, b], -out[holds, a])

    check()


@pytest.mark.parametrize("config", CONFIGS)
def test_antisymmetry_dw3l_around_the_table2_break(config):
    # dtheta = -30 (NL): exact where (NL, Z) does not fire (|dphi| >= 5), broken where it does
    model = model_for(SPEC, config)
    r = RANGE_RAW[config]
    out = model.infer_raw(np.array([[-r, r // 2], [-r, -r], [-r, r // 6], [-r, 0]])).outputs_raw
    assert np.array_equal(out[:3, 5], -out[:3, 1])
    assert out[3, 5] == 0 and out[3, 1] > 0  # dW1L = PL's centroid, dW3L = Z's


@pytest.mark.parametrize("config", CONFIGS)
def test_zero_in_zero_out(config):
    res = model_for(SPEC, config).infer_raw(np.array([[0, 0]]))
    assert res.outputs_raw.tolist() == [[0] * 8]
    assert not res.input_saturated.any() and not res.no_rule_fired.any()
    cols = evaluate_fixed(SPEC, config, np.array([[0.0, 0.0]]))
    assert all(cols[n][0] == 0.0 for n in SPEC.output_names)


@pytest.mark.parametrize("config", CONFIGS)
def test_outputs_in_range_and_flags(config):
    model = model_for(SPEC, config)
    lim = 1050 << model.constants.output_formats[0].frac_bits
    r = RANGE_RAW[config]

    @SETTINGS
    @given(_words(config))
    def check(x):
        res = model.infer_raw(x)
        assert res.outputs_raw.min() >= -lim and res.outputs_raw.max() <= lim
        assert np.array_equal(res.input_saturated, np.abs(x) > r)
        assert not res.no_rule_fired.any()  # every input of the paper fires a rule

    check()


@SETTINGS
@given(st.lists(st.tuples(st.floats(-40, 40), st.floats(-40, 40)), min_size=1, max_size=30))
def test_real_inputs_flag_exactly_outside_range(xs):
    x = np.array(xs)
    cols = evaluate_fixed(SPEC, "paper-q-wavg", x)
    assert cols["dtheta_saturated"].tolist() == (np.abs(x[:, 0]) > 30).astype(int).tolist()
    assert cols["dphi_saturated"].tolist() == (np.abs(x[:, 1]) > 30).astype(int).tolist()


@pytest.mark.parametrize("config", ["paper-q", "paper-q-wavg"])
def test_fast_equals_literal(config):
    model = model_for(SPEC, config)

    @SETTINGS
    @given(_words(config))
    def check(x):
        fast, slow = model.infer_raw(x), model.infer_raw_naive(x)
        assert np.array_equal(fast.outputs_raw, slow.outputs_raw)
        assert np.array_equal(fast.input_saturated, slow.input_saturated)
        assert np.array_equal(fast.no_rule_fired, slow.no_rule_fired)

    check()


@pytest.mark.slow
@pytest.mark.parametrize("config", ["paper-q8", "paper-q8-wavg"])
def test_fast_equals_literal_exhaustive_8bit(config):
    a = np.arange(1 << 16)
    x = np.stack([(a >> 8) - 128, (a & 255) - 128], axis=1)  # all 65,536 pairs
    model = model_for(SPEC, config)
    fast, slow = model.infer_raw(x), model.infer_raw_naive(x)
    assert np.array_equal(fast.outputs_raw, slow.outputs_raw)
    assert np.array_equal(fast.input_saturated, slow.input_saturated)
    assert np.array_equal(fast.no_rule_fired, slow.no_rule_fired)
