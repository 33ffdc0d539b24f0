# SPDX-License-Identifier: MIT
"""Light on the band under a cast shadow whose edge crosses the band slanted, and
under one side's dark texture (not a shadow)."""

from __future__ import annotations

import numpy as np
import pytest

from octofuzz.vision.band import Band, band_lighting
from octofuzz.vision.params import DEFAULT_PARAMS

W, H = 640, 120
CENTRE, HALF = 60.0, 10.0
X0 = 300.0  # where the shadow edge crosses the band's centre line
SLANT = 2.0  # the edge moves 2 columns per row: 36 columns between the two read lines


def _light(x, y):
    """Lit (1.0) right of the slanted edge, shadow (0.5) left of it, 2-column soft edge."""
    d = (x - X0) + (y - CENTRE) * SLANT
    return 0.5 + 0.5 / (1.0 + np.exp(-d / 2.0))


def _scene():
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float64)
    grey = 0.6 * _light(xx, yy)  # a flat surface under the shadow
    return grey.astype(np.float32), Band((CENTRE,), (HALF,))


@pytest.mark.parametrize("offset", [-0.5, 0.0, 0.5])
def test_aligned_gain_follows_the_slanted_shadow_edge(offset):
    grey, band = _scene()
    rows = np.array([offset])
    gain, glare = band_lighting(grey, band, DEFAULT_PARAMS, rows)
    assert gain.shape == (1, W) and glare.shape == (W,)
    y = CENTRE + offset * HALF
    cols = np.array([X0 - 60, X0 - 20, X0 + 20, X0 + 60]) - (y - CENTRE) * SLANT
    truth = _light(cols, y)  # relative light: the lit side is the reference (1.0)
    got = np.interp(cols, np.arange(W), gain[0])
    assert np.abs(got - truth).max() < 0.06


def test_column_average_is_wrong_between_the_two_read_lines():
    # without the alignment the two sides disagree near the edge: half-way values
    grey, band = _scene()
    params = DEFAULT_PARAMS.with_(illum_align=False, illum_combine="mean")
    gain, _ = band_lighting(grey, band, params, np.array([0.0]))
    got = np.interp([X0 - 20, X0 + 20], np.arange(W), gain[0])
    assert np.abs(got - 0.75).max() < 0.05  # truth there: 0.5 and 1.0


def test_uncorrelated_sides_are_read_in_the_same_column():
    # above: a shadow step; below: even light. No lag matches them (lag 0): with "mean"
    # each row weights the same column of both sides by its distance to them
    grey, band = _scene()
    grey[int(CENTRE) :, :] = 0.6
    rows = np.array([-0.5, 0.5])
    params = DEFAULT_PARAMS.with_(illum_combine="mean")
    gain, _ = band_lighting(grey, band, params, rows)
    top, _ = band_lighting(grey[: int(CENTRE)], band, params, rows)  # top side alone
    t = 0.5 * (params.illum_near + params.illum_far)
    w_bottom = (rows + t) / (2 * t)
    for k in range(2):
        want = (1 - w_bottom[k]) * top[k] + w_bottom[k] * 1.0
        np.testing.assert_allclose(gain[k], want, atol=1e-6)


def test_darkening_of_one_side_only_is_not_a_shadow_on_the_band():
    # the same scene with the default "max": the bottom side is evenly lit, so the band
    # is lit wherever it is; the top side alone still reads the step
    grey, band = _scene()
    grey[int(CENTRE) :, :] = 0.6
    rows = np.array([-0.5, 0.0, 0.5])
    gain, _ = band_lighting(grey, band, DEFAULT_PARAMS, rows)
    np.testing.assert_allclose(gain, 1.0, atol=1e-6)
    top, _ = band_lighting(grey[: int(CENTRE)], band, DEFAULT_PARAMS, rows)
    assert top.min() < 0.6


def test_dark_blotches_of_one_side_texture_leave_the_band_lit():
    # blotches (0.5 of the light) on the surface above only, none below: "max" reads the
    # band as lit, "mean" reads a quarter-deep shadow under each blotch
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float64)
    grey = np.full((H, W), 0.6)
    for x0 in (100.0, 330.0, 520.0):
        blotch = ((xx - x0) / 25.0) ** 2 + ((yy - (CENTRE - 18.0)) / 12.0) ** 2 < 1.0
        grey[blotch] = 0.3
    grey, band = grey.astype(np.float32), Band((CENTRE,), (HALF,))
    rows = np.array([0.0])
    gain, _ = band_lighting(grey, band, DEFAULT_PARAMS, rows)
    assert gain.min() > 0.99
    mean, _ = band_lighting(grey, band, DEFAULT_PARAMS.with_(illum_combine="mean"), rows)
    assert mean.min() < 0.85


def test_unknown_combination_is_refused():
    grey, band = _scene()
    with pytest.raises(ValueError, match="illum_combine 'median': must be 'max' or 'mean'"):
        band_lighting(grey, band, DEFAULT_PARAMS.with_(illum_combine="median"), np.array([0.0]))
