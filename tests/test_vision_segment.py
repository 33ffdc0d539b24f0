# SPDX-License-Identifier: MIT
"""Figure 8's majority heuristic, block limits and Hopfield decisions of the vision front-end."""

import numpy as np
import pytest

from octofuzz.vision.decide import decide_blocks
from octofuzz.vision.params import DEFAULT_PARAMS
from octofuzz.vision.segment import find_limits, normalise_band, ternary_value

# Figure 8, pixel values as printed, segments left to right.
FIG8_LEFT = [1, 0.2, 0.1, 0.5, 0.3, 0.7, 0.6, 0.4, 0.23, 0.7, 0.1]
FIG8_MIDDLE = [0, 0, 0, 0.2, 0.1, 0, 0, 0, 0, 0, 0.1, 0, 0, 0, 0]
FIG8_RIGHT = [1, 1, 1, 1, 1, 0.2, 0.1, 1, 1, 1, 0.01, 0.8, 1, 1]


def test_figure8_vector_left_to_right():
    # The caption names the segments right to left: white, black, ambiguous;
    # the vector lists them left to right: [0, -1, 1].
    caption_right_to_left = [
        ternary_value(np.array(s)) for s in (FIG8_RIGHT, FIG8_MIDDLE, FIG8_LEFT)
    ]
    assert caption_right_to_left == [1, -1, 0]
    vector = [ternary_value(np.array(s)) for s in (FIG8_LEFT, FIG8_MIDDLE, FIG8_RIGHT)]
    assert vector == [0, -1, 1]


def test_figure8_segments_as_2d_subarrays():
    # A block is a 2-D subarray; the heuristic counts pixels, not rows.
    left = np.array(FIG8_LEFT * 3).reshape(3, -1)
    assert ternary_value(left) == 0
    assert ternary_value(np.array(FIG8_MIDDLE).reshape(3, 5)) == -1
    assert ternary_value(np.array(FIG8_RIGHT).reshape(2, 7)) == 1


def test_majority_is_strict():
    # exactly half white, half grey: no majority -> vague
    assert ternary_value(np.array([1.0, 1.0, 0.5, 0.5])) == 0
    assert ternary_value(np.array([1.0, 1.0, 1.0, 0.5])) == 1
    assert ternary_value(np.array([0.0, 0.0, 0.0, 0.5])) == -1
    # thresholds: 0.25 counts black, 0.72 counts white (inclusive)
    assert ternary_value(np.array([0.25, 0.25, 0.9])) == -1
    assert ternary_value(np.array([0.72, 0.72, 0.1])) == 1
    assert ternary_value(np.array([0.71, 0.71, 0.1])) == 0
    assert ternary_value(np.array([])) == 0


def test_limits_of_a_periodic_profile_with_a_worn_block():
    # edges every 50 px starting at 25; a worn block adds a weaker peak mid-block
    n = 400
    x = np.arange(n)
    edges = np.arange(25, n, 50)
    profile = sum(np.exp(-0.5 * ((x - e) / 2.0) ** 2) for e in edges)
    profile = profile + 0.4 * np.exp(-0.5 * ((x - 150) / 2.0) ** 2)  # inside block [125, 175)
    limits, width = find_limits(profile, DEFAULT_PARAMS)
    assert limits[0] == 0 and limits[-1] == n
    inner = limits[1:-1]
    assert len(inner) == len(edges)
    assert np.max(np.abs(np.array(inner) - edges)) <= 1
    assert width == pytest.approx(50, abs=1)


def test_decisions_follow_figure10():
    # [0, -1, 1] settles on [1, -1, 1] in more than one iteration: paint block 0 white.
    decisions, triples = decide_blocks([0, -1, 1])
    assert [d.action for d in decisions] == ["paint_white", "keep", "keep"]
    assert triples[0].state == (1, -1, 1) and triples[0].iterations > 1
    # a fundamental memory is recognised in one iteration: nothing to repaint
    decisions, triples = decide_blocks([1, -1, 1, -1, 1])
    assert all(d.action == "keep" and d.iterations == 1 for d in decisions)
    assert [t.iterations for t in triples] == [1, 1, 1]
    # an erased block between white and white is black; the triple centred on it decides
    decisions, _ = decide_blocks([-1, 1, 0, 1, -1])
    assert [d.action for d in decisions] == ["keep", "keep", "paint_black", "keep", "keep"]
    assert decisions[2].triple == 1
    # the triple centred on the erased block, [1, 0, -1], oscillates: the one ending at it,
    # [-1, 1, 0], converged and decides (before: "keep", no decision)
    decisions, triples = decide_blocks([-1, 1, 0, -1, 1])
    assert triples[1].vector == (1, 0, -1) and not triples[1].converged
    assert triples[0].converged and triples[0].state == (-1, 1, -1)
    assert decisions[2].triple == 0 and decisions[2].action == "paint_black"
    # fewer than three blocks: no triple, keep everything
    decisions, triples = decide_blocks([1, 0])
    assert triples == [] and [d.action for d in decisions] == ["keep", "keep"]


def test_documented_defaults_are_the_defaults():
    # every "``name`` [value]" in VisionParams' docstring must equal the field's default
    import ast
    import dataclasses
    import re

    from octofuzz.vision.params import VisionParams

    doc = VisionParams.__doc__
    fields = {f.name: f.default for f in dataclasses.fields(VisionParams)}
    documented = {}
    for name, text in re.findall(r"``(\w+)``\s*\[([^\]]+)\]", doc):
        if name not in fields:
            continue
        try:
            documented[name] = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            documented[name] = ast.literal_eval(text.split(",")[0])
    assert set(documented) == set(fields)
    for name, value in documented.items():
        default = fields[name]
        if isinstance(default, tuple):
            assert tuple(float(v) for v in value) == default, name
        else:
            assert (
                value == pytest.approx(default)
                if isinstance(default, float)
                else (value == default)
            ), name


def _perspective_profile(seed: int, weak: tuple[int, int]):
    """Limits whose gaps shrink by 8 % per block (perspective), two of them weak (a worn
    block's: bare concrete against its neighbours), on a noisy background."""
    n = 640
    x = np.arange(n)
    edges, e, g = [], 60.0, 100.0
    while e < n - 5:
        edges.append(e)
        e, g = e + g, g * 0.92
    rng = np.random.default_rng(seed)
    profile = 0.2 + 0.05 * np.convolve(rng.standard_normal(n), np.ones(9) / 3, mode="same")
    for k, e in enumerate(edges):
        profile += (0.05 if k in weak else 1.0) * np.exp(-0.5 * ((x - e) / 3.0) ** 2)
    return np.array(edges), profile


@pytest.mark.parametrize("seed", [2, 7, 15])
def test_weak_limits_of_a_worn_block_are_kept_under_perspective(seed):
    edges, profile = _perspective_profile(seed, (5, 6))
    limits, _ = find_limits(profile, DEFAULT_PARAMS)
    inner = np.array(limits[1:-1])
    assert len(inner) == len(edges)
    assert np.abs(inner - edges).max() <= 3
    # without the cost on gap changes the chain trades the two weak limits for one
    # between them, at no edge (gaps at the 1.2 bound: two blocks merged)
    hard, _ = find_limits(profile, DEFAULT_PARAMS.with_(gap_change_cost=0.0))
    hard = np.array(hard)
    assert not np.any(np.abs(hard[:, None] - edges[[5, 6]][None, :]) <= 3)
    between = hard[(hard > edges[4] + 3) & (hard < edges[7] - 3)]
    assert len(between) == 1


def _band_with_worn_end(rng, first: float):
    """A band of 10 blocks under perspective: the first two 60 columns long, the others
    40 (the median block width, 40, is what the normalisation window is sized by). The
    first block's level is ``first`` (0.5 = bare concrete: a fully worn white block),
    then black, white, ..., with a little noise."""
    levels = [first] + [0.08 if k % 2 else 0.9 for k in range(1, 10)]
    widths = [60, 60] + [40] * 8
    row = np.concatenate([np.full(n, v, np.float32) for v, n in zip(levels, widths, strict=True)])
    band = row[None, :].repeat(12, axis=0)
    return band + 0.01 * rng.standard_normal(band.shape).astype(np.float32)


def test_worn_block_at_the_strip_end_is_not_read_white():
    rng = np.random.default_rng(4)
    band = _band_with_worn_end(rng, 0.5)
    block = slice(7, 53)  # the first block, its margins trimmed
    norm = normalise_band(band, 40.0, DEFAULT_PARAMS)
    assert ternary_value(norm[:, block], DEFAULT_PARAMS) == 0
    # the window cut by the strip's start holds only the worn block and its black
    # neighbour: without the floor on its span, bare concrete is that window's white
    cut = normalise_band(band, 40.0, DEFAULT_PARAMS.with_(norm_end_span=0.0))
    assert ternary_value(cut[:, block], DEFAULT_PARAMS) == 1
    # an intact white block at the end is still white
    intact = normalise_band(_band_with_worn_end(rng, 0.88), 40.0, DEFAULT_PARAMS)
    assert ternary_value(intact[:, block], DEFAULT_PARAMS) == 1
