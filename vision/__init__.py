# SPDX-License-Identifier: MIT
"""Vision front-end of the paper's decision system (section 4, Figures 7, 8, 10).

camera image -> preparation (:mod:`~octofuzz.vision.prepare`: Gabor + PCA, or the
undecimated Mexican-hat transform) -> curb band (:mod:`~octofuzz.vision.band`) ->
block limits and ternary values (:mod:`~octofuzz.vision.segment`, Figure 8's
majority heuristic) -> Hopfield decisions per triple (:mod:`~octofuzz.vision.decide`).
:func:`analyse_image` runs it all; :mod:`~octofuzz.vision.dataset` makes labelled
synthetic sets, :mod:`~octofuzz.vision.evaluate` and :mod:`~octofuzz.vision.report`
measure the accuracy. Parameters: :class:`VisionParams` (one place, documented).
"""

from octofuzz.vision.params import DEFAULT_PARAMS, METHODS, VisionParams
from octofuzz.vision.pipeline import VisionResult, analyse_image

__all__ = ["DEFAULT_PARAMS", "METHODS", "VisionParams", "VisionResult", "analyse_image"]
