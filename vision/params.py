# SPDX-License-Identifier: MIT
"""Every tunable parameter of the vision front-end, in one place, with its default.

Lengths are in pixels of the *working image* (the input resized to
``work_width`` columns, aspect kept); they scale with ``work_width / 640``
so the defaults hold at any working size.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = ["METHODS", "MEXHAT_FILTERS", "VisionParams", "DEFAULT_PARAMS"]

#: Preparation methods of the paper (section 4, Figure 7-b and 7-c).
METHODS = ("gabor", "mexhat")
#: Implementations of the Mexican hat: OpenCV float32, or the integer model of the RTL.
MEXHAT_FILTERS = ("float", "fixed")


@dataclass(frozen=True)
class VisionParams:
    """Front-end parameters (defaults in brackets).

    Working image
        ``work_width`` [640]: columns of the working image; a wider input is
        reduced with area averaging (``cv2.INTER_AREA``), a narrower one is used
        as is. 0 = full resolution.
    Gabor + PCA (Figure 7-b)
        ``gabor_wavelengths_px`` [(4, 8, 16)] x ``gabor_orientations`` [4, i.e.
        0, 45, 90, 135 degrees]; sigma = 0.56 wavelength (one-octave bandwidth),
        aspect ``gabor_gamma`` [0.5]; quadrature pair (psi 0 and pi/2) -> local
        energy, smoothed by a Gaussian of sigma = ``gabor_energy_smooth`` [0.15] x
        wavelength; the features are
        standardised and projected on their first principal component
        (``pca_samples`` [20000] pixels drawn with ``pca_seed`` [0] fit the PCA).
    Mexican hat / LoG, undecimated (Figure 7-c)
        ``mexhat_sigmas_px`` [(1.5, 3, 6)]: dyadic scales, each computed at the
        full working resolution (no decimation); scale-normalised responses
        ``-sigma^2 * LoG`` combined as the root mean square over scales.
        ``mexhat_filter`` ["float"]: "float" (OpenCV, float32, reflected borders) or
        "fixed" (the bit-accurate integer model of the hardware core,
        :mod:`octofuzz.golden.mexhat_fixed`: u8 pixels, replicated borders).
    Kerb axis (any orientation, :mod:`~octofuzz.vision.orient`)
        ``orient`` [True]: search the axis angle and rectify a strip along it (False =
        the kerb is taken as running left to right across the whole image);
        ``orient_search_width`` [192] columns of the reduced grey image searched;
        ``orient_coarse_deg`` [6]: first angle step over [0, 180), refined twice
        by a third (2 steps each side); ``orient_min_run`` [0.3]: rows of the
        rotated image shorter than this share of its smaller side are not scored;
        ``orient_length_weight`` [0.5]: a row's excess score over the median row is
        multiplied by (its length / the longest row's) to this power (a short corner
        row is a small sample and wins by chance);
        ``strip_aspect`` [0.5625]: strip height / length (the strip is resampled to
        ``work_width`` columns); ``strip_end_margin`` [0.0]: the strip ends where the
        band's centre line comes within this many half-heights (its estimate from
        the search) of the image border;
        ``strip_poly_degree`` [1]: degree of the band's centre line in the strip (a
        straight kerb stays straight under perspective; replaces ``band_poly_degree``);
        ``strip_band_cue`` ["grey"]: the band is found in the strip on the local
        standard deviation along x of the grey image ("grey": high on both faces of the
        kerb, whose paint alternates) or of the prepared image ("prepared", as without
        ``orient``).
    Curb band
        ``band_window_frac`` [0.25]: width of the horizontal window (fraction of the
        image width) over which the local standard deviation of the prepared
        image is taken; the band is where it exceeds ``band_level`` [0.5] of the
        column's maximum (runs shorter than ``band_min_height_frac`` [0.04] of the
        image height are ignored); ``band_columns`` [48] sampled columns; the
        centre line is fitted by a degree-``band_poly_degree`` [2] polynomial, the
        half height by a line, with outlier rejection. Top and bottom are then
        moved to the strongest horizontal intensity edge within ``band_refine``
        [0.8] half-heights (0 = off) and refitted. ``band_inner`` [0.6] = central
        share of the band height read for limits and classification.
    Block limits
        ``limit_grey_weight`` [0.5]: share of the grey band's column-mean derivative
        blended into the prepared image's column profile (``pipeline.limit_profile``);
        ``limit_smooth_px`` [3.0]: Gaussian sigma of the band's column profile; edge
        evidence = profile scaled from its ``limit_baseline_pct`` [65] percentile (0)
        to its maximum (1), minus ``limit_cost`` [0.1] per limit; the
        limits are the chain of columns with the most edge evidence whose gaps lie
        between ``min_block_frac`` [0.04] and ``max_block_frac`` [0.30] of the image
        width and change by at most a factor ``gap_ratio`` [1.2] from one block to
        the next, each change costing ``gap_change_cost`` [0.1] x (its log ratio over
        log ``gap_ratio``) to the power ``gap_change_power`` [2.0] (perspective changes
        the gap slowly and steadily; small changes are nearly free); a border segment
        narrower than ``edge_block_min`` [0.3] of its neighbour is dropped.
    Classification (Figure 8)
        the band is first divided by the relative light falling on it (shadows),
        read from the surfaces between ``illum_near`` [1.4] and ``illum_far`` [2.2]
        half-heights from the band's centre line, above and below, as the median
        per column over its ``illum_ref_pct`` [90] percentile, smoothed along x
        with sigma ``illum_smooth_px`` [8] (``illum_correct`` [True]); with
        ``illum_align`` [True] a cast shadow's slant across the band is followed: the
        lag (at most ``illum_max_lag`` [0.2] of the width) that best correlates the
        light read above and below the band, if that correlation reaches
        ``illum_min_corr`` [0.7] (else 0), shifts the two readings for each band row
        in proportion to its distance from them (without ``illum_align`` both are read
        in the same column); ``illum_combine`` ["max"]: the band's light is the larger
        of the two readings (in shadow only where both sides are: one side's dark
        texture is not a shadow), or "mean" (weighted by the row's distance); glare, the
        excess of that median over its running median across ``glare_window_frac``
        [0.5] of the width minus ``glare_tolerance`` [0.03], is subtracted first
        (``glare_correct`` [True]) except from saturated pixels (>= ``saturated``
        [0.98]), which lost it to clipping; then
        intensities are normalised to [0, 1] between the local black and white
        levels (``norm_percentiles`` [(3, 97)] over ``norm_window_blocks`` [4]
        block widths of band; where that window is cut by an end of the strip, its
        span is at least ``norm_end_span`` [0.8] of the band-wide span: a worn block at
        the end may have no intact white in its cut window); a pixel is black if
        <= ``black_max`` [0.25], white
        if >= ``white_min`` [0.72], grey in between; a block is 1 / -1 when more
        than ``majority`` [0.5] of its pixels are white / black, else 0.
        ``block_margin`` [0.12]: share of the block width trimmed on each side
        (blurred limits). ``min_contrast`` [0.12]: a local white-black span below
        this falls back to the band-wide levels.
    Decisions
        ``hopfield_spec`` ["hopfield-paper"], ``hopfield_mode`` ["sync"].
    """

    work_width: int = 640
    gabor_wavelengths_px: tuple[float, ...] = (4.0, 8.0, 16.0)
    gabor_orientations: int = 4
    gabor_gamma: float = 0.5
    gabor_energy_smooth: float = 0.15
    pca_samples: int = 20000
    pca_seed: int = 0
    mexhat_sigmas_px: tuple[float, ...] = (1.5, 3.0, 6.0)
    mexhat_filter: str = "float"
    orient: bool = True
    orient_search_width: int = 192
    orient_coarse_deg: float = 6.0
    orient_min_run: float = 0.3
    orient_length_weight: float = 0.5
    strip_aspect: float = 0.5625
    strip_end_margin: float = 0.0
    strip_poly_degree: int = 1
    strip_band_cue: str = "grey"
    band_window_frac: float = 0.25
    band_level: float = 0.5
    band_columns: int = 48
    band_poly_degree: int = 2
    band_inner: float = 0.6
    band_min_height_frac: float = 0.04
    band_refine: float = 0.8
    limit_smooth_px: float = 3.0
    limit_grey_weight: float = 0.5
    min_block_frac: float = 0.04
    max_block_frac: float = 0.30
    gap_ratio: float = 1.2
    gap_change_cost: float = 0.1
    gap_change_power: float = 2.0
    limit_baseline_pct: float = 65.0
    limit_cost: float = 0.1
    edge_block_min: float = 0.3
    illum_correct: bool = True
    illum_near: float = 1.4
    illum_far: float = 2.2
    illum_ref_pct: float = 90.0
    illum_smooth_px: float = 8.0
    illum_align: bool = True
    illum_max_lag: float = 0.2
    illum_min_corr: float = 0.7
    illum_combine: str = "max"
    glare_correct: bool = True
    glare_window_frac: float = 0.5
    glare_tolerance: float = 0.03
    saturated: float = 0.98
    norm_percentiles: tuple[float, float] = (3.0, 97.0)
    norm_window_blocks: float = 4.0
    norm_end_span: float = 0.8
    black_max: float = 0.25
    white_min: float = 0.72
    majority: float = 0.5
    block_margin: float = 0.12
    min_contrast: float = 0.12
    hopfield_spec: str = "hopfield-paper"
    hopfield_mode: str = "sync"

    def with_(self, **changes) -> VisionParams:
        """A copy with some fields changed."""
        return replace(self, **changes)


DEFAULT_PARAMS = VisionParams()
